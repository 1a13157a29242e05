#include "target_sampler.hpp"

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/modes/mode_graph.hpp"

namespace dcgplan::planning {

namespace {

constexpr double kLimitMargin = 0.1;  // rad: uniform targets stay this far inside the limits
constexpr int kHandOverAttempts = 6;
constexpr double kHandOverStandOff = 0.12;  // m: the taker waits this far out along the face normal

double uniformIn(std::mt19937_64& rng, double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); }

}  // namespace

TargetSampler::TargetSampler(const control::System& system, TargetSampling mode) : system_(system), mode_(mode) {
  for (const control::RobotSystem& robot : system.robots()) data_.emplace_back(*robot.model);
}

Eigen::VectorXd TargetSampler::uniform(const control::State& state, std::mt19937_64& rng) {
  // Move a random non-empty subset of the robots; the others hold still.
  Eigen::VectorXd q = state.q;
  const int robots = static_cast<int>(system_.robots().size());
  const int subset = std::uniform_int_distribution<int>(1, (1 << robots) - 1)(rng);
  for (int r = 0; r < robots; ++r) {
    if (!((subset >> r) & 1)) continue;
    const control::RobotSystem& robot = system_.robot(r);
    for (int i = robot.offset; i < robot.offset + robot.nq; ++i)
      q[i] = uniformIn(rng, system_.positionLower()[i] + kLimitMargin, system_.positionUpper()[i] - kLimitMargin);
  }
  return q;
}

bool TargetSampler::solve(int robot, const control::IkTarget& target, Eigen::VectorXd& q) {
  const control::RobotSystem& r = system_.robot(robot);
  Eigen::VectorXd joints = q.segment(r.offset, r.nq);
  if (!control::solveIk(r, data_[static_cast<std::size_t>(robot)], target, joints)) return false;
  q.segment(r.offset, r.nq) = joints;
  return true;
}

// The held object to a point above the goal region (resting face chosen at random among those
// the gripper leaves free, random yaw) or to a random point between the robots.
bool TargetSampler::heldObjectTo(const control::State& state, int robot, bool to_goal, std::mt19937_64& rng,
                                 Eigen::VectorXd& q) {
  if (!to_goal) return handOverPose(state, robot, rng, q);
  const Scenario& scenario = system_.scenario();
  const Pose tool_in_object = state.grasp.inverse();
  control::IkTarget target;
  Eigen::Vector3d object_position;
  {
    const std::vector<int> faces = control::freeFaces(state.grasp);
    if (faces.empty()) return false;
    const int face = faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
    const Eigen::Vector3d lo = scenario.goal.position_min, hi = scenario.goal.position_max;
    const SurfaceSpec* surface = scenario.goal.support.empty() ? &scenario.surfaces.front() : scenario.findSurface(scenario.goal.support);
    const double half = scenario.object.size[face / 2] / 2.0;
    const Eigen::Vector3d centre = (lo + hi) / 2, span = (hi - lo) / 2;
    object_position = Eigen::Vector3d(centre.x() + uniformIn(rng, -0.6, 0.6) * span.x(),
                                      centre.y() + uniformIn(rng, -0.6, 0.6) * span.y(),
                                      surface->pose.translation().z() + half + uniformIn(rng, 0.01, 0.06));
    const Eigen::Matrix3d down = Eigen::Quaterniond::FromTwoVectors(faceNormal(face), -Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const Eigen::Matrix3d object_rotation =
        Eigen::AngleAxisd(uniformIn(rng, -M_PI, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
    target.full_orientation = true;
    target.rotation = object_rotation * tool_in_object.linear();
    target.position = object_position + object_rotation * tool_in_object.translation();
    return solve(robot, target, q);
  }
}

// The held object between the robots' bases, in front of them, high enough for a hand-over,
// where another robot can grasp a free face: the holder goes there and the other robot to a pose
// just outside its grasp, so the hand-over transition that follows is short.
bool TargetSampler::handOverPose(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q) {
  const Scenario& scenario = system_.scenario();
  const int robots = static_cast<int>(scenario.robots.size());
  if (robots < 2) return false;
  const Pose tool_in_object = state.grasp.inverse();
  int palm_face = 0, closing_axis = 0;
  control::graspFaces(state.grasp, palm_face, closing_axis);
  const unsigned busy = (1u << control::axisOfFace(palm_face)) | (1u << closing_axis);
  const int other = (robot + 1 + std::uniform_int_distribution<int>(0, robots - 2)(rng)) % robots;
  const control::RobotSystem& taker = system_.robot(other);
  const control::RobotSystem& holder = system_.robot(robot);

  Eigen::Vector3d middle = Eigen::Vector3d::Zero();
  for (const RobotSpec& r : scenario.robots) middle += r.base_pose.translation();
  middle /= static_cast<double>(robots);
  const Eigen::Vector3d start_object = scenario.object.start_pose.translation();
  const Pose tool = state.object_pose * tool_in_object;
  for (int attempt = 0; attempt < kHandOverAttempts; ++attempt) {
    control::IkTarget target;
    const Eigen::Vector3d object_position(middle.x() + uniformIn(rng, -0.3, 0.3), start_object.y() + uniformIn(rng, -0.5, 0.2),
                                          middle.z() + uniformIn(rng, 0.2, 0.6));
    target.approach = tool.linear().col(2);  // keep the gripper's approach direction, or point it
    if (uniformIn(rng, 0.0, 1.0) < 0.6) {    // at the other robot: the face opposite the palm faces it
      Eigen::Vector3d towards = taker.spec->base_pose.translation() - holder.spec->base_pose.translation();
      towards.z() = 0.0;
      if (towards.norm() > 1e-9) target.approach = towards.normalized();
    }
    target.position = object_position + (tool.translation() - state.object_pose.translation());
    Eigen::VectorXd candidate = q;
    if (!solve(robot, target, candidate)) continue;
    // Where the object would be, and a free face the taker can reach there.
    auto& holder_data = data_[static_cast<std::size_t>(robot)];
    kinematics::forwardKinematics(*holder.model, holder_data, candidate.segment(holder.offset, holder.nq), holder.spec->base_pose);
    const Pose object = holder_data.link_pose[static_cast<std::size_t>(holder.tool_link)] * state.grasp;
    auto& taker_data = data_[static_cast<std::size_t>(other)];
    kinematics::forwardKinematics(*taker.model, taker_data, candidate.segment(taker.offset, taker.nq), taker.spec->base_pose);
    const Eigen::Matrix3d taker_tool = taker_data.link_pose[static_cast<std::size_t>(taker.tool_link)].linear();
    for (int face : control::freeFaces(state.grasp)) {
      Eigen::Matrix3d grasp_rotation;
      if (!control::chooseGraspFrame(face, busy, object.linear(), taker_tool, grasp_rotation)) continue;
      control::IkTarget pre;
      pre.full_orientation = true;
      pre.rotation = object.linear() * grasp_rotation;
      pre.position = object.translation() + kHandOverStandOff * (object.linear() * faceNormal(face));
      if (solve(other, pre, candidate)) {
        q = candidate;
        return true;
      }
    }
  }
  return false;
}

// A free gripper above a resting object (ahead of it on a moving surface), pointing down.
bool TargetSampler::gripperNearObject(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q) {
  control::IkTarget target;
  const Eigen::Vector3d velocity = state.object_twist.head<3>();
  target.position = state.object_pose.translation() + velocity * uniformIn(rng, 0.5, 6.0) +
                    Eigen::Vector3d(uniformIn(rng, -0.05, 0.05), uniformIn(rng, -0.05, 0.05), uniformIn(rng, 0.1, 0.25));
  target.approach = -Eigen::Vector3d::UnitZ();
  return solve(robot, target, q);
}

Eigen::VectorXd TargetSampler::sample(const control::State& state, std::mt19937_64& rng) {
  if (mode_ == TargetSampling::kUniform) return uniform(state, rng);
  const double choice = uniformIn(rng, 0.0, 1.0);
  Eigen::VectorXd q = state.q;
  const int holder = system_.robotOfMode(state.mode);
  const int robots = static_cast<int>(system_.robots().size());
  if (holder >= 0) {
    if (choice < 0.35 && heldObjectTo(state, holder, true, rng, q)) return q;
    if (choice < 0.7 && choice >= 0.35 && heldObjectTo(state, holder, false, rng, q)) return q;
  } else if (choice < 0.6) {
    const int robot = std::uniform_int_distribution<int>(0, robots - 1)(rng);
    if (gripperNearObject(state, robot, rng, q)) return q;
  }
  return uniform(state, rng);
}

}  // namespace dcgplan::planning
