#include "dcgplan/geometry/distance.hpp"

#include "dcgplan/core/index.hpp"
#include "dcgplan/core/overloaded.hpp"
#include "hull_shape.hpp"

#include <BulletCollision/CollisionShapes/btBoxShape.h>
#include <BulletCollision/CollisionShapes/btCapsuleShape.h>
#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <BulletCollision/CollisionShapes/btCylinderShape.h>
#include <BulletCollision/CollisionShapes/btSphereShape.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

static_assert(sizeof(btScalar) == sizeof(double), "dcgplan needs the double-precision Bullet build");

namespace dcgplan::geometry {

namespace {

btVector3 toBt(const Eigen::Vector3d& v) { return btVector3(v.x(), v.y(), v.z()); }
Eigen::Vector3d toEigen(const btVector3& v) { return Eigen::Vector3d(v.x(), v.y(), v.z()); }

btTransform toBt(const Pose& pose) {
  const Eigen::Matrix3d& r = pose.linear();
  btMatrix3x3 basis(r(0, 0), r(0, 1), r(0, 2), r(1, 0), r(1, 1), r(1, 2), r(2, 0), r(2, 1), r(2, 2));
  return btTransform(basis, toBt(pose.translation()));
}

void requirePositive(double value, const char* what) {
  if (!(value > 0.0) || !std::isfinite(value))
    throw std::invalid_argument(std::string(what) + " must be positive and finite");
}

std::unique_ptr<btConvexShape> makeBullet(const Shape& description) {
  std::unique_ptr<btConvexShape> shape =
      std::visit(Overloaded{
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
                       if (!h.vertices || h.vertices->size() < 4)
                         throw std::invalid_argument("convex hull needs at least 4 vertices");
                       if (h.neighbours) return std::make_unique<detail::HullShape>(*h.vertices, h.neighbours);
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

// A rotation matrix q with q * n = (0, |n|, 0).
Eigen::Matrix3d rotationTakingToY(const Eigen::Vector3d& n) {
  const Eigen::Vector3d y = n.normalized();
  const Eigen::Vector3d helper = std::abs(y.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d x = helper.cross(y).normalized();
  const Eigen::Vector3d z = x.cross(y);
  Eigen::Matrix3d q;
  q.row(0) = x.transpose();
  q.row(1) = y.transpose();
  q.row(2) = z.transpose();
  return q;
}

}  // namespace

ConvexShape::ConvexShape(const Shape& description)
    : description_(description), local_bounds_(geometry::localBounds(description)), shape_(makeBullet(description)) {}
ConvexShape::~ConvexShape() = default;

void ConvexShape::resetSupportStarts() const {
  if (const auto* h = std::get_if<ConvexHull>(&description_); h && h->neighbours)
    static_cast<const detail::HullShape&>(*shape_).resetStarts();
}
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
  } else if (const auto* capsule = std::get_if<Capsule>(&description_)) {
    half = (0.5 * capsule->length * r.col(2).cwiseAbs()).array() + capsule->radius;
  } else if (const auto* s = std::get_if<Sphere>(&description_)) {
    half.setConstant(s->radius);
  } else if (const auto* h = std::get_if<ConvexHull>(&description_)) {
    // Exact: the extremes of the hull's vertices (the rotated local box can be far larger, and
    // every overlap of loose boxes costs a narrow-phase query), found by climbing its edges.
    if (h->neighbours) {
      Eigen::Vector3d lo, hi;
      static_cast<const detail::HullShape&>(*shape_).worldBounds(r, t, lo, hi);
      return {lo, hi};
    }
    Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
    for (const Eigen::Vector3d& v : *h->vertices) {
      const Eigen::Vector3d w = r * v;
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
    return {t + lo, t + hi};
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

DistanceSolver::DistanceSolver() : impl_(std::make_unique<Impl>()) { setAccuracy(accuracy_); }

void DistanceSolver::setAccuracy(double accuracy) {
  accuracy_ = accuracy;
  // Bullet's default (1e-4, a squared distance: 1 cm) stops GJK as soon as a new support point
  // lies within 1 cm of a simplex vertex, which on curved surfaces leaves errors of several µm.
  // Within the accuracy asked for, the lower-bound check of gjk() catches what an early stop
  // leaves.
  const double stop = std::max(accuracy, 1e-8);
  impl_->simplex.setEqualVertexThreshold(stop * stop);
}

namespace {

// Support point of a shape at a pose in a world direction (margins included: spheres, capsules).
Eigen::Vector3d support(const btConvexShape& shape, const btTransform& pose, const Eigen::Vector3d& direction) {
  const btVector3 local = shape.localGetSupportingVertex(toBt(direction) * pose.getBasis());
  return toEigen(pose(local));
}

// Overlap of A and B along n (from B towards A): how far A must move along n to separate.
double overlapAlong(const btConvexShape& a, const btTransform& ta, const btConvexShape& b, const btTransform& tb,
                    const Eigen::Vector3d& n) {
  return n.dot(support(b, tb, n)) - n.dot(support(a, ta, -n));
}

// The candidate directions that contain the exact separating / penetration axis for boxes and
// spheres: the centre-to-centre direction, the axes of both shapes and their cross products.
// Returns the one with the smallest overlap (starting from `n`, which is returned when no
// candidate is better by more than 1e-12).
Eigen::Vector3d leastOverlapAxis(const btConvexShape& a, const btTransform& ta, const btConvexShape& b,
                                 const btTransform& tb, const Pose& pose_a, const Pose& pose_b,
                                 const Eigen::Vector3d& n, double* overlap) {
  Eigen::Vector3d best_n = n;
  double best = overlapAlong(a, ta, b, tb, best_n);
  auto consider = [&](Eigen::Vector3d d) {
    const double len = d.norm();
    if (len < 1e-9) return;
    d /= len;
    for (int s = 0; s < 2; ++s, d = -d) {
      const double o = overlapAlong(a, ta, b, tb, d);
      if (o < best - 1e-12) {
        best = o;
        best_n = d;
      }
    }
  };
  consider(pose_a.translation() - pose_b.translation());
  for (int i = 0; i < 3; ++i) {
    consider(pose_a.linear().col(i));
    consider(pose_b.linear().col(i));
    for (int j = 0; j < 3; ++j) consider(pose_a.linear().col(i).cross(pose_b.linear().col(j)));
  }
  *overlap = best;
  return best_n;
}

// The exact distance from a convex shape to a box whose closest point lies inside one of the box's
// faces. When the shape lies wholly beyond a face's plane, the half-space behind that plane holds
// the box, so the gap between the plane and the shape's deepest point towards it is a lower bound;
// when that point projects into the face, the projection attains it. Faces whose plane the shape's
// centre lies beyond are tried, farthest first. `normal` points from the box towards the shape.
bool boxFaceDistance(const btConvexShape& shape, const btTransform& shape_pose, const Eigen::Vector3d& shape_centre,
                     const Box& box, const Pose& box_pose, Eigen::Vector3d* on_shape, Eigen::Vector3d* on_box,
                     Eigen::Vector3d* normal, double* distance) {
  const Eigen::Vector3d half = 0.5 * box.size;
  const Eigen::Matrix3d& axes = box_pose.linear();
  const Eigen::Vector3d centre = axes.transpose() * (shape_centre - box_pose.translation());
  const Eigen::Vector3d beyond = centre.cwiseAbs() - half;
  std::array<int, 3> order{0, 1, 2};
  std::sort(order.begin(), order.end(), [&](int i, int j) { return beyond(i) > beyond(j); });
  for (const int i : order) {
    if (!(beyond(i) > 0.0)) break;
    const double side = centre(i) > 0.0 ? 1.0 : -1.0;
    const Eigen::Vector3d n = side * axes.col(i);
    const Eigen::Vector3d deepest = support(shape, shape_pose, -n);
    const Eigen::Vector3d local = axes.transpose() * (deepest - box_pose.translation());
    const double gap = side * local(i) - half(i);
    if (!(gap >= 0.0)) continue;
    const int j = (i + 1) % 3, k = (i + 2) % 3;
    if (!(std::abs(local(j)) <= half(j) && std::abs(local(k)) <= half(k))) continue;
    *on_shape = deepest;
    *on_box = deepest - gap * n;
    *normal = n;
    *distance = gap;
    return true;
  }
  return false;
}

// The exact distance between two cylinders whose axes lie in one plane (they meet or are parallel,
// as the links on either side of a wrist joint). The reflection through that plane maps each
// cylinder onto itself, so for separated cylinders the midpoints of a closest pair and of its
// mirror image are a closest pair in the plane (the distance is convex), where each cylinder is a
// rectangle: its axis segment widened by its radius. Their distance is that of the nearest corner
// of one to an edge of the other. False for cylinders whose axes are skew, that overlap or touch.
bool coplanarCylinderDistance(const Cylinder& a, const Pose& pose_a, const Cylinder& b, const Pose& pose_b,
                              SignedDistance* out) {
  const Eigen::Vector3d axis_a = pose_a.linear().col(2), axis_b = pose_b.linear().col(2);
  const Eigen::Vector3d between = pose_b.translation() - pose_a.translation();
  Eigen::Vector3d plane_normal = axis_a.cross(axis_b);
  if (plane_normal.norm() < 1e-9) plane_normal = axis_a.cross(between);    // parallel axes
  if (plane_normal.norm() < 1e-9) plane_normal = axis_a.unitOrthogonal();  // the same line
  plane_normal.normalize();
  if (std::abs(plane_normal.dot(between)) > 1e-12) return false;  // skew axes
  // In-plane coordinates: x along A's axis, y across it, origin at A's centre.
  const Eigen::Vector3d across = plane_normal.cross(axis_a);
  const auto inPlane = [&](const Eigen::Vector3d& v) { return Eigen::Vector2d(axis_a.dot(v), across.dot(v)); };
  const Eigen::Vector2d centre_b = inPlane(between), along_b = inPlane(axis_b).normalized();
  const Eigen::Vector2d side_b(-along_b.y(), along_b.x());
  const std::array<Eigen::Vector2d, 2> axes_a{Eigen::Vector2d::UnitX(), Eigen::Vector2d::UnitY()};
  const std::array<Eigen::Vector2d, 2> axes_b{along_b, side_b};
  const Eigen::Vector2d half_a(a.length / 2, a.radius), half_b(b.length / 2, b.radius);
  // Separated along one of the four edge normals, or not at all (rectangles are convex polygons).
  bool separated = false;
  for (const auto& axes : {axes_a, axes_b})
    for (const Eigen::Vector2d& n : axes) {
      const double reach_a = half_a.x() * std::abs(n.x()) + half_a.y() * std::abs(n.y());
      const double reach_b = half_b.x() * std::abs(n.dot(along_b)) + half_b.y() * std::abs(n.dot(side_b));
      separated = separated || std::abs(n.dot(centre_b)) > reach_a + reach_b;
    }
  if (!separated) return false;
  std::array<Eigen::Vector2d, 4> corners_a, corners_b;
  for (int k = 0; k < 4; ++k) {
    const double sx = (k & 1) ? 1.0 : -1.0, sy = (k & 2) ? 1.0 : -1.0;
    at(corners_a, k) = Eigen::Vector2d(sx * half_a.x(), sy * half_a.y());
    at(corners_b, k) = centre_b + sx * half_b.x() * along_b + sy * half_b.y() * side_b;
  }
  constexpr std::array<std::array<int, 2>, 4> kEdges{{{0, 1}, {1, 3}, {3, 2}, {2, 0}}};
  double best = INFINITY;
  Eigen::Vector2d on_a, on_b;
  const auto consider = [&](const Eigen::Vector2d& corner, const std::array<Eigen::Vector2d, 4>& other,
                            bool corner_of_a) {
    for (const auto& [i, j] : kEdges) {
      const Eigen::Vector2d p = at(other, i), edge = at(other, j) - p;
      const double t = std::clamp((corner - p).dot(edge) / edge.squaredNorm(), 0.0, 1.0);
      const Eigen::Vector2d nearest = p + t * edge;
      const double d = (corner - nearest).norm();
      if (d < best) {
        best = d;
        on_a = corner_of_a ? corner : nearest;
        on_b = corner_of_a ? nearest : corner;
      }
    }
  };
  for (const Eigen::Vector2d& corner : corners_a) consider(corner, corners_b, true);
  for (const Eigen::Vector2d& corner : corners_b) consider(corner, corners_a, false);
  if (!(best > 1e-12)) return false;  // touching: no normal
  const auto inWorld = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector3d(pose_a.translation() + p.x() * axis_a + p.y() * across);
  };
  out->point_a = inWorld(on_a);
  out->point_b = inWorld(on_b);
  out->distance = best;
  out->normal = (out->point_a - out->point_b) / best;
  return true;
}

// The centre of a shape's local bounding box, in the world.
Eigen::Vector3d worldCentre(const ConvexShape& shape, const Pose& pose) {
  return pose * (0.5 * (shape.localBounds().min + shape.localBounds().max));
}

}  // namespace
DistanceSolver::~DistanceSolver() = default;

bool DistanceSolver::fartherThan(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                 double margin) {
  const Eigen::Vector3d centre_a = worldCentre(a, pose_a), centre_b = worldCentre(b, pose_b);
  const Eigen::Vector3d between = centre_a - centre_b;
  const double length = between.norm();
  if (!(length > margin)) return false;
  return -overlapAlong(a.bullet(), toBt(pose_a), b.bullet(), toBt(pose_b), between / length) > margin;
}

SignedDistance DistanceSolver::gjk(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b, const Pose& pose_b,
                                   Eigen::Vector3d guess, bool* ok, double* lower_out) {
  // btGjkPairDetector always starts from the axis (0, 1, 0). Started far from the answer it can
  // stop on a degenerate simplex several µm short on curved surfaces, so solve in a rotated frame
  // whose y axis is the best guess of the normal, and repeat from the result while the
  // support-function lower bound disagrees with the distance.
  if (guess.norm() < 1e-12) guess = Eigen::Vector3d::UnitY();
  const btTransform ta = toBt(pose_a), tb = toBt(pose_b);
  SignedDistance result;
  *ok = false;
  for (int pass = 0; pass < 3; ++pass) {
    const Eigen::Matrix3d q = rotationTakingToY(guess);
    Pose qa = pose_a, qb = pose_b;
    qa.linear() = q * pose_a.linear();
    qa.translation() = q * pose_a.translation();
    qb.linear() = q * pose_b.linear();
    qb.translation() = q * pose_b.translation();

    btGjkPairDetector detector(&a.bullet(), &b.bullet(), &impl_->simplex, &impl_->epa);
    btGjkPairDetector::ClosestPointInput input;
    input.m_transformA = toBt(qa);
    input.m_transformB = toBt(qb);
    btPointCollector collector;
    detector.getClosestPoints(input, collector, nullptr);
    if (!collector.m_hasResult) break;
    const Eigen::Vector3d normal = toEigen(collector.m_normalOnBInWorld);
    const double length = normal.norm();
    if (!(length > 0.0) || !std::isfinite(length) || !std::isfinite(collector.m_distance)) break;

    SignedDistance r;
    r.normal = q.transpose() * (normal / length);
    r.distance = collector.m_distance;
    r.point_b = q.transpose() * toEigen(collector.m_pointInWorld);
    r.point_a = r.point_b + r.distance * r.normal;
    if (r.distance < 0.0) {
      result = r;
      *ok = true;
      break;
    }
    // Separated: any direction's support gap is a lower bound of the distance.
    const double lower = -overlapAlong(a.bullet(), ta, b.bullet(), tb, r.normal);
    if (!*ok || r.distance < result.distance) {
      result = r;
      *lower_out = lower;
    }
    *ok = true;
    if (result.distance - lower <= accuracy_) break;
    guess = r.normal;
  }
  return result;
}

SignedDistance DistanceSolver::compute(const ConvexShape& a, const Pose& pose_a, const ConvexShape& b,
                                       const Pose& pose_b, const Eigen::Vector3d* normal_hint) {
  const Eigen::Vector3d centre_a = worldCentre(a, pose_a), centre_b = worldCentre(b, pose_b);
  if (box_faces_) {
    SignedDistance face;
    if (const auto* box = std::get_if<Box>(&b.description());
        box != nullptr && boxFaceDistance(a.bullet(), toBt(pose_a), centre_a, *box, pose_b, &face.point_a,
                                          &face.point_b, &face.normal, &face.distance)) {
      ++box_face_hits_;
      return face;
    }
    if (const auto* box = std::get_if<Box>(&a.description());
        box != nullptr && boxFaceDistance(b.bullet(), toBt(pose_b), centre_b, *box, pose_a, &face.point_b,
                                          &face.point_a, &face.normal, &face.distance)) {
      face.normal = -face.normal;
      ++box_face_hits_;
      return face;
    }
  }
  if (coplanar_cylinders_) {
    const auto* cylinder_a = std::get_if<Cylinder>(&a.description());
    const auto* cylinder_b = std::get_if<Cylinder>(&b.description());
    SignedDistance planar;
    if (cylinder_a != nullptr && cylinder_b != nullptr &&
        coplanarCylinderDistance(*cylinder_a, pose_a, *cylinder_b, pose_b, &planar)) {
      ++coplanar_cylinder_hits_;
      return planar;
    }
  }
  const bool hinted = normal_hint != nullptr && normal_hint->squaredNorm() > 0.25;
  bool ok = false;
  double lower = 0.0;
  SignedDistance r =
      gjk(a, pose_a, b, pose_b, hinted ? *normal_hint : Eigen::Vector3d(centre_a - centre_b), &ok, &lower);
  const btTransform ta = toBt(pose_a), tb = toBt(pose_b);
  if (!ok) {
    ++fallbacks_;  // not seen in the tests; the refinement below still gives a lower bound
    r = SignedDistance{};
    r.normal = (centre_a - centre_b).norm() > 1e-12 ? Eigen::Vector3d((centre_a - centre_b).normalized())
                                                    : Eigen::Vector3d::UnitZ();
    r.distance = -overlapAlong(a.bullet(), ta, b.bullet(), tb, r.normal);
  }
  if (!ok || r.distance < 0.0) lower = -overlapAlong(a.bullet(), ta, b.bullet(), tb, r.normal);
  if (hinted && ok && r.distance >= 0.0 && r.distance - lower > accuracy_) {
    // A hint far from the answer (the pair moved a lot) can leave GJK short: start again from the
    // centres and keep the better answer.
    bool centred_ok = false;
    double centred_lower = 0.0;
    const SignedDistance centred = gjk(a, pose_a, b, pose_b, centre_a - centre_b, &centred_ok, &centred_lower);
    if (centred_ok && centred.distance < r.distance) {
      r = centred;
      lower = centred.distance >= 0.0 ? centred_lower : -overlapAlong(a.bullet(), ta, b.bullet(), tb, r.normal);
    }
  }
  // Separated with a tight bound: GJK's answer is exact.
  if (ok && r.distance >= 0.0 && r.distance - lower <= accuracy_) return r;

  // Penetrating, touching with an arbitrary normal, or a failed query. EPA approximates curved
  // Minkowski differences by an inscribed polytope (so its depth is a lower bound of the true
  // depth) and can stop on a wrong face in symmetric configurations (identical boxes with
  // coincident centres); touching shapes leave GJK with an arbitrary normal. The overlap along
  // any direction is an upper bound of the depth: take the axis of least overlap among EPA's
  // normal and the candidates, then move A out along it until the pair is just separated and let
  // GJK (accurate when separated) refine the axis and find witness points inside the contact
  // region; shifting back gives the penetration witnesses.
  double overlap = 0.0;
  Eigen::Vector3d n = leastOverlapAxis(a.bullet(), ta, b.bullet(), tb, pose_a, pose_b, r.normal, &overlap);
  if (ok && r.distance >= 0.0 && -overlap <= lower + 1e-12) return r;  // no better axis: keep GJK's
  constexpr double kClearance = 1e-3;
  for (int iteration = 0; iteration < 4; ++iteration) {
    const double shift = overlap + kClearance;
    Pose moved = pose_a;
    moved.translation() += shift * n;
    bool separated_ok = false;
    double separated_lower = 0.0;
    const SignedDistance s = gjk(a, moved, b, pose_b, n, &separated_ok, &separated_lower);
    if (!separated_ok || s.distance < 0.0) break;
    SignedDistance refined;
    refined.point_b = s.point_b;
    if (ok && r.distance >= 0.0) {
      // Touching or separated: GJK's distance was right, only its normal was arbitrary.
      refined.distance = r.distance;
      refined.normal = s.normal;
    } else {
      refined.distance = -overlap;
      refined.normal = n;
    }
    refined.point_a = refined.point_b + refined.distance * refined.normal;
    r = refined;
    // A better axis (curved shapes): iterate from the separated query's normal.
    const double next = overlapAlong(a.bullet(), ta, b.bullet(), tb, s.normal);
    if (!(next < overlap - 1e-12) || r.distance >= 0.0) break;
    overlap = next;
    n = s.normal;
  }
  return r;
}

}  // namespace dcgplan::geometry
