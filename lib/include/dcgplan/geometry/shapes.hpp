#pragma once
// Collision shape descriptions (plain values) and the mesh loader that turns mesh files into
// convex point sets. Shapes are convex and centred in their own frame; the pose of a shape on its
// body is a separate local offset (see scene.hpp).

#include <Eigen/Core>
#include <memory>
#include <string>
#include <unordered_map>
#include <variant>
#include <vector>

#include "dcgplan/core/pose.hpp"

namespace dcgplan::geometry {

// Axis-aligned box centred at the origin; size = full edge lengths (URDF convention).
struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
};

struct Sphere {
  double radius = 0.0;
};

// Cylinder along z, centred (URDF convention: length = full height).
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;
};

// Capsule along z: a segment of the given length (between the two sphere centres) swept by radius.
struct Capsule {
  double radius = 0.0;
  double length = 0.0;
};

// Convex hull of a point set in the shape frame. The points are shared (immutable) between all
// scenes built from the same description; they are the vertices of the hull, not of the mesh.
struct ConvexHull {
  std::shared_ptr<const std::vector<Eigen::Vector3d>> vertices;
  std::string source;  // mesh file (for messages), may be empty
  // Per vertex, the vertices the hull's edges join it to (convexHullOf fills it): the distance
  // queries then find support points by climbing the edges. Without it they scan the vertices.
  std::shared_ptr<const std::vector<std::vector<int>>> neighbours;
};

using Shape = std::variant<Box, Sphere, Cylinder, Capsule, ConvexHull>;

struct Aabb {
  Eigen::Vector3d min = Eigen::Vector3d::Zero();
  Eigen::Vector3d max = Eigen::Vector3d::Zero();
};

// Exact bounds of a shape in its own frame.
Aabb localBounds(const Shape& shape);

// How far a shape placed at `pose` reaches along a unit direction: max over its points of
// direction . p (exact for every kind of shape).
double supportAlong(const Shape& shape, const Pose& pose, const Eigen::Vector3d& direction);

// A shape with its pose in the frame of the body that carries it.
struct PlacedShape {
  Shape shape;
  Pose offset = Pose::Identity();
};

// Scenario surfaces are solid slabs under their top face: a box of extent_x × extent_y × thickness
// whose top face is the plane z = 0 of the surface frame.
inline constexpr double kSurfaceSlabThickness = 0.02;
PlacedShape surfaceSlab(double extent_x, double extent_y, double thickness = kSurfaceSlabThickness);

// Convex hull of a point set (duplicates and interior points removed). Throws std::invalid_argument
// when fewer than 4 affinely independent points remain (a flat or empty set).
ConvexHull convexHullOf(const std::vector<Eigen::Vector3d>& points, std::string source = {});

// The triangles of a mesh file (STL, OBJ, DAE and whatever else assimp reads): every mesh of the
// file with its node transforms applied, polygons triangulated, points and lines left out; COLLADA
// files keep their own z-up frame, as in ROS. Throws InputError naming the file for a missing,
// unreadable or empty file, or one with non-finite coordinates. The one mesh reader: hulls for
// collisions (MeshLoader) and the result file's obstacle meshes both come from it.
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Eigen::Vector3i> triangles;  // indices into vertices
  // Per vertex: the diffuse rgba of its mesh's material (white where the file gives none), for
  // drawing the mesh.
  std::vector<Eigen::Vector4f> vertex_colors;
};
TriangleMesh readTriangleMesh(const std::string& path);

// Loads mesh files as convex hulls, caching each file
// so that links sharing a mesh share one hull. Not thread-safe: use one loader while building a
// scene description; the hulls it returns are immutable and may be shared freely.
class MeshLoader {
 public:
  // Hull of all vertices of the file (node transforms applied; COLLADA files keep their own z-up
  // frame as in ROS), scaled per axis. Throws InputError for a missing, unreadable or empty file.
  ConvexHull load(const std::string& path, const Eigen::Vector3d& scale = Eigen::Vector3d::Ones());

  std::size_t cachedFiles() const { return unscaled_.size(); }

 private:
  std::unordered_map<std::string, ConvexHull> unscaled_;  // key: canonical path
  std::unordered_map<std::string, ConvexHull> scaled_;    // key: canonical path + scale
};

}  // namespace dcgplan::geometry
