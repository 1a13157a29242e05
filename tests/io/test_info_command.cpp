// `dcgplan info`: runs the built program on result files written by the library.
#include <unistd.h>
#include "temp_dir.hpp"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>
#include <random>

#include "run_program.hpp"
#include "synthetic_result.hpp"

using namespace dcgplan;
namespace fs = std::filesystem;
using Catch::Matchers::Contains;

namespace {

// Splits one CSV line (fields may be quoted, with "" for a quote).
std::vector<std::string> splitCsv(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

ResultFile solvedResult() {
  testing::Synthetic s = testing::benchmark1Clean();
  ResultFile r = s.result;
  r.info.scenario_name = "bench, \"quoted\"";  // exercises CSV quoting
  r.info.dcgplan_commit = "0123abcd4567-dirty";
  r.info.preset = "paper";
  r.info.settings = "optimize=30 fail_fast=0";
  r.result.status = "solved";
  r.result.planning_time_s = 0.8125;
  r.result.execution_time_s = 1.5;
  r.result.first_solution_time_s = 0.75;
  r.result.iterations = 42;
  r.result.tree_nodes = 314;
  r.result.controllers_simulated = 271;
  r.result.control_steps = 123456;
  r.result.qp_solves = 120000;
  r.result.qp_time_s = 0.1;
  r.result.distance_queries = 99999;
  r.result.first_execution_time_s = 2.25;
  r.result.outcome_names = {"converged", "collision"};
  r.result.outcome_counts = {200, 71};
  const int table = testing::modeIndex(r, "table:-z");
  const int grasp = testing::modeIndex(r, "A:+z");
  r.plan.kind = {"random", "transition"};
  r.plan.from_mode = {table, table};
  r.plan.to_mode = {table, grasp};
  r.plan.t_start = Eigen::Vector2d(0.0, 1.0);
  r.plan.t_end = Eigen::Vector2d(1.0, 1.5);
  r.plan.target_q = Eigen::MatrixXd::Zero(2, 14);
  return r;
}

const std::vector<std::string> kColumns = {"scenario",
                                           "seed",
                                           "threads",
                                           "status",
                                           "planning_time_s",
                                           "execution_time_s",
                                           "first_solution_time_s",
                                           "iterations",
                                           "tree_nodes",
                                           "controllers_simulated",
                                           "control_steps",
                                           "qp_solves",
                                           "qp_time_s",
                                           "distance_queries",
                                           "plan_controllers",
                                           "dcgplan_version",
                                           "file",
                                           "first_execution_time_s",
                                           "route_bound_s",
                                           "max_torque_ratio",
                                           "dcgplan_commit",
                                           "preset",
                                           "settings"};

}  // namespace

TEST_CASE("info --csv: one header line and one row, values as stored", "[io][cli]") {
  TempDir dir{"dcgplan-test-info"};
  const ResultFile r = solvedResult();
  const std::string file = (dir.path() / "solved.h5").string();
  writeResultFile(file, r);
  const testing::ProgramRun run = testing::runDcgplan({"info", file, "--csv"});
  INFO(run.err);
  REQUIRE(run.exit_code == 0);
  const std::vector<std::string> out = lines(run.out);
  REQUIRE(out.size() == 2);
  CHECK(splitCsv(out[0]) == kColumns);
  const std::vector<std::string> row = splitCsv(out[1]);
  REQUIRE(row.size() == kColumns.size());
  CHECK(row[0] == "bench, \"quoted\"");
  CHECK(row[1] == "7");
  CHECK(row[2] == "2");
  CHECK(row[3] == "solved");
  CHECK(std::stod(row[4]) == 0.8125);
  CHECK(std::stod(row[5]) == 1.5);
  CHECK(std::stod(row[6]) == 0.75);
  CHECK(row[7] == "42");
  CHECK(row[8] == "314");
  CHECK(row[9] == "271");
  CHECK(row[10] == "123456");
  CHECK(row[11] == "120000");
  CHECK(std::stod(row[12]) == 0.1);  // shortest round-trip text
  CHECK(row[12] == "0.1");
  CHECK(row[13] == "99999");
  CHECK(row[14] == "2");
  CHECK(row[15] == r.info.dcgplan_version);
  CHECK(row[16] == file);
  CHECK(row[17] == "2.25");
  CHECK(row[18] == "0");  // the cube never leaves the table: no contact to make
  CHECK(row[20] == r.info.dcgplan_commit);
  CHECK(row[21] == "paper");
  CHECK(row[22] == "optimize=30 fail_fast=0");
}

TEST_CASE("info --csv of a failed run: NaN as nan, the same header", "[io][cli]") {
  TempDir dir{"dcgplan-test-info"};
  ResultFile r = testing::skeleton("benchmark1").result;
  r.result.status = "time_limit";
  r.result.execution_time_s = std::numeric_limits<double>::quiet_NaN();
  r.result.first_solution_time_s = std::numeric_limits<double>::quiet_NaN();
  const std::string file = (dir.path() / "failed.h5").string();
  writeResultFile(file, r);
  const testing::ProgramRun run = testing::runDcgplan({"info", "--csv", file});
  REQUIRE(run.exit_code == 0);
  const std::vector<std::string> out = lines(run.out);
  REQUIRE(out.size() == 2);
  CHECK(splitCsv(out[0]) == kColumns);
  const std::vector<std::string> row = splitCsv(out[1]);
  CHECK(row[3] == "time_limit");
  CHECK(row[5] == "nan");
  CHECK(row[14] == "0");
  CHECK(row[17] == "nan");
}

TEST_CASE("info --json: the same fields as an object", "[io][cli]") {
  TempDir dir{"dcgplan-test-info"};
  const std::string file = (dir.path() / "solved.h5").string();
  writeResultFile(file, solvedResult());
  const testing::ProgramRun run = testing::runDcgplan({"info", file, "--json"});
  REQUIRE(run.exit_code == 0);
  const nlohmann::json j = nlohmann::json::parse(run.out);
  for (const std::string& c : kColumns) {
    INFO(c);
    CHECK(j.contains(c));
  }
  CHECK(j["seed"] == 7);
  CHECK(j["status"] == "solved");
  CHECK(j["planning_time_s"] == 0.8125);
  CHECK(j["plan_controllers"] == 2);
  CHECK(j["outcomes"]["collision"] == 71);

  ResultFile failed = testing::skeleton("benchmark1").result;
  failed.result.execution_time_s = std::numeric_limits<double>::quiet_NaN();
  writeResultFile(dir.path() / "failed.h5", failed);
  const testing::ProgramRun f = testing::runDcgplan({"info", (dir.path() / "failed.h5").string(), "--json"});
  REQUIRE(f.exit_code == 0);
  CHECK(nlohmann::json::parse(f.out)["execution_time_s"].is_null());
}

TEST_CASE("info: the human summary names status, times, outcomes and the mode sequence", "[io][cli]") {
  TempDir dir{"dcgplan-test-info"};
  const std::string file = (dir.path() / "solved.h5").string();
  writeResultFile(file, solvedResult());
  const testing::ProgramRun run = testing::runDcgplan({"info", file});
  REQUIRE(run.exit_code == 0);
  CHECK_THAT(run.out, Contains("status solved"));
  CHECK_THAT(run.out, Contains("planning:   0.812 s"));
  CHECK_THAT(run.out, Contains("execution:  1.500 s"));
  CHECK_THAT(run.out, Contains("collision"));
  CHECK_THAT(run.out, Contains("mode sequence: table:-z [0.00-1.50 s]"));
  CHECK_THAT(run.out, Contains("transition  table:-z  A:+z"));
}

TEST_CASE("info: a bad file is exit code 2 with a message", "[io][cli]") {
  TempDir dir{"dcgplan-test-info"};
  testing::ProgramRun run = testing::runDcgplan({"info", (dir.path() / "missing.h5").string()});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("no such file"));
  {
    std::ofstream text(dir.path() / "text.h5");
    text << "hello\n";
  }
  run = testing::runDcgplan({"info", (dir.path() / "text.h5").string(), "--csv"});
  CHECK(run.exit_code == 2);
  CHECK_THAT(run.err, Contains("not an HDF5 file"));
  CHECK(run.out.empty());
  run = testing::runDcgplan({"info", (dir.path() / "text.h5").string(), "--csv", "--json"});
  CHECK(run.exit_code == 2);
}
