#include "yaml_document.hpp"

#include <yaml-cpp/yaml.h>

#include <charconv>
#include <cmath>
#include <regex>
#include <set>

namespace dcgplan::scenario::detail {

namespace {

Mark toMark(const YAML::Mark& mark) { return {mark.line + 1, mark.column + 1}; }

std::string escapePointerToken(const std::string& token) {
  std::string out;
  for (char c : token) {
    if (c == '~')
      out += "~0";
    else if (c == '/')
      out += "~1";
    else
      out += c;
  }
  return out;
}

}  // namespace

// The conversion went over a limit (kMaxValues, kMaxDepth): the document is refused at `mark`.
struct LimitExceeded {
  Mark mark;
  std::string pointer, message;
};

class YamlToJson {
 public:
  YamlToJson(YamlDocument& document, std::vector<Diagnostic>& diagnostics)
      : document_(document), diagnostics_(diagnostics) {}

  // `written` is the mark of the deepest node on the path that stands where it is written: an
  // alias's node carries the mark of its anchor, earlier in the file, and so does all below it.
  nlohmann::json convert(const YAML::Node& node, const std::string& pointer, int depth = 0, Mark written = {0, 0},
                         bool in_alias = false) {
    const Mark here = toMark(node.Mark());
    if (!in_alias && (here.line > written.line || (here.line == written.line && here.column >= written.column)))
      written = here;
    else
      in_alias = true;
    // Aliases are expanded here: nine levels of nine references to the level below are a 1 KB
    // file and 387 million values. Count every value as it is made, and the nesting; a limit is
    // reported where the text that expands so far is written.
    if (++values_ > kMaxYamlValues)
      throw LimitExceeded{
          written, pointer,
          "more than " + std::to_string(kMaxYamlValues) + " values (with aliases expanded): not a scenario"};
    if (depth > kMaxYamlDepth)
      throw LimitExceeded{written, pointer, "nested more than " + std::to_string(kMaxYamlDepth) + " levels deep"};
    document_.value_marks_[pointer] = toMark(node.Mark());
    switch (node.Type()) {
      case YAML::NodeType::Map: return convertMap(node, pointer, depth, written, in_alias);
      case YAML::NodeType::Sequence: {
        nlohmann::json array = nlohmann::json::array();
        std::size_t index = 0;
        for (const YAML::Node& item : node)
          array.push_back(convert(item, pointer + "/" + std::to_string(index++), depth + 1, written, in_alias));
        return array;
      }
      case YAML::NodeType::Scalar: return convertScalar(node, pointer);
      case YAML::NodeType::Null:
      case YAML::NodeType::Undefined: return nullptr;
    }
    return nullptr;
  }

 private:
  nlohmann::json convertMap(const YAML::Node& node, const std::string& pointer, int depth, Mark written,
                            bool in_alias) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& member : node) {
      const YAML::Node& key = member.first;
      if (!key.IsScalar()) {
        report(toMark(key.Mark()), pointer, "keys must be plain strings");
        continue;
      }
      const std::string name = key.Scalar();
      const std::string child = pointer + "/" + escapePointerToken(name);
      if (object.contains(name)) {
        report(toMark(key.Mark()), child, "duplicate key '" + name + "'");
        continue;
      }
      document_.key_marks_[child] = toMark(key.Mark());
      // A value that is an alias is caught against its key: the anchor is written before the key.
      object[name] = convert(member.second, child, depth + 1, in_alias ? written : toMark(key.Mark()), in_alias);
    }
    return object;
  }

  // YAML 1.2 core schema for plain scalars; quoted scalars are always strings. Unlike yaml-cpp's
  // as<bool>, "yes"/"no"/"on"/"off" stay strings, so they fail where a boolean is expected.
  nlohmann::json convertScalar(const YAML::Node& node, const std::string& pointer) {
    const std::string& text = node.Scalar();
    if (node.Tag() == "!") return text;
    static const std::set<std::string> kNull{"", "~", "null", "Null", "NULL"};
    static const std::set<std::string> kTrue{"true", "True", "TRUE"};
    static const std::set<std::string> kFalse{"false", "False", "FALSE"};
    if (kNull.count(text)) return nullptr;
    if (kTrue.count(text)) return true;
    if (kFalse.count(text)) return false;
    static const std::regex kInteger{R"([-+]?[0-9]+)"};
    static const std::regex kFloat{R"([-+]?(\.[0-9]+|[0-9]+(\.[0-9]*)?)([eE][-+]?[0-9]+)?)"};
    static const std::regex kNonFinite{
        R"([-+]?(\.inf|\.Inf|\.INF|inf|Inf|INF|infinity)|\.nan|\.NaN|\.NAN|nan|NaN|NAN)"};
    if (std::regex_match(text, kInteger)) {
      long long value = 0;
      const char* begin = text.data() + (text[0] == '+' ? 1 : 0);
      auto [end, error] = std::from_chars(begin, text.data() + text.size(), value);
      if (error == std::errc() && end == text.data() + text.size()) return value;
      return std::strtod(text.c_str(), nullptr);  // too large for an integer: keep it as a number
    }
    if (std::regex_match(text, kFloat)) {
      const double value = std::strtod(text.c_str(), nullptr);
      if (std::isfinite(value)) return value;
    }
    if (std::regex_match(text, kFloat) || std::regex_match(text, kNonFinite)) {
      report(toMark(node.Mark()), pointer, "'" + text + "' is not a finite number");
      return 0.0;  // a placeholder so that schema validation does not add a second error here
    }
    return text;
  }

  void report(Mark mark, const std::string& pointer, std::string message) {
    diagnostics_.push_back(
        {document_.file_, mark.line, mark.column, YamlDocument::dottedPath(pointer), std::move(message)});
  }

  YamlDocument& document_;
  std::vector<Diagnostic>& diagnostics_;
  std::size_t values_ = 0;
};

YamlDocument YamlDocument::parse(const std::string& text, const std::string& file,
                                 std::vector<Diagnostic>& diagnostics) {
  YamlDocument document;
  document.file_ = file;
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    diagnostics.push_back({file, e.mark.line + 1, e.mark.column + 1, "", "YAML syntax error: " + e.msg});
    return document;
  }
  document.value_marks_[""] = {1, 1};
  YamlToJson converter(document, diagnostics);
  try {
    document.root_ = converter.convert(root, "");
  } catch (const LimitExceeded& e) {
    // Named by the top-level key under which it happened (the full path may be thousands long).
    const std::string top = e.pointer.substr(0, e.pointer.find('/', 1));
    diagnostics.push_back({file, e.mark.line, e.mark.column, dottedPath(top), e.message});
    document.root_ = nullptr;
    return document;
  }
  document.value_marks_[""] = {1, 1};
  return document;
}

Mark YamlDocument::valueMark(const std::string& pointer) const {
  std::string p = pointer;
  while (true) {
    if (auto it = value_marks_.find(p); it != value_marks_.end()) return it->second;
    if (p.empty()) return {1, 1};
    p = p.substr(0, p.rfind('/'));
  }
}

Mark YamlDocument::keyMark(const std::string& pointer) const {
  if (auto it = key_marks_.find(pointer); it != key_marks_.end()) return it->second;
  return valueMark(pointer);
}

Diagnostic YamlDocument::at(const std::string& pointer, std::string message, bool at_key) const {
  const Mark mark = at_key ? keyMark(pointer) : valueMark(pointer);
  return {file_, mark.line, mark.column, dottedPath(pointer), std::move(message)};
}

std::string YamlDocument::dottedPath(const std::string& pointer) {
  std::string out;
  std::size_t start = 1;
  while (start <= pointer.size() && !pointer.empty()) {
    std::size_t end = pointer.find('/', start);
    if (end == std::string::npos) end = pointer.size();
    std::string token;  // unescaped: ~1 is '/', ~0 is '~'
    for (std::size_t i = start; i < end; ++i) {
      if (pointer[i] == '~' && i + 1 < end) {
        token.push_back(pointer[i + 1] == '1' ? '/' : '~');
        ++i;
      } else {
        token.push_back(pointer[i]);
      }
    }
    const bool is_index = !token.empty() && token.find_first_not_of("0123456789") == std::string::npos;
    if (is_index)
      out += "[" + token + "]";
    else
      out += (out.empty() ? "" : ".") + token;
    start = end + 1;
  }
  return out;
}

}  // namespace dcgplan::scenario::detail
