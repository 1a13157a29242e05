#include "dcgplan/modes/scenario_modes.hpp"

namespace dcgplan {

ModeGraph buildModeGraph(const Scenario& scenario) {
  std::vector<Support> supports;
  for (const SurfaceSpec& surface : scenario.surfaces) supports.push_back({surface.name, SupportKind::kSurface});
  for (const RobotSpec& robot : scenario.robots) supports.push_back({robot.name, SupportKind::kGripper});
  return ModeGraph(std::move(supports));
}

int restingFace(const Pose& object_pose, const SurfaceSpec& surface) {
  // The face whose outward normal, in the world, points most nearly along -n (into the surface).
  const Eigen::Vector3d down_in_object = object_pose.linear().transpose() * -surface.pose.linear().col(2);
  int best = 0;
  for (int face = 1; face < kNumFaces; ++face)
    if (faceNormal(face).dot(down_in_object) > faceNormal(best).dot(down_in_object)) best = face;
  return best;
}

}  // namespace dcgplan
