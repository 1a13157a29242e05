#pragma once
// Synthetic, physically consistent result files for the io and verify tests: the world of a
// benchmark scenario and a trajectory in which the robots move as exact double integrators with
// piecewise-constant accelerations (so q, qd and u agree to rounding), while the cube rests on
// its support or is carried rigidly by a gripper (pose and twist from forward kinematics).

#include <Eigen/Geometry>
#include <cmath>
#include <stdexcept>
#include <string>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::testing {

inline std::string scenarioPath(const std::string& name) {
  return std::string(DCGPLAN_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

struct Synthetic {
  Scenario scenario;
  ResultFile result;
};

inline Synthetic skeleton(const std::string& scenario_name) {
  Synthetic s{loadScenario(scenarioPath(scenario_name)), {}};
  s.result = makeResultSkeleton(s.scenario, buildModeGraph(s.scenario));
  s.result.info.seed = 7;
  s.result.info.threads = 2;
  s.result.info.command_line = "dcgplan run scenarios/" + scenario_name + ".yaml --seed 7 --threads 2";
  return s;
}

inline int modeIndex(const ResultFile& r, const std::string& name) {
  for (std::size_t i = 0; i < r.modes.name.size(); ++i)
    if (r.modes.name[i] == name) return static_cast<int>(i);
  throw std::invalid_argument("no mode " + name);
}

// Column of "robot/joint" in the trajectory.
inline int column(const ResultFile& r, const std::string& joint) {
  for (std::size_t i = 0; i < r.trajectory.joint_names.size(); ++i)
    if (r.trajectory.joint_names[i] == joint) return static_cast<int>(i);
  throw std::invalid_argument("no joint " + joint);
}

inline Eigen::VectorXd startConfiguration(const ResultFile& r) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(r.trajectory.joint_names.size()));
  Eigen::Index c = 0;
  for (const RobotWorldData& robot : r.world.robots) {
    q.segment(c, robot.start.size()) = robot.start;
    c += robot.start.size();
  }
  return q;
}

// Joint trajectory from the start configuration: every joint moves by delta[j] with a symmetric
// triangular velocity profile (constant acceleration for `ramp` steps, constant deceleration for
// `ramp` steps), then holds for `hold` steps. Exact integration of the double integrator:
// q+ = q + dt qd + dt^2/2 u, qd+ = qd + dt u, with u[k] the acceleration from t[k] to t[k+1].
inline void setJointMotion(ResultFile& r, const Eigen::VectorXd& delta, int ramp, int hold, double dt = 0.01) {
  const Eigen::VectorXd q0 = startConfiguration(r);
  const auto J = q0.size();
  const int N = 2 * ramp + hold + 1;
  const double T = ramp * dt;
  const Eigen::VectorXd a = delta / (T * T);
  TrajectoryData& tr = r.trajectory;
  tr.t.resize(N);
  tr.q.resize(N, J);
  tr.qd.resize(N, J);
  tr.u.resize(N, J);
  Eigen::VectorXd q = q0, qd = Eigen::VectorXd::Zero(J);
  for (int k = 0; k < N; ++k) {
    const Eigen::VectorXd u = k < ramp ? a : (k < 2 * ramp ? Eigen::VectorXd(-a) : Eigen::VectorXd::Zero(J));
    tr.t[k] = k * dt;
    tr.q.row(k) = q.transpose();
    tr.qd.row(k) = qd.transpose();
    tr.u.row(k) = (k + 1 < N ? u : Eigen::VectorXd::Zero(J)).transpose();
    q += dt * qd + 0.5 * dt * dt * u;
    qd += dt * u;
    if (k == 2 * ramp - 1) qd.setZero();  // exactly at rest (removes rounding)
  }
  tr.object_pose.resize(N, 7);
  tr.object_twist.setZero(N, 6);
  tr.mode.assign(static_cast<std::size_t>(N), 0);
}

// The cube rests at its start pose on its start support for the whole trajectory.
inline void setCubeResting(ResultFile& r) {
  TrajectoryData& tr = r.trajectory;
  const auto N = static_cast<Eigen::Index>(tr.size());
  SurfaceSpec support;
  for (const SurfaceWorldData& s : r.world.surfaces)
    if (s.name == r.world.object_start_support) support.pose = fromPoseVector(s.pose);
  const int face = restingFace(fromPoseVector(r.world.object_start_pose), support);
  const int mode = modeIndex(r, r.world.object_start_support + ":" + std::string(faceName(face)));
  for (Eigen::Index k = 0; k < N; ++k) {
    tr.object_pose.row(k) = r.world.object_start_pose.transpose();
    tr.object_twist.row(k).setZero();
    tr.mode[static_cast<std::size_t>(k)] = mode;
  }
}

// Robot `robot_index`'s tool pose and twist at sample k (forward kinematics of the stored q, qd).
struct ToolState {
  Pose pose;
  Eigen::Vector3d v, w;
};
inline ToolState toolState(const ResultFile& r, int robot_index, Eigen::Index k) {
  const RobotWorldData& robot = r.world.robots[static_cast<std::size_t>(robot_index)];
  const auto model = kinematics::KinematicModel::fromUrdfString(robot.urdf, std::filesystem::path(robot.urdf_path).parent_path());
  kinematics::KinematicData data(model);
  Eigen::Index offset = 0;
  for (int i = 0; i < robot_index; ++i) offset += static_cast<Eigen::Index>(r.world.robots[static_cast<std::size_t>(i)].joint_names.size());
  const auto n = model.nq();
  kinematics::forwardKinematics(model, data, r.trajectory.q.row(k).segment(offset, n).transpose(),
                                r.trajectory.qd.row(k).segment(offset, n).transpose(), fromPoseVector(robot.base_pose));
  const int tool = model.linkIndex(robot.tool_link);
  return {data.link_pose[static_cast<std::size_t>(tool)], data.link_linear_velocity.col(tool),
          data.link_angular_velocity.col(tool)};
}

// The cube held by robot `robot_index` with its +z face against the palm (the tool's z axis goes
// into that face) and its centre at the tool frame, for the whole trajectory; the world's object
// start pose and support are changed to match (as if the scenario started with the cube in hand).
inline void setCubeHeld(ResultFile& r, int robot_index) {
  TrajectoryData& tr = r.trajectory;
  const auto N = static_cast<Eigen::Index>(tr.size());
  const std::string& robot = r.world.robots[static_cast<std::size_t>(robot_index)].name;
  const int mode = modeIndex(r, robot + ":+z");
  const Eigen::Matrix3d grasp = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  for (Eigen::Index k = 0; k < N; ++k) {
    const ToolState s = toolState(r, robot_index, k);
    Pose cube = s.pose;
    cube.linear() = s.pose.linear() * grasp;
    tr.object_pose.row(k) = toPoseVector(cube).transpose();
    tr.object_twist.row(k) << s.v.transpose(), s.w.transpose();
    tr.mode[static_cast<std::size_t>(k)] = mode;
  }
  r.world.object_start_pose = tr.object_pose.row(0).transpose();
  r.world.object_start_support = robot;
}

// Moves the goal box around the cube's final position (a synthetic trajectory does not solve the
// benchmark; this keeps the goal check meaningful for the rest).
inline void goalAroundFinalCube(ResultFile& r) {
  const Eigen::Vector3d p = r.trajectory.object_pose.row(r.trajectory.object_pose.rows() - 1).head<3>().transpose();
  r.world.goal_position_min = p - Eigen::Vector3d::Constant(0.01);
  r.world.goal_position_max = p + Eigen::Vector3d::Constant(0.01);
}

// Arm A turns joint_1 by -0.5 rad and joint_4 by -0.2 rad in 1 s and holds 0.5 s; B stands still;
// the cube rests on the table. 151 samples, passes every check.
inline Synthetic benchmark1Clean() {
  Synthetic s = skeleton("benchmark1");
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(static_cast<Eigen::Index>(s.result.trajectory.joint_names.size()));
  delta[column(s.result, "A/joint_1")] = -0.5;
  delta[column(s.result, "A/joint_4")] = -0.2;
  setJointMotion(s.result, delta, 50, 50);
  setCubeResting(s.result);
  goalAroundFinalCube(s.result);
  return s;
}

}  // namespace dcgplan::testing
