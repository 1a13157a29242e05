// The synthetic result files of synthetic_result.hpp, compiled once for all the tests that use
// them (their Eigen code costs tens of seconds to compile in every file).
#include "synthetic_result.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "dcgplan/io/world_layout.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/modes/object_shape.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::testing {

std::string scenarioPath(const std::string& name) {
  return std::string(DCGPLAN_SOURCE_DIR) + "/scenarios/" + name + ".yaml";
}

Synthetic skeleton(const std::string& scenario_name) {
  Synthetic s{loadScenario(scenarioPath(scenario_name)), {}};
  s.result = makeResultSkeleton(s.scenario, buildModeGraph(s.scenario));
  s.result.info.seed = 7;
  s.result.info.threads = 2;
  s.result.info.command_line = "dcgplan run scenarios/" + scenario_name + ".yaml --seed 7 --threads 2";
  return s;
}

int modeIndex(const ResultFile& r, const std::string& name) {
  for (std::size_t i = 0; i < r.modes.name.size(); ++i)
    if (r.modes.name[i] == name) return static_cast<int>(i);
  throw std::invalid_argument("no mode " + name);
}

int column(const ResultFile& r, const std::string& joint) {
  for (std::size_t i = 0; i < r.trajectory.joint_names.size(); ++i)
    if (r.trajectory.joint_names[i] == joint) return static_cast<int>(i);
  throw std::invalid_argument("no joint " + joint);
}

Eigen::VectorXd startConfiguration(const ResultFile& r) {
  Eigen::VectorXd q(static_cast<Eigen::Index>(r.trajectory.joint_names.size()));
  Eigen::Index c = 0;
  for (const RobotWorldData& robot : r.world.robots) {
    q.segment(c, robot.start.size()) = robot.start;
    c += robot.start.size();
  }
  return q;
}

void setJointMotion(ResultFile& r, const Eigen::VectorXd& delta, int ramp, int hold, double dt) {
  const Eigen::VectorXd q0 = startConfiguration(r);
  const auto J = q0.size();
  const int N = 2 * ramp + hold + 1;
  const double T = ramp * dt;
  const Eigen::VectorXd a = delta / (T * T);
  TrajectoryData& tr = r.trajectory;
  tr.resize(N, J);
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
}

void setCubeResting(ResultFile& r) {
  TrajectoryData& tr = r.trajectory;
  const auto N = static_cast<Eigen::Index>(tr.size());
  SurfaceSpec support;
  for (const SurfaceWorldData& s : r.world.surfaces)
    if (s.name == r.world.object_start_support) support.pose = fromPoseVector(s.pose);
  const int face = restingFace(*storedObjectShape(r.world), fromPoseVector(r.world.object_start_pose), support);
  const int mode =
      modeIndex(r, r.world.object_start_support + ":" + std::string(storedObjectShape(r.world)->faceName(face)));
  for (Eigen::Index k = 0; k < N; ++k) {
    tr.object_pose.row(k) = r.world.object_start_pose.transpose();
    tr.object_twist.row(k).setZero();
    tr.mode[static_cast<std::size_t>(k)] = mode;
  }
}

ToolState toolState(const ResultFile& r, int robot_index, Eigen::Index k) {
  const RobotWorldData& robot = r.world.robots[static_cast<std::size_t>(robot_index)];
  const auto model =
      kinematics::KinematicModel::fromUrdfString(robot.urdf, std::filesystem::path(robot.urdf_path).parent_path());
  kinematics::KinematicData data(model);
  Eigen::Index offset = 0;
  for (int i = 0; i < robot_index; ++i)
    offset += static_cast<Eigen::Index>(r.world.robots[static_cast<std::size_t>(i)].joint_names.size());
  const auto n = model.nq();
  kinematics::forwardKinematics(model, data, r.trajectory.q.row(k).segment(offset, n).transpose(),
                                r.trajectory.qd.row(k).segment(offset, n).transpose(), fromPoseVector(robot.base_pose));
  const int tool = model.linkIndex(robot.tool_link);
  return {data.link_pose[static_cast<std::size_t>(tool)], data.link_linear_velocity.col(tool),
          data.link_angular_velocity.col(tool)};
}

void setCubeHeld(ResultFile& r, int robot_index) {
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

void goalAroundFinalCube(ResultFile& r) {
  const Eigen::Vector3d p = r.trajectory.object_pose.row(r.trajectory.object_pose.rows() - 1).head<3>().transpose();
  r.world.goal_position_min = p - Eigen::Vector3d::Constant(0.01);
  r.world.goal_position_max = p + Eigen::Vector3d::Constant(0.01);
}

Synthetic restingCubeMotion(const std::string& scenario_name, const Eigen::VectorXd& delta, int ramp, int hold) {
  Synthetic s = skeleton(scenario_name);
  setJointMotion(s.result, delta, ramp, hold);
  setCubeResting(s.result);
  goalAroundFinalCube(s.result);
  return s;
}

Synthetic benchmark1Clean() {
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  delta[0] = -0.5;  // A/joint_1
  delta[3] = -0.2;  // A/joint_4
  return restingCubeMotion("benchmark1", delta, 50, 50);
}

Synthetic benchmark3LongSweep() {
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  for (int j = 0; j < 7; ++j) {
    delta[j] = 0.3 * ((j % 2) ? -1 : 1);
    delta[7 + j] = -0.2 * ((j % 2) ? 1 : -1);
  }
  return restingCubeMotion("benchmark3", delta, 1400, 199);
}

Eigen::VectorXd toolIk(const ResultFile& r, int robot_index, const Pose& target, Eigen::VectorXd q) {
  const RobotWorldData& robot = r.world.robots[static_cast<std::size_t>(robot_index)];
  const auto model =
      kinematics::KinematicModel::fromUrdfString(robot.urdf, std::filesystem::path(robot.urdf_path).parent_path());
  kinematics::KinematicData data(model);
  const int tool = model.linkIndex(robot.tool_link);
  kinematics::Matrix6Xd J(6, model.nq());
  for (int it = 0; it < 500; ++it) {
    kinematics::forwardKinematics(model, data, q, fromPoseVector(robot.base_pose));
    const Pose& x = data.link_pose[static_cast<std::size_t>(tool)];
    kinematics::Vector6d e;
    e.head<3>() = target.translation() - x.translation();
    const Eigen::AngleAxisd aa(target.linear() * x.linear().transpose());
    e.tail<3>() = aa.angle() * aa.axis();
    if (e.norm() < 1e-12) return q;
    kinematics::pointJacobian(model, data, tool, Eigen::Vector3d::Zero(), kinematics::PointFrame::kLink, J);
    const Eigen::Matrix<double, 6, 6> JJt = J * J.transpose() + 1e-6 * Eigen::Matrix<double, 6, 6>::Identity();
    q += J.transpose() * JJt.ldlt().solve(e);
  }
  throw std::runtime_error("toolIk did not converge");
}

MotionBuilder::MotionBuilder(ResultFile& result, int start_mode) : r(result) {
  const Eigen::VectorXd q0 = startConfiguration(r);
  q.push_back(q0);
  qd.push_back(Eigen::VectorXd::Zero(q0.size()));
  u.push_back(Eigen::VectorXd::Zero(q0.size()));
  mode.push_back(start_mode);
}

void MotionBuilder::move(const Eigen::VectorXd& target, int ramp, int hold, int m) {
  const double T = ramp * dt;
  const Eigen::VectorXd a = (target - q.back()) / (T * T);
  for (int k = 0; k < 2 * ramp + hold; ++k) {
    const Eigen::VectorXd uk = k < ramp ? a : (k < 2 * ramp ? Eigen::VectorXd(-a) : Eigen::VectorXd::Zero(a.size()));
    u.back() = uk;
    Eigen::VectorXd qn = q.back() + dt * qd.back() + 0.5 * dt * dt * uk;
    Eigen::VectorXd qdn = qd.back() + dt * uk;
    if (k == 2 * ramp - 1) qdn.setZero();
    q.push_back(qn);
    qd.push_back(qdn);
    u.push_back(Eigen::VectorXd::Zero(a.size()));
    mode.push_back(m);
  }
}

void MotionBuilder::finish(int robot_index) {
  TrajectoryData& tr = r.trajectory;
  const auto N = static_cast<Eigen::Index>(q.size());
  tr.resize(N, q.front().size());
  for (Eigen::Index k = 0; k < N; ++k) {
    tr.t[k] = static_cast<double>(k) * dt;
    tr.q.row(k) = q[static_cast<std::size_t>(k)].transpose();
    tr.qd.row(k) = qd[static_cast<std::size_t>(k)].transpose();
    tr.u.row(k) = u[static_cast<std::size_t>(k)].transpose();
    tr.mode[static_cast<std::size_t>(k)] = mode[static_cast<std::size_t>(k)];
  }
  Pose cube = fromPoseVector(r.world.object_start_pose);
  Pose grasp = Pose::Identity();
  for (Eigen::Index k = 0; k < N; ++k) {
    const int m = tr.mode[static_cast<std::size_t>(k)];
    const bool held =
        r.modes.support[static_cast<std::size_t>(m)] == r.world.robots[static_cast<std::size_t>(robot_index)].name;
    const bool was_held =
        k > 0 && r.modes.support[static_cast<std::size_t>(tr.mode[static_cast<std::size_t>(k - 1)])] ==
                     r.world.robots[static_cast<std::size_t>(robot_index)].name;
    if (held) {
      const ToolState tool = toolState(r, robot_index, k);
      if (!was_held) grasp = tool.pose.inverse() * cube;
      cube = tool.pose * grasp;
      tr.object_twist.row(k) << (tool.v + tool.w.cross(cube.translation() - tool.pose.translation())).transpose(),
          tool.w.transpose();
    } else if (was_held) {
      // Settle on the surface: the face of the mode flat, at its resting height (table top z = 0).
      const int face = r.modes.face[static_cast<std::size_t>(m)];
      const Eigen::Vector3d down = cube.linear() * storedObjectShape(r.world)->faceNormal(face);
      cube.linear() = rotationBetween(down, -Eigen::Vector3d::UnitZ()) * cube.linear();
      cube.translation().z() = 0.5 * r.world.object_size[face / 2];
    }
    tr.object_pose.row(k) = toPoseVector(cube).transpose();
  }
}

Synthetic pickAndPlace(double release_height) {
  Synthetic s = skeleton("benchmark1");
  ResultFile& r = s.result;
  const Pose cube = fromPoseVector(r.world.object_start_pose);
  auto toolAt = [&](const Eigen::Vector3d& p) {
    Pose t = Pose::Identity();
    t.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();  // z down
    t.translation() = p;
    return t;
  };
  const Eigen::VectorXd start = startConfiguration(r);
  auto withA = [&](const Eigen::VectorXd& qa) {
    Eigen::VectorXd q = start;
    q.head(7) = qa;
    return q;
  };
  const Eigen::Vector3d c0 = cube.translation();
  const Eigen::Vector3d up(0, 0, 0.08), shift(0, 0.10, 0);
  const Eigen::VectorXd pre = withA(toolIk(r, 0, toolAt(c0 + up), start.head(7)));
  const Eigen::VectorXd at = withA(toolIk(r, 0, toolAt(c0), pre.head(7)));
  const Eigen::VectorXd lifted = withA(toolIk(r, 0, toolAt(c0 + up + shift), at.head(7)));
  const Eigen::VectorXd down =
      withA(toolIk(r, 0, toolAt(c0 + shift + Eigen::Vector3d(0, 0, release_height)), lifted.head(7)));
  const Eigen::VectorXd away = withA(toolIk(r, 0, toolAt(c0 + up + shift), down.head(7)));
  const int table = modeIndex(r, "table:-z");
  const int held = modeIndex(r, "A:+z");
  MotionBuilder b(r, table);
  b.move(pre, 100, 5, table);
  b.move(at, 40, 5, table);
  b.move(at, 0, 1, held);  // the switch: at rest, in the grasp mode
  b.move(lifted, 60, 5, held);
  b.move(down, 60, 5, held);
  b.move(down, 0, 1, table);  // released
  b.move(away, 40, 10, table);
  b.finish(0);
  goalAroundFinalCube(r);
  return s;
}
}  // namespace dcgplan::testing
