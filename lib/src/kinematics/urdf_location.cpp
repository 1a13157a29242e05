#include "urdf_location.hpp"

#include <tinyxml.h>

#include <array>
#include <regex>
#include <string_view>

namespace dcgplan::kinematics {

namespace {

TextPosition positionOf(const TiXmlNode& node) { return {node.Row(), node.Column()}; }

// The first element below `root` (at any depth) named `tag` whose `attribute` equals `value`.
const TiXmlElement* findElement(const TiXmlElement& root, const char* tag, const char* attribute,
                                std::string_view value) {
  for (const TiXmlElement* e = root.FirstChildElement(); e != nullptr; e = e->NextSiblingElement()) {
    const char* found = e->Attribute(attribute);
    if (e->ValueStr() == tag && found != nullptr && value == found) return e;
    if (const TiXmlElement* below = findElement(*e, tag, attribute, value)) return below;
  }
  return nullptr;
}

// The child element of a joint or link that the message is about, if it has one.
const TiXmlElement& narrowed(const TiXmlElement& element, const std::string& message) {
  static const std::regex mesh_file(R"(mesh '([^']+)')");
  std::smatch match;
  if (std::regex_search(message, match, mesh_file))
    if (const TiXmlElement* mesh = findElement(element, "mesh", "filename", match[1].str())) return *mesh;
  struct Mention {
    const char* words;
    const char* tag;
  };
  static constexpr std::array<Mention, 8> kMentions{{{"child link", "child"},
                                                     {"parent link", "parent"},
                                                     {"limit", "limit"},
                                                     {"axis", "axis"},
                                                     {"mimic", "mimic"},
                                                     {"dynamics", "dynamics"},
                                                     {"safety", "safety_controller"},
                                                     {"calibration", "calibration"}}};
  for (const Mention& mention : kMentions)
    if (message.find(mention.words) != std::string::npos)
      if (const TiXmlElement* child = element.FirstChildElement(mention.tag)) return *child;
  return element;
}

}  // namespace

TextPosition locateInUrdf(const std::string& xml, const std::string& message) {
  TiXmlDocument document;
  document.Parse(xml.c_str());
  if (document.Error()) return {document.ErrorRow(), document.ErrorCol()};
  const TiXmlElement* robot = document.RootElement();
  if (robot == nullptr) return {};
  static const std::regex named(R"((joint|link) [\['"]([^\]'"]+)[\]'"])", std::regex::icase);
  for (auto it = std::sregex_iterator(message.begin(), message.end(), named); it != std::sregex_iterator(); ++it) {
    const std::string kind = (*it)[1].str()[0] == 'j' || (*it)[1].str()[0] == 'J' ? "joint" : "link";
    const std::string name = (*it)[2].str();
    for (const TiXmlElement* e = robot->FirstChildElement(kind.c_str()); e != nullptr;
         e = e->NextSiblingElement(kind.c_str())) {
      const char* element_name = e->Attribute("name");
      if (element_name != nullptr && name == element_name) return positionOf(narrowed(*e, message));
    }
  }
  return {};
}

}  // namespace dcgplan::kinematics
