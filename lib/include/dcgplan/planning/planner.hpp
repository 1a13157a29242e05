#pragma once
// The kinodynamic tree search of docs/planner.md (buildSearchTree): pick a node (sampleWeighted),
// simulate a random controller in its mode and a transition controller to every neighbouring
// mode, add the states they reach; stop at the first node in the goal region, or keep improving
// the execution time for a while (--optimize). The search sees the system only through
// control::simulateController and the goal test.

#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <array>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/system.hpp"

namespace dcgplan::planning {

struct ProgressSample {
  double t_wall = 0.0;
  std::int64_t tree_nodes = 0;
  int modes_reached = 0;
  double nodes_per_second = 0.0;
  double best_execution_time = 0.0;  // NaN without a solution
};

// One controller of a plan, as it was simulated.
struct PlannedController {
  control::Controller controller;
  int from_mode = 0, to_mode = 0;
  double t_start = 0.0, t_end = 0.0;
};

// A plan: the chain of controllers from the start state to the goal, and the samples their
// simulation recorded (one per control step, then the final state with zero input).
struct PlannedPath {
  std::vector<PlannedController> controllers;
  std::vector<control::Sample> samples;
};

// Why a plan failed its check: the time of the first violation (NaN when it is not tied to a
// time) and what was found.
struct SolutionDefect {
  double t = std::numeric_limits<double>::quiet_NaN();
  std::string finding;
};
// Checks a candidate plan before it counts as a solution (run::solutionCheck gives the
// verifier's checks); nothing when it passes.
using SolutionCheck = std::function<std::optional<SolutionDefect>(const PlannedPath&)>;

// A node of the search tree, as planner data.
struct TreeNode {
  std::int64_t parent = -1;  // -1 for the root
  int mode = 0;
  double t = 0.0;
  Eigen::VectorXd q;
  Pose object_pose = Pose::Identity();
  // The mode switches still needed plus 2/m x the cube's horizontal distance to the goal centre
  // (the informed selection's c without its time term); NaN where not computed.
  double cost_to_go = std::numeric_limits<double>::quiet_NaN();
};

// What a search counted.
struct SearchStatistics {
  double planning_time_s = 0.0;
  double execution_time_s = std::numeric_limits<double>::quiet_NaN();        // of the plan; NaN without one
  double first_solution_time_s = std::numeric_limits<double>::quiet_NaN();   // when the first plan was found
  double first_execution_time_s = std::numeric_limits<double>::quiet_NaN();  // the first plan's execution time
  std::int64_t iterations = 0, tree_nodes = 0, controllers_simulated = 0, control_steps = 0, qp_solves = 0;
  std::int64_t distance_queries = 0, random_targets_sampled = 0, random_targets_rejected = 0;
  double qp_time_s = 0.0;
  std::array<std::int64_t, control::kNumOutcomes> outcomes{};  // controllers ended per Outcome
  // Per pair (mode at the start, target mode; the same for random controllers), in order.
  struct ModePair {
    int from = 0, to = 0;
    std::array<std::int32_t, control::kNumOutcomes> outcomes{};
    std::int64_t control_steps = 0;
  };
  std::vector<ModePair> mode_pairs;
};

struct PlannerOptions {
  // The state to plan from (dcg only; OMPL's planners start at the scenario's): any mode, q, q̇, t
  // and cube pose, e.g. the state of an execution that left its plan (dcgplan execute --replan).
  // Unset: the scenario's start state.
  std::optional<control::State> start;
  // The choices common to every planner: seed, time limit, node selection, targets, shortcuts,
  // branch and bound (the scenario's `planner:` keys with a run's choices over them).
  PlannerParameters search;
  int threads = 1;
  double optimize_seconds = 0.0;  // after the first solution, keep searching this long
  // Informed selection: cost per second of a node's time, added to its cost-to-go. Higher values
  // favour plans that are faster to execute, at some cost in planning time.
  double time_weight = 0.15;
  bool save_tree = false;
  // Every candidate solution is re-simulated and, when a check is given, checked before it counts
  // (run::solutionCheck: the checks of `dcgplan verify`, as `dcgplan run` does). A plan that
  // fails is not a solution: the controller where it first fails is discarded with its subtree
  // (counted as the outcome verify_failed) and the search goes on.
  SolutionCheck check_solution;
  std::function<void(const std::string&)> on_verify_failure;  // the check's finding, per rejected plan
  const std::atomic<bool>* stop = nullptr;                    // set from elsewhere (Ctrl-C): end now, keep results
  std::function<void(const ProgressSample&)> on_progress;     // about once a second
  // Each transition the search simulates, once simulated: from which state, to which mode, how it
  // ended (`dcgplan run --log-level debug` logs them; tests: the transitions of a state are
  // simulated once, however many copies of it are expanded). Called from every search thread.
  std::function<void(const control::State& from, int to_mode, const control::SimulationResult&)> on_transition;
  // A planner's own parameters by name (OMPL's planners: their ParamSet, see PlannerEntry);
  // its factory throws std::invalid_argument for a name the planner does not have. The dcg
  // search's parameters are the fields above.
  std::map<std::string, std::string> parameters;
};

// A parameter of a planner, with its default value and the range OMPL suggests for it.
struct PlannerParameter {
  std::string name, default_value, range;
};

// Why a planner's solve() returned.
enum class PlannerStatus : std::uint8_t {
  kSolved,       // a verified plan (with an optimisation window: the fastest found in it)
  kTimeLimit,    // the time limit ran out before any plan was found
  kInterrupted,  // stopped from elsewhere (Ctrl-C); what was found so far is kept
  kFailed,       // ended before the time limit without a plan
};
// "solved", "time_limit", "interrupted", "failed": the result file's /result status.
const char* statusName(PlannerStatus status);

// When solve() ends, in the manner of OMPL's PlannerTerminationCondition: the time limit, a stop
// flag set from elsewhere (Ctrl-C), and, after the first solution, the optimisation window.
// Thread-safe: the workers of one planner ask it at the same time.
class Termination {
 public:
  explicit Termination(double time_limit, const std::atomic<bool>* stop = nullptr, double optimize_seconds = 0.0)
      : time_limit_(time_limit), optimize_seconds_(optimize_seconds), stop_(stop) {}

  void start() { start_ = std::chrono::steady_clock::now(); }  // the clock starts (solve() calls it)
  double elapsed() const { return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count(); }
  // Whether to stop now; `first_solution_s`: when the first solution was found, NaN for none yet.
  bool shouldStop(double first_solution_s) const;
  bool interrupted() const { return interrupted_.load(); }  // the stop flag has been seen set
  double timeLimit() const { return time_limit_; }
  double optimizeSeconds() const { return optimize_seconds_; }
  // The status of a run that ends now with or without a solution.
  PlannerStatus statusAtEnd(bool solved) const;

 private:
  double time_limit_;
  double optimize_seconds_;
  const std::atomic<bool>* stop_;
  mutable std::atomic<bool> interrupted_{false};
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
};

// What a planner returns, in its own terms; io::recordOutcome turns it into the result file's data.
struct PlanOutcome {
  PlannerStatus status = PlannerStatus::kFailed;
  SearchStatistics statistics;
  std::optional<PlannedPath> path;            // the best plan, when solved
  std::optional<std::vector<TreeNode>> tree;  // with PlannerOptions::save_tree
  std::vector<TreeNode> closest;              // without a plan: the nodes nearest the goal (at most 10), nearest first
  std::vector<ProgressSample> progress;  // every 50 ms for 2 s, then once a second, and at the end (ProgressSchedule)
};

// A planner, in the manner of OMPL's ompl::base::Planner: made for one system with its own
// parameters, solve() searches until the termination condition says stop.
class Planner {
 public:
  virtual ~Planner() = default;
  virtual std::string_view name() const = 0;
  virtual PlanOutcome solve(Termination& termination) = 0;
};

// The dynamic constrained graph search above, with PlannerOptions as its parameters (their
// time_limit, optimize_seconds and stop are plan()'s termination condition, not solve()'s).
class DcgPlanner final : public Planner {
 public:
  DcgPlanner(const control::System& system, PlannerOptions options) : system_(system), options_(std::move(options)) {}
  std::string_view name() const override { return "dcg"; }
  PlanOutcome solve(Termination& termination) override;

 private:
  const control::System& system_;
  PlannerOptions options_;
};

// One planner that `dcgplan run --planner NAME` offers: all it takes to add one is an entry in
// the registry (planners()), in the manner of OMPL's planner specs.
struct PlannerEntry {
  std::string_view name;
  bool parallel = false;  // runs options.threads threads (OMPL's planners run one, whatever it says)
  // The planner for `system`; std::invalid_argument for a parameter in options.parameters that it
  // does not have, or a value it refuses.
  std::function<std::unique_ptr<Planner>(const control::System& system, const PlannerOptions& options)> make;
  // The parameters options.parameters can set, with their defaults (none for dcg, whose choices
  // are PlannerOptions' fields).
  std::function<std::vector<PlannerParameter>()> parameters;
};

// The registry: "dcg", then OMPL's control-based planners "ompl-rrt", "ompl-kpiece", "ompl-sst",
// "ompl-est", "ompl-pdst" (docs/planner.md). They all simulate the same controllers and write the
// same result file.
const std::vector<PlannerEntry>& planners();
// The entry named `name`, or nullptr.
const PlannerEntry* findPlanner(std::string_view name);
// The names in the registry, comma-separated (for messages).
std::string plannerList();

// DcgPlanner(system, options).solve() until options.time_limit, options.stop or the end of the
// options.optimize_seconds window.
PlanOutcome plan(const control::System& system, const PlannerOptions& options);

}  // namespace dcgplan::planning
