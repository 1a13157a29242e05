// plan_one SCENARIO OUT.h5: loads a scenario, plans with one thread, writes the result, reads it
// back and verifies it, all through the installed library. Exit 0 only for a solved, verified
// plan; prints what it did.
#include <filesystem>
#include <iostream>

#include "dcgplan/control/system.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/version.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/run/solution_check.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::cerr << "usage: plan_one SCENARIO OUT.h5\n";
    return 2;
  }
  try {
    std::cout << "dcgplan " << dcgplan::kVersion << ", schema " << std::filesystem::exists(DCGPLAN_SCHEMA_FILE) << "\n";
    const dcgplan::Scenario scenario = dcgplan::loadScenario(argv[1]);
    const dcgplan::control::System system(scenario);
    dcgplan::planning::PlannerOptions options;
    options.threads = 1;
    options.search.seed = 1;
    options.search.time_limit = 30.0;
    options.check_solution = dcgplan::run::solutionCheck(scenario, system.graph());
    const dcgplan::planning::PlanOutcome outcome = dcgplan::planning::plan(system, options);
    std::cout << scenario.name << ": " << dcgplan::planning::statusName(outcome.status) << ", "
              << (outcome.path ? outcome.path->samples.size() : 0) << " samples\n";

    dcgplan::ResultFile result = dcgplan::makeResultSkeleton(scenario, system.graph());
    dcgplan::recordOutcome(outcome, system.jointNames(), result);
    dcgplan::writeResultFile(argv[2], result);
    const dcgplan::verify::Report report = dcgplan::verify::verifyResult(dcgplan::readResultFile(argv[2]));
    std::cout << "verify: " << (report.ok() ? "ok" : "violations") << "\n";
    return result.result.status == "solved" && report.ok() ? 0 : 1;
  } catch (const dcgplan::InputError& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
