// Forward kinematics, point Jacobians and bias accelerations J̇q̇ against central finite
// differences of forward kinematics; size checks; no allocation in the hot path.
#include <catch2/catch.hpp>

#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "allocation_counter.hpp"
#include "kinematics_test_support.hpp"
#include "synthetic_robot.hpp"

using namespace dcgplan;
using namespace dcgplan::kinematics;
using namespace dcgplan::kinematics::test;
using Catch::Matchers::Contains;

// Counts heap allocations of this test program, to prove the hot path allocates nothing.

TEST_CASE("our arm: Jacobians and J̇q̇ match central differences of forward kinematics", "[kinematics][derivatives]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  std::mt19937 rng(12345);
  for (const Pose& base : {Pose(Pose::Identity()), someBasePose()}) {
    const DerivativeErrors e = checkDerivatives(model, rng, 20, base);
    CHECK(e.jacobian < 1e-8);
    CHECK(e.bias < 1e-6);
    CHECK(e.velocity < 1e-12);
  }
}

TEST_CASE("all joint types and mimics: Jacobians and J̇q̇ match central differences", "[kinematics][derivatives]") {
  const KinematicModel model = KinematicModel::fromUrdfString(syntheticUrdf(), ".", {}, "synthetic.urdf");
  std::mt19937 rng(777);
  for (const Pose& base : {Pose(Pose::Identity()), someBasePose()}) {
    const DerivativeErrors e = checkDerivatives(model, rng, 25, base);
    CHECK(e.jacobian < 1e-8);
    CHECK(e.bias < 1e-6);
    CHECK(e.velocity < 1e-12);
  }
}

TEST_CASE("mimic joints follow multiplier * q + offset", "[kinematics][fk]") {
  const KinematicModel model = KinematicModel::fromUrdfString(syntheticUrdf(), ".", {}, "synthetic.urdf");
  KinematicData data(model);
  Eigen::VectorXd q(4);
  q << 0.3, 0.1, -0.7, 0.02;
  forwardKinematics(model, data, q);
  CHECK(data.joint_value[model.jointIndex("g_wrist_follower")] == Approx(0.5 * -0.7 - 0.1));
  CHECK(data.joint_value[model.jointIndex("f_finger_b")] == Approx(-2 * 0.02 + 0.01));
  // Finger b moves along -y of the hand, by -(−2·0.02 + 0.01) = 0.03 along +y.
  const Pose hand = data.link_pose[static_cast<std::size_t>(model.linkIndex("hand"))];
  const Pose finger_b = data.link_pose[static_cast<std::size_t>(model.linkIndex("finger_b"))];
  const Eigen::Vector3d local = hand.inverse() * finger_b.translation();
  CHECK(local.isApprox(Eigen::Vector3d(0, 0.03, 0.05), 1e-12));
}

TEST_CASE("the base pose places the whole robot in the world", "[kinematics][fk]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  std::mt19937 rng(3);
  const Pose base = someBasePose();
  for (int i = 0; i < 10; ++i) {
    const Eigen::VectorXd q = randomConfiguration(model, rng);
    for (int l = 0; l < model.numLinks(); ++l)
      CHECK(linkPose(model, l, q, base).isApprox(base * linkPose(model, l, q), 1e-12));
  }
}

TEST_CASE("points given in world coordinates equal the same points given in the link frame", "[kinematics][jacobian]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  KinematicData data(model);
  std::mt19937 rng(5);
  const int tool = model.linkIndex("tool");
  const Eigen::VectorXd q = randomConfiguration(model, rng), qd = randomVelocity(model, rng);
  forwardKinematics(model, data, q, qd, someBasePose());
  const Eigen::Vector3d local(0.01, 0.02, 0.03);
  const Eigen::Vector3d world = pointPosition(model, data, tool, local, PointFrame::kLink);
  CHECK(world.isApprox(data.link_pose[static_cast<std::size_t>(tool)] * local));
  Matrix6Xd J1(6, 7), J2(6, 7);
  pointJacobian(model, data, tool, local, PointFrame::kLink, J1);
  pointJacobian(model, data, tool, world, PointFrame::kWorld, J2);
  CHECK(J1.isApprox(J2, 1e-14));
  // The linear rows alone, bit for bit (the collision barriers' witness points use them).
  Eigen::Matrix3Xd linear = Eigen::Matrix3Xd::Constant(3, 7, 1.0);
  pointLinearJacobian(model, data, tool, local, PointFrame::kLink, linear);
  CHECK(linear == J1.topRows<3>());
  CHECK(pointBiasAcceleration(model, data, tool, local, PointFrame::kLink)
            .isApprox(pointBiasAcceleration(model, data, tool, world, PointFrame::kWorld), 1e-14));
  // Columns of joints that do not move a link are zero.
  pointJacobian(model, data, model.linkIndex("link_3"), Eigen::Vector3d::Zero(), PointFrame::kLink, J1);
  CHECK(J1.rightCols(4).isZero(0));
  CHECK_FALSE(J1.leftCols(2).isZero(1e-9));
}

TEST_CASE("sizes are checked with expected and actual values", "[kinematics][fk]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  KinematicData data(model);
  CHECK_THROWS_WITH(forwardKinematics(model, data, Eigen::VectorXd::Zero(6)), Contains("expected 7, got 6"));
  CHECK_THROWS_WITH(forwardKinematics(model, data, Eigen::VectorXd::Zero(7), Eigen::VectorXd::Zero(8)),
                    Contains("qd") && Contains("expected 7, got 8"));
  forwardKinematics(model, data, Eigen::VectorXd::Zero(7));
  Matrix6Xd J(6, 5);
  CHECK_THROWS_WITH(pointJacobian(model, data, 0, Eigen::Vector3d::Zero(), PointFrame::kLink, J),
                    Contains("expected 7, got 5"));
  J.resize(6, 7);
  CHECK_THROWS_AS(pointJacobian(model, data, 99, Eigen::Vector3d::Zero(), PointFrame::kLink, J), std::invalid_argument);
  CHECK_THROWS_WITH(pointBiasAcceleration(model, data, 0, Eigen::Vector3d::Zero(), PointFrame::kLink),
                    Contains("with qd first"));
  const KinematicModel other = KinematicModel::fromUrdfString(syntheticUrdf(), ".");
  KinematicData wrong(other);
  CHECK_THROWS_AS(forwardKinematics(model, wrong, Eigen::VectorXd::Zero(7)), std::invalid_argument);
}

TEST_CASE("forward kinematics, Jacobian and J̇q̇ do not allocate", "[kinematics][performance]") {
  const KinematicModel model = KinematicModel::fromUrdfFile(armUrdf());
  KinematicData data(model);
  const int tool = model.linkIndex("tool");
  Eigen::VectorXd q = Eigen::VectorXd::Constant(7, 0.3), qd = Eigen::VectorXd::Constant(7, -0.2);
  Matrix6Xd J(6, 7);
  Eigen::Matrix<double, Eigen::Dynamic, 1> buffer(14);
  buffer << q, qd;
  const Pose base = someBasePose();
  const testing::AllocationCounter counter;
  Vector6d sum = Vector6d::Zero();
  for (int i = 0; i < 10; ++i) {
    forwardKinematics(model, data, q, qd, base);
    forwardKinematics(model, data, buffer.head(7), buffer.tail(7), base);  // segments: no copies
    forwardKinematics(model, data, q, base);
    forwardKinematics(model, data, q, qd, base);
    pointJacobian(model, data, tool, Eigen::Vector3d(0, 0, 0.01), PointFrame::kLink, J);
    pointJacobian(model, data, tool, Eigen::Vector3d(0, 0, 0.01), PointFrame::kLink, J.leftCols(7));
    sum += pointBiasAcceleration(model, data, tool, Eigen::Vector3d::Zero(), PointFrame::kLink);
    sum += pointVelocity(model, data, tool, Eigen::Vector3d::Zero(), PointFrame::kWorld);
  }
  CHECK(counter.count() == 0);
  CHECK(sum.allFinite());
}

TEST_CASE("threads share one model, each with its own data", "[kinematics][threads]") {
  const KinematicModel model = KinematicModel::fromUrdfString(syntheticUrdf(), ".", {}, "synthetic.urdf");
  const int link = model.linkIndex("finger_b");
  auto workload = [&](std::uint32_t seed, Matrix6Xd& sum) {
    std::mt19937 rng(seed);
    KinematicData data(model);
    Matrix6Xd J(6, model.nq());
    sum = Matrix6Xd::Zero(6, model.nq());
    for (int i = 0; i < 2000; ++i) {
      forwardKinematics(model, data, randomConfiguration(model, rng), randomVelocity(model, rng));
      pointJacobian(model, data, link, Eigen::Vector3d(0.01, 0, 0), PointFrame::kLink, J);
      sum += J;
      sum.col(0) += pointBiasAcceleration(model, data, link, Eigen::Vector3d::Zero(), PointFrame::kLink);
    }
  };
  constexpr int kThreads = 4;
  std::vector<Matrix6Xd> serial(kThreads), parallel(kThreads);
  for (int t = 0; t < kThreads; ++t) workload(static_cast<std::uint32_t>(100 + t), serial[static_cast<std::size_t>(t)]);
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t)
    threads.emplace_back(workload, static_cast<std::uint32_t>(100 + t),
                         std::ref(parallel[static_cast<std::size_t>(t)]));
  for (std::thread& t : threads) t.join();
  for (int t = 0; t < kThreads; ++t)
    CHECK(serial[static_cast<std::size_t>(t)] == parallel[static_cast<std::size_t>(t)]);
}
