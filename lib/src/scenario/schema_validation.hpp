#pragma once
// Validation of a scenario document against schemas/scenario.schema.json (compiled into the
// library), with messages written for people: "unknown key 'psoe' (did you mean 'pose'?)".

#include <string>
#include <vector>

#include "dcgplan/core/error.hpp"
#include "yaml_document.hpp"

namespace dcgplan::scenario::detail {

// The schema text, as shipped in schemas/scenario.schema.json.
const std::string& scenarioSchemaText();

// Appends one diagnostic per schema violation, sorted by position.
void validateAgainstSchema(const YamlDocument& document, std::vector<Diagnostic>& diagnostics);

}  // namespace dcgplan::scenario::detail
