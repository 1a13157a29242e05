#include "joint_profile.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace dcgplan::control {

JointProfile::JointProfile(const Eigen::VectorXd& start, const Eigen::VectorXd& target, const Eigen::VectorXd& velocity,
                           const Eigen::VectorXd& acceleration)
    : start_(start), target_(target), delta_(target - start) {
  // The path parameter's bounds are those of the joint with the largest share of each.
  double rate = std::numeric_limits<double>::infinity(), accel = std::numeric_limits<double>::infinity();
  for (Eigen::Index i = 0; i < delta_.size(); ++i) {
    const double distance = std::abs(delta_[i]);
    if (distance < 1e-12) continue;
    rate = std::min(rate, velocity[i] / distance);
    accel = std::min(accel, acceleration[i] / distance);
  }
  if (!std::isfinite(rate) || !std::isfinite(accel)) return;  // already there
  accel_ = accel;
  if (rate * rate / accel >= 1.0) {  // no time to reach the cruise rate: accelerate, then brake
    t_accel_ = std::sqrt(1.0 / accel);
    cruise_ = accel * t_accel_;
  } else {
    cruise_ = rate;
    t_accel_ = rate / accel;
    t_cruise_ = (1.0 - rate * t_accel_) / rate;
  }
  duration_ = 2.0 * t_accel_ + t_cruise_;
}

void JointProfile::at(double t, Point& out) const {
  double s = 1.0, sd = 0.0, sdd = 0.0;
  if (t <= 0.0) {
    s = 0.0;
  } else if (t < t_accel_) {
    s = 0.5 * accel_ * t * t;
    sd = accel_ * t;
    sdd = accel_;
  } else if (t < t_accel_ + t_cruise_) {
    s = 0.5 * accel_ * t_accel_ * t_accel_ + cruise_ * (t - t_accel_);
    sd = cruise_;
  } else if (t < duration_) {
    const double left = duration_ - t;
    s = 1.0 - 0.5 * accel_ * left * left;
    sd = accel_ * left;
    sdd = -accel_;
  } else {
    out.q = target_;  // exactly, not start + delta
    out.qd.setZero(delta_.size());
    out.qdd.setZero(delta_.size());
    return;
  }
  out.q = start_ + s * delta_;
  out.qd = sd * delta_;
  out.qdd = sdd * delta_;
}

}  // namespace dcgplan::control
