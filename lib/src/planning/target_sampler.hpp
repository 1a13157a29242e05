#pragma once
// Targets of random controllers (see TargetSampling).

#include <random>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

class TargetSampler {
 public:
  TargetSampler(const control::System& system, TargetSampling mode);

  // A target configuration (all joints) for a random controller from `state`.
  Eigen::VectorXd sample(const control::State& state, std::mt19937_64& rng);

 private:
  Eigen::VectorXd uniform(const control::State& state, std::mt19937_64& rng);
  bool heldObjectTo(const control::State& state, int robot, bool to_goal, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool handOverPose(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool gripperNearObject(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool solve(int robot, const control::IkTarget& target, Eigen::VectorXd& q);

  const control::System& system_;
  TargetSampling mode_;
  std::vector<kinematics::KinematicData> data_;
};

}  // namespace dcgplan::planning
