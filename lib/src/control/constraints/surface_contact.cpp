#include "surface_contact.hpp"

namespace dcgplan::control {

std::unique_ptr<ConstraintData> SurfaceContact::createData(const System&) const {
  return std::make_unique<SurfaceContactData>();
}

std::optional<Outcome> SurfaceContact::violation(const StepContext& context, const ConstraintData&) const {
  const SurfaceSpec& surface = context.system.surface(surface_);
  if (!surface.isOver(context.state.object_pose.translation())) return Outcome::kObjectLost;
  return std::nullopt;
}

void SurfaceContact::advance(const System&, State& state, double dt) const {
  state.object_pose.translation() += state.object_twist.head<3>() * dt;
}

}  // namespace dcgplan::control
