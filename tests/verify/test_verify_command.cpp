// `dcgplan verify`: exit codes 0 (clean), 1 (violations) and 2 (bad file) and the printed report.
#include <unistd.h>
#include "temp_dir.hpp"

#include <catch2/catch.hpp>
#include <iostream>
#include <random>

#include "../io/synthetic_result.hpp"
#include "run_program.hpp"

using namespace dcgplan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {}  // namespace

TEST_CASE("verify: 0 for a clean file, 1 with the violations printed, 2 for a bad file", "[verify][cli]") {
  TempDir dir{"dcgplan-test-verify"};
  testing::Synthetic s = testing::benchmark1Clean();
  const std::string clean = (dir.path() / "clean.h5").string();
  writeResultFile(clean, s.result);
  testing::ProgramRun run = testing::runDcgplan({"verify", clean});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("OK: no violations"));

  const int c = testing::column(s.result, "A/joint_4");
  for (Eigen::Index k = 50; k < 60; ++k) s.result.trajectory.qd(k, c) = 1.41;
  const std::string bad = (dir.path() / "bad.h5").string();
  writeResultFile(bad, s.result);
  run = testing::runDcgplan({"verify", bad, "--max-per-kind", "1"});
  INFO(run.out);
  CHECK(run.exit_code == 1);
  CHECK_THAT(run.out, Contains("A/joint_4 velocity 1.410 rad/s exceeds limit 1.309 by 0.101"));
  CHECK_THAT(run.out, Contains("velocity_limit: 10 violating samples"));
  CHECK_THAT(run.out, Contains("joint_continuity"));

  run = testing::runDcgplan({"verify", (dir.path() / "nope.h5").string()});
  CHECK(run.exit_code == 2);
  run = testing::runDcgplan({"verify", clean, "--list-exclusions"});
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("A/base_link | surface/table: touching at start"));
}

TEST_CASE("verify: a 3000-sample result of two moving arms is checked and passes", "[verify][cli]") {
  TempDir dir{"dcgplan-test-verify"};
  const std::string file = (dir.path() / "long.h5").string();
  writeResultFile(file, testing::benchmark3LongSweep().result);
  const testing::ProgramRun run = testing::runDcgplan({"verify", file});
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("checked 3000 samples"));
}
