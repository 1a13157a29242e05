#include "placement.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/core/index.hpp"

namespace dcgplan::control {

using namespace tuning;

std::unique_ptr<Placement> Placement::make(const System& system, const State& state, int to_mode,
                                           const ControllerParameters& params, Outcome& failure) {
  const int face = system.graph().mode(to_mode).face;
  const int holder = system.robotOfMode(state.mode);
  const int surface_index = system.surfaceOfMode(to_mode);
  int palm_face = 0, closing_axis = 0;
  graspFaces(state.grasp, system.robot(holder).grasps, palm_face, closing_axis);
  if (system.object().axisOfFace(face) == closing_axis) {
    failure = Outcome::kNoGrasp;  // the fingers would be under the cube
    return nullptr;
  }
  const double half_height = system.object().restingHeight(face);
  // Fail fast: the placement turns the cube as it descends (tilts up to 90 degrees are corrected);
  // a face that points up would need the cube turned over in the hand, a regrasp.
  const SurfaceSpec& surface = system.surface(surface_index);
  const Eigen::Vector3d face_normal = state.object_pose.linear() * system.object().faceNormal(face);
  if (params.fail_fast && face_normal.dot(-surface.pose.linear().col(2)) < std::cos(kMaxPlacementTilt)) {
    failure = Outcome::kHopeless;
    return nullptr;
  }
  // In-plane motion is damped during a placement: the cube must already be above the surface.
  const Eigen::Vector3d cube = state.object_pose.translation();
  if (!surface.isOver(cube, system.scenario().object.placementRoom()) || surface.heightAbove(cube) < 0.0) {
    failure = Outcome::kHopeless;
    return nullptr;
  }
  // Fail fast: the cube resting on `face` must leave room for the hand. A hand that reaches past
  // that face's plane (a palm on a side face of a box smaller than the hand) would end inside the
  // surface wherever all of it is over the surface.
  if (params.fail_fast) {
    if (handReachesIntoSurface(system.robot(holder).hand, system.object(), state.grasp, face, surface, cube)) {
      failure = Outcome::kHopeless;
      return nullptr;
    }
  }
  return std::unique_ptr<Placement>(
      new Placement(to_mode, holder, surface_index, face, system.object().faceNormal(face), half_height));
}

std::unique_ptr<ConstraintData> Placement::createData(const System& system) const {
  return std::make_unique<PlacementData>(system.numJoints(), system.robot(holder_).nq);
}

void Placement::calc(const StepContext& context, ConstraintData& model_data) const {
  PlacementData& d = data(model_data);
  const State& state = context.state;
  const SurfaceSpec& surface = context.system.surface(surface_);
  const RobotSystem& robot = context.system.robot(holder_);
  const auto& kinematics = at(context.evaluation.kinematics, holder_);
  const Eigen::Vector3d p_o = state.object_pose.translation();
  kinematics::pointJacobian(*robot.model, kinematics, robot.tool_link, p_o, PointFrame::kWorld, d.holder_jacobian);
  d.bias = kinematics::pointBiasAcceleration(*robot.model, kinematics, robot.tool_link, p_o, PointFrame::kWorld);
  d.v = state.object_twist.head<3>();
  d.omega = state.object_twist.tail<3>();
  const Eigen::Matrix3d Rs = surface.pose.linear();
  d.n = Rs.col(2);
  d.t1 = Rs.col(0);
  d.t2 = Rs.col(1);
  const Eigen::Vector3d& n = d.n;

  d.height = n.dot(p_o - surface.pose.translation()) - half_height_;
  const Eigen::Vector3d m = state.object_pose.linear() * face_normal_;
  d.c = n.cross(m);  // zero when the face lies flat on the surface
  d.M = n.dot(m) * Eigen::Matrix3d::Identity() - m * n.transpose();
  const Eigen::Vector3d m_dot = d.omega.cross(m);
  d.c_dot = d.M * d.omega;
  d.c_bias = d.M * d.bias.tail<3>() + (n.dot(m_dot) * d.omega - m_dot * n.dot(d.omega));
  d.v_rel = d.v - surface.velocity;
  d.tilt << d.t1.dot(d.c), d.t2.dot(d.c);
  d.velocity << d.t1.dot(d.v_rel), d.t2.dot(d.v_rel), n.dot(d.v);
  d.angular << d.t1.dot(d.c_dot), d.t2.dot(d.c_dot), n.dot(d.omega);
}

void Placement::addToQp(const StepContext& context, ConstraintData& model_data, StepQp& qp) const {
  const PlacementData& d = data(model_data);
  const RobotSystem& robot = context.system.robot(holder_);
  const auto Jlin = d.holder_jacobian.topRows<3>();
  const auto Jang = d.holder_jacobian.bottomRows<3>();
  const double kp = context.params.kp, kd = context.params.kd;
  const Eigen::Vector3d &n = d.n, &t1 = d.t1, &t2 = d.t2;
  int slack = firstSlack();
  auto row = [&](const auto& coefficients, double rhs) {
    const int r = qp.addRow();
    qp.A.row(r).segment(robot.offset, robot.nq).noalias() = coefficients;
    qp.A(r, slack++) = -1.0;
    qp.lA[r] = qp.uA[r] = rhs;
  };
  // The height's PD asks for no more than kMaxPlacementAcceleration: a demand the arm cannot meet
  // would be traded against the in-plane rows through their slacks, and the cube would drift.
  const double h_max = std::min(kMaxPositionError, kMaxPlacementAcceleration / kp);
  const double h_pd = std::clamp(d.height, -h_max, h_max);
  row(n.transpose() * Jlin, -kp * h_pd - kd * n.dot(d.v) - n.dot(d.bias.head<3>()));
  row(t1.transpose() * d.M * Jang, -kp * t1.dot(d.c) - kd * t1.dot(d.c_dot) - t1.dot(d.c_bias));
  row(t2.transpose() * d.M * Jang, -kp * t2.dot(d.c) - kd * t2.dot(d.c_dot) - t2.dot(d.c_bias));
  row(t1.transpose() * Jlin, -kd * t1.dot(d.v_rel) - t1.dot(d.bias.head<3>()));
  row(t2.transpose() * Jlin, -kd * t2.dot(d.v_rel) - t2.dot(d.bias.head<3>()));
  row(n.transpose() * Jang, -kd * n.dot(d.omega) - n.dot(d.bias.tail<3>()));
}

ResidualTerms Placement::residualTerms(const StepContext& context, const ConstraintData& model_data) const {
  const PlacementData& d = data(model_data);
  const RobotSystem& robot = context.system.robot(holder_);
  const auto Jlin = d.holder_jacobian.topRows<3>();
  const auto Jang = d.holder_jacobian.bottomRows<3>();
  const double none = std::numeric_limits<double>::quiet_NaN();
  ResidualTerms terms;
  terms.labels = {"height", "tilt 1", "tilt 2", "in-plane velocity 1", "in-plane velocity 2", "yaw rate"};
  terms.value.resize(6);
  terms.value << d.height, d.tilt, none, none, none;
  terms.rate.resize(6);
  terms.rate << d.n.dot(d.v), d.angular.head<2>(), d.velocity.head<2>(), d.angular[2];
  terms.jacobian = Eigen::MatrixXd::Zero(6, context.system.numJoints());
  auto columns = terms.jacobian.middleCols(robot.offset, robot.nq);
  columns.row(0) = d.n.transpose() * Jlin;
  columns.row(1) = d.t1.transpose() * d.M * Jang;
  columns.row(2) = d.t2.transpose() * d.M * Jang;
  columns.row(3) = d.t1.transpose() * Jlin;
  columns.row(4) = d.t2.transpose() * Jlin;
  columns.row(5) = d.n.transpose() * Jang;
  terms.drift.resize(6);
  terms.drift << d.n.dot(d.bias.head<3>()), d.t1.dot(d.c_bias), d.t2.dot(d.c_bias), d.t1.dot(d.bias.head<3>()),
      d.t2.dot(d.bias.head<3>()), d.n.dot(d.bias.tail<3>());
  return terms;
}

std::optional<Outcome> Placement::violation(const StepContext& context, const ConstraintData& model_data) const {
  // While held, the cube may pass beside the surface; down at its plane, it must be over it.
  if (data(model_data).height >= kPlacementHeightTolerance) return std::nullopt;
  const SurfaceSpec& surface = context.system.surface(surface_);
  if (!surface.isOver(context.state.object_pose.translation())) return Outcome::kObjectLost;
  return std::nullopt;
}

TargetAssessment Placement::assess(const StepContext& context, ConstraintData& model_data) const {
  PlacementData& d = data(model_data);
  const double height = std::abs(d.height), tilt = d.tilt.norm();
  // Moving fingers: how far the holder's are from open, and how fast they move.
  System::FingerOffset fingers;
  if (d.phase == 1) {
    Eigen::VectorXd& open = d.fingers;
    context.system.openFingers(holder_, open);
    fingers = context.system.fingerOffset(holder_, open, context.state.q, context.state.qd);
  }
  if (height < kPlacementHeightTolerance && tilt < kPlacementTiltTolerance &&
      d.velocity.norm() < kPlacementVelocityTolerance &&
      d.angular.norm() < context.params.switch_angular_velocity_tolerance) {
    if (d.phase == 0 && context.system.robot(holder_).movingFingers()) {
      d.phase = 1;  // down and at rest: the fingers let go
      return {TargetAssessment::Status::kRestarted, 0.0};
    }
    if (fingers.settled()) return {TargetAssessment::Status::kReached, 0.0};
  }
  return {TargetAssessment::Status::kApproaching, height + 0.1 * tilt + fingers.error};
}

void Placement::moveFingers(const StepContext& context, const ConstraintData& model_data,
                            Eigen::VectorXd& setpoint) const {
  if (data(model_data).phase == 1) context.system.openFingers(holder_, setpoint);
}

void Placement::enter(const StepContext& context, State& state) const {
  const SurfaceSpec& surface = context.system.surface(surface_);
  // Put the object exactly at rest on the surface (the residual is below 0.25 mm / 0.25 deg).
  const Eigen::Vector3d n = surface.pose.linear().col(2);
  const Eigen::Vector3d m = state.object_pose.linear() * face_normal_;
  state.object_pose.linear() = rotationBetween(m, -n) * state.object_pose.linear();
  Eigen::Vector3d p = state.object_pose.translation();
  p += (half_height_ - n.dot(p - surface.pose.translation())) * n;
  state.object_pose.translation() = p;
  state.object_twist << surface.velocity, Eigen::Vector3d::Zero();
  state.grasp = Pose::Identity();
  state.mode = to_mode_;
}

}  // namespace dcgplan::control
