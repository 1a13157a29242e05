#pragma once
// Targets of random controllers (see TargetSampling).

#include <optional>
#include <random>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/geometry/distance.hpp"
#include "dcgplan/planning/planner.hpp"

namespace dcgplan::planning {

class TargetSampler {
 public:
  // `worker` checks uniform targets against their mode (its buffers are overwritten).
  TargetSampler(const control::System& system, TargetSampling mode, InformedTargets parts, control::Worker& worker);

  // A target configuration (all joints) for a random controller from `state`; none when no
  // uniform draw satisfied the mode.
  std::optional<Eigen::VectorXd> sample(const control::State& state, std::mt19937_64& rng);

  std::int64_t drawn() const { return drawn_; }        // uniform configurations drawn
  std::int64_t rejected() const { return rejected_; }  // ... of which violated their mode

 private:
  std::optional<Eigen::VectorXd> drawTarget(const control::State& state, std::mt19937_64& rng);
  // The paper's target: every robot's joints uniform within the limits, drawn again until the
  // configuration satisfies the mode (control::satisfiesMode).
  std::optional<Eigen::VectorXd> uniformInMode(const control::State& state, std::mt19937_64& rng);
  // The informed sampler's fallback: a random non-empty subset of the robots moves to uniform
  // joint values, the others hold still; not checked (the barriers keep the motion valid).
  Eigen::VectorXd uniformSubset(const control::State& state, std::mt19937_64& rng);
  bool placeHeldObject(const control::State& state, int robot, const Eigen::Vector2d& xy, const SurfaceSpec& surface,
                       bool for_goal, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool heldObjectToGoal(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  // An enclosed goal (a shelf under a board, a slot): the way in is straight, from a side the
  // object and the hand can leave by (docs/planner.md, "Approaches from the free side").
  bool heldObjectIntoEnclosure(const control::State& state, int robot, const Eigen::Vector2d& xy,
                               const SurfaceSpec& surface, std::mt19937_64& rng, Eigen::VectorXd& q);
  // Whether the held object (at `object`) and the hand holding it (`tool_in_object`) stay clear
  // of the obstacles at every step of `step` from there, `steps` steps.
  // (`carrying` false: the hand alone, at `object` * `tool_in_object`.)
  bool sweepsFree(int robot, const Pose& object, const Pose& tool_in_object, const Eigen::Vector3d& step, int steps,
                  bool carrying = true);
  // How far along the horizontal `direction` the held object and the hand go from `object`
  // until they could rise freely (out of the enclosure); none when an obstacle is in the way.
  std::optional<double> wayOut(int robot, const Pose& object, const Pose& tool_in_object,
                               const Eigen::Vector3d& direction, bool carrying = true);
  // Whether the box at `box` meets an obstacle when lifted straight up by kOpenHeadroom.
  bool enclosedAbove(const Pose& box);
  bool gripperIntoEnclosure(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool heldObjectToRelay(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  const SurfaceSpec* surfaceUnder(const Eigen::Vector2d& xy) const;
  bool canHandOver(const control::State& state, int holder) const;
  bool handOverPose(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  int faceForTaker(const Pose& grasp, const control::RobotSystem& holder, const control::RobotSystem& taker,
                   AxisSet busy, std::mt19937_64& rng) const;
  bool gripperNearObject(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q);
  bool solve(int robot, const control::IkTarget& target, Eigen::VectorXd& q);
  // A whole orientation is harder to reach from afar: from the node's configuration, else from
  // the start's.
  bool solveFromHereOrStart(int robot, const control::IkTarget& target, Eigen::VectorXd& q);

  // Where a hand-over can happen, from the scenario alone: inside every robot's reach, above the
  // surfaces, with room for the cube and an approaching gripper between the obstacles.
  bool sampleHandOverPoint(const control::State& state, const control::RobotSystem& holder,
                           const control::RobotSystem& taker, std::mt19937_64& rng, Eigen::Vector3d& point);

  struct Reach {
    Eigen::Vector3d shoulder;  // world position of the second joint on the way to the tool
    double radius = 0.0;       // upper bound of the tool's distance from the shoulder
  };

  const control::System& system_;
  TargetSampling mode_;
  InformedTargets parts_;
  control::Worker& worker_;
  std::int64_t drawn_ = 0, rejected_ = 0;
  std::vector<kinematics::KinematicData> data_;
  std::vector<Reach> reach_;  // per robot
  double highest_surface_ = 0.0;
  bool goal_enclosed_ = false;  // the box in the middle of the goal region cannot be lifted straight out
  std::vector<geometry::ConvexShape> obstacles_;
  std::vector<Pose> obstacle_poses_;
  std::vector<Eigen::Vector3d> obstacle_sides_;  // their frames' axes, both ways, each once
  geometry::DistanceSolver distance_;
};

}  // namespace dcgplan::planning
