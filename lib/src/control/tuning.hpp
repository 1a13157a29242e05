#pragma once
// Tuning of the controllers that is not a scenario parameter (docs/planner.md gives the reasoning).

#include "dcgplan/control/inverse_kinematics.hpp"

namespace dcgplan::control::tuning {

inline constexpr double kPreGraspDistance = 0.08;          // m out along the approach axis, at least
inline constexpr double kPreGraspFingerClearance = 0.025;  // m between fingertips and face at pre-grasp
inline constexpr double kPreGraspTolerance = 0.004;        // m, then the straight final approach starts
inline constexpr double kPreGraspAngleTolerance = 0.05;
inline constexpr double kMaxPositionError = 0.08;                // m: PD errors are clamped so approaches are
inline constexpr double kMaxAngleError = 0.4;                    // rad  straight and speeds bounded (Kp/Kd * max)
inline constexpr double kSlackWeight = 1e4;                      // target-mode rows, relative to the input weight 1
inline constexpr double kCollisionSlackWeight = 1e7;             // one slack on all barriers keeps the QP feasible
inline constexpr double kFailDistance = -0.0008;                 // m: below this a controller fails (verify: -1 mm)
inline constexpr double kPlacementContactMargin = -0.0005;       // m: the cube may touch the surface it goes onto
inline constexpr double kMaxPlacementTilt = 1.5707963267948966;  // rad: the face to go down must not point up
inline constexpr double kMaxPlacementAcceleration = 8.0;         // m/s^2 the descent's PD asks for at most
inline constexpr double kPlacementHeightTolerance = 0.00025;     // m, switch into a placement mode
inline constexpr double kPlacementTiltTolerance = 0.0044;        // rad (0.25 degrees)
inline constexpr double kPlacementVelocityTolerance = 0.0008;    // m/s
inline constexpr double kJointKp = 25.0, kJointKd = 10.0;        // a timed random motion's tracking PD
inline constexpr double kPullKp = 100.0, kPullKd = 20.0;         // the PD pull at a random target: critically
                                                                 //   damped at 10 rad/s
inline constexpr double kProfileVelocityFraction = 0.9;          // of the limits, the timed random motion's
inline constexpr double kProfileAccelerationFraction = 0.5;      //   bounds (room for barriers and braking)
inline constexpr double kTransitionDamping = 4.0;                // 1/s, reference -kd qd in transitions
inline constexpr double kLimitMargin = 0.01;                     // rad kept from joint position limits
inline constexpr double kPrismaticLimitMargin = 0.0005;          // m kept from a prismatic joint's limits
inline constexpr double kFingerTolerance = 0.0005;               // m (rad): moving fingers where they are sent
inline constexpr double kFingerVelocityTolerance = 0.005;        // m/s (rad/s), and at rest there
inline constexpr double kBrakingFraction = 0.5;                  // of the acceleration limit, for braking
inline constexpr double kHopelessWindow = 0.5;                   // s
inline constexpr double kHopelessShrink = 0.9;                   // residual must fall below this fraction
inline constexpr double kStallWindow = 0.5;                      // s
inline constexpr double kStallShrink = 0.99;                // a random motion's error must fall below this fraction
inline constexpr double kConvergedJointError = 0.01;        // rad, a timed random motion
inline constexpr double kConvergedJointVelocity = 0.02;     // rad/s
inline constexpr double kPullConvergedJointError = 0.05;    // rad, the PD pull: its exponential tail
inline constexpr double kPullConvergedJointVelocity = 0.5;  //   (about Kd/2 times the error) is cut

inline constexpr double kGoalYawMargin = 0.05;     // rad: with a goal margin, the goal's yaw range shrunk by this
inline constexpr double kDistanceAccuracy = 1e-5;  // m, of the barriers' signed distances
inline const IkOptions kReachCheck{60, 2e-3, 0.02, 0.05, 0.02};

}  // namespace dcgplan::control::tuning
