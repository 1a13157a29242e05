#include <fmt/core.h>
#include <algorithm>
#include <optional>
#include <random>

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/core/index.hpp"
#include "tuning.hpp"
#include "worker_impl.hpp"

namespace dcgplan::control {

using namespace tuning;

Worker::Worker(const System& system) : impl_(std::make_unique<Impl>(system)) {}
Worker::~Worker() = default;

void Worker::setObjectSensingNoise(double sigma, std::uint64_t seed, double filter_gain) {
  impl_->sensing = SensingNoise(sigma, seed, filter_gain);
}

State startState(const System& system) {
  State state;
  state.mode = system.startMode();
  state.q = system.startConfiguration();
  state.qd = Eigen::VectorXd::Zero(system.numJoints());
  state.t = 0.0;
  state.object_pose = system.scenario().object.start_pose;
  return state;
}

namespace {

constexpr double kReachTolerance = 0.005;  // m
constexpr int kReachAttempts = 10;         // starting configurations per robot
constexpr double kReachTimeStep = 0.5;     // s, along a moving surface

struct StartProblem {
  std::string message;
  std::string pointer;  // the scenario value responsible (JSON pointer)
};

// The first joint outside its limits, -1 if none.
int jointOutsideLimits(const System& system, const Eigen::VectorXd& q) {
  for (int i = 0; i < system.numJoints(); ++i)
    if (q[i] < system.positionLower()[i] || q[i] > system.positionUpper()[i]) return i;
  return -1;
}

// How far apart the barriers keep a pair. A start state is allowed the smaller gripper margin
// everywhere (a robot's base on the table, a gripper resting near the cube).
double pairMargin(const System& system, const Worker::Impl& w, const geometry::PairDistance& pair,
                  bool start_tolerance) {
  const double margin = w.requiredMargin(pair.a, pair.b, -1);
  return start_tolerance ? std::min(margin, system.scenario().controller.gripper_object_margin) : margin;
}

// The first pair (index into w.pairs, after w.evaluate) closer than its margin, -1 if none.
int pairTooClose(const System& system, const Worker::Impl& w, bool start_tolerance) {
  for (std::size_t i = 0; i < w.pair_count; ++i)
    if (w.pairs[i].result.distance < pairMargin(system, w, w.pairs[i], start_tolerance)) return static_cast<int>(i);
  return -1;
}

std::optional<StartProblem> findStartProblem(const System& system, Worker& worker, const State& state) {
  Worker::Impl& w = worker.impl();
  if (const int i = jointOutsideLimits(system, state.q); i >= 0) {
    const std::string out = fmt::format("{} = {:g} is outside its limits [{:g}, {:g}]", at(system.jointNames(), i),
                                        state.q[i], system.positionLower()[i], system.positionUpper()[i]);
    int robot = 0;
    while (robot + 1 < static_cast<int>(system.robots().size()) && system.robot(robot + 1).offset <= i) ++robot;
    return StartProblem{
        out, "/robots/" + std::to_string(robot) + "/start/" + std::to_string(i - system.robot(robot).offset)};
  }
  State evaluated = state;
  w.evaluate(evaluated);
  const int too_close = pairTooClose(system, w, true);
  if (too_close < 0) return std::nullopt;
  const auto& pair = at(w.pairs, too_close);
  std::string out =
      system.sceneDescription()->body(pair.a).name + " and " + system.sceneDescription()->body(pair.b).name;
  if (pair.result.distance < 0)
    out += fmt::format(" are in collision (penetration {:g} m)", -pair.result.distance);
  else
    out += fmt::format(" are {:g} m apart (at least {:g} m needed)", pair.result.distance,
                       pairMargin(system, w, pair, true));
  // Said at the value that places the moving body: the cube's start pose, else the start of the
  // (first) robot involved.
  std::string pointer = system.scenario().object.pointer + "/start_pose";
  if (pair.a != system.objectBody() && pair.b != system.objectBody()) {
    const int robot = system.robotOfBody(pair.a) >= 0 ? system.robotOfBody(pair.a) : system.robotOfBody(pair.b);
    pointer = "/robots/" + std::to_string(std::max(robot, 0)) + "/start";
  }
  return StartProblem{out, pointer};
}

}  // namespace

std::string checkStartState(const System& system, Worker& worker, const State& state) {
  const std::optional<StartProblem> problem = findStartProblem(system, worker, state);
  return problem ? problem->message : std::string();
}

namespace {

// Whether some robot's tool gets to `point` (position only: any orientation), by inverse
// kinematics from the start and from a few more configurations spread over the limits.
bool robotReaches(const System& system, const RobotSystem& robot, kinematics::KinematicData& data,
                  const IkTarget& target, const IkOptions& options) {
  const Eigen::VectorXd lower = system.positionLower().segment(robot.offset, robot.nq);
  const Eigen::VectorXd upper = system.positionUpper().segment(robot.offset, robot.nq);
  std::mt19937_64 rng(1);
  for (int attempt = 0; attempt < kReachAttempts; ++attempt) {
    Eigen::VectorXd q = system.startConfiguration().segment(robot.offset, robot.nq);
    if (attempt == 1) q = (lower + upper) / 2;
    for (int i = 0; i < robot.nq && attempt > 1; ++i)
      q[i] = std::uniform_real_distribution<double>(lower[i], upper[i])(rng);
    if (solveIk(robot, data, target, q, options)) return true;
  }
  return false;
}

bool someRobotReaches(const System& system, const Eigen::Vector3d& point) {
  IkTarget target;
  target.position = point;
  IkOptions options;
  options.position_tolerance = kReachTolerance;
  for (const RobotSystem& robot : system.robots()) {
    kinematics::KinematicData data(*robot.model);
    if (robotReaches(system, robot, data, target, options)) return true;
  }
  return false;
}

// Whether some robot can take the cube resting on `surface` with `resting_face` down at `object`:
// a grasp the planner could choose (the palm on a face the surface leaves free, the fingers along a
// free axis the box fits across, the hand not into the surface) whose tool pose, position and
// orientation, and pre-grasp pose (out along the face by the approach clearance) inverse
// kinematics reaches. Otherwise the diagnostic's text, naming each robot and the grasps it could
// not reach.
std::optional<std::string> graspUnreachable(const System& system, const Pose& object, int resting_face,
                                            const SurfaceSpec& surface) {
  const AxisSet busy = AxisSet::of(system.object().axisOfFace(resting_face));
  IkOptions options = kReachCheck;
  options.position_tolerance = kReachTolerance;
  std::string why;
  for (const RobotSystem& robot : system.robots()) {
    kinematics::KinematicData data(*robot.model);
    std::vector<std::string> tried;
    for (int face = 0; face < 6; ++face) {
      if (face == resting_face) continue;
      bool face_tried = false;
      for (const GraspChoice& choice : graspChoices(face, busy, robot.grasps)) {
        if (!choice.fit.fits || handReachesIntoSurface(robot.hand, system.object(), toolInObject(choice).inverse(),
                                                       resting_face, surface, object.translation()))
          continue;
        face_tried = true;
        const Pose tool = object * toolInObject(choice);
        IkTarget target;
        target.full_orientation = true;
        target.rotation = tool.linear();
        target.position = tool.translation();
        if (!robotReaches(system, robot, data, target, options)) continue;
        target.position =
            tool.translation() - choice.fit.pre_grasp * tool.linear().col(2);  // backed off along the approach
        if (robotReaches(system, robot, data, target, options)) return std::nullopt;
      }
      if (face_tried) tried.emplace_back(system.object().faceName(face));
    }
    std::string faces;
    for (const std::string& f : tried) faces += (faces.empty() ? "" : ", ") + f;
    why += (why.empty() ? "" : "; ") + robot.spec->name +
           (tried.empty() ? ": no grasp fits with its hand clear of " + surface.name
                          : ": no grasp pose with the palm on " + faces +
                                " (inverse kinematics of position and orientation, and of the pre-grasp pose, fails)");
  }
  return why;
}

// Whether some robot can take the cube resting in the goal region at `point` (on a goal mode's
// surface, with a face the goal allows down, at a few yaws in the goal's range): a grasp as
// graspUnreachable's. Otherwise the text for the goal mode with the face down the cube starts on
// (or the first), at its first yaw.
std::optional<std::string> goalGraspUnreachable(const System& system, const Eigen::Vector2d& point) {
  const GoalSpec& goal = system.scenario().goal;
  std::vector<double> yaws = {0.0, M_PI / 4, M_PI / 2, 3 * M_PI / 4};  // a box's grasps repeat after half a turn
  if (goal.yaw_range) yaws = {goal.yaw_range->x(), goal.yaw_range->mean(), goal.yaw_range->y()};
  std::vector<int> modes = system.goalModes();
  const int start_face = system.graph().mode(system.startMode()).face;
  std::stable_partition(modes.begin(), modes.end(), [&](int m) { return system.graph().mode(m).face == start_face; });
  std::optional<std::string> first;
  for (int m : modes) {
    const SurfaceSpec& surface = system.surface(system.surfaceOfMode(m));
    const int face = system.graph().mode(m).face;
    const double height = system.object().restingHeight(face);
    for (double yaw : yaws) {
      Pose object = Pose::Identity();
      object.linear() = system.object().restingRotation(face, yaw, surface.pose.linear());
      object.translation() =
          Eigen::Vector3d(point.x(), point.y(), surface.pose.translation().z()) + height * surface.pose.linear().col(2);
      if (!surface.isOver(object.translation(), system.scenario().object.placementRoom())) break;
      std::optional<std::string> why = graspUnreachable(system, object, face, surface);
      if (!why) return std::nullopt;
      if (!first)
        first = "with " + std::string(system.object().faceName(face)) + " down on " + surface.name + ": " + *why;
    }
  }
  return first;
}

std::string formatPoint(const Eigen::Vector3d& p) {
  return fmt::format("({:.3g}, {:.3g}, {:.3g})", p.x(), p.y(), p.z());
}

}  // namespace

std::vector<Diagnostic> reachDiagnostics(const System& system) {
  const Scenario& scenario = system.scenario();
  std::vector<Diagnostic> problems;
  // The goal: the cube's centre resting over the middle of the region, on its lowest face.
  const Eigen::Vector3d goal_centre = (scenario.goal.position_min + scenario.goal.position_max) / 2;
  double lowest = INFINITY;
  for (int m : system.goalModes()) {
    const SurfaceSpec& surface = at(scenario.surfaces, system.surfaceOfMode(m));
    lowest = std::min(lowest, surface.pose.translation().z() + system.object().smallestRestingHeight());
  }
  const Eigen::Vector3d goal(goal_centre.x(), goal_centre.y(),
                             std::clamp(lowest, scenario.goal.position_min.z(), scenario.goal.position_max.z()));
  if (!someRobotReaches(system, goal))
    problems.push_back(scenario.diagnosticAt(
        scenario.goal.pointer, "no robot's tool reaches the goal region: inverse kinematics for " + formatPoint(goal) +
                                   " fails for every robot"));
  // ... and with the pose of some grasp of the cube resting there.
  else if (const std::optional<std::string> why = goalGraspUnreachable(system, goal.head<2>()))
    problems.push_back(
        scenario.diagnosticAt(scenario.goal.pointer, "no robot can put the cube down in the goal region at " +
                                                         formatPoint(goal) + " holding it by any grasp, " + *why));
  // The start: where the cube is, or, on a moving surface, anywhere on its way until it leaves.
  const SurfaceSpec* start_surface = scenario.findSurface(scenario.object.start_support);
  const Eigen::Vector3d velocity = start_surface ? start_surface->velocity : Eigen::Vector3d::Zero();
  bool reachable = false;
  Eigen::Vector3d p = scenario.object.start_pose.translation();
  for (double t = 0.0; !reachable && t <= scenario.planner.time_limit; t += kReachTimeStep) {
    p = scenario.object.start_pose.translation() + velocity * t;
    if (start_surface && !start_surface->isOver(p)) break;
    reachable = someRobotReaches(system, p);
    if (velocity.squaredNorm() == 0.0) break;
  }
  if (!reachable)
    problems.push_back(scenario.diagnosticAt(
        scenario.object.pointer + "/start_pose",
        velocity.squaredNorm() > 0
            ? "no robot's tool reaches the cube anywhere on its way along " + scenario.object.start_support
            : "no robot's tool reaches the cube at " + formatPoint(p)));
  // Reaching the position is not enough: some grasp's full pose must be reached (a cube close to
  // a robot's base is reached by the tool's origin, but not with the palm on any face). On a
  // moving surface the position check along the way stands alone.
  else if (velocity.squaredNorm() == 0)
    if (const std::optional<std::string> why = graspUnreachable(
            system, scenario.object.start_pose, system.graph().mode(system.startMode()).face, *start_surface))
      problems.push_back(
          scenario.diagnosticAt(scenario.object.pointer + "/start_pose",
                                "no robot can take a grasp of the cube at " + formatPoint(p) + ": " + *why));
  return problems;
}

bool satisfiesMode(const System& system, Worker& worker, State& state) {
  if (jointOutsideLimits(system, state.q) >= 0) return false;
  Worker::Impl& w = worker.impl();
  w.evaluate(state);
  if (pairTooClose(system, w, false) >= 0) return false;
  if (system.robotOfMode(state.mode) < 0) return true;
  const Eigen::Vector3d cube = state.object_pose.translation();
  for (const SurfaceSpec& surface : system.scenario().surfaces)
    if (surface.isOver(cube) && surface.heightAbove(cube) < 0.0) return false;
  return true;
}

std::optional<Diagnostic> startStateDiagnostic(const System& system) {
  Worker worker(system);
  const std::optional<StartProblem> problem = findStartProblem(system, worker, startState(system));
  if (!problem) return std::nullopt;
  return system.scenario().diagnosticAt(problem->pointer, "invalid start state: " + problem->message);
}

}  // namespace dcgplan::control
