#pragma once
// The convex hull of a point set (quickhull), for FCL's convex shapes: its vertices and outward
// triangles, so that FCL can walk the hull's edges to find support points.

#include <Eigen/Core>
#include <array>
#include <vector>

namespace dcgplan::crosscheck {

struct HullMesh {
  std::vector<Eigen::Vector3d> vertices;      // the hull's corners only
  std::vector<std::array<int, 3>> triangles;  // counter-clockwise seen from outside
};

// Points closer than a relative 1e-9 of the set's size to a face count as on it. Throws
// std::invalid_argument for a set with no volume (fewer than 4 points, or all on a plane).
HullMesh convexHull(const std::vector<Eigen::Vector3d>& points);

}  // namespace dcgplan::crosscheck
