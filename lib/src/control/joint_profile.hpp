#pragma once
// A straight line in joint space from a start to a target configuration, timed so that the joint
// that needs longest moves at its velocity and acceleration bounds (a trapezoid in the path
// parameter, the same for all joints: every joint starts and stops together). The random
// controller tracks it instead of pulling at the target with a PD law, whose exponential
// approach spends most of a motion in its tail.

#include <Eigen/Core>

namespace dcgplan::control {

class JointProfile {
 public:
  struct Point {
    Eigen::VectorXd q, qd, qdd;
  };

  // `velocity` and `acceleration`: the bounds per joint (> 0) the profile keeps.
  JointProfile(const Eigen::VectorXd& start, const Eigen::VectorXd& target, const Eigen::VectorXd& velocity,
               const Eigen::VectorXd& acceleration);

  double duration() const { return duration_; }
  // At `t` seconds from the start (before 0: the start, after the duration: the target at rest).
  void at(double t, Point& out) const;

 private:
  Eigen::VectorXd start_, target_, delta_;
  double accel_ = 0.0;     // of the path parameter s in [0, 1], 1/s^2
  double cruise_ = 0.0;    // its largest rate, 1/s
  double t_accel_ = 0.0;   // s spent accelerating (and as long braking)
  double t_cruise_ = 0.0;  // s at the cruise rate
  double duration_ = 0.0;
};

}  // namespace dcgplan::control
