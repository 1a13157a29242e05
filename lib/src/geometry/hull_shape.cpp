#include "hull_shape.hpp"

#include <stdexcept>

namespace dcgplan::geometry::detail {

HullShape::HullShape(const std::vector<Eigen::Vector3d>& vertices,
                     std::shared_ptr<const std::vector<std::vector<int>>> neighbours) {
  m_shapeType = CUSTOM_CONVEX_SHAPE_TYPE;
  if (!neighbours || neighbours->size() != vertices.size())
    throw std::invalid_argument("a hull shape needs every vertex's neighbours");
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    xyz_.insert(xyz_.end(), {vertices[v].x(), vertices[v].y(), vertices[v].z()});
    offsets_.push_back(static_cast<int>(targets_.size()));
    for (int n : (*neighbours)[v]) {
      if (n < 0 || static_cast<std::size_t>(n) >= vertices.size())
        throw std::invalid_argument("a hull vertex's neighbour is no vertex");
      targets_.push_back(n);
    }
  }
  offsets_.push_back(static_cast<int>(targets_.size()));
}

int HullShape::farthest(const btVector3& direction, int& start) const {
  const double dx = direction.x(), dy = direction.y(), dz = direction.z();
  const double* xyz = xyz_.data();
  const auto along = [&](int v) { return xyz[3 * v] * dx + xyz[3 * v + 1] * dy + xyz[3 * v + 2] * dz; };
  int at = start;
  double best = along(at);
  for (;;) {
    int next = at;
    for (int k = offsets_[static_cast<std::size_t>(at)], end = offsets_[static_cast<std::size_t>(at) + 1]; k < end;
         ++k) {
      const int n = targets_[static_cast<std::size_t>(k)];
      const double value = along(n);
      if (value > best) best = value, next = n;
    }
    if (next == at) break;
    at = next;
  }
  start = at;
  return at;
}

btVector3 HullShape::localGetSupportingVertexWithoutMargin(const btVector3& direction) const {
  return point(farthest(direction, start_));
}

void HullShape::batchedUnitVectorGetSupportingVertexWithoutMargin(const btVector3* directions, btVector3* out,
                                                                  int count) const {
  for (int i = 0; i < count; ++i) {
    out[i] = point(farthest(directions[i], start_));
    out[i][3] = out[i].dot(directions[i]);  // as btConvexHullShape leaves it
  }
}

void HullShape::calculateLocalInertia(btScalar mass, btVector3& inertia) const {
  // Of the bounding box (Bullet's own approximation for hulls); the planner never asks for it.
  btVector3 lo, hi;
  getAabb(btTransform::getIdentity(), lo, hi);
  const btVector3 size = hi - lo;
  inertia = mass / 12.0 *
            btVector3(size.y() * size.y() + size.z() * size.z(), size.x() * size.x() + size.z() * size.z(),
                      size.x() * size.x() + size.y() * size.y());
}

void HullShape::getAabb(const btTransform& t, btVector3& aabb_min, btVector3& aabb_max) const {
  Eigen::Matrix3d r;
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) r(i, j) = t.getBasis()[i][j];
  const btVector3& o = t.getOrigin();
  Eigen::Vector3d lo, hi;
  worldBounds(r, Eigen::Vector3d(o.x(), o.y(), o.z()), lo, hi);
  aabb_min = btVector3(lo.x(), lo.y(), lo.z());
  aabb_max = btVector3(hi.x(), hi.y(), hi.z());
}

void HullShape::worldBounds(const Eigen::Matrix3d& r, const Eigen::Vector3d& t, Eigen::Vector3d& lo,
                            Eigen::Vector3d& hi) const {
  for (int axis = 0; axis < 3; ++axis) {
    // World axis `axis` in the hull's frame is row `axis` of r.
    const btVector3 along(r(axis, 0), r(axis, 1), r(axis, 2));
    const btVector3 top = point(farthest(along, bound_start_[2 * axis]));
    const btVector3 bottom = point(farthest(-along, bound_start_[2 * axis + 1]));
    hi[axis] = t[axis] + top.dot(along);
    lo[axis] = t[axis] + bottom.dot(along);
  }
}

}  // namespace dcgplan::geometry::detail
