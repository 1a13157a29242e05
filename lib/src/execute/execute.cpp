// Trials of a plan in true worlds: closed loop (the plan's controllers from the true state, with
// replanning when one fails), open loop (the planned joint accelerations replayed), each judged
// by the verifier on its own result file.
#include "dcgplan/execute/execute.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/io/plan_record.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/solution_check.hpp"
#include "dcgplan/verify/verify.hpp"

namespace dcgplan::execute {

namespace {

constexpr int kMaxDraws = 1000;  // per trial: draws of an invalid start state before giving up
constexpr double kExecutionHorizonFactor = 2.0;
constexpr double kProtectiveStopStep = 0.1;  // s between the samples a protective stop tries  // a transition runs at most this many planning horizons
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void refuse(const std::string& key, const std::string& message) { throw InputError(Diagnostic{"", 0, 0, key, message}); }

// The stream of trial `index`: the same whichever thread runs it (splitmix64 of seed and index).
std::uint64_t trialSeed(std::uint64_t seed, int index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The cause a verifier finding is reported as: the kind of violation, with the cube riding off
// its surface and the goal missed named as the executions' causes.
std::string causeOf(verify::ViolationKind kind) {
  if (kind == verify::ViolationKind::kPlacementExtent) return "object_lost";
  if (kind == verify::ViolationKind::kGoal) return "missed_goal";
  return verify::kindName(kind);
}

// The earliest violation of a report.
const verify::Violation* earliest(const verify::Report& report) {
  const verify::Violation* first = nullptr;
  for (const verify::Violation& v : report.violations)
    if (first == nullptr || (v.first_sample >= 0 && (first->first_sample < 0 || v.first_sample < first->first_sample))) first = &v;
  return first;
}


// Forward kinematics of every robot, for the motions executed outside the controllers (open-loop
// replay, braking): the tool poses and the held cube's pose and twist.
class Kinematics {
 public:
  explicit Kinematics(const control::System& system) : system_(system) {
    for (const control::RobotSystem& robot : system.robots()) data_.emplace_back(*robot.model);
  }

  void update(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
    for (std::size_t r = 0; r < data_.size(); ++r) {
      const control::RobotSystem& robot = system_.robots()[r];
      kinematics::forwardKinematics(*robot.model, data_[r], q.segment(robot.offset, robot.nq), qd.segment(robot.offset, robot.nq),
                                    robot.spec->base_pose);
    }
  }
  Pose tool(int robot) const {
    return data_[static_cast<std::size_t>(robot)].link_pose[static_cast<std::size_t>(system_.robot(robot).tool_link)];
  }
  // The cube held by `robot` at `grasp` (its pose in the tool frame): pose and twist.
  void held(int robot, const Pose& grasp, control::State& state) const {
    const control::RobotSystem& r = system_.robot(robot);
    state.object_pose = tool(robot) * grasp;
    state.object_twist = kinematics::pointVelocity(*r.model, data_[static_cast<std::size_t>(robot)], r.tool_link,
                                                   state.object_pose.translation(), kinematics::PointFrame::kWorld);
  }

 private:
  const control::System& system_;
  std::vector<kinematics::KinematicData> data_;
};

// Advances a resting cube with its surface by one period (its twist is the surface's velocity).
void rideSurface(const control::System& system, double dt, control::State& state) {
  const SurfaceSpec& surface = system.scenario().surfaces[static_cast<std::size_t>(system.surfaceOfMode(state.mode))];
  state.object_pose.translation() += surface.velocity * dt;
  state.object_twist << surface.velocity, Eigen::Vector3d::Zero();
}

// One period of a motion outside the controllers (braking, holding still): the input `u`
// applied and integrated exactly, the held cube with its gripper, a resting cube with its surface.
void stepOutsideControllers(const control::System& system, Kinematics& kinematics, const Eigen::VectorXd& u, control::State& state,
                            std::vector<control::Sample>& samples) {
  const double dt = system.scenario().controller.dt;
  samples.push_back(control::sampleOf(state, u));
  state.q += state.qd * dt + 0.5 * u * dt * dt;
  state.qd += u * dt;
  for (int j = 0; j < u.size(); ++j)
    if (std::abs(state.qd[j]) < 1e-12) state.qd[j] = 0.0;
  state.t += dt;
  if (const int holder = system.robotOfMode(state.mode); holder >= 0) {
    kinematics.update(state.q, state.qd);
    kinematics.held(holder, state.grasp, state);
  } else {
    rideSurface(system, dt, state);
  }
}

// Brakes every joint at its acceleration limit until all are at rest.
void brakeToRest(const control::System& system, Kinematics& kinematics, control::State& state, std::vector<control::Sample>& samples) {
  const double dt = system.scenario().controller.dt;
  const Eigen::VectorXd& a = system.accelerationLimit();
  Eigen::VectorXd u(system.numJoints());
  while (state.qd.cwiseAbs().maxCoeff() > 0.0) {
    for (int j = 0; j < u.size(); ++j) u[j] = std::clamp(-state.qd[j] / dt, -a[j], a[j]);
    stepOutsideControllers(system, kinematics, u, state, samples);
  }
}

// Holds the arms still for `seconds` while a resting cube rides its surface (the world moves on
// while the planner plans again).
void holdStill(const control::System& system, Kinematics& kinematics, double seconds, control::State& state,
               std::vector<control::Sample>& samples) {
  const int steps = static_cast<int>(std::ceil(seconds / system.scenario().controller.dt - 1e-9));
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(system.numJoints());
  for (int i = 0; i < steps; ++i) stepOutsideControllers(system, kinematics, rest, state, samples);
}


double angleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a * b.transpose()).angle(); }

}  // namespace

const char* modeName(Mode mode) { return mode == Mode::kOpenLoop ? "open-loop" : "closed-loop"; }

struct Execution::Impl {
  Scenario scenario;  // the plan's world, as planned
  std::unique_ptr<control::System> system;
  ControllerParameters planned_controller;  // as the plan was simulated (scenario.controller: as executed)
  std::vector<control::Controller> controllers;

  // The controllers of a plan as executed: a random motion stops where it stopped in the plan, at
  // the latest at the planner's horizon.
  std::vector<control::Controller> executable(std::vector<control::Controller> planned) const {
    for (control::Controller& c : planned)
      if (c.kind == control::Controller::Kind::kRandom && c.duration <= 0.0) c.duration = planned_controller.horizon;
    return planned;
  }

  // One trial's world: the scenario with the draw applied, its system (the plan's own when the
  // surfaces move as planned: the system depends on the world only through them) and a worker.
  struct World {
    std::unique_ptr<Scenario> scenario;  // on the heap: the system refers to it, the World moves
    std::unique_ptr<control::System> own_system;
    const control::System* system = nullptr;
    std::unique_ptr<control::Worker> worker;
    control::State start;
  };

  // A valid true world for the draw, or nothing when its start state is invalid.
  std::optional<World> worldFor(const Draw& draw) const {
    World w;
    w.scenario = std::make_unique<Scenario>(trueWorld(scenario, draw));
    const Scenario& truth = *w.scenario;
    const SurfaceSpec* support = truth.findSurface(truth.object.start_support);
    if (support && !support->isOver(truth.object.start_pose.translation())) return std::nullopt;  // off its support
    if (draw.belt_factor != 1.0) {
      w.own_system = std::make_unique<control::System>(truth);
      w.system = w.own_system.get();
    } else {
      w.system = system.get();
    }
    w.worker = std::make_unique<control::Worker>(*w.system);
    w.start = control::startState(*w.system);
    w.start.q = Eigen::VectorXd(w.system->numJoints());
    for (std::size_t r = 0; r < truth.robots.size(); ++r)
      w.start.q.segment(w.system->robot(static_cast<int>(r)).offset, truth.robots[r].start.size()) = truth.robots[r].start;
    w.start.object_pose = truth.object.start_pose;
    if (!control::checkStartState(*w.system, *w.worker, w.start).empty()) return std::nullopt;
    return w;
  }
};

Execution::Execution(ResultFile plan, Options options) : plan_(std::move(plan)), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.trials < 1) refuse("trials", "must be at least 1, got " + std::to_string(options_.trials));
  if (!(options_.replan_time_limit > 0.0)) refuse("replan-time-limit", "must be positive");
  if (options_.max_replans < 0) refuse("max-replans", "must not be negative");
  if (options_.replan && options_.mode == Mode::kOpenLoop) refuse("replan", "replanning needs the closed loop (--mode closed-loop)");
  if (plan_.plan.kind.empty() || plan_.trajectory.size() == 0)
    refuse("plan", "the result file has no plan to execute (status '" + plan_.result.status + "')");
  if (plan_.info.scenario_file.empty())
    refuse("plan", "the result file does not say where its scenario was (written by an older dcgplan): plan it again");
  impl_->scenario = parseScenario(plan_.scenario_yaml, plan_.info.scenario_file);
  for (const auto& [key, value] : plan_.plan.controller) setControllerParameter(impl_->scenario.controller, key, value);
  impl_->planned_controller = impl_->scenario.controller;
  // The fail-fast rules are the planner's predictions of transitions that would not work; an
  // executing robot runs its controllers until they end by themselves (docs/execution.md). And a
  // transition may take longer than the planner's horizon let it (a slower belt brings the cube
  // later).
  impl_->scenario.controller.fail_fast = false;
  impl_->scenario.controller.horizon = kExecutionHorizonFactor * impl_->planned_controller.horizon;
  impl_->system = std::make_unique<control::System>(impl_->scenario);
  if (impl_->system->jointNames() != plan_.trajectory.joint_names)
    refuse("plan", "the plan's joints do not match its scenario's robots (was the scenario's URDF changed?)");
  impl_->controllers = impl_->executable(planControllers(plan_.plan));
}

Execution::~Execution() = default;

const Scenario& Execution::scenario() const { return impl_->scenario; }

Trial Execution::runTrial(int index) const {
  const Impl& impl = *impl_;
  const control::System& planned = *impl.system;
  const int J = planned.numJoints();
  Trial trial;
  trial.index = index;
  std::mt19937_64 rng(trialSeed(options_.seed, index));

  std::optional<Impl::World> world;
  int redraws = 0;
  for (; redraws < kMaxDraws; ++redraws) {
    trial.draw = drawPerturbation(options_.perturbation, J, rng);
    if ((world = impl.worldFor(trial.draw))) break;
  }
  trial.draw.redraws = redraws;
  if (!world) {
    trial.cause = "no_valid_draw";
    trial.detail = "no draw of " + std::to_string(kMaxDraws) + " gave a valid start state";
    return trial;
  }
  trial.draw.start_offset = world->start.q - planned.startConfiguration();  // after clamping into the limits
  const control::System& system = *world->system;
  control::Worker& worker = *world->worker;
  worker.setObjectSensingNoise(options_.perturbation.sensing, trial.draw.sensing_seed, options_.sensing_filter_gain);
  Kinematics kinematics(system);
  const ControllerParameters& params = system.scenario().controller;

  planning::PlannedPath executed;  // the controllers run and the samples recorded
  control::State state = world->start;
  bool failed = false;
  const auto fail = [&](std::string cause, std::string detail) {
    if (failed) return;
    failed = true;
    trial.cause = std::move(cause);
    trial.detail = std::move(detail);
  };

  if (options_.mode == Mode::kClosedLoop) {
    std::vector<control::Controller> controllers = impl.controllers;
    std::size_t k = 0;
    control::State controller_start = state;   // where the controller running now began
    std::size_t controller_first_sample = 0;  // its first sample in executed.samples
    while (!failed) {
      std::string cause, detail;
      if (k < controllers.size()) {
        const control::Controller& controller = controllers[k];
        controller_start = state;
        controller_first_sample = executed.samples.size();
        control::SimulationResult r = control::simulateController(system, worker, state, controller, true);
        executed.controllers.push_back({controller, state.mode, r.final_state.mode, state.t, r.final_state.t});
        executed.samples.insert(executed.samples.end(), std::make_move_iterator(r.samples.begin()), std::make_move_iterator(r.samples.end()));
        const bool random = controller.kind == control::Controller::Kind::kRandom;
        const bool went_on = control::producesState(r.outcome) || (random && r.outcome == control::Outcome::kTimeout);
        state = r.final_state;
        if (went_on) {
          ++k;
          continue;
        }
        cause = control::outcomeName(r.outcome);
        detail = std::string(random ? "a random motion" : "the transition to " + system.graph().mode(controller.target_mode).name) +
                 " ended as " + cause + " at t = " + std::to_string(state.t) + " s";
      } else {
        const bool in_goal = std::find(system.goalModes().begin(), system.goalModes().end(), state.mode) != system.goalModes().end() &&
                             system.inGoalRegion(state.object_pose.translation());
        if (in_goal) break;
        cause = "missed_goal";
        detail = "the plan ended with the cube outside the goal region";
      }
      if (!options_.replan || trial.replans >= options_.max_replans) {
        fail(cause, detail + (options_.replan ? " (after " + std::to_string(trial.replans) + " replans)" : ""));
        break;
      }
      // Plan again from where the arms come to rest and the world has moved on meanwhile. When
      // braking from where the controller failed leaves bodies too close (it collided), the stop
      // comes earlier: a protective stop at the latest of the controller's samples (0.1 s apart)
      // from which braking leaves every pair clear, the rest of its motion not executed.
      {
        const std::size_t end = executed.samples.size();
        const std::size_t back = std::max<std::size_t>(1, static_cast<std::size_t>(std::lround(kProtectiveStopStep / params.dt)));
        bool stopped = false;
        for (std::size_t from = end;; from = from >= controller_first_sample + back ? from - back : controller_first_sample) {
          control::State braked = from == end ? state : control::stateOf(executed.samples[from], controller_start.grasp);
          std::vector<control::Sample> braking;
          brakeToRest(system, kinematics, braked, braking);
          if (control::checkStartState(system, worker, braked).empty()) {
            if (from != end) executed.controllers.back().t_end = executed.samples[from].t;  // stopped there
            executed.samples.resize(from);
            executed.samples.insert(executed.samples.end(), braking.begin(), braking.end());
            state = braked;
            stopped = true;
            break;
          }
          if (from == controller_first_sample || k >= controllers.size()) break;
        }
        if (!stopped) {
          fail(cause, detail + "; no protective stop leaves every body pair clear");
          break;
        }
      }
      holdStill(system, kinematics, options_.replan_time_limit, state, executed.samples);
      if (system.robotOfMode(state.mode) < 0 &&
          !system.scenario().surfaces[static_cast<std::size_t>(system.surfaceOfMode(state.mode))].isOver(state.object_pose.translation())) {
        fail("object_lost", "the cube rode off " + system.graph().mode(state.mode).name + " while the planner planned again");
        break;
      }
      // The planner plans in the true world as it is now, with the controllers as planned.
      Scenario planning_world = system.scenario();
      planning_world.controller = impl.planned_controller;
      const control::System planning_system(planning_world);
      planning::PlannerOptions options = run::searchOptions(planning_world);
      options.start = state;
      options.threads = 1;
      options.seed = trialSeed(options_.seed, index) + static_cast<std::uint64_t>(trial.replans);
      options.time_limit = options_.replan_time_limit;
      options.check_solution = verify::solutionCheck(planning_world, planning_system.graph(), state);
      planning::Termination termination(options.time_limit);
      const auto started = std::chrono::steady_clock::now();
      const planning::PlanOutcome replanned = planning::DcgPlanner(planning_system, options).solve(termination);
      trial.replanning_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      ++trial.replans;
      if (replanned.status != planning::PlannerStatus::kSolved || !replanned.path) {
        fail("replan_failed", detail + "; planning again found no plan within " + std::to_string(options_.replan_time_limit) + " s");
        break;
      }
      controllers.clear();
      for (const planning::PlannedController& c : replanned.path->controllers) controllers.push_back(c.controller);
      controllers = impl.executable(std::move(controllers));
      k = 0;
    }
  } else {
    // Open loop: the planned accelerations from the true start (the joints keep their start
    // offset); the cube changes support only where the true cube is where the plan had it.
    const TrajectoryData& plan = plan_.trajectory;
    const Eigen::VectorXd offset = trial.draw.start_offset;
    int holder = system.robotOfMode(state.mode);
    for (std::size_t i = 0; i < plan.size() && !failed; ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      const int mode = plan.mode[i];
      if (i > 0) {
        const double dt = plan.t[row] - plan.t[row - 1];
        state.q = plan.q.row(row).transpose() + offset;
        state.qd = plan.qd.row(row).transpose();
        state.t = plan.t[row];
        kinematics.update(state.q, state.qd);
        if (holder >= 0) kinematics.held(holder, state.grasp, state);
        else rideSurface(system, dt, state);
      } else {
        kinematics.update(state.q, state.qd);
      }
      if (mode != state.mode) {
        const Pose planned_object = fromPoseVector(plan.object_pose.row(row).transpose());
        const int taker = system.robotOfMode(mode);
        if (taker >= 0) {  // a grasp or hand-over: the tool must be where the plan's tool held the cube
          Kinematics nominal(system);
          nominal.update(plan.q.row(row).transpose(), plan.qd.row(row).transpose());
          const Pose planned_grasp = nominal.tool(taker).inverse() * planned_object;
          const Pose true_grasp = kinematics.tool(taker).inverse() * state.object_pose;
          const double dp = (true_grasp.translation() - planned_grasp.translation()).norm();
          const double da = angleBetween(true_grasp.linear(), planned_grasp.linear());
          if (dp > params.switch_position_tolerance || da > params.switch_angle_tolerance) {
            fail("missed_grasp", system.graph().mode(mode).name + " at t = " + std::to_string(state.t) + " s: the gripper is " +
                                     std::to_string(dp * 1000) + " mm / " + std::to_string(da * 180 / 3.14159265358979) +
                                     " deg from where it grasps the cube");
            break;
          }
          state.grasp = true_grasp;
          state.mode = mode;
          holder = taker;
          kinematics.held(holder, state.grasp, state);
        } else {  // a placement: released where it is, it must rest on the surface as planned
          const verify::Options tolerances;
          const SurfaceSpec& surface = system.scenario().surfaces[static_cast<std::size_t>(system.surfaceOfMode(mode))];
          const Eigen::Vector3d normal = surface.pose.linear().col(2);
          const double dh = normal.dot(state.object_pose.translation() - planned_object.translation());
          // The face down in the plan, seen in the true cube: its tilt from resting.
          const Eigen::Vector3d down = planned_object.linear().transpose() * -normal;
          const double tilt = std::acos(std::clamp((state.object_pose.linear() * down).dot(-normal), -1.0, 1.0));
          if (std::abs(dh) > tolerances.release_settle_position_tolerance || tilt > tolerances.release_settle_angle_tolerance) {
            fail("dropped", "released onto " + surface.name + " at t = " + std::to_string(state.t) + " s " + std::to_string(dh * 1000) +
                                " mm above its resting height, tilted " + std::to_string(tilt * 180 / 3.14159265358979) + " deg");
            break;
          }
          // It settles: onto the surface, flat, where it was released.
          state.object_pose.translation() -= dh * normal;
          state.object_pose.linear() =
              Eigen::Quaterniond::FromTwoVectors(state.object_pose.linear() * down, -normal).toRotationMatrix() * state.object_pose.linear();
          state.mode = mode;
          holder = -1;
          state.object_twist << surface.velocity, Eigen::Vector3d::Zero();
        }
      }
      executed.samples.push_back(control::sampleOf(state, plan.u.row(row).transpose()));
    }
    executed.controllers.clear();
    for (std::size_t k = 0; k < impl.controllers.size(); ++k)
      executed.controllers.push_back({impl.controllers[k], plan_.plan.from_mode[k], plan_.plan.to_mode[k], plan_.plan.t_start[k],
                                      plan_.plan.t_end[k]});
  }
  if (options_.mode == Mode::kClosedLoop) executed.samples.push_back(control::sampleOf(state, Eigen::VectorXd::Zero(J)));

  // The trial's own result file, in the true world; the verifier judges it.
  planning::PlanOutcome outcome;
  outcome.status = planning::PlannerStatus::kSolved;
  outcome.statistics.execution_time_s = executed.samples.empty() ? 0.0 : executed.samples.back().t;
  outcome.path = std::move(executed);
  ResultFile file = makeResultSkeleton(*world->scenario, system.graph());
  file.info.seed = options_.seed;
  file.info.threads = 1;
  file.info.planner = plan_.info.planner;
  file.info.command_line = options_.command_line;
  recordOutcome(outcome, system.jointNames(), file);
  file.plan.controller = plan_.plan.controller;
  if (options_.inject_fault) options_.inject_fault(file);
  trial.execution_time_s = file.trajectory.size() ? file.trajectory.t[static_cast<Eigen::Index>(file.trajectory.size()) - 1] : 0.0;
  if (!failed) {
    const verify::Report report = verify::verifyResult(file);
    if (!report.ok()) {
      const verify::Violation* first = earliest(report);
      fail(first ? causeOf(first->kind) : "verify_failed", first ? first->message : "the verifier refused the trajectory");
    }
  }
  trial.succeeded = !failed;
  file.result.status = trial.succeeded ? "solved" : "failed";
  file.result.execution_time_s = trial.succeeded ? trial.execution_time_s : kNaN;
  ExecutionData& e = file.execution.emplace();
  e.plan_file = options_.plan_file;
  e.mode = modeName(options_.mode);
  e.replan = options_.replan;
  e.trial = index;
  e.seed = options_.seed;
  e.outcome = trial.succeeded ? "succeeded" : trial.cause;
  e.detail = trial.detail;
  e.replans = trial.replans;
  e.replanning_time_s = trial.replanning_time_s;
  e.perturbation = perturbationText(options_.perturbation);
  e.cube_offset = trial.draw.cube_offset;
  e.cube_yaw = trial.draw.cube_yaw;
  e.belt_factor = trial.draw.belt_factor;
  e.start_offset = trial.draw.start_offset;
  e.redraws = trial.draw.redraws;
  if (options_.keep_results) trial.result = std::move(file);
  return trial;
}

Report Execution::run(const std::function<void(const Trial&)>& on_trial) const {
  const auto started = std::chrono::steady_clock::now();
  Report report;
  report.trials.resize(static_cast<std::size_t>(options_.trials));
  const int threads = std::clamp(options_.threads > 0 ? options_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())),
                                 1, options_.trials);
  std::atomic<int> next{0};
  std::mutex report_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (int i = next++; i < options_.trials; i = next++) {
      try {
        Trial trial = runTrial(i);
        std::lock_guard lock(report_mutex);
        if (on_trial) on_trial(trial);
        report.trials[static_cast<std::size_t>(i)] = std::move(trial);
      } catch (...) {
        std::lock_guard lock(report_mutex);
        if (!error) error = std::current_exception();
        next = options_.trials;
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);
  report.summary = summarize(report.trials);
  report.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

Summary summarize(const std::vector<Trial>& trials) {
  Summary s;
  std::vector<double> times;
  for (const Trial& t : trials) {
    ++s.trials;
    s.redraws += t.draw.redraws;
    s.replans += t.replans;
    s.trials_replanned += t.replans > 0 ? 1 : 0;
    if (t.succeeded) {
      ++s.succeeded;
      times.push_back(t.execution_time_s);
    } else {
      ++s.failures[t.cause];
    }
  }
  s.success_rate = s.trials ? static_cast<double>(s.succeeded) / s.trials : 0.0;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  s.execution_time_median_s = n == 0 ? kNaN : (n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]));
  s.execution_time_max_s = n == 0 ? kNaN : times.back();
  return s;
}

std::string summaryJson(const Summary& s, const Options& options) {
  const auto number = [](double v) { return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr); };
  nlohmann::ordered_json out;
  out["trials"] = s.trials;
  out["succeeded"] = s.succeeded;
  out["success_rate"] = s.success_rate;
  out["redraws"] = s.redraws;
  out["replans"] = s.replans;
  out["trials_replanned"] = s.trials_replanned;
  out["failures"] = nlohmann::ordered_json::object();
  for (const auto& [cause, count] : s.failures) out["failures"][cause] = count;
  out["execution_time_s"] = {{"median", number(s.execution_time_median_s)}, {"max", number(s.execution_time_max_s)}};
  out["seconds"] = s.seconds;
  out["mode"] = modeName(options.mode);
  out["perturb"] = perturbationText(options.perturbation);
  out["seed"] = options.seed;
  out["replan"] = options.replan;
  return out.dump();
}

}  // namespace dcgplan::execute
