#pragma once
// Per-caller kinematics buffers and the algorithms on them (Model/Data split).
//
// Usage, once per control step:
//   forwardKinematics(model, data, q, qd, base);              // poses, velocities, bias accels
//   pointJacobian(model, data, tool, p, PointFrame::kLink, J); // 6 x nq
//   Vector6d jdqd = pointBiasAcceleration(model, data, tool, p, PointFrame::kLink);
//   // then  xdd = J * qdd + jdqd
//
// A KinematicData is sized for one model at construction; nothing below allocates. Twists and
// accelerations are 6-vectors (linear x y z, angular x y z) in the world frame; the linear part is
// that of the given point, the angular part that of its link. Jacobians are 6 x nq with the same
// row order and one column per coordinate of q. A point is either given in world coordinates
// (taken at the current configuration, then fixed to the link) or in the link's frame.
//
// Size errors (q or J of the wrong size, link index out of range) throw std::invalid_argument
// saying what was expected and what came.

#include <Eigen/Core>
#include <vector>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::kinematics {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6Xd = Eigen::Matrix<double, 6, Eigen::Dynamic>;

enum class PointFrame { kWorld, kLink };

// Results and scratch of the algorithms for one model. Members are written by the algorithms and
// meant to be read by the caller; do not write them.
struct KinematicData {
  explicit KinematicData(const KinematicModel& model);

  // After forwardKinematics(..., q, ...):
  Pose base = Pose::Identity();  // world pose of the root link
  std::vector<Pose> link_pose;   // [link] world pose of each link frame
  Eigen::VectorXd joint_value;   // [joint] position of every joint (mimics included; 0 if fixed)
  Eigen::Matrix3Xd joint_axis;   // [joint] world direction of each joint's axis (zero if fixed)
  // After forwardKinematics(..., q, qd, ...) only (has_velocity is then true):
  bool has_velocity = false;
  Eigen::Matrix3Xd link_linear_velocity;   // [link] velocity of the link frame's origin
  Eigen::Matrix3Xd link_angular_velocity;  // [link]
  // Bias (velocity-product) accelerations with qdd = 0: d/dt of the link twist minus J qdd.
  Eigen::Matrix3Xd link_linear_bias;   // [link] of the link frame's origin
  Eigen::Matrix3Xd link_angular_bias;  // [link]
  Eigen::VectorXd qd;                  // the qd of the last call

  const Pose& linkPose(int link) const { return link_pose[static_cast<std::size_t>(link)]; }
};

// Forward kinematics of all links for configuration q (size nq), with the root link at `base` in
// the world. Sets has_velocity = false.
void forwardKinematics(const KinematicModel& model, KinematicData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Pose& base = Pose::Identity());

// Forward kinematics plus link velocities and bias accelerations for joint velocities qd (size nq),
// by recursive propagation from the (static) base to the tips.
void forwardKinematics(const KinematicModel& model, KinematicData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, const Pose& base = Pose::Identity());

// World position of a point given in `frame` on `link` (needs forwardKinematics).
Eigen::Vector3d pointPosition(const KinematicModel& model, const KinematicData& data, int link,
                              const Eigen::Vector3d& point, PointFrame frame);

// 6 x nq geometric Jacobian of the point (needs forwardKinematics). J must be 6 x nq; columns of
// joints that do not move `link` are zero.
void pointJacobian(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                   PointFrame frame, Eigen::Ref<Matrix6Xd> J);

// The linear rows of pointJacobian alone (3 x nq), bit for bit: for a collision barrier's witness
// point, which needs no angular part.
void pointLinearJacobian(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                         PointFrame frame, Eigen::Ref<Eigen::Matrix3Xd> J);

// Twist of the point: J qd (needs forwardKinematics with qd).
Vector6d pointVelocity(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                       PointFrame frame);

// Bias acceleration J̇ qd of the point, so that its acceleration is J qdd + J̇ qd
// (needs forwardKinematics with qd).
Vector6d pointBiasAcceleration(const KinematicModel& model, const KinematicData& data, int link,
                               const Eigen::Vector3d& point, PointFrame frame);

}  // namespace dcgplan::kinematics
