#pragma once
// The benchmark-3 world as a collision scene (shared by the tests and the benchmark): two arms
// with grippers at (-0.55, 0, 0) and (+0.55, 0, 0), the cube on the table, the lower and upper
// walls in the plane x = 0, the table and the belt as 0.02 m slabs under z = 0.

#include <memory>
#include <string>

#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

namespace dcgplan::geometry::testing {

struct Benchmark3World {
  kinematics::KinematicModel arm;
  std::shared_ptr<SceneDescription> description = std::make_shared<SceneDescription>();
  RobotBodies a, b;
  Pose base_a = Pose::Identity(), base_b = Pose::Identity();
  BodyId cube = 0, lower_wall = 0, upper_wall = 0, table = 0, belt = 0;
  std::vector<BodyId> gripper_a, gripper_b;

  explicit Benchmark3World(const std::string& urdf) : arm(kinematics::KinematicModel::fromUrdfFile(urdf)) {
    MeshLoader loader;
    a = addRobot(*description, arm, "A/", loader);
    b = addRobot(*description, arm, "B/", loader);
    base_a.translation() = Eigen::Vector3d(-0.55, 0, 0);
    base_b.translation() = Eigen::Vector3d(0.55, 0, 0);
    cube = description->addBody({"cube", {{Box{Eigen::Vector3d::Constant(0.06)}, Pose::Identity()}}, false});
    auto box = [](double sx, double sy, double sz, double x, double y, double z) {
      Pose p = Pose::Identity();
      p.translation() = Eigen::Vector3d(x, y, z);
      return PlacedShape{Box{Eigen::Vector3d(sx, sy, sz)}, p};
    };
    lower_wall = description->addBody({"lower_wall", {box(0.04, 2.5, 0.25, 0, 0.25, 0.125)}, true});
    upper_wall = description->addBody({"upper_wall", {box(0.04, 2.5, 0.9, 0, 0.25, 1.05)}, true});
    auto surface = [](double ex, double ey, double x, double y) {
      PlacedShape slab = surfaceSlab(ex, ey);
      slab.offset.translation() += Eigen::Vector3d(x, y, 0);
      return slab;
    };
    table = description->addBody({"table", {surface(1.6, 1.8, 0.0, 0.3)}, true});
    belt = description->addBody({"belt", {surface(0.3, 1.8, -0.95, 0.3)}, true});
    // The bases stand on the table: touching at the start, not involving the cube.
    description->acm().exclude(a.bodies.front(), table, Exclusion::kTouching);
    description->acm().exclude(b.bodies.front(), table, Exclusion::kTouching);
    const int tool = arm.linkIndex("tool");
    gripper_a = gripperBodies(a, arm, tool);
    gripper_b = gripperBodies(b, arm, tool);
  }

  Pose cubeStart() const {
    Pose p = Pose::Identity();
    p.translation() = Eigen::Vector3d(-0.55, 0.55, 0.03);
    return p;
  }
};

}  // namespace dcgplan::geometry::testing
