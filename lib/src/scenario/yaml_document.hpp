#pragma once
// A YAML file turned into JSON (for schema validation and typed reading) that remembers where each
// value came from, so every later error can say FILE:LINE:COLUMN.

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dcgplan/core/error.hpp"

namespace dcgplan::scenario::detail {

struct Mark {
  int line = 0;    // 1-based
  int column = 0;  // 1-based
};

// Limits of a scenario document (docs/scenario-format.md, "Limits").
inline constexpr std::size_t kMaxYamlValues = 100000;  // values after expanding aliases
inline constexpr int kMaxYamlDepth = 64;               // nesting of mappings and sequences

class YamlDocument {
 public:
  // Parses `text` (the content of `file`). Syntax errors, duplicate keys and non-finite numbers
  // are collected into `diagnostics` (parsing goes on where it can).
  static YamlDocument parse(const std::string& text, const std::string& file, std::vector<Diagnostic>& diagnostics);

  const nlohmann::json& root() const { return root_; }
  const std::string& file() const { return file_; }

  // Where the value at a JSON pointer ("/robots/0/start") starts; the nearest enclosing value
  // that has a mark if the pointer itself has none (a missing key).
  Mark valueMark(const std::string& pointer) const;
  const std::map<std::string, Mark>& valueMarks() const { return value_marks_; }
  // Where the key of the member at `pointer` starts (falls back to the value's mark).
  Mark keyMark(const std::string& pointer) const;

  // A diagnostic at the value (or key) behind `pointer`, with the dotted key path.
  Diagnostic at(const std::string& pointer, std::string message, bool at_key = false) const;

  // "/robots/0/start" -> "robots[0].start"
  static std::string dottedPath(const std::string& pointer);

 private:
  std::string file_;
  nlohmann::json root_;
  std::map<std::string, Mark> value_marks_;
  std::map<std::string, Mark> key_marks_;
  friend class YamlToJson;
};

}  // namespace dcgplan::scenario::detail
