#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/core/index.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace dcgplan::kinematics {

namespace {

[[noreturn]] void sizeError(const char* what, const char* name, Eigen::Index expected, Eigen::Index got) {
  throw std::invalid_argument(std::string(what) + ": " + name + " has the wrong size: expected " +
                              std::to_string(expected) + ", got " + std::to_string(got));
}

void checkLink(const KinematicModel& model, int link, const char* what) {
  if (link < 0 || link >= model.numLinks())
    throw std::invalid_argument(std::string(what) + ": link index " + std::to_string(link) + " out of range [0, " +
                                std::to_string(model.numLinks()) + ")");
}

// Rotation by angle about the unit axis k (Rodrigues).
inline Eigen::Matrix3d axisRotation(const Eigen::Vector3d& k, double angle) {
  const double s = std::sin(angle), c = std::cos(angle), t = 1.0 - c;
  Eigen::Matrix3d r;
  r(0, 0) = t * k.x() * k.x() + c;
  r(0, 1) = t * k.x() * k.y() - s * k.z();
  r(0, 2) = t * k.x() * k.z() + s * k.y();
  r(1, 0) = t * k.x() * k.y() + s * k.z();
  r(1, 1) = t * k.y() * k.y() + c;
  r(1, 2) = t * k.y() * k.z() - s * k.x();
  r(2, 0) = t * k.x() * k.z() - s * k.y();
  r(2, 1) = t * k.y() * k.z() + s * k.x();
  r(2, 2) = t * k.z() * k.z() + c;
  return r;
}

// One pass over the joints (parents before children). With kVelocity, also propagates link
// velocities and bias accelerations (qdd = 0) from the static base.
template <bool kVelocity>
void propagate(const KinematicModel& model, KinematicData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
               const Eigen::VectorXd* qd, const Pose& base) {
  data.base = base;
  data.link_pose[0] = base;
  if constexpr (kVelocity) {
    data.link_linear_velocity.col(0).setZero();
    data.link_angular_velocity.col(0).setZero();
    data.link_linear_bias.col(0).setZero();
    data.link_angular_bias.col(0).setZero();
  }
  const std::vector<Joint>& joints = model.joints();
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());
  for (Eigen::Index j = 0; j < n; ++j) {
    const Joint& joint = at(joints, j);
    const Pose& parent = data.linkPose(joint.parent_link);
    Pose& child = at(data.link_pose, joint.child_link);
    const Eigen::Matrix3d r_joint = parent.linear() * joint.origin.linear();  // joint frame at value 0
    Eigen::Vector3d p_child = parent.linear() * joint.origin.translation() + parent.translation();
    Eigen::Vector3d axis = Eigen::Vector3d::Zero();
    double value = 0.0, rate = 0.0;
    switch (joint.type) {
      case JointType::kFixed: child.linear() = r_joint; break;
      case JointType::kRevolute:
      case JointType::kContinuous:
        value = joint.multiplier * q[joint.q_index] + joint.offset;
        axis.noalias() = r_joint * joint.axis;
        child.linear().noalias() = r_joint * axisRotation(joint.axis, value);
        break;
      case JointType::kPrismatic:
        value = joint.multiplier * q[joint.q_index] + joint.offset;
        axis.noalias() = r_joint * joint.axis;
        child.linear() = r_joint;
        p_child += value * axis;
        break;
    }
    child.translation() = p_child;
    data.joint_value[j] = value;
    data.joint_axis.col(j) = axis;

    if constexpr (kVelocity) {
      const Eigen::Index p = joint.parent_link, c = joint.child_link;
      if (joint.type != JointType::kFixed) rate = joint.multiplier * (*qd)[joint.q_index];
      const Eigen::Vector3d w_p = data.link_angular_velocity.col(p);
      const Eigen::Vector3d al_p = data.link_angular_bias.col(p);
      const Eigen::Vector3d r = p_child - parent.translation();
      const Eigen::Vector3d w_x_r = w_p.cross(r);
      Eigen::Vector3d v = data.link_linear_velocity.col(p) + w_x_r;
      Eigen::Vector3d a = data.link_linear_bias.col(p) + al_p.cross(r) + w_p.cross(w_x_r);
      Eigen::Vector3d w = w_p;
      Eigen::Vector3d al = al_p;
      if (joint.type == JointType::kRevolute || joint.type == JointType::kContinuous) {
        const Eigen::Vector3d axis_rate = axis * rate;
        w += axis_rate;
        al += w_p.cross(axis_rate);
      } else if (joint.type == JointType::kPrismatic) {
        const Eigen::Vector3d axis_rate = axis * rate;
        v += axis_rate;
        a += 2.0 * w_p.cross(axis_rate);
      }
      data.link_linear_velocity.col(c) = v;
      data.link_angular_velocity.col(c) = w;
      data.link_linear_bias.col(c) = a;
      data.link_angular_bias.col(c) = al;
    }
  }
}

inline Eigen::Vector3d worldPoint(const KinematicData& data, int link, const Eigen::Vector3d& point, PointFrame frame) {
  return frame == PointFrame::kWorld ? point : Eigen::Vector3d(data.linkPose(link) * point);
}

}  // namespace

KinematicData::KinematicData(const KinematicModel& model)
    : link_pose(static_cast<std::size_t>(model.numLinks()), Pose::Identity()),
      joint_value(Eigen::VectorXd::Zero(model.numJoints())), joint_axis(Eigen::Matrix3Xd::Zero(3, model.numJoints())),
      link_linear_velocity(Eigen::Matrix3Xd::Zero(3, model.numLinks())),
      link_angular_velocity(Eigen::Matrix3Xd::Zero(3, model.numLinks())),
      link_linear_bias(Eigen::Matrix3Xd::Zero(3, model.numLinks())),
      link_angular_bias(Eigen::Matrix3Xd::Zero(3, model.numLinks())), qd(Eigen::VectorXd::Zero(model.nq())) {}

void forwardKinematics(const KinematicModel& model, KinematicData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Pose& base) {
  if (q.size() != model.nq()) sizeError("forwardKinematics", "q", model.nq(), q.size());
  if (static_cast<int>(data.link_pose.size()) != model.numLinks())
    sizeError("forwardKinematics", "data (made for another model): links", model.numLinks(),
              static_cast<Eigen::Index>(data.link_pose.size()));
  propagate<false>(model, data, q, nullptr, base);
  data.has_velocity = false;
}

void forwardKinematics(const KinematicModel& model, KinematicData& data, const Eigen::Ref<const Eigen::VectorXd>& q,
                       const Eigen::Ref<const Eigen::VectorXd>& qd, const Pose& base) {
  if (q.size() != model.nq()) sizeError("forwardKinematics", "q", model.nq(), q.size());
  if (qd.size() != model.nq()) sizeError("forwardKinematics", "qd", model.nq(), qd.size());
  if (static_cast<int>(data.link_pose.size()) != model.numLinks())
    sizeError("forwardKinematics", "data (made for another model): links", model.numLinks(),
              static_cast<Eigen::Index>(data.link_pose.size()));
  data.qd = qd;  // same size: no allocation
  propagate<true>(model, data, q, &data.qd, base);
  data.has_velocity = true;
}

Eigen::Vector3d pointPosition(const KinematicModel& model, const KinematicData& data, int link,
                              const Eigen::Vector3d& point, PointFrame frame) {
  checkLink(model, link, "pointPosition");
  return worldPoint(data, link, point, frame);
}

namespace {

// The point Jacobian's rows: 3 (linear) or 6 (linear, then angular).
template <int Rows>
void accumulatePointJacobian(const KinematicModel& model, const KinematicData& data, int link,
                             const Eigen::Vector3d& point, PointFrame frame,
                             Eigen::Ref<Eigen::Matrix<double, Rows, Eigen::Dynamic>> J, const char* what) {
  checkLink(model, link, what);
  if (J.cols() != model.nq()) sizeError(what, "J (columns)", model.nq(), J.cols());
  const Eigen::Vector3d x = worldPoint(data, link, point, frame);
  J.setZero();
  const std::vector<Joint>& joints = model.joints();
  for (int j : model.supportingJoints(link)) {
    const Joint& joint = at(joints, j);
    const Eigen::Vector3d a = joint.multiplier * data.joint_axis.col(j);
    auto column = J.col(joint.q_index);
    if (joint.type == JointType::kPrismatic) {
      column.template head<3>() += a;
    } else {
      const Eigen::Vector3d& origin = data.linkPose(joint.child_link).translation();
      column.template head<3>() += a.cross(x - origin);
      if constexpr (Rows == 6) column.template tail<3>() += a;
    }
  }
}

}  // namespace

void pointJacobian(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                   PointFrame frame, Eigen::Ref<Matrix6Xd> J) {
  accumulatePointJacobian<6>(model, data, link, point, frame, J, "pointJacobian");
}

void pointLinearJacobian(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                         PointFrame frame, Eigen::Ref<Eigen::Matrix3Xd> J) {
  accumulatePointJacobian<3>(model, data, link, point, frame, J, "pointLinearJacobian");
}

Vector6d pointVelocity(const KinematicModel& model, const KinematicData& data, int link, const Eigen::Vector3d& point,
                       PointFrame frame) {
  checkLink(model, link, "pointVelocity");
  if (!data.has_velocity) throw std::invalid_argument("pointVelocity: call forwardKinematics with qd first");
  const Eigen::Vector3d r = worldPoint(data, link, point, frame) - data.linkPose(link).translation();
  const Eigen::Vector3d w = data.link_angular_velocity.col(link);
  Vector6d twist;
  twist.head<3>() = data.link_linear_velocity.col(link) + w.cross(r);
  twist.tail<3>() = w;
  return twist;
}

Vector6d pointBiasAcceleration(const KinematicModel& model, const KinematicData& data, int link,
                               const Eigen::Vector3d& point, PointFrame frame) {
  checkLink(model, link, "pointBiasAcceleration");
  if (!data.has_velocity) throw std::invalid_argument("pointBiasAcceleration: call forwardKinematics with qd first");
  const Eigen::Vector3d r = worldPoint(data, link, point, frame) - data.linkPose(link).translation();
  const Eigen::Vector3d w = data.link_angular_velocity.col(link);
  const Eigen::Vector3d al = data.link_angular_bias.col(link);
  Vector6d acc;
  acc.head<3>() = data.link_linear_bias.col(link) + al.cross(r) + w.cross(w.cross(r));
  acc.tail<3>() = al;
  return acc;
}

}  // namespace dcgplan::kinematics
