#pragma once
// Collision barriers (docs/planner.md): for every body pair the distance query reports within the
// activation distance, the distance's second derivative keeps it above its margin,
//   n·(J_a - J_b) u + s >= -Kp (d - d_min) - Kd ḋ - n·(a_a - a_b),
// with one slack s >= 0 shared by all pairs, weighted heavily, so that the QP stays feasible when
// two barriers conflict; the controller fails when a distance falls below kFailDistance. The
// normal n is taken as fixed over the step: the drift leaves out the terms of its rotation.

#include "constraint_model.hpp"

namespace dcgplan::control {

struct CollisionBarrierData : ConstraintData {
  CollisionBarrierData(int joints, std::size_t max_pairs)
      : point_a(joints), point_b(joints), jacobian_difference(3, joints),
        rows(static_cast<Eigen::Index>(max_pairs), joints), distance(rows.rows()), margin(rows.rows()),
        rate(rows.rows()), drift(rows.rows()), pair(max_pairs) {}
  PointTerms point_a, point_b;          // the witness points of a pair (scratch)
  Eigen::MatrixXd jacobian_difference;  // 3 x J (scratch)
  // One entry per pair the robots can act on (the first `count`), in the order of the query.
  int count = 0;
  Eigen::MatrixXd rows;                           // n·(J_a - J_b): the Jacobian of the signed distance
  Eigen::VectorXd distance, margin, rate, drift;  // d, d_min, ḋ, n·(a_a - a_b)
  std::vector<std::size_t> pair;                  // the pair of the distance query
};

class CollisionBarrier final : public ModelWithData<CollisionBarrierData> {
 public:
  // `target_surface`: the surface a placement puts the cube on (the cube may touch it), or -1;
  // `max_pairs`: how many pairs the distance query can report.
  CollisionBarrier(int target_surface, std::size_t max_pairs)
      : target_surface_(target_surface), max_pairs_(max_pairs) {}

  int slackCount() const override { return 1; }
  double slackWeight() const override;
  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  void calc(const StepContext& context, ConstraintData& data) const override;
  std::optional<Outcome> violation(const StepContext& context, const ConstraintData& data) const override;
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override;
  // One component per row: the pair's signed distance (its drift left out: n is taken as fixed).
  ResidualTerms residualTerms(const StepContext& context, const ConstraintData& data) const override;

 private:
  int target_surface_;
  std::size_t max_pairs_;
};

}  // namespace dcgplan::control
