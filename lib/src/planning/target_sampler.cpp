#include "target_sampler.hpp"

#include "dcgplan/modes/mode_graph.hpp"

namespace dcgplan::planning {

namespace {

constexpr double kLimitMargin = 0.1;  // rad: uniform targets stay this far inside the limits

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
  const Scenario& scenario = system_.scenario();
  const Pose tool_in_object = state.grasp.inverse();
  control::IkTarget target;
  Eigen::Vector3d object_position;
  if (to_goal) {
    const Eigen::Matrix3d object_to_tool = tool_in_object.linear();
    const int palm_axis = [&] {
      int axis = 0;
      object_to_tool.col(2).cwiseAbs().maxCoeff(&axis);
      return axis;
    }();
    int closing_axis = 0;
    object_to_tool.col(0).cwiseAbs().maxCoeff(&closing_axis);
    std::vector<int> faces;
    for (int face = 0; face < kNumFaces; ++face) {
      const bool palm_side = face / 2 == palm_axis && object_to_tool.col(2).dot(faceNormal(face)) < 0;
      if (face / 2 != closing_axis && !palm_side) faces.push_back(face);
    }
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
  } else {
    // Between the robots' bases, in front of them, high enough for a hand-over.
    Eigen::Vector3d middle = Eigen::Vector3d::Zero();
    for (const RobotSpec& r : scenario.robots) middle += r.base_pose.translation();
    middle /= static_cast<double>(scenario.robots.size());
    const Eigen::Vector3d start_object = scenario.object.start_pose.translation();
    object_position = Eigen::Vector3d(middle.x() + uniformIn(rng, -0.3, 0.3), start_object.y() + uniformIn(rng, -0.5, 0.2),
                                      middle.z() + uniformIn(rng, 0.2, 0.6));
    const Pose& tool = state.object_pose * tool_in_object;
    target.approach = tool.linear().col(2);  // keep the gripper's approach direction, or
    if (scenario.robots.size() > 1 && uniformIn(rng, 0.0, 1.0) < 0.6) {
      // point it at another robot: the face opposite the palm then faces that robot, which can
      // take it with a horizontal approach of its own.
      const int other = (robot + 1 + static_cast<int>(uniformIn(rng, 0.0, 0.999) * (scenario.robots.size() - 1))) %
                        static_cast<int>(scenario.robots.size());
      Eigen::Vector3d towards = scenario.robots[static_cast<std::size_t>(other)].base_pose.translation() -
                                scenario.robots[static_cast<std::size_t>(robot)].base_pose.translation();
      towards.z() = 0.0;
      if (towards.norm() > 1e-9) target.approach = towards.normalized();
    }
    target.position = object_position + (tool.translation() - state.object_pose.translation());
  }
  return solve(robot, target, q);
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
