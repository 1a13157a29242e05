// Support points of convex hulls found by climbing the hull's edges (geometry/hull_shape.cpp),
// against the brute-force scan over every vertex: the same support value for every direction,
// warm-started or not, the same bounds, and the same distances as Bullet's own hull shape.
#include <BulletCollision/CollisionShapes/btConvexShape.h>

#include <catch2/catch.hpp>
#include <random>

#include "analytic.hpp"
#include "dcgplan/geometry/distance.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;
using namespace dcgplan::geometry::testing;

namespace {

// A hull of `count` points: on an ellipsoid, or inside a box with a few points on its faces.
ConvexHull randomHull(std::mt19937& rng, int count, bool round) {
  std::normal_distribution<double> normal;
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  const Eigen::Vector3d radii(0.05 + 0.1 * std::abs(normal(rng)), 0.03 + 0.05 * std::abs(normal(rng)), 0.08);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < count; ++i) {
    Eigen::Vector3d p;
    if (round)
      p = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
    else
      p = Eigen::Vector3d(uniform(rng), uniform(rng), uniform(rng));
    points.push_back(p.cwiseProduct(radii));
  }
  return convexHullOf(points, "random");
}

double bruteSupport(const ConvexHull& hull, const Eigen::Vector3d& direction) {
  double best = -INFINITY;
  for (const Eigen::Vector3d& v : *hull.vertices) best = std::max(best, v.dot(direction));
  return best;
}

}  // namespace

TEST_CASE("hull support by climbing the edges equals the scan over all vertices", "[distance]") {
  std::mt19937 rng(11);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 12; ++trial) {
    const ConvexHull hull = randomHull(rng, trial % 2 ? 400 : 60, trial % 3 != 0);
    REQUIRE(hull.neighbours);
    REQUIRE(hull.neighbours->size() == hull.vertices->size());
    const ConvexShape shape(hull);
    // Directions that wander (as a controller's do from step to step) and ones that jump.
    Eigen::Vector3d d = Eigen::Vector3d::UnitX();
    for (int k = 0; k < 2000; ++k) {
      if (k % 2)
        d = (d + 0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng))).normalized();
      else
        d = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      const btVector3 s = shape.bullet().localGetSupportingVertexWithoutMargin(btVector3(d.x(), d.y(), d.z()));
      const double climbed = Eigen::Vector3d(s.x(), s.y(), s.z()).dot(d);
      REQUIRE(climbed == Approx(bruteSupport(hull, d)).margin(1e-15));
    }
    // World bounds: the extremes of the rotated vertices.
    for (int k = 0; k < 50; ++k) {
      const Pose pose = randomPose(rng, 0.5);
      const Aabb bounds = shape.worldBounds(pose);
      Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = -lo;
      for (const Eigen::Vector3d& v : *hull.vertices) {
        lo = lo.cwiseMin(pose * v);
        hi = hi.cwiseMax(pose * v);
      }
      CHECK((bounds.min - lo).cwiseAbs().maxCoeff() < 1e-15);
      CHECK((bounds.max - hi).cwiseAbs().maxCoeff() < 1e-15);
    }
  }
}

TEST_CASE("distances between hulls with climbing support equal those of Bullet's hull shape", "[distance]") {
  std::mt19937 rng(5);
  DistanceSolver climbing_solver, scanning_solver;
  for (int trial = 0; trial < 40; ++trial) {
    const ConvexHull a = randomHull(rng, 200, trial % 2 == 0), b = randomHull(rng, 80, trial % 3 == 0);
    ConvexHull a_plain = a, b_plain = b;  // the same vertices without edges: Bullet scans them
    a_plain.neighbours.reset();
    b_plain.neighbours.reset();
    const ConvexShape climbing_a(a), climbing_b(b), scanning_a(a_plain), scanning_b(b_plain);
    for (int k = 0; k < 25; ++k) {
      const Pose pa = randomPose(rng, 0.15), pb = randomPose(rng, 0.15);
      const double climbed = climbing_solver.compute(climbing_a, pa, climbing_b, pb).distance;
      const double scanned = scanning_solver.compute(scanning_a, pa, scanning_b, pb).distance;
      REQUIRE(climbed == Approx(scanned).margin(1e-9));
    }
  }
}
