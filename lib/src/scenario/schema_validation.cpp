#include "schema_validation.hpp"

#include <algorithm>
#include <memory>
#include <valijson/adapters/nlohmann_json_adapter.hpp>
#include <valijson/schema.hpp>
#include <valijson/schema_parser.hpp>
#include <valijson/validation_results.hpp>
#include <valijson/validator.hpp>

namespace dcgplan::scenario::detail {

namespace {

using nlohmann::json;

const json& schemaDocument() {
  static const json document = json::parse(scenarioSchemaText());
  return document;
}

const valijson::Schema& compiledSchema() {
  static const std::unique_ptr<valijson::Schema> schema = [] {
    auto compiled = std::make_unique<valijson::Schema>();
    valijson::SchemaParser parser;
    valijson::adapters::NlohmannJsonAdapter adapter(schemaDocument());
    parser.populateSchema(adapter, *compiled);
    return compiled;
  }();
  return *schema;
}

// The unescaped tokens of a JSON pointer.
std::vector<std::string> pointerTokens(const std::string& pointer) {
  std::vector<std::string> tokens;
  json::json_pointer parsed(pointer);
  while (!parsed.empty()) {
    tokens.insert(tokens.begin(), parsed.back());
    parsed.pop_back();
  }
  return tokens;
}

const json* resolveRef(const json* node) {
  while (node && node->is_object() && node->contains("$ref")) {
    const std::string ref = (*node)["$ref"].get<std::string>();  // "#/definitions/NAME"
    node = &schemaDocument().at(json::json_pointer(ref.substr(1)));
  }
  return node;
}

// The schema that applies to the value at `pointer` (nullptr when the schema has none).
const json* schemaAt(const std::string& pointer) {
  const json* node = resolveRef(&schemaDocument());
  for (const std::string& token : pointerTokens(pointer)) {
    if (!node) return nullptr;
    const json* next = nullptr;
    if (node->contains("properties") && (*node)["properties"].contains(token))
      next = &(*node)["properties"][token];
    else if (node->contains("additionalProperties") && (*node)["additionalProperties"].is_object())
      next = &(*node)["additionalProperties"];
    else if (node->contains("items"))
      next = &(*node)["items"];
    node = resolveRef(next);
  }
  return node;
}

std::string describeType(const std::string& type) {
  if (type == "number") return "a number";
  if (type == "integer") return "an integer";
  if (type == "string") return "a string";
  if (type == "array") return "a list";
  if (type == "object") return "a mapping";
  if (type == "boolean") return "true or false";
  return type;
}

std::string describeValue(const json& value) {
  switch (value.type()) {
    case json::value_t::null: return "nothing";
    case json::value_t::string: return "the string '" + value.get<std::string>() + "'";
    case json::value_t::boolean: return value.get<bool>() ? "true" : "false";
    case json::value_t::array: return "a list";
    case json::value_t::object: return "a mapping";
    case json::value_t::number_integer:
    case json::value_t::number_unsigned:
    case json::value_t::number_float: return "the number " + value.dump();
    default: return "a value";
  }
}

std::string expectedTypes(const json& schema) {
  if (!schema.contains("type")) return "another value";
  const json& type = schema["type"];
  if (type.is_string()) return describeType(type.get<std::string>());
  std::string out;
  for (std::size_t i = 0; i < type.size(); ++i)
    out += (i == 0 ? "" : i + 1 == type.size() ? " or " : ", ") + describeType(type[i].get<std::string>());
  return out;
}

std::string unknownKeyMessage(const std::string& key, const json* object_schema) {
  std::string message = "unknown key '" + key + "'";
  if (!object_schema || !object_schema->contains("properties")) return message;
  std::string best;
  std::size_t best_distance = 3;  // suggest only near misses
  std::string known;
  for (const auto& [name, _] : (*object_schema)["properties"].items()) {
    known += (known.empty() ? "" : ", ") + name;
    const std::size_t distance = editDistance(key, name);
    if (distance < best_distance) best_distance = distance, best = name;
  }
  return message + (best.empty() ? " (known keys: " + known + ")" : " (did you mean '" + best + "'?)");
}

std::string number(const json& value) { return value.dump(); }

// Rewrites one leaf error of valijson into a diagnostic; returns false for the errors that only
// say that a child failed (those children have errors of their own).
bool describe(const YamlDocument& document, const std::string& pointer, const std::string& description,
              Diagnostic& out) {
  const json* schema = schemaAt(pointer);
  const json& value = document.root().at(json::json_pointer(pointer));
  auto starts = [&](const char* prefix) { return description.rfind(prefix, 0) == 0; };

  if (starts("Failed to validate") || starts("Cannot validate")) return false;
  if (starts("Missing required property '")) {
    const std::string key = description.substr(27, description.find('\'', 27) - 27);
    out = document.at(pointer, "missing required key '" + key + "'");
    return true;
  }
  if (starts("Object contains a property that could not be validated")) {
    // "...constraints: 'KEY'."
    const std::size_t open = description.rfind(": '") + 3;
    const std::string key = description.substr(open, description.rfind('\'') - open);
    const std::string child = pointer + "/" + key;
    out = document.at(child, unknownKeyMessage(key, schema), /*at_key=*/true);
    out.key = YamlDocument::dottedPath(pointer + "/" + key);
    return true;
  }
  std::string message = description;
  if (schema) {
    const json& s = *schema;
    if (starts("Value type not permitted")) {
      message = "expected " + expectedTypes(s) + ", got " + describeValue(value);
    } else if (starts("Expected number greater than or equal")) {
      message = "must be at least " + number(s.value("minimum", json(0))) + ", got " + number(value);
    } else if (starts("Expected number greater than")) {
      message = "must be greater than " + number(s.value("exclusiveMinimum", json(0))) + ", got " + number(value);
    } else if (starts("Expected number less than or equal")) {
      message = "must be at most " + number(s.value("maximum", json(0))) + ", got " + number(value);
    } else if (starts("Expected number less than")) {
      message = "must be less than " + number(s.value("exclusiveMaximum", json(0))) + ", got " + number(value);
    } else if (starts("Array should contain no")) {
      const auto min_items = s.value("minItems", 0), max_items = s.value("maxItems", -1);
      const std::string got = ", got " + std::to_string(value.size());
      if (min_items == max_items)
        message = "expected " + std::to_string(min_items) + " values" + got;
      else if (starts("Array should contain no fewer"))
        message = "expected at least " + std::to_string(min_items) + " value" + (min_items == 1 ? "" : "s") + got;
      else
        message = "expected at most " + std::to_string(max_items) + " values" + got;
    } else if (starts("String should be no fewer")) {
      message = "must not be empty";
    } else if (starts("Failed to match against any enum values")) {
      std::string choices;
      for (const json& choice : s["enum"]) choices += (choices.empty() ? "" : ", ") + choice.dump();
      message = "must be one of " + choices + ", got " + describeValue(value);
    } else if (starts("Failed to match regex")) {
      message = describeValue(value) + " is not allowed here: use letters, digits, '_' and '-'";
    }
  }
  out = document.at(pointer, message);
  return true;
}

// valijson's context is {"<root>", "[robots]", "[0]", ...}; turn it into a JSON pointer.
std::string contextToPointer(const std::vector<std::string>& context) {
  std::string pointer;
  for (std::size_t i = 1; i < context.size(); ++i) {
    std::string token = context[i].substr(1, context[i].size() - 2);
    std::string escaped;
    for (char c : token) escaped += c == '~' ? "~0" : c == '/' ? "~1" : std::string(1, c);
    pointer += "/" + escaped;
  }
  return pointer;
}

}  // namespace

void validateAgainstSchema(const YamlDocument& document, std::vector<Diagnostic>& diagnostics) {
  valijson::Validator validator;
  valijson::ValidationResults results;
  valijson::adapters::NlohmannJsonAdapter adapter(document.root());
  if (validator.validate(compiledSchema(), adapter, &results)) return;

  std::vector<Diagnostic> found;
  valijson::ValidationResults::Error error;
  while (results.popError(error)) {
    Diagnostic diagnostic;
    if (describe(document, contextToPointer(error.context), error.description, diagnostic))
      found.push_back(std::move(diagnostic));
  }
  std::stable_sort(found.begin(), found.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::tie(a.line, a.column) < std::tie(b.line, b.column);
  });
  found.erase(std::unique(found.begin(), found.end(),
                          [](const Diagnostic& a, const Diagnostic& b) {
                            return a.line == b.line && a.column == b.column && a.message == b.message;
                          }),
              found.end());
  diagnostics.insert(diagnostics.end(), found.begin(), found.end());
}

}  // namespace dcgplan::scenario::detail
