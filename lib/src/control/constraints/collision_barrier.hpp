#pragma once
// Collision barriers (docs/planner.md): for every body pair the distance query reports within the
// activation distance, the distance's second derivative keeps it above its margin,
//   n·(J_a - J_b) u + s >= -Kp (d - d_min) - Kd ḋ - n·(a_a - a_b),
// with one slack s >= 0 shared by all pairs, weighted heavily, so that the QP stays feasible when
// two barriers conflict; the controller fails when a distance falls below kFailDistance.

#include "constraint_model.hpp"

namespace dcgplan::control {

struct CollisionBarrierData : ConstraintData {
  explicit CollisionBarrierData(int joints)
      : point_a(joints), point_b(joints), jacobian_difference(3, joints), row(joints) {}
  PointTerms point_a, point_b;                // the witness points of a pair
  Eigen::MatrixXd jacobian_difference;        // 3 x J
  Eigen::RowVectorXd row;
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
