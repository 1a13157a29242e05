#pragma once
// Rigid-body dynamics of one robot from its URDF inertials: the joint-space mass matrix M(q)
// (composite rigid body algorithm) and the joint torques τ = M(q) q̈ + h(q, q̇) (recursive
// Newton–Euler), with h = C(q, q̇) q̇ + g(q) the bias torques.
//
// Both run on a KinematicData after forwardKinematics(model, data, q, qd, base): they use its
// world poses and joint axes, and work in the world frame (gravity is a world vector, so a tilted
// base needs nothing special). Fixed and locked joints carry their links' masses to their parent;
// a mimic joint's torque is charged to the coordinate it follows, times its multiplier. The base
// is fixed: its own mass does not enter. Nothing here allocates after DynamicsData is built.

#include <Eigen/Core>
#include <vector>

#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::kinematics {

inline const Eigen::Vector3d kStandardGravity(0.0, 0.0, -9.81);

// A rigid mass carried by one link, such as a held object: its inertial in that link's frame.
struct Payload {
  int link = -1;  // -1: none
  Inertial inertial;
};

// The inertia of a uniform box of `mass` and edge lengths `size` about its centre, in its axes.
Eigen::Matrix3d boxInertia(double mass, const Eigen::Vector3d& size);

// A body of `mass` and `inertia` (about its centre of mass, in its axes) whose centre of mass and
// axes are at `pose` in the frame of `link`: a held object.
Payload heldPayload(int link, double mass, const Eigen::Matrix3d& inertia, const Pose& pose);

// Results and scratch of the dynamics algorithms for one model.
struct DynamicsData {
  explicit DynamicsData(const KinematicModel& model);

  Eigen::MatrixXd mass_matrix;  // nq x nq, after massMatrix()
  Eigen::VectorXd tau;          // nq, after inverseDynamics() / biasTorques()

  // Scratch, per link, world frame.
  std::vector<double> mass;                 // composite or own mass
  Eigen::Matrix3Xd first_moment;            // mass times centre of mass (about the world origin)
  std::vector<Eigen::Matrix3d> rotational;  // inertia about the world origin
  Eigen::Matrix3Xd angular_velocity, angular_acceleration, linear_acceleration;  // of the link origin
  Eigen::Matrix3Xd force, moment;  // the wrench the parent exerts (moment about the link origin)
  Eigen::VectorXd zero_qdd;
};

// M(q) into data.mass_matrix. `payload` (if any) is added to its link.
void massMatrix(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                const Payload* payload = nullptr);

// τ = M(q) q̈ + C(q, q̇) q̇ + g(q) into data.tau (needs forwardKinematics with qd). The world
// `gravity` acts on every link (and the payload).
void inverseDynamics(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                     const Eigen::Ref<const Eigen::VectorXd>& qdd, const Eigen::Vector3d& gravity = kStandardGravity,
                     const Payload* payload = nullptr);

// h(q, q̇) = C(q, q̇) q̇ + g(q) into data.tau: inverseDynamics with q̈ = 0.
void biasTorques(const KinematicModel& model, const KinematicData& kinematics, DynamicsData& data,
                 const Eigen::Vector3d& gravity = kStandardGravity, const Payload* payload = nullptr);

}  // namespace dcgplan::kinematics
