#include "dcgplan/kinematics/dynamics.hpp"
#include "dcgplan/core/index.hpp"

#include <stdexcept>
#include <string>

namespace dcgplan::kinematics {

namespace {

void checkSizes(const KinematicModel& model, const KinematicData& kinematics, const char* what) {
  if (static_cast<int>(kinematics.link_pose.size()) != model.numLinks())
    throw std::invalid_argument(std::string(what) + ": the kinematic data belongs to another model");
}

// The payload's inertial if it rides on `link`, else nullptr.
inline const Inertial* payloadOn(const Payload* payload, int link) {
  return payload && payload->link == link && payload->inertial.mass > 0.0 ? &payload->inertial : nullptr;
}

// Adds a body's mass, first moment and inertia about the world origin (world frame) at `pose`.
void addAboutOrigin(const Inertial& body, const Pose& pose, double& mass, Eigen::Ref<Eigen::Vector3d> first_moment,
                    Eigen::Matrix3d& rotational) {
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d c = pose.translation() + r * body.com;
  mass += body.mass;
  first_moment += body.mass * c;
  rotational += r * body.inertia * r.transpose() +
                body.mass * (c.squaredNorm() * Eigen::Matrix3d::Identity() - c * c.transpose());
}

// The wrench (force, moment about the link origin) that moves a body on a link whose origin
// accelerates at `a`, spins at ω and accelerates angularly at α (world frame).
void addBodyWrench(const Inertial& body, const Pose& pose, const Eigen::Vector3d& a, const Eigen::Vector3d& w,
                   const Eigen::Vector3d& alpha, Eigen::Ref<Eigen::Vector3d> force,
                   Eigen::Ref<Eigen::Vector3d> moment) {
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d d = r * body.com;
  const Eigen::Vector3d a_com = a + alpha.cross(d) + w.cross(w.cross(d));
  const Eigen::Matrix3d inertia = r * body.inertia * r.transpose();
  const Eigen::Vector3d f = body.mass * a_com;
  force += f;
  moment += inertia * alpha + w.cross(inertia * w) + d.cross(f);
}

}  // namespace

DynamicsData::DynamicsData(const KinematicModel& model)
    : mass_matrix(Eigen::MatrixXd::Zero(model.nq(), model.nq())), tau(Eigen::VectorXd::Zero(model.nq())),
      mass(static_cast<std::size_t>(model.numLinks()), 0.0), first_moment(3, model.numLinks()),
      rotational(static_cast<std::size_t>(model.numLinks()), Eigen::Matrix3d::Zero()),
      angular_velocity(3, model.numLinks()), angular_acceleration(3, model.numLinks()),
      linear_acceleration(3, model.numLinks()), force(3, model.numLinks()), moment(3, model.numLinks()),
      zero_qdd(Eigen::VectorXd::Zero(model.nq())) {}

Eigen::Matrix3d boxInertia(double mass, const Eigen::Vector3d& size) {
  const Eigen::Vector3d s2 = size.cwiseProduct(size);
  return Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()).asDiagonal() * (mass / 12.0);
}

Payload heldPayload(int link, double mass, const Eigen::Matrix3d& inertia, const Pose& pose) {
  return Payload{link, Inertial{mass, pose.translation(), pose.linear() * inertia * pose.linear().transpose()}};
}

void massMatrix(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                const Payload* payload) {
  checkSizes(model, kinematics, "massMatrix");
  const int links = model.numLinks();
  // Each link's own inertia about the world origin, then the composite of its subtree.
  for (int l = 0; l < links; ++l) {
    const auto i = static_cast<std::size_t>(l);
    data.mass[i] = 0.0;
    data.first_moment.col(l).setZero();
    data.rotational[i].setZero();
    const Pose& pose = kinematics.link_pose[i];
    if (const auto& own = model.link(l).inertial)
      addAboutOrigin(*own, pose, data.mass[i], data.first_moment.col(l), data.rotational[i]);
    if (const Inertial* carried = payloadOn(payload, l))
      addAboutOrigin(*carried, pose, data.mass[i], data.first_moment.col(l), data.rotational[i]);
  }
  for (int l = links - 1; l > 0; --l) {
    const auto parent = static_cast<std::size_t>(model.link(l).parent_link);
    data.mass[parent] += at(data.mass, l);
    data.first_moment.col(static_cast<Eigen::Index>(parent)) += data.first_moment.col(l);
    data.rotational[parent] += at(data.rotational, l);
  }

  // M[j][k] = S_jᵀ I_c(j) S_k for every joint k that supports joint j's child link, with S the
  // joint's motion (angular; linear at the world origin).
  const auto motion = [&](const Joint& joint, Eigen::Vector3d& w, Eigen::Vector3d& v) {
    const int j = static_cast<int>(&joint - model.joints().data());
    const Eigen::Vector3d z = kinematics.joint_axis.col(j);
    if (joint.type == JointType::kPrismatic) {
      w.setZero();
      v = z;
    } else {
      w = z;
      v = kinematics.linkPose(joint.child_link).translation().cross(z);
    }
  };
  data.mass_matrix.setZero();
  for (const Joint& joint : model.joints()) {
    if (!joint.movable()) continue;
    const auto l = static_cast<std::size_t>(joint.child_link);
    Eigen::Vector3d w, v;
    motion(joint, w, v);
    const Eigen::Vector3d h = data.first_moment.col(joint.child_link);
    const Eigen::Vector3d angular = data.rotational[l] * w + h.cross(v);  // momentum of the subtree
    const Eigen::Vector3d linear = data.mass[l] * v + w.cross(h);
    for (const int k : model.supportingJoints(joint.child_link)) {
      const Joint& other = model.joint(k);
      Eigen::Vector3d wk, vk;
      motion(other, wk, vk);
      const double entry = joint.multiplier * other.multiplier * (wk.dot(angular) + vk.dot(linear));
      data.mass_matrix(joint.q_index, other.q_index) += entry;
      if (&other != &joint) data.mass_matrix(other.q_index, joint.q_index) += entry;
    }
  }
}

void inverseDynamics(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                     const Eigen::Ref<const Eigen::VectorXd>& qdd, const Eigen::Vector3d& gravity,
                     const Payload* payload) {
  checkSizes(model, kinematics, "inverseDynamics");
  if (!kinematics.has_velocity) throw std::invalid_argument("inverseDynamics: needs forwardKinematics with qd");
  if (qdd.size() != model.nq())
    throw std::invalid_argument("inverseDynamics: qdd has the wrong size: expected " + std::to_string(model.nq()) +
                                ", got " + std::to_string(qdd.size()));
  // Forward: link motions from the base, which accelerates upwards against gravity (so that
  // every body's weight enters as an inertial force).
  data.angular_velocity.col(0).setZero();
  data.angular_acceleration.col(0).setZero();
  data.linear_acceleration.col(0) = -gravity;
  const std::vector<Joint>& joints = model.joints();
  for (std::size_t j = 0; j < joints.size(); ++j) {
    const Joint& joint = joints[j];
    const int p = joint.parent_link, c = joint.child_link;
    const Eigen::Vector3d w = data.angular_velocity.col(p), alpha = data.angular_acceleration.col(p);
    const Eigen::Vector3d r = kinematics.linkPose(c).translation() - kinematics.linkPose(p).translation();
    Eigen::Vector3d a = data.linear_acceleration.col(p) + alpha.cross(r) + w.cross(w.cross(r));
    Eigen::Vector3d w_child = w, alpha_child = alpha;
    if (joint.movable()) {
      const Eigen::Vector3d z = kinematics.joint_axis.col(static_cast<Eigen::Index>(j));
      const double rate = joint.multiplier * kinematics.qd[joint.q_index];
      const double acceleration = joint.multiplier * qdd[joint.q_index];
      if (joint.type == JointType::kPrismatic) {
        a += 2.0 * rate * w.cross(z) + acceleration * z;
      } else {
        w_child += rate * z;
        alpha_child += acceleration * z + rate * w.cross(z);
      }
    }
    data.angular_velocity.col(c) = w_child;
    data.angular_acceleration.col(c) = alpha_child;
    data.linear_acceleration.col(c) = a;
  }
  // Each link's wrench, then backwards: a link's wrench carries its subtree.
  for (int l = 0; l < model.numLinks(); ++l) {
    const Pose& pose = kinematics.linkPose(l);
    data.force.col(l).setZero();
    data.moment.col(l).setZero();
    const Eigen::Vector3d a = data.linear_acceleration.col(l), w = data.angular_velocity.col(l),
                          alpha = data.angular_acceleration.col(l);
    if (const auto& own = model.link(l).inertial)
      addBodyWrench(*own, pose, a, w, alpha, data.force.col(l), data.moment.col(l));
    if (const Inertial* carried = payloadOn(payload, l))
      addBodyWrench(*carried, pose, a, w, alpha, data.force.col(l), data.moment.col(l));
  }
  data.tau.setZero();
  for (std::size_t j = joints.size(); j-- > 0;) {
    const Joint& joint = joints[j];
    const int p = joint.parent_link, c = joint.child_link;
    const Eigen::Vector3d f = data.force.col(c), n = data.moment.col(c);
    if (joint.movable()) {
      const Eigen::Vector3d z = kinematics.joint_axis.col(static_cast<Eigen::Index>(j));
      data.tau[joint.q_index] += joint.multiplier * (joint.type == JointType::kPrismatic ? z.dot(f) : z.dot(n));
    }
    const Eigen::Vector3d r = kinematics.linkPose(c).translation() - kinematics.linkPose(p).translation();
    data.force.col(p) += f;
    data.moment.col(p) += n + r.cross(f);
  }
}

void biasTorques(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                 const Eigen::Vector3d& gravity, const Payload* payload) {
  inverseDynamics(model, kinematics, data, data.zero_qdd, gravity, payload);
}

}  // namespace dcgplan::kinematics
