// Collision scenes: broad phase against brute force, the allowed-collision matrix of our arm.

#include <catch2/catch.hpp>

#include <map>
#include <random>
#include <set>

#include "analytic.hpp"
#include "arm_urdf.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "scene_fixture.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;
using namespace dcgplan::geometry::testing;

namespace {

Eigen::VectorXd randomConfiguration(const kinematics::KinematicModel& model, std::mt19937& rng) {
  Eigen::VectorXd q(model.nq());
  for (int i = 0; i < model.nq(); ++i) {
    std::uniform_real_distribution<double> u(model.positionLower()(i), model.positionUpper()(i));
    q(i) = u(rng);
  }
  return q;
}

void poseWorld(Benchmark3World& w, CollisionScene& scene, kinematics::KinematicData& data, const Eigen::VectorXd& qa,
               const Eigen::VectorXd& qb, const Pose& cube) {
  kinematics::forwardKinematics(w.arm, data, qa, w.base_a);
  setRobotPoses(scene, w.a, data);
  kinematics::forwardKinematics(w.arm, data, qb, w.base_b);
  setRobotPoses(scene, w.b, data);
  scene.setPose(w.cube, cube);
}

}  // namespace

TEST_CASE("allowed-collision matrix of our arm", "[scene][acm]") {
  const auto model = kinematics::KinematicModel::fromUrdfFile(test::kArmUrdf);
  auto description = std::make_shared<SceneDescription>();
  MeshLoader loader;
  const RobotBodies robot = addRobot(*description, model, "", loader);
  REQUIRE(robot.bodies.size() == 11);  // base, 7 links, gripper, two fingers (the tool has no shape)
  std::vector<BodyPair> touching;
  {
    CollisionScene at_zero(description);
    kinematics::KinematicData zero(model);
    kinematics::forwardKinematics(model, zero, Eigen::VectorXd::Zero(model.nq()));
    setRobotPoses(at_zero, robot, zero);
    touching = excludeTouchingPairs(*description, at_zero, {});
  }

  SECTION("every exclusion is rigid or adjacent: contact at zero adds nothing else") {
    CHECK(touching.empty());
    for (const BodyPair& p : description->acm().excludedPairs()) {
      const int la = robot.body_link[p.a], lb = robot.body_link[p.b];
      INFO(model.link(la).name << " - " << model.link(lb).name << ": "
                               << exclusionName(description->acm().reason(p.a, p.b)));
      CHECK((model.rigidlyConnected(la, lb) || model.adjacent(la, lb)));
    }
    // Gripper and fingers are one rigid body with link_7.
    const auto id = [&](const char* name) { return *robot.link_body[static_cast<std::size_t>(model.linkIndex(name))]; };
    CHECK(description->acm().reason(id("gripper"), id("finger_left")) == Exclusion::kRigid);
    CHECK(description->acm().reason(id("link_7"), id("finger_right")) == Exclusion::kRigid);
    CHECK(description->acm().reason(id("link_3"), id("link_4")) == Exclusion::kAdjacent);
    CHECK(description->acm().reason(id("link_6"), id("gripper")) == Exclusion::kAdjacent);
    CHECK_FALSE(description->acm().excluded(id("link_5"), id("link_7")));
    CHECK_FALSE(description->acm().excluded(id("base_link"), id("finger_left")));
  }

  CollisionScene scene(description);
  kinematics::KinematicData data(model);
  auto pose = [&](const Eigen::VectorXd& q) {
    kinematics::forwardKinematics(model, data, q);
    setRobotPoses(scene, robot, data);
  };

  SECTION("no non-excluded pair is in contact at the zero configuration") {
    pose(Eigen::VectorXd::Zero(model.nq()));
    std::vector<PairDistance> all(scene.maxPairs());
    const std::size_t n = scene.computeDistancesBruteForce({INFINITY, {}}, all);
    CHECK(n == scene.maxPairs());
    for (std::size_t i = 0; i < n; ++i) {
      INFO(description->body(all[i].a).name << " - " << description->body(all[i].b).name);
      CHECK(all[i].result.distance > 1e-3);
    }
  }

  SECTION("random configurations: the check is active, exclusions are honest") {
    std::mt19937 rng(2024);
    std::vector<PairDistance> all(scene.maxPairs());
    std::set<std::pair<std::string, std::string>> colliding;
    // Rigid pairs keep their distance; adjacent pairs that are not parent and child link (the
    // joint between their rigid bodies is not on either of them) never penetrate.
    std::map<std::pair<BodyId, BodyId>, double> rigid_distance;
    pose(Eigen::VectorXd::Zero(model.nq()));
    for (const BodyPair& p : description->acm().excludedPairs())
      if (description->acm().reason(p.a, p.b) == Exclusion::kRigid)
        rigid_distance[{p.a, p.b}] = scene.distance(p.a, p.b).distance;
    double worst_indirect_adjacent = INFINITY;
    for (int i = 0; i < 1000; ++i) {
      pose(randomConfiguration(model, rng));
      const std::size_t n = scene.computeDistances({0.0, {}}, all);
      for (std::size_t k = 0; k < n; ++k)
        if (all[k].result.distance < 0.0)
          colliding.insert({description->body(all[k].a).name, description->body(all[k].b).name});
      for (const BodyPair& p : description->acm().excludedPairs()) {
        const int la = robot.body_link[p.a], lb = robot.body_link[p.b];
        if (description->acm().reason(p.a, p.b) == Exclusion::kRigid) {
          CHECK(scene.distance(p.a, p.b).distance == Approx(rigid_distance[{p.a, p.b}]).margin(1e-9));
        } else if (model.link(la).parent_link != lb && model.link(lb).parent_link != la) {
          worst_indirect_adjacent = std::min(worst_indirect_adjacent, scene.distance(p.a, p.b).distance);
        }
      }
    }
    std::string seen;
    for (const auto& [x, y] : colliding) seen += x + "-" + y + " ";
    INFO("colliding pairs seen: " << seen);
    // Within the joint limits this arm rarely reaches itself; joint 6 folded far enough brings
    // link_7 into link_5 (two links apart, not excluded): the self-collision check is active.
    CHECK(colliding.count({"link_5", "link_7"}) == 1);
    CHECK(worst_indirect_adjacent > 0.0);  // e.g. link_6 and the gripper: only joint 7 between them
  }
}

TEST_CASE("broad phase reports exactly the brute-force pairs", "[scene][broadphase]") {
  Benchmark3World w(test::kArmUrdf);
  CollisionScene scene(w.description);
  CollisionScene hinted(w.description);  // never forgets: each GJK starts from the last configuration's normal
  kinematics::KinematicData data(w.arm);
  std::mt19937 rng(77);
  std::vector<PairDistance> fast(scene.maxPairs()), slow(scene.maxPairs()), warm(scene.maxPairs());
  std::uniform_real_distribution<double> cx(-0.9, 0.9), cy(-0.5, 1.1), cz(0.0, 1.0);
  std::size_t total = 0, narrow_fast = 0, narrow_slow = 0;
  for (int i = 0; i < 300; ++i) {
    Pose cube = randomPose(rng, 1.0);
    cube.translation() = Eigen::Vector3d(cx(rng), cy(rng), cz(rng));
    const Eigen::VectorXd qa = randomConfiguration(w.arm, rng), qb = randomConfiguration(w.arm, rng);
    poseWorld(w, scene, data, qa, qb, cube);
    poseWorld(w, hinted, data, qa, qb, cube);
    for (double activation : {0.0, 0.05, 0.10, 0.3}) {
      std::vector<BodyPair> held;
      if (i % 2 == 0) appendHeldObjectPairs(w.gripper_a, w.cube, held);
      const DistanceQuery query{activation, held};
      scene.forgetLastNormals();  // GJK from the centres, as the brute force starts it
      const std::size_t n = scene.computeDistances(query, fast);
      narrow_fast += scene.lastNarrowPhaseCount();
      const std::size_t m = scene.computeDistancesBruteForce(query, slow);
      narrow_slow += scene.lastNarrowPhaseCount();
      REQUIRE(n == m);
      for (std::size_t k = 0; k < n; ++k) {
        CHECK(fast[k].a == slow[k].a);
        CHECK(fast[k].b == slow[k].b);
        CHECK(fast[k].result.distance == Approx(slow[k].result.distance).margin(1e-12));
        CHECK(fast[k].result.distance <= activation);
        for (const BodyPair& h : held) CHECK_FALSE((fast[k].a == h.a && fast[k].b == h.b));
      }
      // Started from the normals of another configuration, GJK's answer (an upper bound of the
      // distance: two points on the shapes) is never worse than from the centres; penetration
      // depths, refined from another start, agree to 10 nm.
      REQUIRE(hinted.computeDistances(query, warm) == n);
      for (std::size_t k = 0; k < n; ++k) {
        CHECK(warm[k].a == slow[k].a);
        CHECK(warm[k].b == slow[k].b);
        if (slow[k].result.distance >= 0.0)
          CHECK(warm[k].result.distance <= slow[k].result.distance + 1e-10);
        else
          CHECK(warm[k].result.distance == Approx(slow[k].result.distance).margin(1e-8));
      }
      total += n;
    }
  }
  CHECK(total > 1000);
  CHECK(narrow_fast * 5 < narrow_slow);  // the broad phase does skip most pairs
}

TEST_CASE("benchmark-3 world at home: what the controller sees", "[scene]") {
  Benchmark3World w(test::kArmUrdf);
  CollisionScene scene(w.description);
  kinematics::KinematicData data(w.arm);
  const Eigen::VectorXd home = Eigen::VectorXd::Zero(w.arm.nq());
  poseWorld(w, scene, data, home, home, w.cubeStart());
  const std::vector<BodyPair> resting{{w.cube, w.table}};
  const auto pairs = scene.computeDistances({0.10, resting});
  CHECK(!pairs.empty());
  for (const PairDistance& p : pairs) {
    INFO(w.description->body(p.a).name << " - " << w.description->body(p.b).name << ": " << p.result.distance);
    CHECK(p.result.distance > 0.0);
    CHECK(p.result.distance <= 0.10);
  }
  // Without the resting exclusion the cube touches the table.
  const auto with_cube = scene.computeDistances({0.10, {}});
  CHECK(with_cube.size() == pairs.size() + 1);
  std::vector<PairDistance> small(1);
  CHECK_THROWS_AS(scene.computeDistances({0.10, {}}, small), std::length_error);
}
