#pragma once
// Noisy sensing of the cube (dcgplan execute --perturb sensing=S): the error of the controllers'
// estimate of its position, step by step.

#include <Eigen/Core>
#include <cstdint>
#include <random>

namespace dcgplan::control {

// Each control step a measurement with Gaussian noise of `sigma` m per axis; the estimate moves
// `gain` of the way to it (a first-order filter, the cube's motion with its surface predicted, so
// that only the errors are filtered). The estimate's error is then stationary with a standard
// deviation of sigma * sqrt(gain / (2 - gain)) per axis; gain 1 gives the raw measurements.
class SensingNoise {
 public:
  SensingNoise() = default;
  SensingNoise(double sigma, std::uint64_t seed, double gain) : sigma_(sigma), gain_(gain), rng_(seed) {}

  bool active() const { return sigma_ > 0.0; }
  // The estimate's error after the next measurement (the first one is taken as it is).
  const Eigen::Vector3d& next() {
    for (int axis = 0; axis < 3; ++axis) {
      const double measured = sigma_ * normal_(rng_);
      error_[axis] = started_ ? error_[axis] + gain_ * (measured - error_[axis]) : measured;
    }
    started_ = true;
    return error_;
  }

 private:
  double sigma_ = 0.0, gain_ = 1.0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> normal_{0.0, 1.0};
  Eigen::Vector3d error_ = Eigen::Vector3d::Zero();
  bool started_ = false;
};

}  // namespace dcgplan::control
