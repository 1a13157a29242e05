// Pairs kept apart by joint limits: against the analytic minimum distance of a two-joint arm, and
// against sampled configurations of our arm.

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <sstream>

#include "arm_urdf.hpp"
#include "dcgplan/geometry/kept_apart.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;

namespace {

// A planar arm: a ball of radius 0.05 at the root, joint 1 at the root about z, joint 2 0.3 m out
// about z, a ball of radius 0.05 0.2 m beyond joint 2. The balls' centres are
// sqrt(0.13 + 0.12 cos q2) apart whatever q1, so over |q2| <= a the distance is at least
// sqrt(0.13 + 0.12 cos a) - 0.1, reached at |q2| = a.
std::string twoJointArm(const std::string& second_joint, double limit) {
  std::ostringstream urdf;
  urdf << R"(<robot name="two_joints">
  <link name="root"><collision><geometry><sphere radius="0.05"/></geometry></collision></link>
  <link name="upper"/>
  <link name="fore"><collision><origin xyz="0.2 0 0"/><geometry><sphere radius="0.05"/></geometry></collision></link>
  <joint name="j1" type="revolute"><parent link="root"/><child link="upper"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" velocity="1" effort="1"/></joint>
  <joint name="j2" type=")"
       << second_joint << R"("><parent link="upper"/><child link="fore"/>
    <origin xyz="0.3 0 0"/><axis xyz="0 0 1"/>
    <limit lower=")"
       << -limit << R"(" upper=")" << limit << R"(" velocity="1" effort="1"/></joint>
</robot>)";
  return urdf.str();
}

struct Arm {
  kinematics::KinematicModel model;
  std::shared_ptr<SceneDescription> description = std::make_shared<SceneDescription>();
  RobotBodies bodies;
  explicit Arm(kinematics::KinematicModel m) : model(std::move(m)) {
    MeshLoader loader;
    bodies = addRobot(*description, model, "", loader);
  }
};

Arm twoJoints(const std::string& second_joint, double limit) {
  return Arm(kinematics::KinematicModel::fromUrdfString(twoJointArm(second_joint, limit), "."));
}

std::vector<KeptApartPair> keptApart(const Arm& arm, double clearance, const KeptApartOptions& options = {}) {
  CollisionScene scene(arm.description);
  return pairsKeptApartByLimits(scene, arm.bodies, arm.model, clearance, options);
}

double analyticMinimum(double limit) { return std::sqrt(0.13 + 0.12 * std::cos(limit)) - 0.1; }

}  // namespace

TEST_CASE("a pair is kept apart exactly when its analytic minimum distance reaches the clearance", "[kept_apart]") {
  for (double limit : {1.0, 2.0, 2.5, 3.0}) {
    const double minimum = analyticMinimum(limit);
    INFO("limit " << limit << ", minimum distance " << minimum);
    const Arm arm = twoJoints("revolute", limit);
    REQUIRE(arm.bodies.bodies.size() == 2);
    REQUIRE_FALSE(arm.description->acm().excluded(arm.bodies.bodies[0], arm.bodies.bodies[1]));

    const auto below = keptApart(arm, minimum - 0.005);
    REQUIRE(below.size() == 1);
    CHECK(below[0].lower_bound >= minimum - 0.005);
    CHECK(below[0].lower_bound <= minimum + 1e-9);  // a bound, never above the true minimum
    CHECK(below[0].evaluations > 1);

    CHECK(keptApart(arm, minimum + 0.005).empty());
  }
}

TEST_CASE("a continuous joint is taken over a full turn, a prismatic one is never proved", "[kept_apart]") {
  // A full turn brings the balls to 0.1 m apart centre to centre: touching.
  const Arm continuous = twoJoints("continuous", 0.0);
  CHECK(keptApart(continuous, 0.001).empty());
  const Arm prismatic = twoJoints("prismatic", 0.01);  // 0.3 +- 0.01 m: far apart, but not proved
  CHECK(keptApart(prismatic, 0.001).empty());
}

TEST_CASE("too small a budget leaves the pair checked", "[kept_apart]") {
  const Arm arm = twoJoints("revolute", 2.5);
  KeptApartOptions options;
  options.max_evaluations = 3;
  CHECK(keptApart(arm, analyticMinimum(2.5) - 0.005, options).empty());
  options.max_coordinates = 1;  // the pair moves with both joints
  options.max_evaluations = 20000;
  CHECK(keptApart(arm, analyticMinimum(2.5) - 0.005, options).empty());
}

TEST_CASE("on our arm, no sampled configuration brings a kept-apart pair below its bound", "[kept_apart]") {
  Arm arm(kinematics::KinematicModel::fromUrdfFile(test::kArmUrdf));
  const double clearance = 0.01;
  const auto kept = keptApart(arm, clearance);
  REQUIRE_FALSE(kept.empty());
  CollisionScene scene(arm.description);
  kinematics::KinematicData data(arm.model);
  std::mt19937 rng(7);
  std::vector<double> closest(kept.size(), std::numeric_limits<double>::infinity());
  for (int sample = 0; sample < 20000; ++sample) {
    Eigen::VectorXd q(arm.model.nq());
    for (int i = 0; i < arm.model.nq(); ++i)
      q[i] = std::uniform_real_distribution<double>(arm.model.positionLower()[i], arm.model.positionUpper()[i])(rng);
    kinematics::forwardKinematics(arm.model, data, q);
    setRobotPoses(scene, arm.bodies, data);
    for (std::size_t k = 0; k < kept.size(); ++k)
      closest[k] = std::min(closest[k], scene.distance(kept[k].pair.a, kept[k].pair.b).distance);
  }
  for (std::size_t k = 0; k < kept.size(); ++k) {
    INFO(arm.description->body(kept[k].pair.a).name << " - " << arm.description->body(kept[k].pair.b).name << ": bound "
                                                    << kept[k].lower_bound << ", closest sampled " << closest[k] << ", "
                                                    << kept[k].evaluations << " queries");
    CHECK(kept[k].lower_bound >= clearance);
    CHECK(closest[k] >= kept[k].lower_bound);
  }
}
