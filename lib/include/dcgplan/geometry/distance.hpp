#pragma once
// Signed distance between two convex shapes (Bullet GJK + EPA, double precision, zero margins).

#include <Eigen/Core>
#include <memory>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/shapes.hpp"

class btConvexShape;

namespace dcgplan::geometry {

// A Bullet convex shape built from a Shape description, with every collision margin at 0 (spheres
// and capsules are a point / segment whose Bullet "margin" is the radius itself: still exact).
// Owned by one thread; not copyable.
class ConvexShape {
 public:
  explicit ConvexShape(const Shape& description);
  ~ConvexShape();
  ConvexShape(ConvexShape&&) noexcept;
  ConvexShape& operator=(ConvexShape&&) noexcept;
  ConvexShape(const ConvexShape&) = delete;
  ConvexShape& operator=(const ConvexShape&) = delete;

  const Shape& description() const { return description_; }
  const Aabb& localBounds() const { return local_bounds_; }
  // World bounds at a pose (tight for every kind of shape; a hull's from its vertices).
  Aabb worldBounds(const Pose& pose) const;
  const btConvexShape& bullet() const { return *shape_; }
  // A hull with edges climbs to its support points from where its last query ended
  // (hull_shape.hpp); this forgets those starts, so that the queries after it give the same
  // support points (also where several vertices tie) whatever came before.
  void resetSupportStarts() const;

 private:
  Shape description_;
  Aabb local_bounds_;
  std::unique_ptr<btConvexShape> shape_;
};

struct SignedDistance {
  double distance = 0.0;                              // > 0 separated, < 0 penetrating (minus the penetration depth)
  Eigen::Vector3d point_a = Eigen::Vector3d::Zero();  // witness on A's surface, world frame
  Eigen::Vector3d point_b = Eigen::Vector3d::Zero();  // witness on B's surface, world frame
  // Unit normal from B towards A: moving A along it by -distance (or B against it) makes them
  // just touch. point_a = point_b + distance * normal.
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();
};

// Scratch objects for distance queries (simplex and penetration-depth solvers). Cheap; give each
// thread its own.
class DistanceSolver {
 public:
  DistanceSolver();
  ~DistanceSolver();
  DistanceSolver(const DistanceSolver&) = delete;
  DistanceSolver& operator=(const DistanceSolver&) = delete;

  // `normal_hint`, when given and not zero, starts GJK from that normal (from b towards a) instead
  // of the line between the centres: the last normal of a pair that moved a little is close to
  // the answer, and GJK then needs few iterations.
  SignedDistance compute(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                         const Eigen::Vector3d* normal_hint = nullptr);

  // True when the two shapes are proven to be more than `margin` apart: their support gap along
  // the line between their centres (a lower bound of the distance, two support points) exceeds it.
  // Far pairs that pass the bounding boxes' test then cost no GJK query.
  static bool fartherThan(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                          double margin);

  // How often GJK and EPA both failed and the fallback (centre-to-centre estimate) was used.
  std::size_t fallbackCount() const { return fallbacks_; }

  // How far a separated distance may exceed its proven lower bound before GJK is run again from a
  // better start (m). The default gives exact distances; controllers trade it for speed (1e-5 m
  // is far below any margin they keep). GJK also stops as soon as a new support point lies within
  // this distance (but at least 1e-8 m) of a vertex of its simplex.
  void setAccuracy(double accuracy);
  double accuracy() const { return accuracy_; }

  // A pair with a box whose closest point lies inside one of the box's faces gets its distance
  // from the face's plane and one support point, exactly and without GJK (on by default; off,
  // every pair goes through GJK, for comparison).
  void setBoxFaceShortcut(bool on) { box_faces_ = on; }
  // How many queries the box-face shortcut answered.
  std::size_t boxFaceCount() const { return box_face_hits_; }
  // Two separated cylinders whose axes lie in one plane (the links on either side of a wrist
  // joint) get their exact distance from the rectangles they cut out of that plane, without GJK
  // (on by default; off, for comparison).
  void setCoplanarCylinderShortcut(bool on) { coplanar_cylinders_ = on; }
  std::size_t coplanarCylinderCount() const { return coplanar_cylinder_hits_; }

 private:
  // `*lower`: for a separated result, the support gap along its normal (a lower bound of the
  // distance); left alone otherwise.
  SignedDistance gjk(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                     Eigen::Vector3d guess, bool* ok, double* lower);

  struct Impl;
  std::unique_ptr<Impl> impl_;
  std::size_t fallbacks_ = 0;
  double accuracy_ = 1e-10;
  bool box_faces_ = true;
  std::size_t box_face_hits_ = 0;
  bool coplanar_cylinders_ = true;
  std::size_t coplanar_cylinder_hits_ = 0;
};

}  // namespace dcgplan::geometry
