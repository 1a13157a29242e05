#pragma once
// The collision bodies of a world, built in one way for the controllers (from a scenario) and for
// the verifier (from a result file): the same bodies in the same order, the same names, the same
// pairs that are never checked.
//
//   WorldLayout layout = ...;                       // robots, object, surfaces, obstacles
//   World world = buildWorld(layout, loader);
//   world.excludeTouchingAtStart(placeAtStart);     // a robot's base on the table, ...
//   CollisionScene scene(world.description);  world.placeStaticBodies(scene);
//
// Body names: "<robot>/<link>" for the robots' links, the object's own name, "surface/<name>"
// and "obstacle/<name>".

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/geometry/scene.hpp"
#include "dcgplan/geometry/shapes.hpp"

namespace dcgplan::geometry {

// What a world is made of, wherever it was read from.
struct WorldLayout {
  struct Robot {
    std::string name;
    const kinematics::KinematicModel* model = nullptr;
    int tool_link = -1;              // the gripper is every body rigidly attached to it
    std::vector<int> finger_joints;  // and the fingers these joints move (joint indices of the model)
  };
  struct Surface {
    std::string name;
    Eigen::Vector2d extent = Eigen::Vector2d::Zero();  // m along the surface frame's x and y
    Pose pose = Pose::Identity();                      // its top face, z up
  };
  struct Obstacle {
    std::string name;
    Shape shape;  // a box or the convex hull of a mesh
    Pose pose = Pose::Identity();
  };
  std::vector<Robot> robots;
  std::string object_name = "object";
  Shape object_shape = Box{};     // the object's collision shape (ObjectShape::collisionShape)
  std::vector<Surface> surfaces;  // slabs of kSurfaceSlabThickness under their top face
  std::vector<Obstacle> obstacles;
};

struct World {
  std::shared_ptr<SceneDescription> description;
  std::vector<RobotBodies> robots;            // per robot of the layout
  std::vector<std::vector<BodyId>> grippers;  // per robot: its hand's bodies (geometry::gripperBodies)
  BodyId object = 0;
  std::vector<BodyId> surfaces, obstacles;  // per surface, per obstacle of the layout

  // Sets the poses of the bodies that never move (surfaces, obstacles).
  void placeStaticBodies(CollisionScene& scene) const;

  // Excludes from every check the pairs that touch in the start state (geometry::excludeTouchingPairs:
  // a robot's base on the table, a real arm's meshes meeting at a joint; the object's pairs are kept).
  // `place_moving` sets the robots' and the object's start poses in the scene it is given.
  std::vector<BodyPair> excludeTouchingAtStart(const std::function<void(CollisionScene&)>& place_moving,
                                               double tolerance);

  std::vector<Pose> static_poses;  // [body id] for static bodies, identity for the others
};

// Throws std::invalid_argument for two bodies of the same name or a shape of invalid size.
World buildWorld(const WorldLayout& layout, MeshLoader& loader);

}  // namespace dcgplan::geometry
