// `dcgplan run SCENARIO`: plan, then write the result file (atomically) and print a summary.
#include <spdlog/spdlog.h>

#include <atomic>
#include <cmath>
#include <csignal>
#include <cstdlib>
#include <vector>

#include "command.hpp"
#include "dcgplan/control/grasp.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "option_checks.hpp"

namespace dcgplan::app {

namespace {

// Set by SIGINT (Ctrl-C), SIGTERM (kill, Slurm's time limit) and SIGHUP (the terminal closed): the
// search stops at once and the result file is still written, with status "interrupted".
std::atomic<bool> g_interrupted{false};
std::atomic<int> g_signal{0};
constexpr int kStopSignals[] = {SIGINT, SIGTERM, SIGHUP};

// A --controller value as a number: true/on and false/off as 1 and 0, random_motion's pd and timed
// as 1 and 0, anything else as the number it reads as (NaN when none: refused by the run).
double controllerValue(const std::string& text) {
  if (text == "true" || text == "on" || text == "pd") return 1.0;
  if (text == "false" || text == "off" || text == "timed") return 0.0;
  char* end = nullptr;
  const double value = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' ? value : std::nan("");
}
extern "C" void onStopSignal(int signal) {
  g_signal.store(signal);
  g_interrupted.store(true);
}

const char* signalName(int signal) {
  switch (signal) {
    case SIGINT: return "SIGINT";
    case SIGTERM: return "SIGTERM";
    case SIGHUP: return "SIGHUP";
    default: return "a signal";
  }
}

struct RunOptions {
  std::string scenario;
  std::string output;
  std::optional<std::string> strategy;
  std::optional<std::string> targets;
  std::optional<std::string> informed_targets;
  std::vector<std::string> planner_parameters;     // NAME=VALUE
  std::vector<std::string> controller_parameters;  // KEY=VALUE
  bool paper = false, paper_strict = false;
  std::string verifier = "fast";
  run::RunChoices choices;
  std::string command_line;
};

int runCommand(const RunOptions& o) {
  run::RunChoices choices = o.choices;
  if (o.strategy) choices.selection = strategyNamed<NodeSelection>(*o.strategy);
  if (o.targets) choices.targets = strategyNamed<TargetSampling>(*o.targets);
  if (o.informed_targets) choices.informed_targets = informedTargetsNamed(*o.informed_targets);
  if (o.paper) choices.preset = PlannerPreset::kPaper;
  if (o.paper_strict) choices.preset = PlannerPreset::kPaperStrict;
  choices.verifier = run::verifierNamed(o.verifier).value_or(run::SolutionVerifier::kFast);
  for (const std::string& assignment : o.controller_parameters) {
    const std::size_t equals = assignment.find('=');
    choices.controller_parameters.emplace_back(assignment.substr(0, equals),
                                               controllerValue(assignment.substr(equals + 1)));
  }
  for (const std::string& assignment : o.planner_parameters) {
    const std::size_t equals = assignment.find('=');
    choices.planner_parameters[assignment.substr(0, equals)] = assignment.substr(equals + 1);
  }
  const run::Run prepared(loadScenario(o.scenario), choices);
  const Scenario& scenario = prepared.scenario();
  const planning::PlannerOptions& options = prepared.options();
  const std::filesystem::path output =
      o.output.empty() ? std::filesystem::path(scenario.name + ".h5") : std::filesystem::path(o.output);
  checkResultFileWritable(output);  // fail before planning, not after

  const PlannerParameters& chosen = scenario.planner;
  const bool some_parts_off =
      chosen.targets == TargetSampling::kInformed && chosen.informed_targets != InformedTargets{};
  // What the run does otherwise than by default, in the order of the line: the informed targets'
  // parts (after "targets"), then each switch as ", what".
  std::string departures = some_parts_off ? " (" + informedTargetsName(chosen.informed_targets) + ")" : "";
  if (chosen.repeat_transitions) departures += ", transitions at every expansion";
  if (chosen.min_random_duration <= 0) departures += ", every random motion kept";
  if (!scenario.controller.fail_fast) departures += ", no fail-fast";
  if (scenario.controller.torque_limits) departures += ", torque limits";
  if (!chosen.shortcut) departures += ", no shortcuts";
  if (!chosen.prune) departures += ", no branch and bound";
  const std::string planner = prepared.plannerName() == "dcg" ? "" : std::string(prepared.plannerName()) + ", ";
  spdlog::info("planning {} with {}{} thread{}, seed {}, time limit {} s, strategy {}, targets {}{}", scenario.name,
               planner, options.threads, options.threads == 1 ? "" : "s", options.search.seed,
               options.search.time_limit, strategyName(chosen.selection), strategyName(chosen.targets), departures);
  if (choices.verifier == run::SolutionVerifier::kIndependent)
    spdlog::info("every candidate plan is checked by the independent verifier (verify --independent)");
  run::RunHooks hooks;
  hooks.stop = &g_interrupted;
  hooks.on_progress = [](const planning::ProgressSample& p) {
    if (std::isnan(p.best_execution_time))
      spdlog::info("{:6.1f} s  {:6d} nodes  {:2d} modes reached  {:7.1f} nodes/s  no solution yet", p.t_wall,
                   p.tree_nodes, p.modes_reached, p.nodes_per_second);
    else
      spdlog::info("{:6.1f} s  {:6d} nodes  {:2d} modes reached  {:7.1f} nodes/s  best execution time {:.2f} s",
                   p.t_wall, p.tree_nodes, p.modes_reached, p.nodes_per_second, p.best_execution_time);
  };
  hooks.on_verify_failure = [](const std::string& finding) {
    spdlog::warn("a plan failed verification and was discarded ({}); searching on", finding);
  };
  if (spdlog::should_log(spdlog::level::debug))
    hooks.on_transition = [&system = prepared.system()](const control::State& from, int to,
                                                        const control::SimulationResult& r) {
      // A grasp taken: which cube axis the fingers close along (it decides which faces stay free).
      std::string fingers;
      if (r.outcome == control::Outcome::kSwitched && system.isGrasp(to)) {
        int palm_face = 0, closing_axis = 0;
        control::graspFaces(r.final_state.grasp, system.robot(system.robotOfMode(to)).grasps, palm_face, closing_axis);
        fingers = std::string(", the fingers along ") + "xyz"[closing_axis];
      }
      spdlog::debug("transition {} -> {} from t = {:.2f} s: {}{}", system.graph().mode(from.mode).name,
                    system.graph().mode(to).name, from.t, control::outcomeName(r.outcome), fingers);
    };
  g_interrupted.store(false);
  g_signal.store(0);
  std::vector<void (*)(int)> previous;
  for (int signal : kStopSignals) previous.push_back(std::signal(signal, onStopSignal));
  const run::RunOutcome outcome = prepared.solve(hooks, o.command_line);
  for (std::size_t i = 0; i < previous.size(); ++i) std::signal(kStopSignals[i], previous[i]);
  if (g_signal.load() != 0)
    spdlog::warn("{} received: the search stopped, writing what it has", signalName(g_signal.load()));

  const ResultFile& result = outcome.result;
  try {
    writeResultFile(output, result);
  } catch (const ResultWriteError& e) {
    spdlog::error("{}", e.what());  // names the file and the cause
    // The plan is not lost: the same result under a fallback name.
    if (const std::optional<std::filesystem::path> kept = writeResultFileElsewhere(output, result))
      spdlog::warn("the result was written to {} instead", kept->string());
    else
      spdlog::error("the result could not be written elsewhere either (the folder of {}, the temporary folder)",
                    output.string());
    return kExitFailed;
  }

  const RunStatistics& s = result.result;
  if (outcome.status == planning::PlannerStatus::kSolved || !std::isnan(s.execution_time_s))
    spdlog::info("{}: planning time {:.3f} s, execution time {:.2f} s, {} controllers on the path, {} tree nodes -> {}",
                 s.status, s.planning_time_s, s.execution_time_s, result.plan.kind.size(), s.tree_nodes,
                 output.string());
  else
    spdlog::warn("{}: no solution after {:.1f} s ({} tree nodes) -> {}", s.status, s.planning_time_s, s.tree_nodes,
                 output.string());
  if (!s.diagnosis.empty()) spdlog::warn("why no plan: {}", s.diagnosis);
  // 128 + the signal, as a shell reports a process the signal ended: 130 SIGINT, 143 SIGTERM, 129 SIGHUP.
  if (outcome.status == planning::PlannerStatus::kInterrupted)
    return g_signal.load() != 0 ? 128 + g_signal.load() : kExitInterrupted;
  return outcome.status == planning::PlannerStatus::kSolved ? kExitOk : kExitFailed;
}

// --planner's help: every planner, with the parameters of OMPL's (their defaults and ranges).
std::string plannerHelp() {
  std::string help =
      "The planner: dcg, the dynamic constrained graph search (docs/planner.md; its parameters are the options below), "
      "or one of "
      "OMPL's control-based planners simulating the same controllers (single-threaded; --planner-param NAME=VALUE):";
  for (const planning::PlannerEntry& planner : planning::planners()) {
    if (planner.name == "dcg") continue;
    help += "\n  " + std::string(planner.name) + ":";
    for (const planning::PlannerParameter& p : planner.parameters())
      help += " " + p.name + "=" + p.default_value + (p.range.empty() ? "" : " [" + p.range + "]");
  }
  return help;
}

}  // namespace

void addRunCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd =
      app.add_subcommand("run", "Plan: search controllers until the cube reaches the goal, write the result (HDF5)");
  auto o = std::make_shared<RunOptions>();
  cmd->add_option("scenario", o->scenario, "Scenario file (YAML)")->required();
  cmd->add_option("-o,--output", o->output, "Result file (default: <scenario name>.h5 in the current folder)");
  std::vector<std::string> planners;
  for (const planning::PlannerEntry& planner : planning::planners()) planners.emplace_back(planner.name);
  cmd->add_option("--planner", o->choices.planner, plannerHelp())->check(CLI::IsMember(planners))->default_str("dcg");
  cmd->add_option("--planner-param", o->planner_parameters,
                  "NAME=VALUE: a parameter of an OMPL planner (listed under --planner); may be given several times")
      ->check(CLI::Validator(
          [](std::string& value) {
            return value.find('=') != std::string::npos && value.front() != '='
                       ? std::string()
                       : "expected NAME=VALUE, got '" + value + "'";
          },
          "NAME=VALUE"));
  cmd->add_option(
         "--controller", o->controller_parameters,
         "KEY=VALUE: a key of the scenario's controller section (e.g. fail_fast=false, skip_kept_apart_pairs=0, "
         "random_motion=pd, kp=100), applied after the preset and the other options; may be given several times")
      ->check(CLI::Validator(
          [](std::string& value) {
            return value.find('=') != std::string::npos && value.front() != '='
                       ? std::string()
                       : "expected KEY=VALUE, got '" + value + "'";
          },
          "KEY=VALUE"));
  cmd->add_option("--seed", o->choices.seed, "Seed of the random number generators (default: the scenario's, else 1)")
      ->check(wholeNumberAtLeast(0, "as seed"));  // CLI11 would take "-3" as 2^64 - 3
  cmd->add_option("--threads", o->choices.threads, "Worker threads (default: one per core)")
      ->check(wholeNumberAtLeast(1, "of threads"));
  cmd->add_option("--time-limit", o->choices.time_limit,
                  "Wall-clock limit in seconds (default: the scenario's, else 60)")
      ->check(positiveNumber("of seconds"));
  cmd->add_option("--strategy", o->strategy,
                  "Node selection: informed or uniform (the paper's); default: the scenario's, else informed")
      ->check(CLI::IsMember({"uniform", "informed"}));
  cmd->add_option(
         "--targets", o->targets,
         "Random-controller targets: informed or uniform (the paper's); default: the scenario's, else informed")
      ->check(CLI::IsMember({"uniform", "informed"}));
  cmd->add_option("--informed-targets", o->informed_targets,
                  "Parts of the informed targets, comma-separated: goal, handover, grasp; or none (default: the "
                  "scenario's, else all three)")
      ->check([](const std::string& value) {
        return informedTargetsNamed(value) ? std::string()
                                           : "expected goal, handover and grasp, comma-separated, each once, or none";
      });
  CLI::Option* paper = cmd->add_flag(
      "--paper", o->paper,
      "Every choice as the paper makes it: uniform selection and targets, transitions at every expansion, every random "
      "motion kept, PD random motions, no shortcuts, no branch and bound (docs/planner.md); the options below override "
      "it");
  cmd->add_flag("--paper-strict", o->paper_strict,
                "--paper with every departure that has a switch turned off too: no fail-fast rules, barriers for every "
                "pair of a "
                "robot's links (docs/planner.md); the options below override it")
      ->excludes(paper);
  // An on/off pair sets the optional only when given (the preset or the scenario decides otherwise).
  const auto on_off = [cmd](const std::string& names, std::optional<bool>& value, const std::string& help) {
    cmd->add_flag_function(
        names, [&value](std::int64_t count) { value = count > 0; }, help);
  };
  on_off("--repeat-transitions,!--no-repeat-transitions", o->choices.repeat_transitions,
         "Transitions at every expansion of a node, as the paper's loop (default: at the first only)");
  cmd->add_option("--min-random-duration", o->choices.min_random_duration,
                  "Random motions shorter than this (s) add no node (default 0.1)")
      ->check(nonNegativeNumber("of seconds"));
  on_off("--fail-fast,!--no-fail-fast", o->choices.fail_fast,
         "End transitions known to be useless early: out of reach, a placement face pointing up or the hand in the "
         "surface, residual not shrinking (default: on)");
  on_off("--torque-limits,!--no-torque-limits", o->choices.torque_limits,
         "Keep every joint torque within its effort limit, tau = M(q) u + h(q, qd) bounded in each control step "
         "(default: on when "
         "every robot's URDF has inertials; off in --paper; docs/dynamics.md)");
  cmd->add_option("--optimize", o->choices.optimize_seconds,
                  "After the first solution keep searching this many seconds for a faster one")
      ->check(nonNegativeNumber("of seconds"));
  on_off("--shortcut,!--no-shortcut", o->choices.shortcut,
         "Shorten the first plan (with --optimize: each new best) by dropping blocks of its controllers or cutting "
         "random motions "
         "short (default: on; off in --paper)");
  on_off("--prune,!--no-prune", o->choices.prune,
         "Branch and bound once a plan is found: never expand a node no earlier than the best plan (default: on; off "
         "in --paper)");
  cmd->add_option(
         "--goal-margin", o->choices.goal_margin,
         "Metres the planner's goal test keeps the cube inside the goal region, so that plans survive a world that "
         "differs a little (default: the scenario's, else 0.02; 0 in --paper)")
      ->check(nonNegativeNumber("of metres"));
  cmd->add_option("--time-weight", o->choices.time_weight,
                  "Informed selection: cost per second of a node's time; higher favours faster plans (default 0.15)")
      ->check(nonNegativeNumber("(a cost per second)"));
  cmd->add_flag("--save-tree", o->choices.save_tree, "Store the whole search tree in /tree");
  cmd->add_option(
         "--verify", o->verifier,
         "The check of every candidate plan before it counts: fast (the checks of dcgplan verify) or independent "
         "(those of dcgplan verify --independent: no planner code, three to four times slower)")
      ->check(CLI::IsMember({"fast", "independent"}))
      ->capture_default_str();
  cmd->callback([&action, o] {
    o->command_line = commandLine();
    action = [o] { return runReportingInputErrors([&] { return runCommand(*o); }); };
  });
}

}  // namespace dcgplan::app
