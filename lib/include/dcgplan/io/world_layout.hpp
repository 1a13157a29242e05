#pragma once
// The static world a result file stores (/world), laid out for geometry::buildWorld: the object,
// the surfaces and the obstacles (a mesh obstacle as the convex hull of its stored vertices). The
// caller adds the robots, whose models it builds itself.

#include <functional>
#include <memory>
#include <string>

#include "dcgplan/geometry/world.hpp"
#include "dcgplan/io/result_data.hpp"
#include "dcgplan/modes/object_shape.hpp"

namespace dcgplan {

// The shape of the object a result file stores (/world/object: a box of edges `size`).
std::shared_ptr<const ObjectShape> storedObjectShape(const WorldData& world);

// An obstacle whose vertices have no hull is left out and handed to `bad_obstacle` with the reason
// (which may throw to refuse the world instead).
geometry::WorldLayout storedWorldLayout(
    const WorldData& world, const std::function<void(const ObstacleWorldData&, const std::string&)>& bad_obstacle);

// A stored robot laid out for geometry::buildWorld, with the model its caller built: its hand
// includes the moving fingers the file names (/world/robots/<name> gripper_joints).
geometry::WorldLayout::Robot storedRobotLayout(const RobotWorldData& robot, const kinematics::KinematicModel* model,
                                               int tool_link);

}  // namespace dcgplan
