#include "motion.hpp"

#include <algorithm>
#include <cmath>
#include "dcgplan/core/index.hpp"

namespace dcgplan::execute::detail {

Kinematics::Kinematics(const control::System& system) : system_(system) {
  for (const control::RobotSystem& robot : system.robots()) data_.emplace_back(*robot.model);
}

void Kinematics::update(const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  for (std::size_t r = 0; r < data_.size(); ++r) {
    const control::RobotSystem& robot = system_.robots()[r];
    kinematics::forwardKinematics(*robot.model, data_[r], q.segment(robot.offset, robot.nq),
                                  qd.segment(robot.offset, robot.nq), robot.spec->base_pose);
  }
}

Pose Kinematics::tool(int robot) const { return at(data_, robot).linkPose(system_.robot(robot).tool_link); }

void Kinematics::held(int robot, const Pose& grasp, control::State& state) const {
  const control::RobotSystem& r = system_.robot(robot);
  state.object_pose = tool(robot) * grasp;
  state.object_twist = kinematics::pointVelocity(*r.model, at(data_, robot), r.tool_link,
                                                 state.object_pose.translation(), kinematics::PointFrame::kWorld);
}

void rideSurface(const control::System& system, double dt, control::State& state) {
  const SurfaceSpec& surface = system.surface(system.surfaceOfMode(state.mode));
  state.object_pose.translation() += surface.velocity * dt;
  state.object_twist << surface.velocity, Eigen::Vector3d::Zero();
}

namespace {

// One period: the input `u` applied and integrated exactly, the held cube with its gripper, a
// resting cube with its surface.
void step(const control::System& system, Kinematics& kinematics, const Eigen::VectorXd& u, control::State& state,
          std::vector<control::Sample>& samples) {
  const double dt = system.scenario().controller.dt;
  samples.push_back(control::sampleOf(state, u));
  state.q += state.qd * dt + 0.5 * u * dt * dt;
  state.qd += u * dt;
  for (int j = 0; j < u.size(); ++j)
    if (std::abs(state.qd[j]) < 1e-12) state.qd[j] = 0.0;  // at rest, not a rounding error away
  state.t += dt;
  if (const int holder = system.robotOfMode(state.mode); holder >= 0) {
    kinematics.update(state.q, state.qd);
    kinematics.held(holder, state.grasp, state);
  } else {
    rideSurface(system, dt, state);
  }
}

}  // namespace

void brakeToRest(const control::System& system, Kinematics& kinematics, control::State& state,
                 std::vector<control::Sample>& samples) {
  const double dt = system.scenario().controller.dt;
  const Eigen::VectorXd& a = system.accelerationLimit();
  Eigen::VectorXd u(system.numJoints());
  while (state.qd.cwiseAbs().maxCoeff() > 0.0) {
    for (int j = 0; j < u.size(); ++j) u[j] = std::clamp(-state.qd[j] / dt, -a[j], a[j]);
    step(system, kinematics, u, state, samples);
  }
}

void holdStill(const control::System& system, Kinematics& kinematics, double seconds, control::State& state,
               std::vector<control::Sample>& samples) {
  const int steps = static_cast<int>(std::ceil(seconds / system.scenario().controller.dt - 1e-9));
  const Eigen::VectorXd rest = Eigen::VectorXd::Zero(system.numJoints());
  for (int i = 0; i < steps; ++i) step(system, kinematics, rest, state, samples);
}

}  // namespace dcgplan::execute::detail
