// `dcgplan run SCENARIO`: plan, then write the result file (atomically) and print a summary.
#include <spdlog/spdlog.h>

#include <atomic>
#include <csignal>
#include <thread>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/control/controller.hpp"
#include "dcgplan/io/plan_record.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/solution_check.hpp"

namespace dcgplan::app {

namespace {

std::atomic<bool> g_interrupted{false};
extern "C" void onInterrupt(int) { g_interrupted.store(true); }

struct RunOptions {
  std::string scenario;
  std::string output;
  std::string planner = "dcg";
  std::vector<std::string> planner_parameters;  // NAME=VALUE
  std::optional<std::uint64_t> seed;
  int threads = 0;
  std::optional<double> time_limit;
  std::optional<std::string> strategy;
  std::optional<std::string> targets;
  bool paper = false;
  std::optional<bool> repeat_transitions;
  std::optional<double> min_random_duration;
  std::optional<bool> fail_fast;
  double optimize = 0.0;
  bool shortcut = true;
  double time_weight = planning::PlannerOptions{}.time_weight;
  bool save_tree = false;
  std::string command_line;
};

SearchStrategy strategyNamed(const std::string& name) { return name == "uniform" ? SearchStrategy::kUniform : SearchStrategy::kInformed; }
const char* strategyName(SearchStrategy s) { return s == SearchStrategy::kUniform ? "uniform" : "informed"; }

// The scenario's choices, then --paper, then the options given one by one.
void applyChoices(const RunOptions& o, Scenario& scenario) {
  if (o.paper) applyPreset(PlannerPreset::kPaper, scenario.planner, scenario.controller);
  if (o.strategy) scenario.planner.strategy = strategyNamed(*o.strategy);
  if (o.targets) scenario.planner.targets = strategyNamed(*o.targets);
  if (o.repeat_transitions) scenario.planner.repeat_transitions = *o.repeat_transitions;
  if (o.min_random_duration) scenario.planner.min_random_duration = *o.min_random_duration;
  if (o.fail_fast) scenario.controller.fail_fast = *o.fail_fast;
}

int run(const RunOptions& o) {
  Scenario scenario = loadScenario(o.scenario);
  applyChoices(o, scenario);
  const control::System system(scenario);
  if (const std::optional<Diagnostic> problem = control::startStateDiagnostic(system)) throw InputError(*problem);
  if (std::vector<Diagnostic> problems = control::reachDiagnostics(system); !problems.empty()) throw InputError(std::move(problems));
  planning::PlannerOptions options;
  options.threads = o.threads > 0 ? o.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!planning::plannerIsParallel(o.planner)) options.threads = 1;  // OMPL's planners run one thread
  for (const std::string& assignment : o.planner_parameters) {
    const std::size_t equals = assignment.find('=');
    options.parameters[assignment.substr(0, equals)] = assignment.substr(equals + 1);
  }
  options.seed = o.seed.value_or(scenario.planner.seed);
  options.time_limit = o.time_limit.value_or(scenario.planner.time_limit);
  const PlannerParameters& choices = scenario.planner;
  options.selection = choices.strategy == SearchStrategy::kUniform ? planning::NodeSelection::kUniform : planning::NodeSelection::kInformed;
  options.targets = choices.targets == SearchStrategy::kUniform ? planning::TargetSampling::kUniform : planning::TargetSampling::kInformed;
  options.repeat_transitions = choices.repeat_transitions;
  options.min_random_duration = choices.min_random_duration;
  options.optimize_seconds = o.optimize;
  options.shortcut = o.shortcut;
  options.time_weight = o.time_weight;
  options.save_tree = o.save_tree;
  options.stop = &g_interrupted;
  options.on_progress = [](const planning::ProgressSample& p) {
    if (std::isnan(p.best_execution_time))
      spdlog::info("{:6.1f} s  {:6d} nodes  {:2d} modes reached  {:7.1f} nodes/s  no solution yet", p.t_wall, p.tree_nodes,
                   p.modes_reached, p.nodes_per_second);
    else
      spdlog::info("{:6.1f} s  {:6d} nodes  {:2d} modes reached  {:7.1f} nodes/s  best execution time {:.2f} s", p.t_wall,
                   p.tree_nodes, p.modes_reached, p.nodes_per_second, p.best_execution_time);
  };
  options.check_solution = verify::solutionCheck(scenario, system.graph());  // success means verified
  options.on_verify_failure = [](const std::string& finding) {
    spdlog::warn("a plan failed verification and was discarded ({}); searching on", finding);
  };
  const std::filesystem::path output = o.output.empty() ? std::filesystem::path(scenario.name + ".h5") : std::filesystem::path(o.output);
  checkResultFileWritable(output);  // fail before planning, not after

  std::unique_ptr<planning::Planner> planner;
  try {
    planner = planning::makePlanner(o.planner, system, options);
  } catch (const std::invalid_argument& e) {
    spdlog::error("--planner-param: {}", e.what());
    return kExitBadInput;
  }
  spdlog::info("planning {} with {}{} thread{}, seed {}, time limit {} s, strategy {}, targets {}{}{}{}", scenario.name,
               o.planner == "dcg" ? "" : o.planner + ", ", options.threads, options.threads == 1 ? "" : "s", options.seed, options.time_limit, strategyName(choices.strategy),
               strategyName(choices.targets), choices.repeat_transitions ? ", transitions at every expansion" : "",
               choices.min_random_duration > 0 ? "" : ", every random motion kept",
               scenario.controller.fail_fast ? "" : ", no fail-fast");
  planning::Termination termination(options.time_limit, &g_interrupted, options.optimize_seconds);
  g_interrupted.store(false);
  auto previous = std::signal(SIGINT, onInterrupt);
  planning::PlanOutcome outcome = planner->solve(termination);
  std::signal(SIGINT, previous);

  ResultFile result = makeResultSkeleton(scenario, system.graph());
  result.info.seed = options.seed;
  result.info.threads = options.threads;
  result.info.planner = o.planner;
  result.info.command_line = o.command_line;
  recordOutcome(outcome, system.jointNames(), result);
  try {
    writeResultFile(output, result);
  } catch (const ResultWriteError& e) {
    spdlog::error("{}", e.what());  // names the file and the cause
    return kExitFailed;
  }

  const RunStatistics& s = result.result;
  if (outcome.status == planning::PlannerStatus::kSolved || !std::isnan(s.execution_time_s))
    spdlog::info("{}: planning time {:.3f} s, execution time {:.2f} s, {} controllers on the path, {} tree nodes -> {}", s.status,
                 s.planning_time_s, s.execution_time_s, result.plan.kind.size(), s.tree_nodes, output.string());
  else
    spdlog::warn("{}: no solution after {:.1f} s ({} tree nodes) -> {}", s.status, s.planning_time_s, s.tree_nodes, output.string());
  if (outcome.status == planning::PlannerStatus::kInterrupted) return kExitInterrupted;
  return outcome.status == planning::PlannerStatus::kSolved ? kExitOk : kExitFailed;
}

// --planner's help: every planner, with the parameters of OMPL's (their defaults and ranges).
std::string plannerHelp() {
  std::string help =
      "The planner: dcg, the dynamic constrained graph search (docs/planner.md; its parameters are the options below), or one of "
      "OMPL's control-based planners simulating the same controllers (single-threaded; --planner-param NAME=VALUE):";
  for (std::string_view name : planning::plannerNames()) {
    if (name == "dcg") continue;
    help += "\n  " + std::string(name) + ":";
    for (const planning::PlannerParameter& p : planning::plannerParameters(name))
      help += " " + p.name + "=" + p.default_value + (p.range.empty() ? "" : " [" + p.range + "]");
  }
  return help;
}

}  // namespace

void addRunCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("run", "Plan: search controllers until the cube reaches the goal, write the result (HDF5)");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("-o,--output", o->output, "Result file (default: <scenario name>.h5 in the current folder)");
  // CLI11 would take "-3" as 2^64 - 3 for an unsigned option.
  const CLI::Validator unsigned_integer(
      [](std::string& value) {
        return !value.empty() && value.find_first_not_of("0123456789") == std::string::npos
                   ? std::string()
                   : "must be a non-negative integer, got '" + value + "'";
      },
      "UINT");
  std::vector<std::string> planners;
  for (std::string_view name : planning::plannerNames()) planners.emplace_back(name);
  cmd->add_option("--planner", o->planner, plannerHelp())->check(CLI::IsMember(planners))->default_str("dcg");
  cmd->add_option("--planner-param", o->planner_parameters,
                  "NAME=VALUE: a parameter of an OMPL planner (listed under --planner); may be given several times")
      ->check(CLI::Validator(
          [](std::string& value) { return value.find('=') != std::string::npos && value.front() != '=' ? std::string() : "expected NAME=VALUE, got '" + value + "'"; },
          "NAME=VALUE"));
  cmd->add_option("--seed", o->seed, "Seed of the random number generators (default: the scenario's, else 1)")
      ->check(unsigned_integer);
  cmd->add_option("--threads", o->threads, "Worker threads (default: all cores)")->check(CLI::NonNegativeNumber);
  cmd->add_option("--time-limit", o->time_limit, "Wall-clock limit in seconds (default: the scenario's, else 60)")
      ->check(CLI::PositiveNumber);
  cmd->add_option("--strategy", o->strategy, "Node selection: informed or uniform (the paper's); default: the scenario's, else informed")
      ->check(CLI::IsMember({"uniform", "informed"}));
  cmd->add_option("--targets", o->targets, "Random-controller targets: informed or uniform (the paper's); default: the scenario's, else informed")
      ->check(CLI::IsMember({"uniform", "informed"}));
  cmd->add_flag("--paper", o->paper,
               "Every choice as the paper makes it: uniform selection and targets, transitions at every expansion, every random "
               "motion kept (docs/planner.md); the options below override it");
  // An on/off pair sets the optional only when given (the preset or the scenario decides otherwise).
  const auto on_off = [cmd](const std::string& names, std::optional<bool>& value, const std::string& help) {
    cmd->add_flag_function(names, [&value](std::int64_t count) { value = count > 0; }, help);
  };
  on_off("--repeat-transitions,!--no-repeat-transitions", o->repeat_transitions,
         "Transitions at every expansion of a node, as the paper's loop (default: at the first only)");
  cmd->add_option("--min-random-duration", o->min_random_duration, "Random motions shorter than this (s) add no node (default 0.1)")
      ->check(CLI::NonNegativeNumber);
  on_off("--fail-fast,!--no-fail-fast", o->fail_fast,
         "End transitions known to be useless early: out of reach, too much tilt, residual not shrinking (default: on)");
  cmd->add_option("--optimize", o->optimize, "After the first solution keep searching this many seconds for a faster one")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--shortcut,!--no-shortcut", o->shortcut,
                "With --optimize: shorten each new best plan by dropping a block of its controllers (default: on)");
  cmd->add_option("--time-weight", o->time_weight,
                  "Informed selection: cost per second of a node's time; higher favours faster plans (default 0.15)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--save-tree", o->save_tree, "Store the whole search tree in /tree");
  cmd->callback([&action, o] {
    o->command_line = commandLine();
    action = [o] { return runReportingInputErrors([&] { return run(*o); }); };
  });
}

}  // namespace dcgplan::app
