#pragma once
// Reading scenario files: YAML syntax, then the JSON Schema (schemas/scenario.schema.json), then
// the semantic checks (names, files, URDFs, joint limits, the start state, the goal). Every
// problem found is reported together as `FILE:LINE:COLUMN: key: message`.

#include <cstddef>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan {

// Scenario files larger than this are refused unread (docs/scenario-format.md, "Limits").
inline constexpr std::size_t kMaxScenarioBytes = 1024 * 1024;

// Throws dcgplan::InputError with all diagnostics when the file is not a valid scenario.
Scenario loadScenario(const std::filesystem::path& file);

// Same from text; `file` names it in messages and anchors relative paths.
Scenario parseScenario(const std::string& yaml_text, const std::filesystem::path& file);

// A scenario's text as the loader reads it, as JSON (numbers, booleans and strings typed as the
// schema sees them), with every relative path (robots' urdf, obstacles' mesh file) made absolute
// against the folder of `file`: a description that loads the same from anywhere. Throws
// InputError for text that is not YAML. (Python's Scenario.to_dict.)
nlohmann::json scenarioJson(const std::string& yaml_text, const std::filesystem::path& file);

// JSON as YAML text in block style (lists of numbers and short lists of strings in flow style,
// [0.1, 0.2, 0.3]); parseScenario reads it back as the same JSON. (Python's Scenario.to_yaml.)
std::string yamlText(const nlohmann::json& json);

// The JSON Schema the files are validated against (the text of schemas/scenario.schema.json).
const std::string& scenarioSchema();

}  // namespace dcgplan
