#include "dcgplan/io/world_layout.hpp"

#include <stdexcept>
#include <vector>

#include "dcgplan/geometry/shapes.hpp"

namespace dcgplan {

std::shared_ptr<const ObjectShape> storedObjectShape(const WorldData& world) {
  return std::make_shared<const BoxShape>(world.object_size);
}

geometry::WorldLayout storedWorldLayout(
    const WorldData& world, const std::function<void(const ObstacleWorldData&, const std::string&)>& bad_obstacle) {
  geometry::WorldLayout layout;
  if (!world.object_name.empty()) layout.object_name = world.object_name;
  layout.object_shape = storedObjectShape(world)->collisionShape();
  for (const SurfaceWorldData& s : world.surfaces)
    layout.surfaces.push_back({s.name, s.extent, fromPoseVector(s.pose)});
  for (const ObstacleWorldData& o : world.obstacles) {
    geometry::Shape shape = geometry::Box{o.size};
    if (o.shape != "box") {
      std::vector<Eigen::Vector3d> points;
      for (Eigen::Index i = 0; i < o.vertices.rows(); ++i) points.emplace_back(o.vertices.row(i).transpose());
      try {
        shape = geometry::convexHullOf(points, o.name);
      } catch (const std::invalid_argument& e) {
        bad_obstacle(o, e.what());
        continue;
      }
    }
    layout.obstacles.push_back({o.name, std::move(shape), fromPoseVector(o.pose)});
  }
  return layout;
}

geometry::WorldLayout::Robot storedRobotLayout(const RobotWorldData& robot, const kinematics::KinematicModel* model,
                                               int tool_link) {
  geometry::WorldLayout::Robot out{robot.name, model, tool_link, {}};
  for (const std::string& joint : robot.gripper_joints)
    if (const std::optional<int> index = model->findJoint(joint)) out.finger_joints.push_back(*index);
  return out;
}

}  // namespace dcgplan
