// The independent verifier's own convex hull (quickhull), which its FCL convex shapes walk.
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>
#include <set>

#include "convex_hull.hpp"

using dcgplan::crosscheck::convexHull;
using dcgplan::crosscheck::HullMesh;

namespace {

// Every point on or under every face (outward normals), and the surface closed: each edge in two
// triangles, once each way, and V - E + F = 2.
void isHullOf(const HullMesh& hull, const std::vector<Eigen::Vector3d>& points) {
  std::set<std::pair<int, int>> edges;
  for (const auto& t : hull.triangles) {
    const Eigen::Vector3d& a = hull.vertices[static_cast<std::size_t>(t[0])];
    const Eigen::Vector3d normal =
        (hull.vertices[static_cast<std::size_t>(t[1])] - a).cross(hull.vertices[static_cast<std::size_t>(t[2])] - a);
    REQUIRE(normal.norm() > 0.0);
    for (const Eigen::Vector3d& p : points) CHECK(normal.normalized().dot(p - a) <= 1e-9);
    for (int e = 0; e < 3; ++e)
      CHECK(edges.emplace(t[static_cast<std::size_t>(e)], t[static_cast<std::size_t>((e + 1) % 3)]).second);
  }
  for (const auto& [a, b] : edges) CHECK(edges.count({b, a}) == 1);
  const auto v = static_cast<long>(hull.vertices.size()), e = static_cast<long>(edges.size() / 2),
             f = static_cast<long>(hull.triangles.size());
  CHECK(v - e + f == 2);
}

}  // namespace

TEST_CASE("the hull of a box's corners and points inside it is the box", "[crosscheck]") {
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 8; ++i) points.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.2 : -0.2, i & 4 ? 0.3 : -0.3);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> inside(-0.09, 0.09);
  for (int i = 0; i < 200; ++i) points.emplace_back(inside(rng), inside(rng), inside(rng));
  points.emplace_back(0.1, 0.0, 0.0);  // on a face
  const HullMesh hull = convexHull(points);
  CHECK(hull.vertices.size() == 8);
  CHECK(hull.triangles.size() == 12);
  isHullOf(hull, points);
}

TEST_CASE("the hull of points on a sphere keeps every point and is closed", "[crosscheck]") {
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 500; ++i)
    points.push_back(0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized());
  const HullMesh hull = convexHull(points);
  CHECK(hull.vertices.size() == points.size());
  isHullOf(hull, points);
}

TEST_CASE("a flat or tiny point set has no solid hull", "[crosscheck]") {
  CHECK_THROWS_AS(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}}), std::invalid_argument);
  CHECK_THROWS_AS(convexHull({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0.5, 0.5, 0}}), std::invalid_argument);
}
