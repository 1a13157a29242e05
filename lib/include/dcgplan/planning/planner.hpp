#pragma once
// The kinodynamic tree search of docs/planner.md (buildSearchTree): pick a node (sampleWeighted),
// simulate a random controller in its mode and a transition controller to every neighbouring
// mode, add the states they reach; stop at the first node in the goal region, or keep improving
// the execution time for a while (--optimize). The search sees the system only through
// control::simulateController and the goal test.

#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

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

struct PlanOutcome {
  RunStatistics statistics;  // status: solved, time_limit, interrupted, failed
  TrajectoryData trajectory;
  PlanData plan;
  std::optional<TreeData> tree;
  ProgressData progress;
};

PlanOutcome plan(const control::System& system, const PlannerOptions& options);

}  // namespace dcgplan::planning
