// Forward kinematics and Jacobians against KDL (kdl_parser on the same URDF), to 1e-9.
#include <catch2/catch.hpp>

#include "kdl_reference.hpp"
#include "synthetic_robot.hpp"

using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;

TEST_CASE("our arm agrees with KDL at 200 random configurations", "[kinematics][kdl]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  std::mt19937 rng(2024);
  const KdlComparison c = compareWithKdl(readText(armUrdf()), model, rng, 200);
  CHECK(c.configurations == 200);
  CHECK(c.links_compared == 200 * (model.numLinks() - 1));
  CHECK(c.position < 1e-9);
  CHECK(c.rotation < 1e-9);
  CHECK(c.jacobian < 1e-9);
}

TEST_CASE("all joint types, mimics and locked joints agree with KDL", "[kinematics][kdl]") {
  std::mt19937 rng(99);
  ModelOptions locked;
  locked.locked_joints = {{"b_lift", -0.15}, {"e_finger_a", 0.01}};
  for (const ModelOptions& options : {ModelOptions{}, locked}) {
    const KinematicModel model = KinematicModel::fromUrdfString(syntheticUrdf(), ".", options);
    const KdlComparison c = compareWithKdl(syntheticUrdf(), model, rng, 150);
    CHECK(c.position < 1e-9);
    CHECK(c.rotation < 1e-9);
    CHECK(c.jacobian < 1e-9);
  }
}
