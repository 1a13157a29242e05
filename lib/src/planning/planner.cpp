#include "dcgplan/planning/planner.hpp"
#include "dcgplan/core/index.hpp"

#include <chrono>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <mutex>
#include <random>
#include <stdexcept>
#include <thread>
#include <tuple>

#include "ompl/ompl_planners.hpp"
#include "path_simulation.hpp"
#include "progress_schedule.hpp"
#include "search_counters.hpp"
#include "shortcut.hpp"
#include "target_sampler.hpp"

namespace dcgplan::planning {

namespace {

// Informed selection: weight exp(-cost_to_go) / (1 + expansions), and a share of uniform picks so
// that no part of the tree starves.
constexpr double kUniformShare = 0.2;
constexpr double kCostPerMeter = 2.0;  // of the cube's distance to the goal region's centre

struct Node {
  control::State state;
  std::int64_t parent = -1;
  control::Controller edge;  // the controller that reached this node from its parent
  int expansions = 0;
  double cost_to_go = 0.0;               // heuristic of the informed selection, set when added
  bool discarded = false;                // on a plan that failed verification: never expanded again
  std::vector<std::int64_t> switched{};  // children reached by transitions at the first expansion
  bool transitions_done = false;         // all of them (repeat_transitions)
  std::int64_t original = -1;            // the node this one is a copy of (the same state), if any
  // In a node that is no copy: the first of it and its copies whose transitions were simulated.
  std::int64_t transitions_of_family = -1;
};

// A plan: the controllers on the path to a goal node, re-simulated and recorded.
struct Solution {
  PlannedPath path;
  std::vector<std::int64_t> nodes;  // node indices from the root to the goal node
};

class Search {
 public:
  Search(const control::System& system, const PlannerOptions& options, Termination& termination)
      : system_(system), options_(options), termination_(termination),
        mode_reached_(static_cast<std::size_t>(system.graph().numModes()), 0) {
    Node root;
    root.state = options.start ? *options.start : control::startState(system);
    addNode(std::move(root));
  }

  // Until the first plan, then that plan shortened until no shortcut helps: what a run without
  // an optimisation window returns. Only then does a window search on, so it can only make the
  // plan faster (with one thread and a seed: never slower than the same run without a window).
  PlanOutcome run() {
    termination_.start();
    const int threads = std::max(1, options_.threads);
    std::vector<SearchCounters> counters(static_cast<std::size_t>(threads));
    std::vector<std::mt19937_64> rngs;
    for (int id = 0; id < threads; ++id)
      rngs.emplace_back(options_.search.seed * 0x9E3779B97F4A7C15ull +
                        static_cast<std::uint64_t>(id) * 0xBF58476D1CE4E5B9ull + 1);
    until_first_plan_ = true;
    searchWith(counters, rngs);
    if (options_.search.shortcut) shortenUntilDone(counters[0]);
    until_first_plan_ = false;
    if (termination_.optimizeSeconds() > 0 && best_node_ >= 0) searchWith(counters, rngs);
    sampleProgress(true);
    for (std::size_t i = 1; i < counters.size(); ++i) counters[0].merge(counters[i]);
    return finish(counters[0]);
  }

 private:
  double elapsed() const { return termination_.elapsed(); }

  bool shouldStop() {
    std::lock_guard lock(mutex_);
    if (until_first_plan_ && best_node_ >= 0) return true;
    return termination_.shouldStop(best_node_ >= 0 ? first_solution_time_ : kNaN);
  }

  // One worker per thread, each with its own random stream, until shouldStop().
  void searchWith(std::vector<SearchCounters>& counters, std::vector<std::mt19937_64>& rngs) {
    std::vector<std::thread> workers;
    for (std::size_t id = 1; id < counters.size(); ++id)
      workers.emplace_back([this, id, &counters, &rngs] { work(static_cast<int>(id), counters[id], rngs[id]); });
    // Worker 0 is this thread; progress is sampled between its controllers and by the others.
    work(0, counters[0], rngs[0]);
    for (std::thread& t : workers) t.join();
  }

  void work(int id, SearchCounters& counters, std::mt19937_64& rng) {
    control::Worker worker(system_);
    TargetSampler sampler(system_, options_.search.targets, options_.search.informed_targets, worker);
    while (!shouldStop()) {
      if (id == 0) sampleProgress(false);
      if (id == 0 && options_.search.shortcut && !until_first_plan_)
        shortenBest(worker, counters, [this] { return shouldStop(); });
      const auto [index, state, first_expansion] = select(rng);
      ++counters.iterations;
      if (const std::optional<Eigen::VectorXd> target = sampler.sample(state, rng)) {
        const control::Controller random = control::Controller::random(*target);
        const control::SimulationResult moved = control::simulateController(system_, worker, state, random, false);
        counters.add(moved, state.mode, state.mode);
        // A random motion that runs out of the horizon still moved the system: where it got to is
        // a state like any other (moving, which the next controller takes over).
        if (random.leavesState(moved.outcome) && moved.final_state.t - state.t >= options_.search.min_random_duration)
          considerSolution(addNode({moved.final_state, index, random}).candidate, counters);
      }
      if (!first_expansion) {
        if (options_.search.repeat_transitions) addSwitchedAgain(index);
        continue;
      }
      if (options_.search.repeat_transitions && addSwitchedAgain(index)) continue;  // a copy's first expansion
      bool all_transitions = true;
      for (int next : system_.graph().neighbours(state.mode)) {
        if (shouldStop()) {
          all_transitions = false;
          break;
        }
        if (id == 0) sampleProgress(false);
        const control::Controller transition = control::Controller::transition(next);
        const control::SimulationResult switched =
            control::simulateController(system_, worker, state, transition, false);
        counters.add(switched, state.mode, next);
        if (options_.on_transition) options_.on_transition(state, next, switched);
        if (switched.outcome != control::Outcome::kSwitched) continue;
        const Added child = addNode({switched.final_state, index, transition});
        if (options_.search.repeat_transitions) {
          std::lock_guard lock(mutex_);
          at(nodes_, index).switched.push_back(child.index);
        }
        considerSolution(child.candidate, counters);
      }
      if (options_.search.repeat_transitions && all_transitions) {
        std::lock_guard lock(mutex_);
        Node& node = at(nodes_, index);
        node.transitions_done = true;
        Node& family = at(nodes_, node.original >= 0 ? node.original : index);
        if (family.transitions_of_family < 0) family.transitions_of_family = index;
      }
    }
    counters.targets_drawn += sampler.drawn();
    counters.targets_rejected += sampler.rejected();
  }

  // Once per new best plan: the first shortcut that makes it faster (findShortcut) becomes new
  // nodes under the node where the dropped block began, and a candidate solution like any other.
  void shortenBest(control::Worker& worker, SearchCounters& counters, const std::function<bool()>& stop) {
    ControllerChain plan;
    std::vector<std::int64_t> path;
    control::State start;
    {
      std::lock_guard lock(mutex_);
      if (best_node_ < 0 || best_node_ == shortened_) return;
      shortened_ = best_node_;
      for (std::int64_t i = best_node_; i >= 0; i = at(nodes_, i).parent) path.push_back(i);
      std::reverse(path.begin(), path.end());
      start = at(nodes_, path.front()).state;
      for (std::size_t k = 1; k < path.size(); ++k) {
        const Node& node = at(nodes_, path[k]);
        plan.controllers.push_back(node.edge);
        plan.states.push_back(node.state);
      }
    }
    const std::optional<Shortcut> found = findShortcut(system_, worker, start, plan, stop, counters);
    if (!found) return;
    Added added{path[found->first_dropped], -1};
    for (std::size_t k = found->first_dropped; k < found->chain.controllers.size(); ++k)
      added = addNode({found->chain.states[k], added.index, found->chain.controllers[k]});
    considerSolution(added.candidate, counters);
  }

  // Without an optimisation window: the first plan, shortened until no shortcut helps. It is
  // deterministic, so one thread and a seed still give the same plan; the time limit and a stop
  // request end it early.
  void shortenUntilDone(SearchCounters& counters) {
    control::Worker worker(system_);
    const auto stop = [this] { return termination_.shouldStop(kNaN); };
    while (best_node_ >= 0 && !stop()) {
      const std::int64_t before = best_node_;
      shortenBest(worker, counters, stop);
      if (best_node_ == before) break;
    }
  }

  // The paper's loop simulates a node's transitions at every expansion, and a copy of a node (the
  // same state) has the same transitions. They are deterministic: the states they reached from
  // `parent`, or from any node with its state (the original or another copy, whichever simulated
  // them first), are added again as new children of `parent` instead of being simulated again.
  // False when none has simulated them yet.
  bool addSwitchedAgain(std::int64_t parent) {
    std::vector<Node> copies;
    bool own = true;
    {
      std::lock_guard lock(mutex_);
      const Node& node = at(nodes_, parent);
      own = node.transitions_done;
      const std::int64_t source =
          own ? parent : at(nodes_, node.original >= 0 ? node.original : parent).transitions_of_family;
      if (source < 0) return false;
      for (std::int64_t child : at(nodes_, source).switched) {
        const Node& original = at(nodes_, child);
        Node copy{original.state, parent, original.edge};
        copy.discarded = original.discarded;  // the same controller from the same state fails the same check
        copy.original = original.original >= 0 ? original.original : child;
        copies.push_back(std::move(copy));
      }
    }
    std::vector<std::int64_t> added;
    for (Node& copy : copies)
      added.push_back(addNode(std::move(copy)).index);  // never a candidate: the original was first
    if (!own) {
      std::lock_guard lock(mutex_);
      Node& node = at(nodes_, parent);
      node.switched = std::move(added);
      node.transitions_done = true;
    }
    return true;
  }

  // Whether a node may still be picked: not on a plan that failed verification, and, with branch
  // and bound, earlier than the best plan (everything below a node ends later than it; the root,
  // at time 0, always is).
  bool expandable(const Node& node) const {
    return !node.discarded && !(options_.search.prune && node.state.t >= best_time_);
  }

  // sampleWeighted(N): returns the node's index, a copy of its state and whether this is its
  // first expansion.
  std::tuple<std::int64_t, control::State, bool> select(std::mt19937_64& rng) {
    std::lock_guard lock(mutex_);
    std::int64_t chosen = 0;
    const auto n = static_cast<std::int64_t>(nodes_.size());
    if (options_.search.selection == NodeSelection::kUniform ||
        std::uniform_real_distribution<double>(0, 1)(rng) < kUniformShare) {
      do chosen = std::uniform_int_distribution<std::int64_t>(0, n - 1)(rng);
      while (!expandable(at(nodes_, chosen)));  // the root always is
    } else {
      weights_.resize(static_cast<std::size_t>(n));
      double total = 0.0;
      for (std::int64_t i = 0; i < n; ++i) {
        const Node& node = at(nodes_, i);
        if (expandable(node)) total += std::exp(-node.cost_to_go) / (1.0 + node.expansions);
        at(weights_, i) = total;
      }
      const double pick = std::uniform_real_distribution<double>(0.0, total)(rng);
      chosen = std::lower_bound(weights_.begin(), weights_.end(), pick) - weights_.begin();
      chosen = std::min(chosen, n - 1);
    }
    Node& node = at(nodes_, chosen);
    return {chosen, node.state, node.expansions++ == 0};
  }

  // Mode switches still needed (0 in the goal; a placement elsewhere needs a grasp and a new
  // placement) plus the cube's distance to the goal region.
  double costToGo(const control::State& state, bool goal) const {
    if (goal) return 0.0;
    const int surface = system_.surfaceOfMode(state.mode);
    const double switches = surface >= 0 ? std::max(2, at(system_.modeDistanceToGoal(), state.mode))
                                         : system_.switchesToGoal(state.mode, state.grasp);
    const Eigen::Vector3d centre = (system_.scenario().goal.position_min + system_.scenario().goal.position_max) / 2;
    return switches + kCostPerMeter * (state.object_pose.translation() - centre).head<2>().norm() +
           options_.time_weight * state.t;
  }

  struct Added {
    std::int64_t index;
    std::int64_t candidate;  // the index again if the node is in the goal and faster than the best plan so far, else -1
  };

  // Adds a node (a candidate solution when it reaches the goal faster than the best plan so far).
  Added addNode(Node node) {
    std::lock_guard lock(mutex_);
    const auto index = static_cast<std::int64_t>(nodes_.size());
    if (node.parent >= 0 && at(nodes_, node.parent).discarded) node.discarded = true;
    at(mode_reached_, node.state.mode) = 1;
    const bool goal = isGoalState(system_, node.state);
    node.cost_to_go = costToGo(node.state, goal);
    const bool candidate = goal && !node.discarded && node.state.t < best_time_;
    nodes_.push_back(std::move(node));
    return {index, candidate ? index : -1};
  }

  // Re-simulates the plan to a candidate goal node and, when there is a check, checks it (outside
  // the lock: other workers go on). A plan that passes becomes the best solution if it still is
  // the fastest; one that fails discards the controller where it first fails, with everything
  // below it.
  void considerSolution(std::int64_t goal_node, SearchCounters& counters) {
    if (goal_node < 0) return;
    Solution solution = assemble(goal_node);
    std::int64_t failed_node = -1;
    if (options_.check_solution) {
      if (const std::optional<SolutionDefect> defect = options_.check_solution(solution.path)) {
        failed_node = firstFailingNode(solution, defect->t);
        if (options_.on_verify_failure) options_.on_verify_failure(defect->finding);
      }
    }
    std::lock_guard lock(mutex_);
    if (failed_node >= 0) {
      discardSubtree(failed_node);
      const Node& failed = at(nodes_, failed_node);
      const Node& parent = at(nodes_, failed.parent);
      const int to = failed.edge.endMode(parent.state.mode);
      counters.countVerifyFailure(parent.state.mode, to);
      return;
    }
    const double t = at(nodes_, goal_node).state.t;
    if (t >= best_time_) return;  // another worker found a faster plan meanwhile
    if (best_node_ < 0) {
      first_solution_time_ = elapsed();
      first_execution_time_ = t;
    }
    best_found_time_ = elapsed();
    best_node_ = goal_node;
    best_time_ = t;
    best_ = std::move(solution);
  }

  // The node whose incoming controller was running at time t (the goal node when t is NaN).
  static std::int64_t firstFailingNode(const Solution& solution, double t) {
    return solution.nodes[controllerAt(solution.path, t) + 1];
  }

  // Children always come after their parents, so one pass over the later nodes finds the subtree.
  void discardSubtree(std::int64_t root) {
    at(nodes_, root).discarded = true;
    for (std::size_t i = static_cast<std::size_t>(root) + 1; i < nodes_.size(); ++i)
      if (nodes_[i].parent >= 0 && at(nodes_, nodes_[i].parent).discarded) nodes_[i].discarded = true;
  }

  void sampleProgress(bool final) {
    const double now = elapsed();
    bool report = false;
    if (!progress_schedule_.due(now, report) && !final) return;
    ProgressSample sample;
    {
      std::lock_guard lock(mutex_);
      sample.t_wall = now;
      sample.tree_nodes = static_cast<std::int64_t>(nodes_.size());
      sample.modes_reached = static_cast<int>(std::count(mode_reached_.begin(), mode_reached_.end(), 1));
      sample.best_execution_time = best_node_ >= 0 ? best_time_ : kNaN;
    }
    sample.nodes_per_second = now > 0 ? static_cast<double>(sample.tree_nodes) / now : 0.0;
    progress_.push_back(sample);
    if (options_.on_progress && report && !final) options_.on_progress(sample);
  }

  PlanOutcome finish(const SearchCounters& counters) {
    PlanOutcome out;
    SearchStatistics& s = out.statistics;
    const double total = elapsed();
    out.status = termination_.statusAtEnd(best_node_ >= 0);
    s.first_solution_time_s = best_node_ >= 0 ? first_solution_time_ : kNaN;
    s.first_execution_time_s = best_node_ >= 0 ? first_execution_time_ : kNaN;
    // Without a window: until the reported plan was found (the first, shortened); with one: all of it.
    s.planning_time_s = best_node_ >= 0 && termination_.optimizeSeconds() <= 0 ? best_found_time_ : total;
    s.execution_time_s = best_node_ >= 0 ? best_time_ : kNaN;
    counters.fill(s);
    s.tree_nodes = static_cast<std::int64_t>(nodes_.size());
    if (best_node_ >= 0) out.path = std::move(best_.path);
    if (options_.save_tree) out.tree = tree();
    if (best_node_ < 0) out.closest = closestToGoal();
    out.progress = progress_;
    return out;
  }

  // Re-simulates the controllers on the path to a node (simulation is deterministic), recording
  // their samples, and ends with the final state.
  Solution assemble(std::int64_t goal_node) {
    Solution solution;
    std::vector<control::Controller> edges;
    control::State start;
    {  // the path, copied under the lock (other workers add nodes meanwhile)
      std::lock_guard lock(mutex_);
      for (std::int64_t i = goal_node; i >= 0; i = at(nodes_, i).parent) solution.nodes.push_back(i);
      std::reverse(solution.nodes.begin(), solution.nodes.end());
      for (std::size_t k = 1; k < solution.nodes.size(); ++k) edges.push_back(at(nodes_, solution.nodes[k]).edge);
      start = at(nodes_, solution.nodes.front()).state;
    }
    solution.path = simulatePath(system_, start, edges);
    return solution;
  }

  // The nodes with the least cost to go, time left out: where the search got nearest the goal.
  std::vector<TreeNode> closestToGoal() const {
    constexpr std::size_t kClosest = 10;
    std::vector<std::pair<double, std::size_t>> order;
    order.reserve(nodes_.size());
    for (std::size_t i = 0; i < nodes_.size(); ++i)
      if (nodes_[i].original < 0)
        order.emplace_back(nodes_[i].cost_to_go - options_.time_weight * nodes_[i].state.t, i);
    const std::size_t kept = std::min(kClosest, order.size());
    std::partial_sort(order.begin(), order.begin() + static_cast<std::ptrdiff_t>(kept), order.end());
    std::vector<TreeNode> closest;
    for (std::size_t k = 0; k < kept; ++k) {
      const Node& node = nodes_[order[k].second];
      closest.push_back(
          {node.parent, node.state.mode, node.state.t, node.state.q, node.state.object_pose, order[k].first});
    }
    return closest;
  }

  std::vector<TreeNode> tree() const {
    std::vector<TreeNode> tree;
    tree.reserve(nodes_.size());
    for (const Node& node : nodes_)
      tree.push_back({node.parent, node.state.mode, node.state.t, node.state.q, node.state.object_pose});
    return tree;
  }

  const control::System& system_;
  const PlannerOptions& options_;
  Termination& termination_;
  std::mutex mutex_;
  std::deque<Node> nodes_;
  std::vector<double> weights_;
  std::vector<char> mode_reached_;
  std::int64_t best_node_ = -1;
  std::int64_t shortened_ = -1;  // the best plan's goal node when shortenBest last looked at it
  double best_time_ = std::numeric_limits<double>::infinity();
  Solution best_;  // the best plan that passed its check
  double first_solution_time_ = kNaN;
  double best_found_time_ = kNaN;       // when the best plan so far was found
  double first_execution_time_ = kNaN;  // of the first plan found
  bool until_first_plan_ = true;        // the search's first phase; set only while no worker runs
  ProgressSchedule progress_schedule_;
  std::vector<ProgressSample> progress_;
};

}  // namespace

const char* statusName(PlannerStatus status) {
  switch (status) {
    case PlannerStatus::kSolved: return "solved";
    case PlannerStatus::kTimeLimit: return "time_limit";
    case PlannerStatus::kInterrupted: return "interrupted";
    case PlannerStatus::kFailed: return "failed";
  }
  return "failed";
}

bool Termination::shouldStop(double first_solution_s) const {
  if (stop_ && stop_->load()) {
    interrupted_ = true;
    return true;
  }
  const double now = elapsed();
  if (now >= time_limit_) return true;
  return !std::isnan(first_solution_s) && now >= first_solution_s + optimize_seconds_;
}

PlannerStatus Termination::statusAtEnd(bool solved) const {
  if (interrupted()) return PlannerStatus::kInterrupted;
  if (solved) return PlannerStatus::kSolved;
  return elapsed() >= time_limit_ ? PlannerStatus::kTimeLimit : PlannerStatus::kFailed;
}

PlanOutcome DcgPlanner::solve(Termination& termination) { return Search(system_, options_, termination).run(); }

const std::vector<PlannerEntry>& planners() {
  static const std::vector<PlannerEntry> registry = [] {
    std::vector<PlannerEntry> entries;
    entries.push_back({"dcg", true,
                       [](const control::System& system, const PlannerOptions& options) -> std::unique_ptr<Planner> {
                         if (!options.parameters.empty())
                           throw std::invalid_argument("dcg has no planner parameters (" +
                                                       options.parameters.begin()->first +
                                                       "): its choices are options");
                         return std::make_unique<DcgPlanner>(system, options);
                       },
                       [] { return std::vector<PlannerParameter>{}; }});
    for (PlannerEntry& entry : omplPlanners()) entries.push_back(std::move(entry));
    return entries;
  }();
  return registry;
}

const PlannerEntry* findPlanner(std::string_view name) {
  for (const PlannerEntry& entry : planners())
    if (entry.name == name) return &entry;
  return nullptr;
}

std::string plannerList() {
  std::string list;
  for (const PlannerEntry& entry : planners()) list += (list.empty() ? "" : ", ") + std::string(entry.name);
  return list;
}

PlanOutcome plan(const control::System& system, const PlannerOptions& options) {
  Termination termination(options.search.time_limit, options.stop, options.optimize_seconds);
  return DcgPlanner(system, options).solve(termination);
}

}  // namespace dcgplan::planning
