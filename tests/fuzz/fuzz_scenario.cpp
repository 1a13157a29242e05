// Fuzz target: scenario text -> parseScenario (YAML syntax, limits, schema, semantic checks,
// the URDFs it names). Every refusal must be FILE:LINE:COLUMN diagnostics in the scenario.
#include <string>

#include "dcgplan/scenario/loader.hpp"
#include "fuzz_support.hpp"

namespace {
// Inside the source tree, so that the seeds' relative URDF paths resolve.
const std::string kAnchor = std::string(DCGPLAN_SOURCE_DIR) + "/tests/data/scenarios/fuzz-input.yaml";
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace dcgplan;
  // loadScenario refuses more than kMaxScenarioBytes before parsing; parseScenario is what follows.
  if (size > kMaxScenarioBytes) return 0;
  const std::string yaml(fuzz::text(data, size));
  fuzz::expectOnlyInputErrors([&] { (void)parseScenario(yaml, kAnchor); },
                              [&](const Diagnostic& d) {
                                if (d.file != kAnchor) fuzz::finding("diagnostic names another file: " + d.format());
                                if (d.line < 1 || d.column < 1)
                                  fuzz::finding("diagnostic without a position: " + d.format());
                              });
  return 0;
}
