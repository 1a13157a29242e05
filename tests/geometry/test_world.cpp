// The world builder shared by the controllers and the verifier: which bodies, in which order,
// under which names, where the static ones are, and which pairs it never checks.

#include <catch2/catch.hpp>

#include "arm_urdf.hpp"
#include "dcgplan/geometry/world.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;

namespace {

Pose at(double x, double y, double z) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(x, y, z);
  return p;
}

struct TwoArms {
  kinematics::KinematicModel arm = kinematics::KinematicModel::fromUrdfFile(test::kArmUrdf);
  WorldLayout layout;
  TwoArms() {
    const int tool = arm.linkIndex("tool");
    layout.robots = {{"A", &arm, tool}, {"B", &arm, tool}};
    layout.object_name = "cube";
    layout.object_shape = geometry::Box{Eigen::Vector3d::Constant(0.06)};
    layout.surfaces = {{"table", {1.6, 1.8}, at(0, 0.3, 0)}, {"belt", {0.3, 1.8}, at(-0.95, 0.3, 0)}};
    layout.obstacles = {{"wall", Box{Eigen::Vector3d(0.04, 2.5, 0.25)}, at(0, 0.25, 0.125)}};
  }
};

}  // namespace

TEST_CASE("the world's bodies: robots' links, the object, surfaces and obstacles, in that order and so named",
          "[world]") {
  TwoArms w;
  MeshLoader loader;
  const World world = buildWorld(w.layout, loader);
  const SceneDescription& d = *world.description;
  REQUIRE(world.robots.size() == 2);
  const std::size_t links = world.robots[0].bodies.size();
  REQUIRE(links > 0);
  CHECK(d.bodyCount() == 2 * links + 1 + 2 + 1);
  for (std::size_t i = 0; i < links; ++i) {
    CHECK(world.robots[0].bodies[i] == i);
    CHECK(d.body(world.robots[0].bodies[i]).name.rfind("A/", 0) == 0);
    CHECK(d.body(world.robots[1].bodies[i]).name.rfind("B/", 0) == 0);
  }
  CHECK(world.object == 2 * links);
  CHECK(d.body(world.object).name == "cube");
  CHECK_FALSE(d.body(world.object).is_static);
  CHECK(d.body(world.surfaces[0]).name == "surface/table");
  CHECK(d.body(world.surfaces[1]).name == "surface/belt");
  CHECK(d.body(world.obstacles[0]).name == "obstacle/wall");
  CHECK(d.body(world.obstacles[0]).is_static);
  // The grippers are the bodies rigidly attached to the tool link, as the robot module finds them.
  CHECK(world.grippers[0] == gripperBodies(world.robots[0], w.arm, w.arm.linkIndex("tool")));
  CHECK_FALSE(world.grippers[1].empty());
}

TEST_CASE("static bodies are placed where the layout puts them: distances to the cube agree with the geometry",
          "[world]") {
  TwoArms w;
  MeshLoader loader;
  const World world = buildWorld(w.layout, loader);
  CollisionScene scene(world.description);
  world.placeStaticBodies(scene);
  // The cube 0.05 m above the table's top face (its bottom face 0.02 m above it), far from the robots
  // (left at the origin) and the wall's face at x = 0.02.
  scene.setPose(world.object, at(0.52, 0.9, 0.05));
  CHECK(scene.distance(world.object, world.surfaces[0]).distance == Approx(0.02).margin(1e-6));
  CHECK(scene.distance(world.object, world.obstacles[0]).distance == Approx(0.52 - 0.03 - 0.02).margin(1e-6));
  // The belt's slab spans x in [-1.10, -0.80]: the cube's side at x = 0.49 is 1.29 m from it.
  CHECK(scene.distance(world.object, world.surfaces[1]).distance == Approx(0.52 - 0.03 + 0.80).margin(1e-3));
}

TEST_CASE("pairs touching at the start are never checked, except the object's", "[world]") {
  TwoArms w;
  MeshLoader loader;
  World world = buildWorld(w.layout, loader);
  kinematics::KinematicData data(w.arm);
  const Eigen::VectorXd home = Eigen::VectorXd::Zero(w.arm.nq());
  const std::vector<BodyPair> excluded = world.excludeTouchingAtStart(
      [&](CollisionScene& scene) {
        kinematics::forwardKinematics(w.arm, data, home, at(-0.55, 0, 0));
        setRobotPoses(scene, world.robots[0], data);
        kinematics::forwardKinematics(w.arm, data, home, at(0.55, 0, 0));
        setRobotPoses(scene, world.robots[1], data);
        scene.setPose(world.object, at(-0.55, 0.55, 0.03));  // resting on the table: touching
      },
      1e-3);
  const AllowedCollisionMatrix& acm = world.description->acm();
  const BodyId base_a = world.robots[0].bodies.front(), base_b = world.robots[1].bodies.front();
  CHECK(acm.excluded(base_a, world.surfaces[0]));
  CHECK(acm.reason(base_a, world.surfaces[0]) == Exclusion::kTouching);
  CHECK(acm.excluded(base_b, world.surfaces[0]));
  CHECK_FALSE(acm.excluded(world.object, world.surfaces[0]));
  CHECK(excluded.size() >= 2);
  for (const BodyPair& p : excluded) CHECK((p.a != world.object && p.b != world.object));
}

TEST_CASE("two bodies of the same name make no world", "[world]") {
  TwoArms w;
  w.layout.obstacles.push_back({"wall", Box{Eigen::Vector3d::Constant(0.1)}, at(1, 1, 1)});
  MeshLoader loader;
  CHECK_THROWS_AS(buildWorld(w.layout, loader), std::invalid_argument);
}
