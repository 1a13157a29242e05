#include "dcgplan/run/run.hpp"

#include <fmt/core.h>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <thread>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/run/diagnosis.hpp"
#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/run/solution_check.hpp"
#include "independent_check.hpp"

namespace dcgplan::run {

namespace {

// The scenario with the choices applied, for the system to be built from it.
const Scenario& withChoices(Scenario& scenario, const RunChoices& choices) {
  applyChoices(choices, scenario);
  return scenario;
}

const planning::PlannerEntry& knownPlanner(const std::string& name) {
  if (const planning::PlannerEntry* entry = planning::findPlanner(name)) return *entry;
  throw InputError(
      Diagnostic{"", 0, 0, "planner", "unknown planner '" + name + "' (offered: " + planning::plannerList() + ")"});
}

}  // namespace

std::string settingsDifferingFromPreset(const Scenario& scenario, const planning::PlannerOptions& options) {
  PlannerParameters planner;
  ControllerParameters controller;
  controller.torque_limits = !torqueLimitsUnavailable(scenario);  // the loader's default
  applyPreset(scenario.planner.preset, planner, controller);
  const PlannerParameters& p = scenario.planner;
  std::vector<std::string> words;
  auto differs = [&words](const char* key, auto value, auto preset_value, const std::string& text) {
    if (value != preset_value) words.push_back(std::string(key) + "=" + text);
  };
  differs("time_limit", options.search.time_limit, planner.time_limit, formatNumber(options.search.time_limit));
  differs("optimize", options.optimize_seconds, 0.0, formatNumber(options.optimize_seconds));
  differs("strategy", p.selection, planner.selection, strategyName(p.selection));
  differs("targets", p.targets, planner.targets, strategyName(p.targets));
  std::string parts = informedTargetsName(p.informed_targets);
  std::replace(parts.begin(), parts.end(), ',', '+');  // a CSV field
  differs("informed_targets", p.informed_targets, planner.informed_targets, parts);
  differs("repeat_transitions", p.repeat_transitions, planner.repeat_transitions, formatNumber(p.repeat_transitions));
  differs("min_random_duration", p.min_random_duration, planner.min_random_duration,
          formatNumber(p.min_random_duration));
  differs("shortcut", p.shortcut, planner.shortcut, formatNumber(p.shortcut));
  differs("prune", p.prune, planner.prune, formatNumber(p.prune));
  differs("goal_margin", p.goal_margin, planner.goal_margin, formatNumber(p.goal_margin));
  differs("time_weight", options.time_weight, planning::PlannerOptions{}.time_weight,
          formatNumber(options.time_weight));
  const auto values = controllerParameterValues(scenario.controller);
  const auto preset_values = controllerParameterValues(controller);
  for (std::size_t i = 0; i < values.size(); ++i)
    differs(values[i].first.c_str(), values[i].second, preset_values[i].second, formatNumber(values[i].second));
  for (const auto& [name, value] : options.parameters) words.push_back(name + "=" + value);  // an OMPL planner's own
  std::string text;
  for (const std::string& word : words) text += (text.empty() ? "" : " ") + word;
  return text;
}

const char* verifierName(SolutionVerifier verifier) {
  return verifier == SolutionVerifier::kIndependent ? "independent" : "fast";
}

std::optional<SolutionVerifier> verifierNamed(std::string_view name) {
  if (name == "fast") return SolutionVerifier::kFast;
  if (name == "independent") return SolutionVerifier::kIndependent;
  return std::nullopt;
}

void applyChoices(const RunChoices& choices, Scenario& scenario) {
  if (choices.preset) applyPreset(*choices.preset, scenario.planner, scenario.controller);
  if (choices.selection) scenario.planner.selection = *choices.selection;
  if (choices.targets) scenario.planner.targets = *choices.targets;
  if (choices.informed_targets) scenario.planner.informed_targets = *choices.informed_targets;
  if (choices.repeat_transitions) scenario.planner.repeat_transitions = *choices.repeat_transitions;
  if (choices.min_random_duration) scenario.planner.min_random_duration = *choices.min_random_duration;
  if (choices.fail_fast) scenario.controller.fail_fast = *choices.fail_fast;
  if (choices.torque_limits) {
    if (*choices.torque_limits)
      if (const std::optional<std::string> why = torqueLimitsUnavailable(scenario))
        throw InputError(Diagnostic{"", 0, 0, "torque_limits", "no torque limits possible: " + *why});
    scenario.controller.torque_limits = *choices.torque_limits;
  }
  if (choices.shortcut) scenario.planner.shortcut = *choices.shortcut;
  if (choices.prune) scenario.planner.prune = *choices.prune;
  if (choices.goal_margin) scenario.planner.goal_margin = *choices.goal_margin;
  for (const auto& [key, value] : choices.controller_parameters) {
    auto refuse = [&key = key](const std::string& why) {
      throw InputError(Diagnostic{"", 0, 0, "controller", "'" + key + "': " + why});
    };
    if (!std::isfinite(value) || value < 0) refuse("expected a number of 0 or more");
    if ((key == "dt" || key == "horizon") && value <= 0) refuse("expected a positive number");
    ControllerParameters changed = scenario.controller;
    if (!setControllerParameter(changed, key, value)) {
      std::string keys;
      for (const auto& [name, ignored] : controllerParameterValues(changed)) keys += (keys.empty() ? "" : ", ") + name;
      refuse("not a controller key (keys: " + keys + ")");
    }
    if (changed.torque_limits && !scenario.controller.torque_limits)
      if (const std::optional<std::string> why = torqueLimitsUnavailable(scenario))
        refuse("no torque limits possible: " + *why);
    scenario.controller = changed;
  }
}

planning::PlannerOptions searchOptions(const Scenario& scenario) {
  planning::PlannerOptions options;
  options.search = scenario.planner;
  return options;
}

Run::Run(Scenario scenario, const RunChoices& choices)
    : scenario_(std::move(scenario)), system_(withChoices(scenario_, choices)), planner_(knownPlanner(choices.planner)),
      verifier_(choices.verifier) {
  if (const std::optional<Diagnostic> problem = control::startStateDiagnostic(system_)) throw InputError(*problem);
  if (std::vector<Diagnostic> problems = control::reachDiagnostics(system_); !problems.empty())
    throw InputError(std::move(problems));
  options_ = searchOptions(scenario_);
  options_.threads =
      choices.threads > 0 ? choices.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  if (!planner_.parallel) options_.threads = 1;
  if (choices.seed) options_.search.seed = *choices.seed;
  if (choices.time_limit) options_.search.time_limit = *choices.time_limit;
  options_.optimize_seconds = choices.optimize_seconds;
  options_.parameters = choices.planner_parameters;
  options_.time_weight = choices.time_weight;
  options_.save_tree = choices.save_tree;
  // Success means verified, by the chosen verifier.
  options_.check_solution = choices.verifier == SolutionVerifier::kIndependent
                                ? independentSolutionCheck(scenario_, system_.graph())
                                : run::solutionCheck(scenario_, system_.graph());
  try {  // a planner parameter it does not have fails now, not after loading
    planner_.make(system_, options_);
  } catch (const std::invalid_argument& e) {
    throw InputError(Diagnostic{"", 0, 0, "planner-param", e.what()});
  }
}

RunOutcome Run::solve(const RunHooks& hooks, const std::string& command_line) const {
  planning::PlannerOptions options = options_;
  options.stop = hooks.stop;
  options.on_progress = hooks.on_progress;
  options.on_verify_failure = hooks.on_verify_failure;
  options.on_transition = hooks.on_transition;
  const std::unique_ptr<planning::Planner> planner = planner_.make(system_, options);
  planning::Termination termination(options.search.time_limit, hooks.stop, options.optimize_seconds);
  const planning::PlanOutcome outcome = planner->solve(termination);

  RunOutcome run{outcome.status, makeResultSkeleton(scenario_, system_.graph())};
  run.result.info.seed = options.search.seed;
  run.result.info.threads = options.threads;
  run.result.info.planner = planner_.name;
  run.result.info.command_line = command_line;
  run.result.info.settings = settingsDifferingFromPreset(scenario_, options_);
  if (verifier_ != SolutionVerifier::kFast)  // which verifier vouches for the plan is provenance too
    run.result.info.settings +=
        std::string(run.result.info.settings.empty() ? "" : " ") + "verify=" + verifierName(verifier_);
  recordOutcome(outcome, system_.jointNames(), run.result);
  if (outcome.status != planning::PlannerStatus::kSolved)
    run.result.result.diagnosis = diagnoseNoPlan(system_, run.result.result);
  run.result.plan.controller = controllerParameterValues(scenario_.controller);  // to rebuild the plan's controllers
  return run;
}

}  // namespace dcgplan::run
