#include "dcgplan/modes/scenario_modes.hpp"

namespace dcgplan {

ModeGraph buildModeGraph(const Scenario& scenario) {
  std::vector<Support> supports;
  for (std::size_t s = 0; s < scenario.surfaces.size(); ++s)
    supports.push_back({scenario.surfaces[s].name, SupportKind::kSurface, static_cast<int>(s)});
  for (std::size_t r = 0; r < scenario.robots.size(); ++r)
    supports.push_back({scenario.robots[r].name, SupportKind::kGripper, static_cast<int>(r)});
  return ModeGraph(std::move(supports), *makeObjectShape(scenario.object));
}

int restingFace(const ObjectShape& object, const Pose& object_pose, const SurfaceSpec& surface) {
  // The face whose outward normal, in the world, points most nearly along -n (into the surface).
  return object.restingFace(object_pose.linear().transpose() * -surface.pose.linear().col(2));
}

}  // namespace dcgplan
