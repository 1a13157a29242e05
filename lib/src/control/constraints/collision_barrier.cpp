#include "collision_barrier.hpp"
#include "dcgplan/core/index.hpp"

namespace dcgplan::control {

std::unique_ptr<ConstraintData> CollisionBarrier::createData(const System& system) const {
  return std::make_unique<CollisionBarrierData>(system.numJoints(), max_pairs_);
}

double CollisionBarrier::slackWeight() const { return tuning::kCollisionSlackWeight; }

void CollisionBarrier::calc(const StepContext& context, ConstraintData& model_data) const {
  CollisionBarrierData& d = data(model_data);
  const Worker::Impl& w = context.evaluation;
  d.count = 0;
  for (std::size_t i = 0; i < w.pair_count; ++i) {
    const geometry::PairDistance& pair = w.pairs[i];
    const Eigen::Vector3d& n = pair.result.normal;
    w.pointTerms(context.state, pair.a, pair.result.point_a, d.point_a);
    w.pointTerms(context.state, pair.b, pair.result.point_b, d.point_b);
    d.jacobian_difference.noalias() = d.point_a.jacobian - d.point_b.jacobian;
    auto row = d.rows.row(d.count);
    row.noalias() = n.transpose() * d.jacobian_difference;
    if (row.cwiseAbs().maxCoeff() < 1e-12) continue;  // nothing the robots can do about it
    d.distance[d.count] = pair.result.distance;
    d.margin[d.count] = w.requiredMargin(pair.a, pair.b, target_surface_);
    d.rate[d.count] = n.dot(d.point_a.velocity - d.point_b.velocity);
    d.drift[d.count] = n.dot(d.point_a.bias - d.point_b.bias);
    at(d.pair, d.count) = i;
    ++d.count;
  }
}

std::optional<Outcome> CollisionBarrier::violation(const StepContext& context, const ConstraintData&) const {
  if (context.evaluation.smallestDistance() < tuning::kFailDistance) return Outcome::kCollision;
  return std::nullopt;
}

void CollisionBarrier::addToQp(const StepContext& context, ConstraintData& model_data, StepQp& qp) const {
  const CollisionBarrierData& d = data(model_data);
  const double kp = context.params.kp, kd = context.params.kd;
  for (int k = 0; k < d.count; ++k) {
    const int r = qp.addRow();
    qp.A.row(r).head(qp.joints) = d.rows.row(k);
    qp.A(r, firstSlack()) = 1.0;  // the shared barrier slack
    qp.lA[r] = -kp * (d.distance[k] - d.margin[k]) - kd * d.rate[k] - d.drift[k];
    qp.uA[r] = std::numeric_limits<double>::infinity();
  }
  qp.lb[firstSlack()] = 0.0;  // the barrier slack only relaxes
}

ResidualTerms CollisionBarrier::residualTerms(const StepContext& context, const ConstraintData& model_data) const {
  const CollisionBarrierData& d = data(model_data);
  const Worker::Impl& w = context.evaluation;
  ResidualTerms terms;
  for (int k = 0; k < d.count; ++k) {
    const geometry::PairDistance& pair = w.pairs[at(d.pair, k)];
    const auto& scene = *context.system.sceneDescription();
    terms.labels.push_back(scene.body(pair.a).name + " and " + scene.body(pair.b).name);
  }
  terms.value = d.distance.head(d.count);
  terms.rate = d.rate.head(d.count);
  terms.jacobian = d.rows.topRows(d.count);
  terms.drift = Eigen::VectorXd::Constant(d.count, std::numeric_limits<double>::quiet_NaN());
  terms.kinks = true;  // polytopes: where the closest features change
  return terms;
}

}  // namespace dcgplan::control
