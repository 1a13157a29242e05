// The closed loop: the plan's controllers from the true state; a failure brakes, waits and plans
// again from where the arms came to rest.
#include <algorithm>
#include <chrono>
#include <cmath>

#include "dcgplan/run/run.hpp"
#include "dcgplan/run/solution_check.hpp"
#include "motion.hpp"
#include "trial.hpp"

namespace dcgplan::execute::detail {

namespace {

constexpr double kProtectiveStopStep = 0.1;  // s between the samples a protective stop tries

class ClosedLoop {
 public:
  ClosedLoop(const PlanContext& context, const TrialWorld& world, std::uint64_t seed)
      : context_(context), options_(context.options), system_(world.system), worker_(world.worker),
        kinematics_(world.system), seed_(seed), state_(world.start), controllers_(context.controllers) {}

  Motion run() {
    while (!motion_.failed()) {
      std::string cause, detail;
      if (next_ < controllers_.size()) {
        if (runNext(cause, detail)) continue;
      } else if (inGoal()) {
        break;
      } else {
        cause = "missed_goal";
        detail = "the plan ended with the cube outside the goal (its region, up face or yaw)";
      }
      if (!options_.replan || motion_.replans >= options_.max_replans) {
        motion_.fail(cause,
                     detail + (options_.replan ? " (after " + std::to_string(motion_.replans) + " replans)" : ""));
        break;
      }
      if (!protectiveStop()) {
        motion_.fail(cause, detail + "; no protective stop leaves every body pair clear");
        break;
      }
      holdStill(system_, kinematics_, options_.replan_time_limit, state_, motion_.executed.samples);
      if (system_.robotOfMode(state_.mode) < 0 &&
          !system_.surface(system_.surfaceOfMode(state_.mode)).isOver(state_.object_pose.translation())) {
        motion_.fail("object_lost", "the cube rode off " + system_.graph().mode(state_.mode).name +
                                        " while the planner planned again");
        break;
      }
      if (!replan()) {
        motion_.fail("replan_failed", detail + "; planning again found no plan within " +
                                          std::to_string(options_.replan_time_limit) + " s");
        break;
      }
    }
    motion_.executed.samples.push_back(control::sampleOf(state_, Eigen::VectorXd::Zero(system_.numJoints())));
    return std::move(motion_);
  }

 private:
  // Runs the next controller; true when it ended with a state to go on from, else the cause.
  bool runNext(std::string& cause, std::string& detail) {
    const control::Controller& controller = controllers_[next_];
    controller_start_ = state_;
    controller_first_sample_ = motion_.executed.samples.size();
    control::SimulationResult r = control::simulateController(system_, worker_, state_, controller, true);
    planning::PlannedPath& executed = motion_.executed;
    executed.controllers.push_back({controller, state_.mode, r.final_state.mode, state_.t, r.final_state.t});
    executed.samples.insert(executed.samples.end(), std::make_move_iterator(r.samples.begin()),
                            std::make_move_iterator(r.samples.end()));
    state_ = r.final_state;
    if (controller.leavesState(r.outcome)) {
      ++next_;
      return true;
    }
    cause = control::outcomeName(r.outcome);
    detail =
        std::string(controller.isRandom() ? "a random motion"
                                          : "the transition to " + system_.graph().mode(controller.targetMode()).name) +
        " ended as " + cause + " at t = " + std::to_string(state_.t) + " s";
    return false;
  }

  bool inGoal() const {
    return system_.inGoal(state_.mode, state_.object_pose);  // the region itself: no margin in the true world
  }

  // Brakes the arms to rest. When braking from where the controller failed leaves bodies too close
  // (it collided), the stop comes earlier: at the latest of the failed controller's samples (0.1 s
  // apart) from which braking leaves every pair clear; the rest of its motion is not executed.
  // False when no sample allows that.
  bool protectiveStop() {
    std::vector<control::Sample>& samples = motion_.executed.samples;
    const std::size_t end = samples.size();
    const std::size_t first =
        next_ < controllers_.size() ? controller_first_sample_ : end;  // the plan's end: stop there
    const std::size_t back = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::lround(kProtectiveStopStep / system_.scenario().controller.dt)));
    for (std::size_t from = end;; from = from >= first + back ? from - back : first) {
      control::State braked = from == end ? state_ : control::stateOf(samples[from], controller_start_.grasp);
      std::vector<control::Sample> braking;
      brakeToRest(system_, kinematics_, braked, braking);
      if (control::checkStartState(system_, worker_, braked).empty()) {
        if (from != end) motion_.executed.controllers.back().t_end = samples[from].t;  // stopped there
        samples.resize(from);
        samples.insert(samples.end(), braking.begin(), braking.end());
        state_ = braked;
        return true;
      }
      if (from == first) return false;
    }
  }

  // Plans in the true world as it is now, with the controllers as planned, from the state at rest.
  bool replan() {
    Scenario planning_world = system_.scenario();
    planning_world.controller = context_.planned_controller;
    const control::System planning_system(planning_world);
    planning::PlannerOptions options = run::searchOptions(planning_world);
    options.start = state_;
    options.threads = 1;
    options.search.seed = seed_ + static_cast<std::uint64_t>(motion_.replans);
    options.search.time_limit = options_.replan_time_limit;
    options.check_solution = run::solutionCheck(planning_world, planning_system.graph(), state_);
    planning::Termination termination(options.search.time_limit);
    const auto started = std::chrono::steady_clock::now();
    const planning::PlanOutcome replanned = planning::DcgPlanner(planning_system, options).solve(termination);
    motion_.replanning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    ++motion_.replans;
    if (replanned.status != planning::PlannerStatus::kSolved || !replanned.path) return false;
    std::vector<control::Controller> controllers;
    for (const planning::PlannedController& c : replanned.path->controllers) controllers.push_back(c.controller);
    controllers_ = executable(std::move(controllers), context_.planned_controller.horizon);
    next_ = 0;
    return true;
  }

  const PlanContext& context_;
  const Options& options_;
  const control::System& system_;
  control::Worker& worker_;
  Kinematics kinematics_;
  std::uint64_t seed_;
  control::State state_;
  std::vector<control::Controller> controllers_;
  std::size_t next_ = 0;                     // the next controller to run
  control::State controller_start_;          // where the last controller run began
  std::size_t controller_first_sample_ = 0;  // its first sample
  Motion motion_;
};

}  // namespace

std::vector<control::Controller> executable(std::vector<control::Controller> planned, double planned_horizon) {
  for (control::Controller& c : planned)
    if (c.isRandom() && c.duration <= 0.0) c.duration = planned_horizon;
  return planned;
}

Motion runClosedLoop(const PlanContext& context, const TrialWorld& world, std::uint64_t seed) {
  return ClosedLoop(context, world, seed).run();
}

}  // namespace dcgplan::execute::detail
