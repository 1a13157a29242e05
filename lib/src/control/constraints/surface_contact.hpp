#pragma once
// The contact of a resting cube with its surface: the cube moves with the surface's velocity (a
// belt carries it; Worker::Impl::evaluate gives it that twist) and is lost when it leaves the
// surface's extent (the end of the belt). No rows: the robots cannot act on a resting cube.

#include "constraint_model.hpp"

namespace dcgplan::control {

struct SurfaceContactData : ConstraintData {};

class SurfaceContact final : public ModelWithData<SurfaceContactData> {
 public:
  explicit SurfaceContact(int surface) : surface_(surface) {}

  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  std::optional<Outcome> violation(const StepContext& context, const ConstraintData& data) const override;
  void advance(const System& system, State& state, double dt) const override;

 private:
  int surface_;
};

}  // namespace dcgplan::control
