// `dcgplan verify --independent` run as a user runs it: exit 0 and the report for a planned result,
// 1 with the violations for a tampered copy, 2 for a file that is not a result; `dcgplan run
// --verify independent` plans with it as the solution check.
#include <catch2/catch.hpp>

#include "planned_results.hpp"
#include "run_program.hpp"

using namespace dcgplan;
using Catch::Matchers::Contains;

TEST_CASE("verify --independent: 0 for a planned result, 1 for a tampered copy, 2 for a bad file",
          "[crosscheck][cli]") {
  const std::string good = testing::plannedResult("scenarios/benchmark1.yaml").string();
  testing::ProgramRun run = testing::runDcgplan({"verify", "--independent", good, "--list-exclusions"});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("benchmark1 (status solved)"));
  CHECK_THAT(run.out, Contains("A/base_link | surface/table: touching at start"));
  CHECK_THAT(run.out, Contains("closest approach: "));
  CHECK_THAT(run.out, Contains("largest torque of A: "));
  CHECK_THAT(run.out, Contains("OK: no violations"));

  const std::string slow = testing::tamperedCopy(good, "cli_velocity", [](H5::H5File& f) {
                             std::vector<double> limit =
                                 testing::readDoublesAttribute(f, "/world/robots/A", "velocity_limit");
                             for (double& v : limit) v *= 0.5;
                             testing::writeDoublesAttribute(f, "/world/robots/A", "velocity_limit", limit);
                           }).string();
  run = testing::runDcgplan({"verify", "--independent", slow, "--max-per-kind", "1"});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.out, Contains("FAILED: "));
  CHECK_THAT(run.out, Contains("velocity_limit: ") && Contains("(first 1 shown)"));
  CHECK_THAT(run.out, Contains("rad/s exceeds limit"));
  // The default verifier says the same.
  CHECK(testing::runDcgplan({"verify", slow}).exit_code == 1);

  run = testing::runDcgplan({"verify", "--independent", good + ".missing"});
  CHECK(run.exit_code == 2);
  CHECK(run.out.empty());
  CHECK_THAT(run.err, Contains(".missing"));
}

TEST_CASE("run --verify independent: solved and accepted by both verifiers, and an unknown verifier is a usage error",
          "[crosscheck][cli]") {
  const TempDir dir("dcgplan-test-crosscheck-run");
  const std::string out = (dir.path() / "b1.h5").string();
  testing::ProgramRun run = testing::runDcgplan({"run", DCGPLAN_SOURCE_DIR "/scenarios/benchmark1.yaml", "--threads",
                                                 "1", "--seed", "2", "--verify", "independent", "-o", out});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.err, Contains("checked by the independent verifier"));
  CHECK(testing::runDcgplan({"verify", "--independent", out}).exit_code == 0);
  CHECK(testing::runDcgplan({"verify", out}).exit_code == 0);
  CHECK(readResultFile(out).info.command_line.find("--verify independent") != std::string::npos);
  CHECK(readResultFile(out).info.settings.find("verify=independent") != std::string::npos);  // provenance

  run = testing::runDcgplan(
      {"run", DCGPLAN_SOURCE_DIR "/scenarios/benchmark1.yaml", "--verify", "slow", "-o", out + ".never"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("--verify"));
  CHECK_FALSE(std::filesystem::exists(out + ".never"));
}
