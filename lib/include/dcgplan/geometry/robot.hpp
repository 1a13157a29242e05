#pragma once
// Robots in a collision scene: one body per link with collision geometry, the allowed-collision
// matrix of the robot (rigid and adjacent links; pairs touching at the start are excluded by
// excludeTouchingPairs, scene.hpp) and the mode-dependent exclusion of a gripper and the object
// it holds.

#include <Eigen/Core>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/geometry/scene.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::geometry {

// URDF collision geometry -> shape (meshes through the loader: their convex hull, scaled).
Shape shapeFromGeometry(const kinematics::Geometry& geometry, MeshLoader& loader);

struct RobotBodies {
  std::string prefix;                            // body names are prefix + link name
  std::vector<std::optional<BodyId>> link_body;  // [link index] -> body, nullopt without geometry
  std::vector<BodyId> bodies;                    // all bodies of the robot, in link order
  std::vector<int> body_link;                    // [i] link index of bodies[i]
};

// Adds the robot's links as bodies and excludes their rigid (kRigid) and adjacent (kAdjacent)
// pairs, using the model's topology: links joined by fixed joints only, or whose rigid bodies are
// joined by exactly one movable joint.
RobotBodies addRobot(SceneDescription& description, const kinematics::KinematicModel& model, std::string_view prefix,
                     MeshLoader& loader);

// Sets the poses of the robot's bodies from forward kinematics (data.link_pose).
void setRobotPoses(CollisionScene& scene, const RobotBodies& robot, const kinematics::KinematicData& data);

// Whether `link` belongs to the hand of `tool_link`: it is rigidly attached to the tool link, or
// hangs off the hand through finger joints only (`finger_joints`: joint indices of the model, the
// moving fingers of a gripper; their mimics count as finger joints too).
bool inHand(const kinematics::KinematicModel& model, int link, int tool_link, std::span<const int> finger_joints = {});

// The bodies of the gripper: every link of the hand (inHand: palm, flange, fingers).
std::vector<BodyId> gripperBodies(const RobotBodies& robot, const kinematics::KinematicModel& model, int tool_link,
                                  std::span<const int> finger_joints = {});

// The shapes of the gripper's bodies (those of gripperBodies) in the tool link's frame, from the
// link poses in `data` (rigid to the tool link, but for moving fingers: they are where `data`
// puts them).
std::vector<PlacedShape> gripperShapes(const SceneDescription& description, const RobotBodies& robot,
                                       const kinematics::KinematicModel& model, int tool_link,
                                       const kinematics::KinematicData& data, std::span<const int> finger_joints = {});

// Pairs (gripper body, object) to pass as DistanceQuery::also_excluded while the gripper holds the
// object. Appends to `out` (no allocation when it has capacity).
void appendHeldObjectPairs(std::span<const BodyId> gripper, BodyId object, std::vector<BodyPair>& out);

}  // namespace dcgplan::geometry
