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
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/io/result_data.hpp"

namespace dcgplan::planning {

// How sampleWeighted picks the node to expand.
enum class NodeSelection {
  kUniform,   // every node equally likely (the paper's choice)
  kInformed,  // weight exp(-c) / (1 + expansions), c = mode switches still needed, the cube's
              // distance to the goal and the node's time (see docs/planner.md)
};
// How a random controller's target configuration is chosen.
enum class TargetSampling {
  kUniform,   // uniform within the joint limits (the paper's choice)
  kInformed,  // mostly task-space targets solved by IK: the held cube above the goal or between
              // the robots, a free gripper near (or ahead of) a resting cube; uniform otherwise
};

struct ProgressSample {
  double t_wall = 0.0;
  std::int64_t tree_nodes = 0;
  int modes_reached = 0;
  double nodes_per_second = 0.0;
  double best_execution_time = 0.0;  // NaN without a solution
};

struct PlannerOptions {
  int threads = 1;
  std::uint64_t seed = 1;
  double time_limit = 60.0;       // s of wall time
  double optimize_seconds = 0.0;  // after the first solution, keep searching this long
  NodeSelection selection = NodeSelection::kInformed;
  // Informed selection: cost per second of a node's time, added to its cost-to-go. Higher values
  // favour plans that are faster to execute, at some cost in planning time.
  double time_weight = 0.15;
  TargetSampling targets = TargetSampling::kInformed;
  // The paper's loop simulates the transitions at every expansion of a node; they are
  // deterministic, so dcgplan simulates them at the first one. With this set the later expansions
  // add the same new nodes again (from the first one's results, without simulating): the tree
  // the paper's loop grows, at no extra simulation.
  bool repeat_transitions = false;
  double min_random_duration = 0.1;  // s: shorter random motions add no node (the paper: 0)
  bool save_tree = false;
  // Success means verified: every candidate solution is re-simulated and checked with the checks
  // of `dcgplan verify` (verify::verifyResult) before it counts. A plan that fails is not a
  // solution: the controller where it first fails is discarded with its subtree (counted as the
  // outcome verify_failed) and the search goes on.
  bool verify_solutions = true;
  std::function<void(const std::string&)> on_verify_failure;  // the verifier's first finding, per rejected plan
  const std::atomic<bool>* stop = nullptr;  // set from elsewhere (Ctrl-C): end now, keep results
  std::function<void(const ProgressSample&)> on_progress;  // about once a second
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

struct PlanOutcome {
  PlannerStatus status = PlannerStatus::kFailed;
  RunStatistics statistics;  // statistics.status is statusName(status)
  TrajectoryData trajectory;
  PlanData plan;
  std::optional<TreeData> tree;
  ProgressData progress;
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

// The planners `dcgplan run --planner NAME` offers, and one of them by name (nullptr for a name
// not in the list).
std::vector<std::string_view> plannerNames();
std::unique_ptr<Planner> makePlanner(std::string_view name, const control::System& system, const PlannerOptions& options);

// DcgPlanner(system, options).solve() until options.time_limit, options.stop or the end of the
// options.optimize_seconds window.
PlanOutcome plan(const control::System& system, const PlannerOptions& options);

}  // namespace dcgplan::planning
