#pragma once
// The mutable buffers of a worker (kinematics, collision scene, QP solvers) and the evaluation of
// a state each control step: forward kinematics, the object's pose and twist, the distances.

#include <chrono>
#include <map>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/sensing.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/qp/solver.hpp"
#include "step_qp.hpp"
#include "tuning.hpp"

namespace dcgplan::control {

using geometry::BodyId;
using kinematics::PointFrame;

// A point's linear Jacobian (3 x J, nonzero only in the columns of the robot that moves it), its
// velocity and its bias acceleration. Only the columns last written are cleared for the next
// point: zeroing all of them for every witness point cost 3 % of the planner's time.
struct PointTerms {
  explicit PointTerms(int joints) : jacobian(Eigen::Matrix3Xd::Zero(3, joints)) {}
  Eigen::Matrix3Xd jacobian;
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero(), bias = Eigen::Vector3d::Zero();
  int robot = -1;  // whose columns `jacobian` holds, or -1 (all zero)

  void clearJacobian(const System& system) {
    if (robot < 0) return;
    const RobotSystem& r = system.robot(robot);
    jacobian.middleCols(r.offset, r.nq).setZero();
    robot = -1;
  }
};

struct Worker::Impl {
  explicit Impl(const System& s) : system(s), scene(s.sceneDescription()) {
    for (const RobotSystem& robot : s.robots()) {
      kinematics.emplace_back(*robot.model);
    }
    pairs.resize(scene.maxPairs());
    scene.setAccuracy(tuning::kDistanceAccuracy);
    s.placeStaticBodies(scene);
    excluded.reserve(64);
    u_ref.resize(s.numJoints());
  }

  const System& system;
  std::vector<kinematics::KinematicData> kinematics;  // per robot
  geometry::CollisionScene scene;
  std::vector<geometry::PairDistance> pairs;
  std::size_t pair_count = 0;
  std::vector<geometry::BodyPair> excluded;
  std::map<int, qp::Solver> solvers;  // by number of variables
  qp::Result result;
  std::vector<qp::ActiveSide> warm;
  StepQp qp;
  Eigen::VectorXd c, u_ref;  // the QP's linear cost, the controller's reference input
  int fingers_closing = -1;  // the robot whose moving fingers close on the object: they may touch it

  // --- per-step evaluation -------------------------------------------------------------------

  // Forward kinematics of all robots, the object's pose and twist, and the distances.
  void evaluate(State& state) {
    const auto start = std::chrono::steady_clock::now();
    for (std::size_t r = 0; r < kinematics.size(); ++r) {
      const RobotSystem& robot = system.robots()[r];
      kinematics::forwardKinematics(*robot.model, kinematics[r], state.q.segment(robot.offset, robot.nq),
                                    state.qd.segment(robot.offset, robot.nq), robot.spec->base_pose);
      geometry::setRobotPoses(scene, robot.bodies, kinematics[r]);
    }
    const int holder = system.robotOfMode(state.mode);
    if (holder >= 0) {
      const RobotSystem& robot = system.robot(holder);
      const auto& data = at(kinematics, holder);
      state.object_pose = data.linkPose(robot.tool_link) * state.grasp;
      state.object_twist = kinematics::pointVelocity(*robot.model, data, robot.tool_link,
                                                     state.object_pose.translation(), PointFrame::kWorld);
    } else {
      const SurfaceSpec& surface = system.surface(system.surfaceOfMode(state.mode));
      state.object_twist << surface.velocity, Eigen::Vector3d::Zero();
    }
    scene.setPose(system.objectBody(), state.object_pose);

    excluded.clear();
    if (holder >= 0)
      geometry::appendHeldObjectPairs(system.robot(holder).gripper, system.objectBody(), excluded);
    else
      excluded.push_back(orderedPair(system.objectBody(), system.surfaceBody(system.surfaceOfMode(state.mode))));
    if (fingers_closing >= 0)
      geometry::appendHeldObjectPairs(system.robot(fingers_closing).finger_bodies, system.objectBody(), excluded);
    geometry::DistanceQuery query;
    query.activation_distance = system.scenario().controller.activation_distance;
    query.also_excluded = excluded;
    const auto kinematics_done = std::chrono::steady_clock::now();
    pair_count = scene.computeDistances(query, pairs);
    kinematics_time_s += std::chrono::duration<double>(kinematics_done - start).count();
    distance_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - kinematics_done).count();
  }

  SensingNoise sensing;  // Worker::setObjectSensingNoise

  // Time spent in evaluate() since the worker was made, for the statistics.
  double kinematics_time_s = 0.0, distance_time_s = 0.0;

  static geometry::BodyPair orderedPair(BodyId a, BodyId b) {
    return a < b ? geometry::BodyPair{a, b} : geometry::BodyPair{b, a};
  }

  double smallestDistance(std::string* which = nullptr) const {
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < pair_count; ++i) {
      if (pairs[i].result.distance < smallest) {
        smallest = pairs[i].result.distance;
        if (which)
          *which = system.sceneDescription()->body(pairs[i].a).name + " and " +
                   system.sceneDescription()->body(pairs[i].b).name;
      }
    }
    return smallest;
  }

  // Linear Jacobian, velocity and bias acceleration of a point on a body, into `out`. Static
  // bodies and a resting object contribute no input dependence.
  void pointTerms(const State& state, BodyId body, const Eigen::Vector3d& point, PointTerms& out) const {
    out.velocity.setZero();
    out.bias.setZero();
    int robot_index = system.robotOfBody(body);
    int link = robot_index >= 0 ? system.linkOfBody(body) : -1;
    if (body == system.objectBody()) {
      robot_index = system.robotOfMode(state.mode);
      if (robot_index < 0) {
        out.clearJacobian(system);
        out.velocity = state.object_twist.head<3>();
        return;
      }
      link = system.robot(robot_index).tool_link;
    }
    if (robot_index < 0) {  // static
      out.clearJacobian(system);
      return;
    }
    const RobotSystem& robot = system.robot(robot_index);
    const auto& data = at(kinematics, robot_index);
    if (out.robot != robot_index) out.clearJacobian(system);
    auto J = out.jacobian.middleCols(robot.offset, robot.nq);
    kinematics::pointLinearJacobian(*robot.model, data, link, point, PointFrame::kWorld, J);
    out.robot = robot_index;
    out.velocity = J * state.qd.segment(robot.offset, robot.nq);
    out.bias = kinematics::pointBiasAcceleration(*robot.model, data, link, point, PointFrame::kWorld).head<3>();
  }

  double requiredMargin(BodyId a, BodyId b, int target_surface) const {
    const auto& params = system.scenario().controller;
    const BodyId object = system.objectBody();
    if (a == object || b == object) {
      const BodyId other = a == object ? b : a;
      if (target_surface >= 0 && other == system.surfaceBody(target_surface)) return tuning::kPlacementContactMargin;
      if (system.isGripperBody(other)) return params.gripper_object_margin;
      return params.collision_margin;
    }
    const bool gripper_a = system.isGripperBody(a), gripper_b = system.isGripperBody(b);
    if ((gripper_a && (gripper_b || system.isSurfaceBody(b))) || (gripper_b && system.isSurfaceBody(a)))
      return params.gripper_object_margin;
    return params.collision_margin;
  }
};

}  // namespace dcgplan::control
