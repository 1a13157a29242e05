#pragma once
// Where in a URDF's text a problem lies, for FILE:LINE:COLUMN messages. urdfdom reports neither
// lines nor columns. Its messages, and ours, name the joint or link at fault (`joint [j1]`,
// `link 'hand'`), so the element is found again in the XML with TinyXML, urdfdom's own parser,
// which keeps the positions.

#include <string>

namespace dcgplan::kinematics {

struct TextPosition {
  int line = 0;    // 1-based; 0 when unknown
  int column = 0;  // 1-based; 0 when unknown
};

// The position of an XML syntax error in `xml`; else that of the first joint or link the message
// names that exists in the file, narrowed to its child element the message is about (<limit>,
// <axis>, <child>, <parent>, <mimic>, a <mesh> by its file name); else unknown.
TextPosition locateInUrdf(const std::string& xml, const std::string& message);

}  // namespace dcgplan::kinematics
