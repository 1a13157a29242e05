#pragma once
// Shared helpers of the kinematics tests: seeded random configurations and numerical derivatives
// of forward kinematics (central differences), used as the reference for Jacobians and J̇q̇.

#include <Eigen/Geometry>
#include <random>
#include <string>

#include "arm_urdf.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::kinematics::test {

inline std::string sourcePath(const std::string& relative) { return std::string(DCGPLAN_SOURCE_DIR) + "/" + relative; }
inline std::string robotsPath(const std::string& relative) { return std::string(DCGPLAN_ROBOTS_DIR) + "/" + relative; }

inline std::string armUrdf() { return ::dcgplan::test::kArmUrdf; }
inline std::string pandaUrdf() { return robotsPath("example-robot-data/robots/panda_description/urdf/panda.urdf"); }
inline std::string iiwaUrdf() { return robotsPath("kuka_iiwa/model.urdf"); }

// Uniform inside the position limits; continuous joints in [-pi, pi].
inline Eigen::VectorXd randomConfiguration(const KinematicModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    double lo = model.positionLower()[i], hi = model.positionUpper()[i];
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = -M_PI;
      hi = M_PI;
    }
    q[i] = std::uniform_real_distribution<double>(lo, hi)(rng);
  }
  return q;
}

inline Eigen::VectorXd randomVelocity(const KinematicModel& model, std::mt19937& rng, double scale = 1.0) {
  Eigen::VectorXd qd(model.nq());
  for (int i = 0; i < model.nq(); ++i) qd[i] = std::uniform_real_distribution<double>(-scale, scale)(rng);
  return qd;
}

// World pose of `link` at q (base identity unless given).
inline Pose linkPose(const KinematicModel& model, int link, const Eigen::VectorXd& q,
                     const Pose& base = Pose::Identity()) {
  KinematicData data(model);
  forwardKinematics(model, data, q, base);
  return data.link_pose[static_cast<std::size_t>(link)];
}

// Rotation vector w with R_plus * R_minus^T = exp([w]).
inline Eigen::Vector3d rotationDifference(const Eigen::Matrix3d& r_plus, const Eigen::Matrix3d& r_minus) {
  const Eigen::AngleAxisd aa(Eigen::Matrix3d(r_plus * r_minus.transpose()));
  return aa.angle() * aa.axis();
}

// Twist (linear of the link-fixed point p_link, angular) along the path q(t) = q + t*qd at t = 0,
// by central differences of forward kinematics.
inline Vector6d numericalTwist(const KinematicModel& model, int link, const Eigen::Vector3d& p_link,
                               const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Pose& base, double h) {
  const Pose plus = linkPose(model, link, q + h * qd, base);
  const Pose minus = linkPose(model, link, q - h * qd, base);
  Vector6d twist;
  twist.head<3>() = (plus * p_link - minus * p_link) / (2 * h);
  twist.tail<3>() = rotationDifference(plus.linear(), minus.linear()) / (2 * h);
  return twist;
}

// 6 x nq Jacobian of the link-fixed point p_link by central differences, column by column.
inline Matrix6Xd numericalJacobian(const KinematicModel& model, int link, const Eigen::Vector3d& p_link,
                                   const Eigen::VectorXd& q, const Pose& base = Pose::Identity(), double h = 1e-6) {
  Matrix6Xd J(6, model.nq());
  for (int k = 0; k < model.nq(); ++k) {
    J.col(k) = numericalTwist(model, link, p_link, q, Eigen::VectorXd::Unit(model.nq(), k), base, h);
  }
  return J;
}

// Acceleration of the link-fixed point along q(t) = q + t*qd (qdd = 0) at t = 0, i.e. J̇ qd, by
// central differences: linear part as a second difference of the position, angular part as the
// central difference of the (numerical) angular velocity.
inline Vector6d numericalBiasAcceleration(const KinematicModel& model, int link, const Eigen::Vector3d& p_link,
                                          const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                          const Pose& base = Pose::Identity(), double h = 1e-4) {
  const Eigen::Vector3d x_plus = linkPose(model, link, q + h * qd, base) * p_link;
  const Eigen::Vector3d x_zero = linkPose(model, link, q, base) * p_link;
  const Eigen::Vector3d x_minus = linkPose(model, link, q - h * qd, base) * p_link;
  const double inner = 1e-5;
  const Vector6d twist_plus = numericalTwist(model, link, p_link, q + h * qd, qd, base, inner);
  const Vector6d twist_minus = numericalTwist(model, link, p_link, q - h * qd, qd, base, inner);
  Vector6d acc;
  acc.head<3>() = (x_plus - 2 * x_zero + x_minus) / (h * h);
  acc.tail<3>() = (twist_plus.tail<3>() - twist_minus.tail<3>()) / (2 * h);
  return acc;
}

// Checks J and J̇q̇ of every link (at its origin and at an offset point) against central
// differences at `samples` random configurations; returns the largest deviations.
struct DerivativeErrors {
  double jacobian = 0.0;
  double bias = 0.0;
  double velocity = 0.0;  // |pointVelocity - J qd|
};

inline DerivativeErrors checkDerivatives(const KinematicModel& model, std::mt19937& rng, int samples,
                                         const Pose& base) {
  DerivativeErrors worst;
  KinematicData data(model);
  Matrix6Xd J(6, model.nq());
  const Eigen::Vector3d offsets[] = {Eigen::Vector3d::Zero(), Eigen::Vector3d(0.07, -0.04, 0.11)};
  for (int s = 0; s < samples; ++s) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    const Eigen::VectorXd qd = randomVelocity(model, rng);
    forwardKinematics(model, data, q, qd, base);
    for (int link = 0; link < model.numLinks(); ++link) {
      for (const Eigen::Vector3d& p : offsets) {
        pointJacobian(model, data, link, p, PointFrame::kLink, J);
        worst.jacobian =
            std::max(worst.jacobian, (J - numericalJacobian(model, link, p, q, base)).cwiseAbs().maxCoeff());
        const Vector6d bias = pointBiasAcceleration(model, data, link, p, PointFrame::kLink);
        worst.bias =
            std::max(worst.bias, (bias - numericalBiasAcceleration(model, link, p, q, qd, base)).cwiseAbs().maxCoeff());
        const Vector6d twist = pointVelocity(model, data, link, p, PointFrame::kLink);
        worst.velocity = std::max(worst.velocity, (twist - J * qd).cwiseAbs().maxCoeff());
      }
    }
  }
  return worst;
}

inline Pose someBasePose() {
  Pose base = Pose::Identity();
  base.translation() = Eigen::Vector3d(-0.55, 0.2, 0.05);
  base.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, -0.3, 1.0).normalized()).toRotationMatrix();
  return base;
}

}  // namespace dcgplan::kinematics::test
