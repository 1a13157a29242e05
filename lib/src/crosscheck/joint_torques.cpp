#include "joint_torques.hpp"

#include <stdexcept>

namespace dcgplan::crosscheck {

namespace {

constexpr double kGravity = 9.81;
constexpr const char* kPayload = "crosscheck/held_object";

KDL::Frame kdlFrame(const Eigen::Isometry3d& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  return KDL::Frame(KDL::Rotation(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2)),
                    KDL::Vector(pose.translation().x(), pose.translation().y(), pose.translation().z()));
}

}  // namespace

JointTorques::JointTorques(const StoredRobot& robot, double object_mass, const Eigen::Vector3d& object_size)
    : robot_(robot), mass_(object_mass), size_(object_size) {
  const Eigen::Vector3d down =
      poseOf(robot.stored().base_pose).linear().transpose() * Eigen::Vector3d(0.0, 0.0, -kGravity);
  gravity_ = KDL::Vector(down.x(), down.y(), down.z());
  free_ = std::make_unique<KDL::TreeIdSolver_RNE>(robot.tree(), gravity_);
}

// A copy of the tree with the cube as one more segment on the tool link, and its solver. Made
// again only when the grasp changes (a new grasp, or rounding within one).
void JointTorques::hold(const Eigen::Isometry3d& grasp) {
  if (held_grasp_ && held_grasp_->isApprox(grasp, 1e-12)) return;
  held_.reset();
  held_tree_ = robot_.tree();
  const Eigen::Vector3d s2 = size_.cwiseProduct(size_);
  const KDL::RotationalInertia box(mass_ / 12.0 * (s2.y() + s2.z()), mass_ / 12.0 * (s2.x() + s2.z()),
                                   mass_ / 12.0 * (s2.x() + s2.y()), 0.0, 0.0, 0.0);
  const KDL::Segment cube(kPayload, KDL::Joint(KDL::Joint::None), kdlFrame(grasp),
                          KDL::RigidBodyInertia(mass_, KDL::Vector::Zero(), box));
  const std::string& tool = robot_.links()[static_cast<std::size_t>(robot_.toolLink())].name;
  if (!held_tree_.addSegment(cube, tool)) throw std::logic_error("KDL refused the held cube on " + tool);
  held_ = std::make_unique<KDL::TreeIdSolver_RNE>(held_tree_, gravity_);
  held_grasp_ = grasp;
}

Eigen::VectorXd JointTorques::at(const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& u,
                                 const std::optional<Eigen::Isometry3d>& grasp) {
  robot_.kdlJoints(q, q_, false);
  robot_.kdlJoints(qd, qd_, true);
  robot_.kdlJoints(u, qdd_, true);
  tau_.resize(q_.rows());
  KDL::TreeIdSolver_RNE* solver = free_.get();
  if (grasp && robot_.toolLink() >= 0) {
    hold(*grasp);
    solver = held_.get();
  }
  if (solver->CartToJnt(q_, qd_, qdd_, KDL::WrenchMap{}, tau_) < 0)
    throw std::logic_error("KDL's inverse dynamics failed");
  return robot_.coordinateTorques(tau_);
}

}  // namespace dcgplan::crosscheck
