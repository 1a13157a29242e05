#pragma once
// One planning run as `dcgplan run` makes it, for every front end (the program, the Python
// module): the run's choices over the scenario's, the system and its start-state checks, the
// planner's options, the search with every candidate plan checked by the verifier, and the
// outcome as the result file's data.
//
//   const run::Run prepared(loadScenario("benchmark1.yaml"), run::RunChoices{.seed = 4});  // InputError if unusable
//   std::atomic<bool> stop{false};  // set it to end the search (Ctrl-C)
//   run::RunOutcome outcome = prepared.solve({.stop = &stop}, "how the run was made");
//   writeResultFile("benchmark1.h5", outcome.result);

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>

#include "dcgplan/control/system.hpp"
#include "dcgplan/io/result_data.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::run {

// Which verifier checks every candidate plan before it counts: verify's checks (fast), or the
// second verifier that shares no code with the planner (dcgplan::crosscheck, three to four times
// slower; `dcgplan verify --independent`).
enum class SolutionVerifier { kFast, kIndependent };

// "fast" or "independent", and back (nothing for another name).
const char* verifierName(SolutionVerifier verifier);
std::optional<SolutionVerifier> verifierNamed(std::string_view name);

// The choices of a run over the scenario's: an unset one keeps the scenario's value. There are
// two layers of options, not three: the scenario's PlannerParameters (with these applied over
// them by applyChoices) become PlannerOptions::search unchanged; what only a run decides
// (threads, the optimisation window, the verifier, a planner's own parameters) is here too.
struct RunChoices {
  std::string planner = "dcg";                            // the name of one of planning::planners()
  std::map<std::string, std::string> planner_parameters;  // an OMPL planner's own, by name
  std::optional<std::uint64_t> seed;
  int threads = 0;  // 0: one per core
  std::optional<double> time_limit;
  std::optional<PlannerPreset> preset;              // applied over the scenario's, before the choices below
  std::optional<NodeSelection> selection;           // the scenario key `strategy`
  std::optional<TargetSampling> targets;            // random controllers' targets
  std::optional<InformedTargets> informed_targets;  // ... when informed, which parts
  std::optional<bool> repeat_transitions;
  std::optional<double> min_random_duration;
  std::optional<bool> fail_fast;
  std::optional<bool> torque_limits;  // on needs every robot's inertias (InputError otherwise)
  double optimize_seconds = 0.0;
  std::optional<bool> shortcut;       // shorten the plans found
  std::optional<bool> prune;          // branch and bound on the best plan's time
  std::optional<double> goal_margin;  // m the goal test keeps inside the goal region
  double time_weight = planning::PlannerOptions{}.time_weight;
  bool save_tree = false;
  SolutionVerifier verifier = SolutionVerifier::kFast;  // the solution check
  // Controller keys of the scenario file (`controller:`) set by name, last: the flags as 0 or 1,
  // random_motion as 0 (timed) or 1 (pd). An unknown key, a value that is not finite or below
  // 0, a dt or horizon of 0, or torque limits asked for without inertias throw InputError.
  std::vector<std::pair<std::string, double>> controller_parameters;
};

// The scenario's choices, then the paper's preset, then the choices given one by one.
void applyChoices(const RunChoices& choices, Scenario& scenario);

// The search's options as the scenario's planner parameters set them (seed, time limit, node
// selection, targets, shortcuts, branch and bound); one thread, no solution check.
planning::PlannerOptions searchOptions(const Scenario& scenario);

// The planner and controller settings of a run that differ from its preset's (and the search
// options: time limit, optimisation window, an OMPL planner's parameters), as `key=value` words
// separated by spaces, in a fixed order: the provenance a result file stores (RunInfo::settings).
std::string settingsDifferingFromPreset(const Scenario& scenario, const planning::PlannerOptions& options);

// What a run reports as it goes; called from the planner's threads.
struct RunHooks {
  const std::atomic<bool>* stop = nullptr;  // set from elsewhere (Ctrl-C): end now, keep what was found
  std::function<void(const planning::ProgressSample&)> on_progress;  // about once a second
  std::function<void(const std::string&)> on_verify_failure;         // a plan the verifier refused
  // Each transition simulated, with how it ended (from every search thread; `--log-level debug`).
  std::function<void(const control::State& from, int to_mode, const control::SimulationResult&)> on_transition;
};

struct RunOutcome {
  planning::PlannerStatus status = planning::PlannerStatus::kFailed;
  ResultFile result;  // everything the result file holds
};

// A run ready to plan: owns the scenario (with the choices applied) and the system built from it.
class Run {
 public:
  // Throws InputError for a start state that violates the scenario's own constraints, a goal or
  // cube start out of every robot's reach, a planner name that is not offered, or a planner
  // parameter the planner does not have (or a value it refuses). OMPL's planners run one thread.
  Run(Scenario scenario, const RunChoices& choices);
  Run(const Run&) = delete;  // the system refers to the scenario
  Run& operator=(const Run&) = delete;

  const Scenario& scenario() const { return scenario_; }
  const control::System& system() const { return system_; }
  // The planner's options (threads, seed, time limit, ...), with the chosen verifier as solution check.
  const planning::PlannerOptions& options() const { return options_; }
  std::string_view plannerName() const { return planner_.name; }

  // Plans until the time limit, the stop flag or the end of the optimisation window; the result
  // carries `command_line` in its /result info. May be called more than once.
  RunOutcome solve(const RunHooks& hooks, const std::string& command_line) const;

 private:
  Scenario scenario_;
  control::System system_;
  planning::PlannerOptions options_;
  const planning::PlannerEntry& planner_;  // in the registry
  SolutionVerifier verifier_ = SolutionVerifier::kFast;
};

}  // namespace dcgplan::run
