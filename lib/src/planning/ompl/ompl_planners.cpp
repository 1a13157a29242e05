#include "ompl_planners.hpp"

#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <stdexcept>
#include <unordered_map>

#include <ompl/base/Goal.h>
#include <ompl/base/OptimizationObjective.h>
#include <ompl/base/PlannerData.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/control/PathControl.h>
#include <ompl/control/SpaceInformation.h>
#include <ompl/control/planners/est/EST.h>
#include <ompl/control/planners/kpiece/KPIECE1.h>
#include <ompl/control/planners/pdst/PDST.h>
#include <ompl/control/planners/rrt/RRT.h>
#include <ompl/control/planners/sst/SST.h>
#include <ompl/control/spaces/RealVectorControlSpace.h>
#include <ompl/util/Console.h>

#include "../path_simulation.hpp"
#include "../progress_schedule.hpp"
#include "../search_counters.hpp"
#include "../target_sampler.hpp"
#include "dcgplan/core/index.hpp"
#include "spaces.hpp"

namespace dcgplan::planning {

namespace ob = ompl::base;
namespace oc = ompl::control;
using ompl_adapter::ControllerControlSpace;
using ompl_adapter::ControllerStateSpace;

namespace {

const ControllerStateSpace::StateType& stateOf(const ob::State* state) {
  return *static_cast<const ControllerStateSpace::StateType*>(state);
}
ControllerStateSpace::StateType& stateOf(ob::State* state) {
  return *static_cast<ControllerStateSpace::StateType*>(state);
}

// OMPL's planner P drawing from its own generator seeded with --seed: reproducible, also with
// several plans in one process (OMPL's process-wide seed can be set only before the first draw).
template <class P>
class Seeded final : public P {
 public:
  Seeded(const oc::SpaceInformationPtr& si, std::uint64_t seed) : P(si) {
    this->rng_.setLocalSeed(static_cast<std::uint_fast32_t>(seed % 0xFFFFFFFFu) + 1);
  }
};

using PlannerMaker = ob::PlannerPtr (*)(const oc::SpaceInformationPtr&, std::uint64_t seed);
template <class P>
ob::PlannerPtr make(const oc::SpaceInformationPtr& si, std::uint64_t seed) {
  return std::make_shared<Seeded<P>>(si, seed);
}
const std::pair<std::string_view, PlannerMaker> kOmplPlanners[] = {{"ompl-rrt", &make<oc::RRT>},
                                                                   {"ompl-kpiece", &make<oc::KPIECE1>},
                                                                   {"ompl-sst", &make<oc::SST>},
                                                                   {"ompl-est", &make<oc::EST>},
                                                                   {"ompl-pdst", &make<oc::PDST>}};

// What the search shares with the propagator while OMPL's solve() runs.
struct SharedProgress {
  double best_execution_time = kNaN;
  std::int64_t states_reached = 1;  // the start, then every valid propagation
  std::vector<char> mode_reached;
  ProgressSchedule schedule;
  std::vector<ProgressSample> samples;
};

// One OMPL propagation: the control's controller, resolved in the state it starts from (a random
// target in its mode or a transition to one of its neighbouring modes, equally likely), simulated
// until it ends. The result is invalid when the controller ends without a usable state, so the
// planner discards it (propagateWhileValid).
class ControllerPropagator : public oc::StatePropagator {
 public:
  ControllerPropagator(const oc::SpaceInformationPtr& si, const control::System& system, TargetSampling targets,
                       InformedTargets parts, const Termination& termination, SharedProgress& progress,
                       const PlannerOptions& options)
      : StatePropagator(si), system_(system), worker_(system), sampler_(system, targets, parts, worker_),
        termination_(termination), progress_(progress), on_progress_(options.on_progress),
        on_transition_(options.on_transition) {}

  void propagate(const ob::State* from, const oc::Control* control, double, ob::State* result) const override {
    const control::State& start = stateOf(from).state;
    const auto& recipe = static_cast<const ControllerControlSpace::ControlType*>(control)->recipe;
    ControllerStateSpace::StateType& out = stateOf(result);
    ++counters_.iterations;
    const std::vector<int>& neighbours = system_.graph().neighbours(start.mode);
    const auto k = std::min(static_cast<std::size_t>(recipe.choice * static_cast<double>(neighbours.size() + 1)),
                            neighbours.size());
    control::Controller controller;
    if (k == 0) {
      std::mt19937_64 rng(recipe.seed);
      const std::optional<Eigen::VectorXd> target = sampler_.sample(start, rng);
      if (!target) return invalid(from, result);
      controller = control::Controller::random(*target);
    } else {
      controller = control::Controller::transition(neighbours[k - 1]);
    }
    const control::SimulationResult r = control::simulateController(system_, worker_, start, controller, false);
    counters_.add(r, start.mode, controller.endMode(start.mode));
    if (!controller.isRandom() && on_transition_) on_transition_(start, controller.targetMode(), r);
    if (!controller.leavesState(r.outcome)) return invalid(from, result);
    out.state = r.final_state;
    out.reached_by = controller;
    out.valid = true;
    ++progress_.states_reached;
    at(progress_.mode_reached, out.state.mode) = 1;
    sampleProgress(false);
  }

  bool canPropagateBackward() const override { return false; }

  void sampleProgress(bool final) const {
    const double now = termination_.elapsed();
    bool report = false;
    if (!progress_.schedule.due(now, report) && !final) return;
    ProgressSample sample;
    sample.t_wall = now;
    sample.tree_nodes = progress_.states_reached;
    sample.modes_reached =
        static_cast<int>(std::count(progress_.mode_reached.begin(), progress_.mode_reached.end(), 1));
    sample.nodes_per_second = now > 0 ? static_cast<double>(sample.tree_nodes) / now : 0.0;
    sample.best_execution_time = progress_.best_execution_time;
    progress_.samples.push_back(sample);
    if (on_progress_ && report && !final) on_progress_(sample);
  }

  SearchCounters counters() const {
    SearchCounters c = counters_;
    c.targets_drawn = sampler_.drawn();
    c.targets_rejected = sampler_.rejected();
    return c;
  }
  SearchCounters& mutableCounters() { return counters_; }

 private:
  void invalid(const ob::State* from, ob::State* result) const {
    si_->copyState(result, from);
    stateOf(result).valid = false;
  }

  const control::System& system_;
  mutable control::Worker worker_;
  mutable TargetSampler sampler_;
  const Termination& termination_;
  SharedProgress& progress_;
  const std::function<void(const ProgressSample&)>& on_progress_;
  const std::function<void(const control::State&, int, const control::SimulationResult&)>& on_transition_;
  mutable SearchCounters counters_;
};

// The scenario's goal: a goal mode with the cube's centre in the goal region. The distance the
// planners rank approximate solutions by: mode switches still needed plus the cube's distance to
// the region.
class TaskGoal : public ob::Goal {
 public:
  TaskGoal(const ob::SpaceInformationPtr& si, const control::System& system) : Goal(si), system_(system) {}
  bool isSatisfied(const ob::State* state) const override { return isGoalState(system_, stateOf(state).state); }
  bool isSatisfied(const ob::State* state, double* distance) const override {
    const control::State& s = stateOf(state).state;
    const bool goal = isGoalState(system_, s);
    if (distance != nullptr) {
      const Eigen::Vector3d& p = s.object_pose.translation();
      const Eigen::Vector3d outside =
          (system_.scenario().goal.position_min - p).cwiseMax(p - system_.scenario().goal.position_max).cwiseMax(0.0);
      *distance = goal ? 0.0 : at(system_.modeDistanceToGoal(), s.mode) + outside.norm();
    }
    return goal;
  }

 private:
  const control::System& system_;
};

// What the planners that optimise (SST) minimise: the plan's execution time.
class ExecutionTimeObjective : public ob::OptimizationObjective {
 public:
  explicit ExecutionTimeObjective(const ob::SpaceInformationPtr& si) : OptimizationObjective(si) {
    description_ = "execution time";
  }
  ob::Cost stateCost(const ob::State*) const override { return identityCost(); }
  ob::Cost motionCost(const ob::State* from, const ob::State* to) const override {
    return ob::Cost(stateOf(to).state.t - stateOf(from).state.t);
  }
};

// The parameters a planner declares (its ParamSet), with their current values.
std::vector<PlannerParameter> parametersOf(ob::Planner& planner) {
  std::map<std::string, std::string> values;
  planner.params().getParams(values);
  std::vector<PlannerParameter> out;
  for (const auto& [key, value] : values) out.push_back({key, value, planner.params()[key].getRangeSuggestion()});
  return out;
}

class OmplPlanner final : public Planner {
 public:
  OmplPlanner(std::string_view name, PlannerMaker maker, const control::System& system, const PlannerOptions& options)
      : name_(name), maker_(maker), system_(system), options_(options) {
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);  // OMPL's progress messages are not ours to print
    // Parameters are checked now, on a planner made for the real problem, so that a wrong name
    // fails before any planning.
    const oc::SpaceInformationPtr si = spaceInformation(nullptr);
    applyParameters(*maker_(si, options_.search.seed));
  }

  std::string_view name() const override { return name_; }

  PlanOutcome solve(Termination& termination) override {
    termination.start();
    SharedProgress progress;
    progress.mode_reached.assign(static_cast<std::size_t>(system_.graph().numModes()), 0);
    at(progress.mode_reached, system_.startMode()) = 1;
    std::shared_ptr<ControllerPropagator> propagator;
    const oc::SpaceInformationPtr si = spaceInformation(&propagator, &termination, &progress);

    auto pdef = std::make_shared<ob::ProblemDefinition>(si);
    ob::State* start = si->allocState();
    stateOf(start).state = control::startState(system_);
    pdef->addStartState(start);
    si->freeState(start);
    pdef->setGoal(std::make_shared<TaskGoal>(si, system_));
    auto objective = std::make_shared<ExecutionTimeObjective>(si);
    // Without an optimisation window any plan is good enough (SST then stops at its first one).
    objective->setCostThreshold(termination.optimizeSeconds() > 0 ? objective->identityCost()
                                                                  : objective->infiniteCost());
    pdef->setOptimizationObjective(objective);

    const ob::PlannerPtr planner = maker_(si, options_.search.seed);
    applyParameters(*planner);
    planner->setProblemDefinition(pdef);
    planner->setup();

    double first_solution_s = kNaN, first_execution_s = kNaN;
    std::optional<PlannedPath> best;
    const ob::PlannerTerminationCondition ptc([&] { return termination.shouldStop(first_solution_s); });
    while (!ptc) {
      planner->solve(ptc);
      if (!pdef->hasExactSolution()) break;  // the termination condition ended it
      const auto* path = pdef->getSolutionPath()->as<oc::PathControl>();
      std::vector<control::Controller> controllers;
      for (unsigned i = 1; i < path->getStateCount(); ++i) controllers.push_back(stateOf(path->getState(i)).reached_by);
      PlannedPath candidate = simulatePath(system_, stateOf(path->getState(0)).state, controllers);
      pdef->clearSolutionPaths();
      if (!accept(candidate, propagator->mutableCounters())) continue;  // searching on: the tree stays
      const double t = candidate.samples.back().t;
      if (best && t >= best->samples.back().t) continue;
      if (!best) {
        first_solution_s = termination.elapsed();
        first_execution_s = t;
      }
      best = std::move(candidate);
      progress.best_execution_time = t;
    }
    PlanOutcome out = finish(termination, *planner, *propagator, progress, first_solution_s, std::move(best));
    out.statistics.first_execution_time_s = first_execution_s;
    return out;
  }

 private:
  oc::SpaceInformationPtr spaceInformation(std::shared_ptr<ControllerPropagator>* propagator,
                                           const Termination* termination = nullptr,
                                           SharedProgress* progress = nullptr) const {
    auto space = std::make_shared<ControllerStateSpace>(system_, options_.search.seed);
    auto controls = std::make_shared<ControllerControlSpace>(space, options_.search.seed);
    auto si = std::make_shared<oc::SpaceInformation>(space, controls);
    si->setStateValidityChecker([](const ob::State* state) { return stateOf(state).valid; });
    // One propagation step is one whole controller, however long it runs.
    si->setPropagationStepSize(1.0);
    si->setMinMaxControlDuration(1, 1);
    if (propagator != nullptr) {
      *propagator = std::make_shared<ControllerPropagator>(
          si, system_, options_.search.targets, options_.search.informed_targets, *termination, *progress, options_);
      si->setStatePropagator(*propagator);
    } else {
      si->setStatePropagator([](const ob::State*, const oc::Control*, double, ob::State*) {});
    }
    si->setup();
    return si;
  }

  void applyParameters(ob::Planner& planner) const {
    for (const auto& [key, value] : options_.parameters) {
      if (!planner.params().hasParam(key)) {
        std::string known;
        for (const PlannerParameter& p : parametersOf(planner)) known += (known.empty() ? "" : ", ") + p.name;
        throw std::invalid_argument(std::string(name_) + " has no parameter '" + key + "' (it has: " + known + ")");
      }
      bool accepted = false;
      try {
        accepted = planner.params().setParam(key, value);
      } catch (const std::exception&) {  // OMPL converts with boost::lexical_cast
      }
      if (!accepted)
        throw std::invalid_argument(std::string(name_) + ": '" + value + "' is not a valid value of " + key);
    }
  }

  // A plan counts when it passes the check; one that fails is counted (verify_failed, at the
  // controller where it first fails) and the search goes on with the tree it has.
  bool accept(const PlannedPath& candidate, SearchCounters& counters) const {
    if (!options_.check_solution) return true;
    const std::optional<SolutionDefect> defect = options_.check_solution(candidate);
    if (!defect) return true;
    const PlannedController& failed = candidate.controllers[controllerAt(candidate, defect->t)];
    counters.countVerifyFailure(failed.from_mode, failed.controller.endMode(failed.from_mode));
    if (options_.on_verify_failure) options_.on_verify_failure(defect->finding);
    return false;
  }

  PlanOutcome finish(const Termination& termination, const ob::Planner& planner, const ControllerPropagator& propagator,
                     SharedProgress& progress, double first_solution_s, std::optional<PlannedPath> best) const {
    PlanOutcome out;
    out.status = termination.statusAtEnd(best.has_value());
    SearchStatistics& s = out.statistics;
    propagator.counters().fill(s);
    s.first_solution_time_s = first_solution_s;
    s.planning_time_s = best && termination.optimizeSeconds() <= 0 ? first_solution_s : termination.elapsed();
    s.execution_time_s = best ? best->samples.back().t : kNaN;
    ob::PlannerData data(planner.getSpaceInformation());
    planner.getPlannerData(data);
    s.tree_nodes = static_cast<std::int64_t>(data.numVertices());
    if (options_.save_tree) out.tree = treeOf(data);
    propagator.sampleProgress(true);
    out.progress = std::move(progress.samples);
    out.path = std::move(best);
    return out;
  }

  // The planner's tree, parents before children (breadth first from the start).
  static std::vector<TreeNode> treeOf(const ob::PlannerData& data) {
    std::vector<TreeNode> tree;
    if (data.numStartVertices() == 0) return tree;
    std::unordered_map<unsigned, std::int64_t> index_of;
    std::deque<unsigned> queue{data.getStartIndex(0)};
    index_of[queue.front()] = 0;
    std::vector<unsigned> children;
    while (!queue.empty()) {
      const unsigned v = queue.front();
      queue.pop_front();
      const control::State& s = stateOf(data.getVertex(v).getState()).state;
      tree.push_back({-1, s.mode, s.t, s.q, s.object_pose});
      data.getEdges(v, children);
      for (const unsigned child : children) {
        if (index_of.count(child) != 0) continue;
        index_of[child] = static_cast<std::int64_t>(index_of.size());
        queue.push_back(child);
      }
    }
    // Parents: every edge's source.
    for (const auto& [v, index] : index_of) {
      data.getEdges(v, children);
      for (const unsigned child : children) at(tree, index_of.at(child)).parent = index;
    }
    return tree;
  }

  std::string_view name_;
  PlannerMaker maker_;
  const control::System& system_;
  PlannerOptions options_;
};

}  // namespace

std::vector<PlannerEntry> omplPlanners() {
  std::vector<PlannerEntry> entries;
  for (const auto& [name, maker] : kOmplPlanners) {
    const std::string_view planner = name;
    const PlannerMaker make = maker;
    entries.push_back(
        {planner, false,
         [planner, make](const control::System& system, const PlannerOptions& options) -> std::unique_ptr<Planner> {
           return std::make_unique<OmplPlanner>(planner, make, system, options);
         },
         [make] {
           ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
           // The parameters a planner declares do not depend on the problem: a
           // one-dimensional one will do.
           auto space = std::make_shared<ob::RealVectorStateSpace>(1);
           space->setBounds(0.0, 1.0);
           auto controls = std::make_shared<oc::RealVectorControlSpace>(space, 1);
           controls->setBounds(ob::RealVectorBounds(1));
           auto si = std::make_shared<oc::SpaceInformation>(space, controls);
           return parametersOf(*make(si, 1));
         }});
  }
  return entries;
}

}  // namespace dcgplan::planning
