// Real third-party descriptions (Franka Panda with package:// meshes and mimic fingers, KUKA iiwa
// with relative mesh paths): loading, mesh resolution, limits, locking, derivatives, KDL.
#include <catch2/catch.hpp>

#include "dcgplan/core/error.hpp"
#include "kinematics_test_support.hpp"
#ifdef DCGPLAN_TEST_KDL
#include "kdl_reference.hpp"
#endif
#include "synthetic_robot.hpp"

using namespace dcgplan;
using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;

namespace {

ModelOptions pandaOptions(bool lock_fingers) {
  ModelOptions options;
  options.use_ros_package_path = false;
  options.package_paths = {DCGPLAN_ROBOTS_DIR};  // holds the package folder example-robot-data
  if (lock_fingers) options.locked_joints = {{"panda_finger_joint1", 0.02}, {"panda_finger_joint2", 0.02}};
  return options;
}

// Every collision mesh resolved to an existing absolute file; returns how many.
int checkMeshes(const KinematicModel& model) {
  int meshes = 0;
  for (const Link& link : model.links())
    for (const CollisionShape& shape : link.collisions)
      if (const auto* mesh = std::get_if<Mesh>(&shape.geometry)) {
        CHECK(mesh->path.is_absolute());
        CHECK(std::filesystem::is_regular_file(mesh->path));
        ++meshes;
      }
  return meshes;
}

}  // namespace

TEST_CASE("Panda: package:// meshes resolve, limits and mimic fingers as in the URDF", "[kinematics][robots]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(pandaUrdf(), pandaOptions(false));
  CHECK(model.name() == "panda");
  CHECK(checkMeshes(model) == 9);  // link0..7 and the hand; the fingers are boxes
  const Mesh& hand = std::get<Mesh>(model.link(model.linkIndex("panda_hand")).collisions.at(0).geometry);
  CHECK(hand.path ==
        std::filesystem::path(robotsPath("example-robot-data/robots/panda_description/meshes/collision/hand.stl"))
            .lexically_normal());
  CHECK(model.link(model.linkIndex("panda_leftfinger")).collisions.size() == 4);

  // 7 arm joints + finger joint 1; finger joint 2 mimics it.
  REQUIRE(model.nq() == 8);
  CHECK(model.jointNames().back() == "panda_finger_joint1");
  CHECK(model.joint(model.jointIndex("panda_finger_joint2")).mimic_of == model.jointIndex("panda_finger_joint1"));
  CHECK(model.positionLower()[3] == -3.0718);
  CHECK(model.positionUpper()[3] == -0.0698);
  CHECK(model.positionUpper()[5] == 3.7525);
  CHECK(model.velocityLimit()[0] == 2.175);
  CHECK(model.velocityLimit()[6] == 2.61);
  CHECK(model.effortLimit()[4] == 12.0);
  CHECK(model.positionUpper()[7] == 0.04);
  CHECK(model.velocityLimit()[7] == 0.2);

  // Reference values at q = 0 (KDL): hand TCP and flange.
  const Eigen::VectorXd q = Eigen::VectorXd::Zero(8);
  const Pose tcp = linkPose(model, model.linkIndex("panda_hand_tcp"), q);
  CHECK(tcp.translation().isApprox(Eigen::Vector3d(0.088, 0, 0.8226), 1e-12));
  CHECK(tcp.linear().isApprox(rotationFromRpy(Eigen::Vector3d(M_PI, 0, M_PI / 4)), 1e-12));
  const Pose link8 = linkPose(model, model.linkIndex("panda_link8"), q);
  CHECK(link8.translation().isApprox(Eigen::Vector3d(0.088, 0, 0.926), 1e-12));
}

TEST_CASE("Panda: the package is found through ROS_PACKAGE_PATH and as the folder itself", "[kinematics][robots]") {
  {
    ScopedEnv env("ROS_PACKAGE_PATH", std::string("/nonexistent/dcgplan:") + DCGPLAN_ROBOTS_DIR);
    CHECK(checkMeshes(KinematicModel::fromUrdfFile(pandaUrdf())) == 9);
  }
  ModelOptions options;
  options.use_ros_package_path = false;
  options.package_paths = {robotsPath("example-robot-data")};
  CHECK(checkMeshes(KinematicModel::fromUrdfFile(pandaUrdf(), options)) == 9);
  options.package_paths = {};
  CHECK_THROWS_AS(KinematicModel::fromUrdfFile(pandaUrdf(), options), InputError);
}

TEST_CASE("Panda: locked fingers", "[kinematics][robots]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(pandaUrdf(), pandaOptions(true));
  REQUIRE(model.nq() == 7);
  CHECK(model.jointNames().back() == "panda_joint7");
  CHECK(model.rigidlyConnected(model.linkIndex("panda_leftfinger"), model.linkIndex("panda_hand")));
  CHECK(model.rigidlyConnected(model.linkIndex("panda_leftfinger"), model.linkIndex("panda_rightfinger")));
  const KinematicModel free = KinematicModel::fromUrdfFile(pandaUrdf(), pandaOptions(false));
  Eigen::VectorXd q = Eigen::VectorXd::Zero(7), q_free = Eigen::VectorXd::Zero(8);
  q[3] = q_free[3] = -1.5;
  q_free[7] = 0.02;
  for (const char* name : {"panda_leftfinger", "panda_rightfinger", "panda_hand_tcp"}) {
    CHECK(linkPose(model, model.linkIndex(name), q).isApprox(linkPose(free, free.linkIndex(name), q_free), 1e-12));
  }
  // The fingers are 2 x 0.02 apart along the hand's y axis.
  const Pose hand = linkPose(model, model.linkIndex("panda_hand"), q);
  const Eigen::Vector3d left = hand.inverse() * linkPose(model, model.linkIndex("panda_leftfinger"), q).translation();
  const Eigen::Vector3d right = hand.inverse() * linkPose(model, model.linkIndex("panda_rightfinger"), q).translation();
  CHECK((left - right).isApprox(Eigen::Vector3d(0, 0.04, 0), 1e-12));
}

TEST_CASE("KUKA iiwa: relative mesh paths, limits, reference pose", "[kinematics][robots]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(iiwaUrdf());
  CHECK(checkMeshes(model) == 8);
  REQUIRE(model.nq() == 7);
  CHECK(model.jointNames().front() == "lbr_iiwa_joint_1");
  CHECK(model.positionUpper()[0] == 2.96705972839);
  CHECK(model.positionLower()[6] == -3.05432619099);
  CHECK(model.velocityLimit()[3] == 10);
  CHECK(model.effortLimit()[3] == 300);
  const Pose link7 = linkPose(model, model.linkIndex("lbr_iiwa_link_7"), Eigen::VectorXd::Zero(7));
  // The file's rpy values carry pi to 11 digits, so this holds to about 1e-11.
  CHECK((link7.translation() - Eigen::Vector3d(0, 0, 1.261)).cwiseAbs().maxCoeff() < 1e-9);
  CHECK((link7.linear() - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("Panda and iiwa: Jacobians and J̇q̇ match central differences", "[kinematics][robots][derivatives]") {
  std::mt19937 rng(31);
  const KinematicModel panda = KinematicModel::fromUrdfFile(pandaUrdf(), pandaOptions(false));
  const KinematicModel panda_locked = KinematicModel::fromUrdfFile(pandaUrdf(), pandaOptions(true));
  const KinematicModel iiwa = KinematicModel::fromUrdfFile(iiwaUrdf());
  for (const KinematicModel* model : {&panda, &panda_locked, &iiwa}) {
    INFO(model->name() << " nq=" << model->nq());
    const DerivativeErrors e = checkDerivatives(*model, rng, 10, someBasePose());
    CHECK(e.jacobian < 1e-8);
    CHECK(e.bias < 1e-6);
    CHECK(e.velocity < 1e-12);
  }
}

#ifdef DCGPLAN_TEST_KDL
TEST_CASE("Panda and iiwa agree with KDL at 200 random configurations", "[kinematics][robots][kdl]") {
  std::mt19937 rng(4242);
  struct Case {
    std::string urdf;
    ModelOptions options;
  };
  ModelOptions iiwa_options;
  for (const Case& c : {Case{pandaUrdf(), pandaOptions(false)}, Case{pandaUrdf(), pandaOptions(true)},
                        Case{iiwaUrdf(), iiwa_options}}) {
    const KinematicModel model = KinematicModel::fromUrdfFile(c.urdf, c.options);
    INFO(model.name() << " nq=" << model.nq());
    const KdlComparison r = compareWithKdl(readText(c.urdf), model, rng, 200);
    CHECK(r.configurations == 200);
    CHECK(r.position < 1e-9);
    CHECK(r.rotation < 1e-9);
    CHECK(r.jacobian < 1e-9);
  }
}
#endif
