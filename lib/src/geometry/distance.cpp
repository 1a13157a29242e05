#include "dcgplan/geometry/distance.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <cmath>
#include <stdexcept>

static_assert(sizeof(btScalar) == sizeof(double), "dcgplan needs the double-precision Bullet build");

namespace dcgplan::geometry {

namespace {

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform toBt(const Pose& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, toBt(pose.translation()));
}

void requirePositive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value)) throw std::invalid_argument(std::string(what) + " must be positive and finite");
}

std::unique_ptr<btConvexShape> makeBullet(const Shape& description) {
  std::unique_ptr<btConvexShape> shape = std::visit(
      Overloaded{
          [](const Box& b) -> std::unique_ptr<btConvexShape> {
            for (int i = 0; i < 3; ++i) requirePositive(b.size(i), "box size");
            return std::make_unique<btBoxShape>(toBt(0.5 * b.size));
          },
          [](const Sphere& s) -> std::unique_ptr<btConvexShape> {
            requirePositive(s.radius, "sphere radius");
            return std::make_unique<btSphereShape>(s.radius);  // a point with the radius as margin
          },
          [](const Cylinder& c) -> std::unique_ptr<btConvexShape> {
            requirePositive(c.radius, "cylinder radius");
            requirePositive(c.length, "cylinder length");
            return std::make_unique<btCylinderShapeZ>(btVector3(c.radius, c.radius, 0.5 * c.length));
          },
          [](const Capsule& c) -> std::unique_ptr<btConvexShape> {
            requirePositive(c.radius, "capsule radius");
            if (!(c.length >= 0.0)) throw std::invalid_argument("capsule length must be non-negative");
            return std::make_unique<btCapsuleShapeZ>(c.radius, c.length);  // a segment, radius as margin
          },
          [](const ConvexHull& h) -> std::unique_ptr<btConvexShape> {
            if (!h.vertices || h.vertices->size() < 4) throw std::invalid_argument("convex hull needs at least 4 vertices");
            auto hull = std::make_unique<btConvexHullShape>();
            for (const Eigen::Vector3d& v : *h.vertices) hull->addPoint(toBt(v), false);
            hull->recalcLocalAabb();
            return hull;
          },
      },
      description);
  // Zero margin for boxes, cylinders and hulls (Bullet keeps the full extents when the margin
  // changes). Spheres and capsules ignore this: their margin is their radius, which is exact.
  shape->setMargin(0.0);
  return shape;
}

}  // namespace

ConvexShape::ConvexShape(const Shape& description)
    : description_(description), local_bounds_(geometry::localBounds(description)), shape_(makeBullet(description)) {}
ConvexShape::~ConvexShape() = default;
ConvexShape::ConvexShape(ConvexShape&&) noexcept = default;
ConvexShape& ConvexShape::operator=(ConvexShape&&) noexcept = default;

Aabb ConvexShape::worldBounds(const Pose& pose) const {
  const Eigen::Matrix3d& r = pose.linear();
  const Eigen::Vector3d& t = pose.translation();
  Eigen::Vector3d half;
  Eigen::Vector3d centre = t;
  if (const auto* c = std::get_if<Cylinder>(&description_)) {
    // Disc of radius r spanned by the local x, y axes: extent r * sqrt(1 - a_z^2) per world axis.
    for (int i = 0; i < 3; ++i) {
      const double az = r(i, 2);
      half(i) = c->radius * std::sqrt(std::max(0.0, 1.0 - az * az)) + 0.5 * c->length * std::abs(az);
    }
  } else if (const auto* c = std::get_if<Capsule>(&description_)) {
    half = (0.5 * c->length * r.col(2).cwiseAbs()).array() + c->radius;
  } else if (const auto* s = std::get_if<Sphere>(&description_)) {
    half.setConstant(s->radius);
  } else {
    const Eigen::Vector3d local_centre = 0.5 * (local_bounds_.min + local_bounds_.max);
    const Eigen::Vector3d local_half = 0.5 * (local_bounds_.max - local_bounds_.min);
    centre = t + r * local_centre;
    half = r.cwiseAbs() * local_half;
  }
  return {centre - half, centre + half};
}

struct DistanceSolver::Impl {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
};

DistanceSolver::DistanceSolver() : impl_(std::make_unique<Impl>()) {}
DistanceSolver::~DistanceSolver() = default;

SignedDistance DistanceSolver::compute(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b,
                                       const Pose& pose_b) {
  btGjkPairDetector detector(&a.bullet(), &b.bullet(), &impl_->simplex, &impl_->epa);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA = toBt(pose_a);
  input.m_transformB = toBt(pose_b);
  btPointCollector collector;
  detector.getClosestPoints(input, collector, nullptr);

  SignedDistance result;
  if (collector.m_hasResult) {
    Eigen::Vector3d normal = toEigen(collector.m_normalOnBInWorld);
    const double length = normal.norm();
    if (length > 0.0 && std::isfinite(length) && std::isfinite(collector.m_distance)) {
      result.normal = normal / length;
      result.distance = collector.m_distance;
      result.point_b = toEigen(collector.m_pointInWorld);
      result.point_a = result.point_b + result.distance * result.normal;
      return result;
    }
  }
  // Neither GJK nor EPA produced a usable answer (only seen for exactly coincident, identical
  // shapes): report contact between the centres, which keeps a collision constraint active.
  ++fallbacks_;
  const Eigen::Vector3d ca = pose_a.translation();
  const Eigen::Vector3d cb = pose_b.translation();
  const Eigen::Vector3d diff = ca - cb;
  result.normal = diff.norm() > 1e-12 ? Eigen::Vector3d(diff.normalized()) : Eigen::Vector3d::UnitZ();
  result.distance = 0.0;
  result.point_a = result.point_b = 0.5 * (ca + cb);
  return result;
}

}  // namespace dcgplan::geometry
