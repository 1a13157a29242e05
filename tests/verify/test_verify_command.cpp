// `dcgplan verify`: exit codes 0 (clean), 1 (violations) and 2 (bad file) and the printed report.
#include "temp_dir.hpp"
#include <unistd.h>

#include <catch2/catch.hpp>
#include <chrono>
#include <iostream>
#include <random>

#include "run_program.hpp"
#include "../io/synthetic_result.hpp"

using namespace dcgplan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {
}  // namespace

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
  CHECK_THAT(run.out, Contains("A/base_link | table: touching at start"));
}

TEST_CASE("verify: a 3000-sample result of two moving arms is checked in well under a second", "[verify][cli][speed]") {
  TempDir dir{"dcgplan-test-verify"};
  testing::Synthetic s = testing::skeleton("benchmark3");
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  for (int j = 0; j < 7; ++j) {
    delta[j] = 0.3 * ((j % 2) ? -1 : 1);
    delta[7 + j] = -0.2 * ((j % 2) ? 1 : -1);
  }
  testing::setJointMotion(s.result, delta, 1400, 199);
  testing::setCubeResting(s.result);
  testing::goalAroundFinalCube(s.result);
  const std::string file = (dir.path() / "long.h5").string();
  writeResultFile(file, s.result);
  const auto start = std::chrono::steady_clock::now();
  const testing::ProgramRun run = testing::runDcgplan({"verify", file});
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  INFO(run.out << run.err);
  CHECK(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("checked 3000 samples"));
  std::cout << "dcgplan verify of 3000 samples (whole process): " << seconds << " s\n";
  CHECK(seconds < 1.0);
}
