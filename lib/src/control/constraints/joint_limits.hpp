#pragma once
// Joint limits as bounds on the accelerations: every joint stays inside its position limits (less
// a margin), braking in time at a fraction of its acceleration limit, and within its velocity and
// acceleration limits. The controller fails when a joint is outside its limits all the same.

#include "constraint_model.hpp"

namespace dcgplan::control {

struct JointLimitsData : ConstraintData {};

class JointLimits final : public ModelWithData<JointLimitsData> {
 public:
  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  std::optional<Outcome> violation(const StepContext& context, const ConstraintData& data) const override;
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override;
};

}  // namespace dcgplan::control
