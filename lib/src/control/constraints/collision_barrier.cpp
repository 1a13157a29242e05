#include "collision_barrier.hpp"

namespace dcgplan::control {

std::unique_ptr<ConstraintData> CollisionBarrier::createData(const System& system) const {
  return std::make_unique<CollisionBarrierData>(system.numJoints());
}

double CollisionBarrier::slackWeight() const { return kCollisionSlackWeight; }

std::optional<Outcome> CollisionBarrier::violation(const StepContext& context, const ConstraintData&) const {
  if (context.worker.smallestDistance() < kFailDistance) return Outcome::kCollision;
  return std::nullopt;
}

void CollisionBarrier::addToQp(const StepContext& context, ConstraintData& model_data, StepQp& qp) const {
  CollisionBarrierData& d = data(model_data);
  Worker::Impl& w = context.worker;
  const int J = qp.joints;
  const double kp = context.params.kp, kd = context.params.kd;
  for (std::size_t i = 0; i < w.pair_count; ++i) {
    const geometry::PairDistance& pair = w.pairs[i];
    const Eigen::Vector3d& n = pair.result.normal;
    w.pointTerms(context.state, pair.a, pair.result.point_a, d.point_a);
    w.pointTerms(context.state, pair.b, pair.result.point_b, d.point_b);
    d.jacobian_difference.noalias() = d.point_a.jacobian - d.point_b.jacobian;
    d.row.noalias() = n.transpose() * d.jacobian_difference;
    if (d.row.cwiseAbs().maxCoeff() < 1e-12) continue;  // nothing the robots can do about it
    const double d_min = w.requiredMargin(pair.a, pair.b, target_surface_);
    const double d_dot = n.dot(d.point_a.velocity - d.point_b.velocity);
    const int r = qp.addRow();
    qp.A.row(r).head(J) = d.row;
    qp.A(r, firstSlack()) = 1.0;  // the shared barrier slack
    qp.lA[r] = -kp * (pair.result.distance - d_min) - kd * d_dot - n.dot(d.point_a.bias - d.point_b.bias);
    qp.uA[r] = std::numeric_limits<double>::infinity();
  }
  qp.lb[firstSlack()] = 0.0;  // the barrier slack only relaxes
}

}  // namespace dcgplan::control
