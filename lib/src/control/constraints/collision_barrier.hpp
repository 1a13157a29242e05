#pragma once
// Collision barriers (docs/planner.md): for every body pair the distance query reports within the
// activation distance, the distance's second derivative keeps it above its margin,
//   n·(J_a - J_b) u + s >= -Kp (d - d_min) - Kd ḋ - n·(a_a - a_b),
// with one slack s >= 0 shared by all pairs, weighted heavily, so that the QP stays feasible when
// two barriers conflict; the controller fails when a distance falls below kFailDistance.

#include "constraint_model.hpp"

namespace dcgplan::control {

struct CollisionBarrierData : ConstraintData {
  explicit CollisionBarrierData(int joints) : jacobian_a(3, joints), jacobian_b(3, joints), row(joints) {}
  Eigen::MatrixXd jacobian_a, jacobian_b;  // 3 x J: witness-point Jacobians of a pair
  Eigen::RowVectorXd row;
  Eigen::Vector3d velocity_a, velocity_b, bias_a, bias_b;
};

class CollisionBarrier final : public ModelWithData<CollisionBarrierData> {
 public:
  // `target_surface`: the surface a placement puts the cube on (the cube may touch it), or -1.
  explicit CollisionBarrier(int target_surface) : target_surface_(target_surface) {}

  int slackCount() const override { return 1; }
  double slackWeight() const override;
  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  std::optional<Outcome> violation(const StepContext& context, const ConstraintData& data) const override;
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override;

 private:
  int target_surface_;
};

}  // namespace dcgplan::control
