// The independent verifier's signed distance of two FCL shapes: exact apart and in a deep overlap,
// and no abort for shapes flush with each other (FCL's EPA can fail there: a base standing on the
// table).
#include <catch2/catch.hpp>
#include <cmath>

#include "collision_world.hpp"

using dcgplan::crosscheck::signedDistance;

namespace {

fcl::CollisionObjectd placed(std::shared_ptr<fcl::CollisionGeometryd> shape, const Eigen::Vector3d& at,
                             const Eigen::Matrix3d& rotation = Eigen::Matrix3d::Identity()) {
  fcl::Transform3d pose = fcl::Transform3d::Identity();
  pose.linear() = rotation;
  pose.translation() = at;
  return fcl::CollisionObjectd(std::move(shape), pose);
}

}  // namespace

TEST_CASE("signed distances of a cylinder and a slab: apart, flush, sunk in", "[crosscheck]") {
  auto slab = std::make_shared<fcl::Boxd>(1.6, 1.8, 0.02);
  auto base = std::make_shared<fcl::Cylinderd>(0.1, 0.2);
  fcl::CollisionObjectd table = placed(slab, Eigen::Vector3d(0.0, 0.3, -0.01));  // top face at z = 0
  for (const double gap : {0.05, 0.003, 1e-5}) {
    fcl::CollisionObjectd standing = placed(base, Eigen::Vector3d(-0.55, 0.0, 0.1 + gap));
    CHECK(signedDistance(standing, table) == Approx(gap).margin(1e-7));
  }
  for (int i = 0; i < 20; ++i) {  // flush: the depth is 0 to 0.1 mm, whatever the place on the table
    fcl::CollisionObjectd flush = placed(base, Eigen::Vector3d(-0.55 + 0.05 * i, 0.01 * i, 0.1));
    const double d = signedDistance(flush, table);
    CHECK(d <= 1e-7);
    CHECK(d >= -1e-4);
  }
  for (const double depth : {0.002, 0.01, 0.05}) {
    fcl::CollisionObjectd sunk = placed(base, Eigen::Vector3d(-0.55, 0.0, 0.1 - depth));
    CHECK(signedDistance(sunk, table) == Approx(-depth).margin(1e-5));
  }
}

TEST_CASE("signed distances of two boxes, one turned: apart and overlapping", "[crosscheck]") {
  auto cube = std::make_shared<fcl::Boxd>(0.06, 0.06, 0.06);
  const Eigen::Matrix3d turned = Eigen::AngleAxisd(0.25 * M_PI, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  fcl::CollisionObjectd a = placed(cube, Eigen::Vector3d::Zero());
  const double corner = 0.03 * std::sqrt(2.0);  // the turned cube's corner along x
  for (const double gap : {0.01, 0.001, -0.002, -0.01}) {
    fcl::CollisionObjectd b = placed(cube, Eigen::Vector3d(0.03 + corner + gap, 0.0, 0.0), turned);
    CHECK(signedDistance(a, b) == Approx(gap).margin(1e-5));
  }
}

TEST_CASE("shapes at coordinates no world has: FCL cannot measure them, and the distance says so instead of throwing",
          "[crosscheck]") {
  // Two links of an arm 5e199 m from the origin (a fuzzed file): every digit of their offset is lost.
  const Eigen::Vector3d far(5.2634066942086802467e+199, 1.9285913794719965437e-168, -2.2273778176266796473e+168);
  Eigen::Matrix3d turned;
  turned << -3.5091468672693745463e-06, -0.99999999999325372979, -1.0855063312504665991e-06, 0.95533648911916102531,
      -3.6732051033465739314e-06, 0.29552020665934586319, -0.29552020666133954618, 0.0, 0.95533648912560598099;
  fcl::CollisionObjectd a = placed(std::make_shared<fcl::Cylinderd>(0.07, 0.1575), far);
  fcl::CollisionObjectd b = placed(std::make_shared<fcl::Cylinderd>(0.065, 0.2045),
                                   Eigen::Vector3d(far.x(), 0.030216941130918113789, far.z()), turned);
  double d = 0.0;
  CHECK_NOTHROW(d = signedDistance(a, b));
  CHECK(std::isnan(d));
}
