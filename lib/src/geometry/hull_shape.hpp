#pragma once
// A convex hull for Bullet's GJK and EPA whose support function climbs the hull's edges from the
// last answer instead of scanning every vertex (btConvexHullShape's way). On a convex polytope a
// vertex that no edge-neighbour beats along a direction is the farthest of all, so the answer is
// the exact support point; a link's hull seen a control step later is answered in a few steps.
// Its caches make it one thread's, as every ConvexShape is.

#include <BulletCollision/CollisionShapes/btConvexInternalShape.h>

#include <Eigen/Core>
#include <array>
#include <memory>
#include <vector>

namespace dcgplan::geometry::detail {

class HullShape final : public btConvexInternalShape {
 public:
  HullShape(const std::vector<Eigen::Vector3d>& vertices,
            std::shared_ptr<const std::vector<std::vector<int>>> neighbours);

  // The farthest vertex along `direction` (any length), climbing from `start`, which it updates.
  int farthest(const btVector3& direction, int& start) const;

  btVector3 localGetSupportingVertexWithoutMargin(const btVector3& direction) const override;
  void batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                         int count) const override;
  void calculateLocalInertia(btScalar mass, btVector3& inertia) const override;
  const char* getName() const override { return "dcgplan hull"; }
  void getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const override;

  void resetStarts() const {
    start_ = 0;
    bound_start_.fill(0);
  }

  // World bounds at rotation `r` and translation `t`, exact (the extreme vertices along the axes).
  void worldBounds(const Eigen::Matrix3d& r, const Eigen::Vector3d& t, Eigen::Vector3d& lo, Eigen::Vector3d& hi) const;

 private:
  btVector3 point(int vertex) const {
    const double* p = &xyz_[3 * static_cast<std::size_t>(vertex)];
    return btVector3(p[0], p[1], p[2]);
  }

  // Flat, for the climb's few cache lines: coordinates x y z per vertex, and each vertex's
  // neighbours as targets_[offsets_[v] .. offsets_[v + 1]).
  std::vector<double> xyz_;
  std::vector<int> offsets_, targets_;
  mutable int start_ = 0;                     // where the last support query ended
  mutable std::array<int, 6> bound_start_{};  // the same for the bounds: +x, -x, +y, -y, +z, -z
};

}  // namespace dcgplan::geometry::detail
