#include "dcgplan/geometry/world.hpp"

namespace dcgplan::geometry {

World buildWorld(const WorldLayout& layout, MeshLoader& loader) {
  World world;
  world.description = std::make_shared<SceneDescription>();
  SceneDescription& description = *world.description;
  for (const WorldLayout::Robot& robot : layout.robots) {
    world.robots.push_back(addRobot(description, *robot.model, robot.name + "/", loader));
    world.grippers.push_back(
        robot.tool_link >= 0 ? gripperBodies(world.robots.back(), *robot.model, robot.tool_link, robot.finger_joints)
                             : std::vector<BodyId>{});
  }
  world.object = description.addBody({layout.object_name, {{layout.object_shape, Pose::Identity()}}, false});
  world.static_poses.assign(description.bodyCount(), Pose::Identity());
  auto addStatic = [&](BodyDescription body, const Pose& pose) {
    const BodyId id = description.addBody(std::move(body));
    world.static_poses.push_back(pose);
    return id;
  };
  for (const WorldLayout::Surface& surface : layout.surfaces)
    world.surfaces.push_back(addStatic(
        {"surface/" + surface.name, {surfaceSlab(surface.extent.x(), surface.extent.y())}, true}, surface.pose));
  for (const WorldLayout::Obstacle& obstacle : layout.obstacles)
    world.obstacles.push_back(
        addStatic({"obstacle/" + obstacle.name, {{obstacle.shape, Pose::Identity()}}, true}, obstacle.pose));
  return world;
}

void World::placeStaticBodies(CollisionScene& scene) const {
  for (BodyId body : surfaces) scene.setPose(body, static_poses[body]);
  for (BodyId body : obstacles) scene.setPose(body, static_poses[body]);
}

std::vector<BodyPair> World::excludeTouchingAtStart(const std::function<void(CollisionScene&)>& place_moving,
                                                    double tolerance) {
  CollisionScene scene(description);
  place_moving(scene);
  placeStaticBodies(scene);
  const BodyId mode_dependent[] = {object};
  return excludeTouchingPairs(*description, scene, mode_dependent, tolerance);
}

}  // namespace dcgplan::geometry
