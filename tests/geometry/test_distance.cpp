// Signed distances of convex shape pairs against analytic values.

#include <catch2/catch.hpp>

#include <array>
#include <cmath>
#include <random>

#include "analytic.hpp"
#include "dcgplan/geometry/distance.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;
using namespace dcgplan::geometry::testing;

namespace {

constexpr double kTol = 1e-7;     // distances of polytopes and spheres
constexpr double kCurved = 1e-6;  // distances involving cylinders (GJK converges on a curved surface)

// Signed distance of a world point to a shape at a pose, analytic.
double surfaceDistance(const Shape& shape, const Pose& pose, const Eigen::Vector3d& world) {
  const Eigen::Vector3d p = pose.inverse() * world;
  if (const auto* b = std::get_if<Box>(&shape)) return sdBox(p, 0.5 * b->size);
  if (const auto* s = std::get_if<Sphere>(&shape)) return sdSphere(p, s->radius);
  if (const auto* c = std::get_if<Cylinder>(&shape)) return sdCylinder(p, c->radius, c->length);
  if (const auto* c = std::get_if<Capsule>(&shape)) return sdCapsule(p, c->radius, c->length);
  FAIL("no analytic surface for this shape");
  return 0.0;
}

// Checks the invariants every result must satisfy and returns it.
SignedDistance checked(DistanceSolver& solver, const Shape& a, const Pose& pa, const Shape& b, const Pose& pb,
                       double tol = kTol) {
  ConvexShape sa(a), sb(b);
  const SignedDistance r = solver.compute(sa, pa, sb, pb);
  CHECK(r.normal.norm() == Approx(1.0).margin(1e-12));
  // Witness points lie on the respective surfaces.
  CHECK(std::abs(surfaceDistance(a, pa, r.point_a)) < tol);
  CHECK(std::abs(surfaceDistance(b, pb, r.point_b)) < tol);
  // point_a = point_b + distance * normal.
  CHECK((r.point_a - (r.point_b + r.distance * r.normal)).norm() < 1e-12);
  // Moving A by -distance along the normal makes the pair touch (zero distance).
  if (std::abs(r.distance) > 1e-6) {
    Pose moved = pa;
    moved.translation() -= r.distance * r.normal;
    const SignedDistance touching = solver.compute(sa, moved, sb, pb);
    CHECK(std::abs(touching.distance) < 10 * tol);
  }
  CHECK(solver.fallbackCount() == 0);
  return r;
}

Eigen::Vector3d boxHalf(const Box& b) { return 0.5 * b.size; }

// Penetration depth of two boxes by the separating axis theorem (15 axes); exact for boxes since
// these are the face normals of their Minkowski difference. Returns +inf when separated.
double boxBoxDepth(const Box& a, const Pose& pa, const Box& b, const Pose& pb, Eigen::Vector3d* axis_out) {
  std::vector<Eigen::Vector3d> axes;
  for (int i = 0; i < 3; ++i) axes.push_back(pa.linear().col(i));
  for (int i = 0; i < 3; ++i) axes.push_back(pb.linear().col(i));
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      const Eigen::Vector3d c = pa.linear().col(i).cross(pb.linear().col(j));
      if (c.norm() > 1e-6) axes.push_back(c.normalized());
    }
  const Eigen::Vector3d d = pa.translation() - pb.translation();
  double best = INFINITY;
  for (const Eigen::Vector3d& l : axes) {
    const double ra = (pa.linear().transpose() * l).cwiseAbs().dot(boxHalf(a));
    const double rb = (pb.linear().transpose() * l).cwiseAbs().dot(boxHalf(b));
    const double overlap = ra + rb - std::abs(l.dot(d));
    if (overlap < 0) return INFINITY;
    if (overlap < best) {
      best = overlap;
      if (axis_out) *axis_out = l.dot(d) >= 0 ? l : Eigen::Vector3d(-l);
    }
  }
  return best;
}

}  // namespace

TEST_CASE("sphere-sphere: separated, penetrating, coincident centres", "[distance]") {
  DistanceSolver solver;
  const Sphere a{0.1}, b{0.2};
  SECTION("separated") {
    const auto r = checked(solver, a, translation(0.5, 0, 0), b, translation(0, 0, 0));
    CHECK(r.distance == Approx(0.2).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
    CHECK((r.point_a - Eigen::Vector3d(0.4, 0, 0)).norm() < kTol);
    CHECK((r.point_b - Eigen::Vector3d(0.2, 0, 0)).norm() < kTol);
  }
  SECTION("penetrating") {
    const auto r = checked(solver, a, translation(0, 0.25, 0), b, translation(0, 0, 0));
    CHECK(r.distance == Approx(-0.05).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitY()).norm() < 1e-9);
  }
  SECTION("touching") {
    const auto r = checked(solver, a, translation(0, 0, 0.3), b, translation(0, 0, 0));
    CHECK(std::abs(r.distance) < kTol);
    CHECK((r.normal - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
  }
  SECTION("coincident centres: full depth, any direction") {
    const auto r = checked(solver, a, translation(0.1, 0.2, 0.3), b, translation(0.1, 0.2, 0.3));
    CHECK(r.distance == Approx(-0.3).margin(1e-6));
  }
  SECTION("random poses") {
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> radius(0.01, 0.3);
    for (int i = 0; i < 500; ++i) {
      const Sphere sa{radius(rng)}, sb{radius(rng)};
      const Pose pa = randomPose(rng, 0.4), pb = randomPose(rng, 0.4);
      const Eigen::Vector3d d = pa.translation() - pb.translation();
      if (d.norm() < 1e-3) continue;
      const auto r = checked(solver, sa, pa, sb, pb, 1e-6);
      CHECK(r.distance == Approx(d.norm() - sa.radius - sb.radius).margin(1e-6));
      CHECK((r.normal - d.normalized()).norm() < 1e-5);
    }
  }
}

TEST_CASE("sphere-box: random poses against the clamped closest point", "[distance]") {
  DistanceSolver solver;
  std::mt19937 rng(12345);
  std::uniform_real_distribution<double> size(0.05, 0.5), radius(0.01, 0.2);
  int inside = 0, penetrating = 0, separated = 0;
  for (int i = 0; i < 2000; ++i) {
    const Box box{Eigen::Vector3d(size(rng), size(rng), size(rng))};
    const Sphere sphere{radius(rng)};
    const Pose pb = randomPose(rng, 0.3);
    const Pose pa = randomPose(rng, 0.6);
    const Eigen::Vector3d c = pb.inverse() * pa.translation();  // sphere centre in the box frame
    const double sd = sdBox(c, boxHalf(box));
    const double expected = sd - sphere.radius;
    const auto r = checked(solver, sphere, pa, box, pb);
    CHECK(r.distance == Approx(expected).margin(kTol));
    if (sd > 1e-6) {
      // Closest point on the box = clamping; normal from it towards the sphere centre.
      const Eigen::Vector3d closest = pb * clampToBox(c, boxHalf(box));
      CHECK((r.point_b - closest).norm() < 1e-6);
      CHECK((r.normal - (pa.translation() - closest).normalized()).norm() < 1e-6);
      expected < 0 ? ++penetrating : ++separated;
    } else {
      ++inside;
    }
    // The sphere's witness point is the centre moved back along the normal by the radius.
    CHECK((r.point_a - (pa.translation() - sphere.radius * r.normal)).norm() < 1e-6);
  }
  CHECK(separated > 100);
  CHECK(penetrating > 20);
  CHECK(inside > 10);
}

TEST_CASE("box-box separated: face, edge, corner", "[distance]") {
  DistanceSolver solver;
  const Box small{Eigen::Vector3d::Constant(0.2)};  // half 0.1
  const Box big{Eigen::Vector3d::Constant(0.4)};    // half 0.2
  const Pose origin = Pose::Identity();
  SECTION("face-face") {
    const auto r = checked(solver, small, translation(0.5, 0.05, -0.02), big, origin);
    CHECK(r.distance == Approx(0.2).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  SECTION("edge of A against a face of B") {
    Pose pa = translation(0.5, 0, 0);
    pa.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    const auto r = checked(solver, small, pa, big, origin);
    CHECK(r.distance == Approx(0.5 - 0.1 * std::sqrt(2.0) - 0.2).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
    CHECK(r.point_a.x() == Approx(0.5 - 0.1 * std::sqrt(2.0)).margin(kTol));
  }
  SECTION("corner of A against a face of B") {
    Pose pa = translation(0.6, 0, 0);
    // Rotate the cube diagonal (1,1,1)/sqrt(3) onto -x: one corner points at B.
    pa.linear() = rotationBetween(Eigen::Vector3d(1, 1, 1).normalized(), -Eigen::Vector3d::UnitX());
    const auto r = checked(solver, small, pa, big, origin);
    CHECK(r.distance == Approx(0.6 - 0.1 * std::sqrt(3.0) - 0.2).margin(kTol));
    CHECK((r.point_a - Eigen::Vector3d(0.6 - 0.1 * std::sqrt(3.0), 0, 0)).norm() < 1e-6);
  }
  SECTION("corner against corner, edge against edge") {
    auto r = checked(solver, small, translation(0.5, 0.5, 0.5), big, origin);
    CHECK(r.distance == Approx(0.2 * std::sqrt(3.0)).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d(1, 1, 1).normalized()).norm() < 1e-6);
    r = checked(solver, small, translation(0.5, 0.6, 0.0), big, origin);
    CHECK(r.distance == Approx(std::hypot(0.2, 0.3)).margin(kTol));
  }
  SECTION("random axis-aligned boxes: distance = norm of the per-axis gaps") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> size(0.05, 0.4), pos(-0.6, 0.6);
    for (int i = 0; i < 500; ++i) {
      const Box a{Eigen::Vector3d(size(rng), size(rng), size(rng))};
      const Box b{Eigen::Vector3d(size(rng), size(rng), size(rng))};
      const Pose pa = translation(pos(rng), pos(rng), pos(rng));
      const Pose pb = translation(pos(rng), pos(rng), pos(rng));
      const Eigen::Vector3d gap =
          ((pa.translation() - pb.translation()).cwiseAbs() - boxHalf(a) - boxHalf(b)).cwiseMax(0.0);
      if (gap.norm() == 0.0) continue;  // overlapping: covered below
      const auto r = checked(solver, a, pa, b, pb);
      CHECK(r.distance == Approx(gap.norm()).margin(kTol));
    }
  }
}

TEST_CASE("box-box penetrating: depth equals the separating-axis minimum", "[distance]") {
  DistanceSolver solver;
  const Box small{Eigen::Vector3d::Constant(0.2)}, big{Eigen::Vector3d::Constant(0.4)};
  SECTION("aligned, shallow") {
    const auto r = checked(solver, small, translation(0.25, 0, 0), big, Pose::Identity());
    CHECK(r.distance == Approx(-0.05).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  SECTION("touching faces") {
    const auto r = checked(solver, small, translation(0, 0, 0.3), big, Pose::Identity());
    CHECK(std::abs(r.distance) < kTol);
    CHECK((r.normal - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
  }
  SECTION("deep: A entirely inside B, off centre") {
    const auto r = checked(solver, small, translation(0.05, 0.02, 0), big, Pose::Identity());
    CHECK(r.distance == Approx(-(0.1 + 0.2 - 0.05)).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-9);
  }
  SECTION("coincident centres") {
    const Box flat{Eigen::Vector3d(0.4, 0.3, 0.1)};
    const auto r = checked(solver, flat, translation(0.1, 0.1, 0.1), flat, translation(0.1, 0.1, 0.1));
    CHECK(r.distance == Approx(-0.1).margin(kTol));
    CHECK(std::abs(r.normal.z()) == Approx(1.0).margin(1e-9));
  }
  SECTION("random poses") {
    std::mt19937 rng(99);
    std::uniform_real_distribution<double> size(0.05, 0.4);
    int penetrating = 0;
    for (int i = 0; i < 1000; ++i) {
      const Box a{Eigen::Vector3d(size(rng), size(rng), size(rng))};
      const Box b{Eigen::Vector3d(size(rng), size(rng), size(rng))};
      const Pose pa = randomPose(rng, 0.15), pb = randomPose(rng, 0.15);
      Eigen::Vector3d axis;
      const double depth = boxBoxDepth(a, pa, b, pb, &axis);
      if (!std::isfinite(depth)) continue;
      ++penetrating;
      const auto r = checked(solver, a, pa, b, pb, 1e-6);
      CHECK(r.distance == Approx(-depth).margin(1e-6));
    }
    CHECK(penetrating > 300);
  }
}

TEST_CASE("capsules: segment distances", "[distance]") {
  DistanceSolver solver;
  SECTION("parallel and crossing") {
    const Capsule c{0.05, 0.4};
    auto r = checked(solver, c, translation(0.3, 0, 0.1), c, Pose::Identity());
    CHECK(r.distance == Approx(0.2).margin(kTol));
    Pose crossing = translation(0, 0, 0.1);
    crossing.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
    crossing.translation() = Eigen::Vector3d(0.08, 0, 0);
    r = checked(solver, c, crossing, c, Pose::Identity());
    CHECK(r.distance == Approx(-0.02).margin(kTol));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-6);
  }
  SECTION("random capsule pairs against segment-segment distance") {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> radius(0.01, 0.1), length(0.0, 0.5);
    for (int i = 0; i < 500; ++i) {
      const Capsule a{radius(rng), length(rng)}, b{radius(rng), length(rng)};
      const Pose pa = randomPose(rng, 0.4), pb = randomPose(rng, 0.4);
      auto ends = [](const Capsule& c, const Pose& p) {
        return std::array<Eigen::Vector3d, 2>{p * Eigen::Vector3d(0, 0, -0.5 * c.length),
                                              p * Eigen::Vector3d(0, 0, 0.5 * c.length)};
      };
      const auto ea = ends(a, pa), eb = ends(b, pb);
      const double seg = std::sqrt(segmentSegment(ea[0], ea[1], eb[0], eb[1], nullptr, nullptr));
      if (seg < 1e-3) continue;  // axes intersect: the depth is not the segment formula
      const auto r = checked(solver, a, pa, b, pb, 1e-6);
      CHECK(r.distance == Approx(seg - a.radius - b.radius).margin(1e-6));
    }
  }
}

TEST_CASE("cylinders: against spheres, slabs and each other", "[distance]") {
  DistanceSolver solver;
  const Cylinder cyl{0.06, 0.3};
  SECTION("random spheres against the analytic cylinder distance") {
    std::mt19937 rng(3);
    std::uniform_real_distribution<double> radius(0.01, 0.1);
    int n = 0;
    for (int i = 0; i < 1000; ++i) {
      const Sphere s{radius(rng)};
      const Pose pc = randomPose(rng, 0.2), ps = randomPose(rng, 0.4);
      const double sd = sdCylinder(pc.inverse() * ps.translation(), cyl.radius, cyl.length);
      if (sd < 1e-4) continue;  // centre inside the cylinder: no closed form we trust more
      const auto r = checked(solver, s, ps, cyl, pc, kCurved);
      CHECK(r.distance == Approx(sd - s.radius).margin(kCurved));
      ++n;
    }
    CHECK(n > 500);
  }
  SECTION("tilted cylinder above a slab: lowest point") {
    const Box slab{Eigen::Vector3d(2.0, 2.0, 0.02)};
    const Pose ps = translation(0, 0, -0.01);
    for (double angle : {0.0, 0.3, 0.9, M_PI / 2, 2.0}) {
      Pose pc = translation(0.1, -0.2, 0.25);
      pc.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
      const double lowest =
          0.25 - 0.5 * cyl.length * std::abs(std::cos(angle)) - cyl.radius * std::abs(std::sin(angle));
      for (double drop : {0.0, 0.02}) {
        pc.translation().z() = 0.25 - drop;
        const auto r = checked(solver, cyl, pc, slab, ps, kCurved);
        CHECK(r.distance == Approx(lowest - drop).margin(kCurved));
        CHECK((r.normal - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
      }
    }
  }
  SECTION("stacked (touching) and side by side") {
    const Cylinder other{0.065, 0.2};
    auto r = checked(solver, cyl, translation(0, 0, 0.25), other, Pose::Identity(), kCurved);
    CHECK(std::abs(r.distance) < kCurved);
    CHECK((r.normal - Eigen::Vector3d::UnitZ()).norm() < 1e-6);
    r = checked(solver, cyl, translation(0.2, 0, 0.05), other, Pose::Identity(), kCurved);
    CHECK(r.distance == Approx(0.2 - 0.06 - 0.065).margin(kCurved));
    CHECK((r.normal - Eigen::Vector3d::UnitX()).norm() < 1e-6);
    r = checked(solver, cyl, translation(0.1, 0, 0.05), other, Pose::Identity(), kCurved);
    CHECK(r.distance == Approx(0.1 - 0.06 - 0.065).margin(kCurved));
  }
}

TEST_CASE("a looser accuracy keeps every distance within it (the controllers' 1e-5 m)", "[distance]") {
  constexpr double kLoose = 1e-5;
  DistanceSolver loose, exact;
  loose.setAccuracy(kLoose);
  REQUIRE(loose.accuracy() == kLoose);
  const ConvexShape cylinder(Cylinder{0.06, 0.3}), other(Cylinder{0.045, 0.2}),
      box(Box{Eigen::Vector3d(0.1, 0.04, 0.2)});
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> radius(0.01, 0.1);
  int spheres = 0, pairs = 0;
  for (int i = 0; i < 2000; ++i) {
    const Pose pc = randomPose(rng, 0.2), ps = randomPose(rng, 0.4);
    // Against the analytic distance of a sphere to the cylinder.
    const Sphere s{radius(rng)};
    const double sd = sdCylinder(pc.inverse() * ps.translation(), 0.06, 0.3) - s.radius;
    if (sd > 1e-4) {
      const SignedDistance r = loose.compute(ConvexShape(s), ps, cylinder, pc);
      CHECK(std::abs(r.distance - sd) <= kLoose);
      ++spheres;
    }
    // Curved and flat pairs against the exact solver.
    for (const ConvexShape* shape : {&other, &box}) {
      const double d = exact.compute(*shape, ps, cylinder, pc).distance;
      if (d < 1e-4) continue;
      const SignedDistance r = loose.compute(*shape, ps, cylinder, pc);
      CHECK(std::abs(r.distance - d) <= kLoose);
      CHECK(std::abs((r.point_a - r.point_b).norm() - r.distance) < 1e-9);
      ++pairs;
    }
  }
  CHECK(spheres > 1000);
  CHECK(pairs > 1000);
  CHECK(loose.fallbackCount() == 0);
}

TEST_CASE("two cylinders with coplanar axes get GJK's distances from their rectangles in that plane", "[distance]") {
  DistanceSolver shortcut, gjk_only;
  gjk_only.setCoplanarCylinderShortcut(false);
  std::mt19937 rng(23);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), radius(0.02, 0.08), length(0.03, 0.3);
  int answered = 0, separated = 0;
  for (int i = 0; i < 2000; ++i) {
    const Cylinder a{radius(rng), length(rng)}, b{radius(rng), length(rng)};
    // Both axes in the plane z = 0 of a random frame: through a common point, or parallel.
    const Pose frame = randomPose(rng, 0.3);
    const auto inPlane = [&](double angle, const Eigen::Vector3d& centre) {
      Pose p = Pose::Identity();  // a cylinder's axis is its z: turn z into the plane's direction `angle`
      p.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                   Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitY()).toRotationMatrix();
      p.translation() = centre;
      return frame * p;
    };
    const double angle_a = M_PI * unit(rng), angle_b = i % 10 == 0 ? angle_a : M_PI * unit(rng);
    const Eigen::Vector3d centre_a(0.2 * unit(rng), 0.2 * unit(rng), 0.0),
        centre_b(0.2 * unit(rng), 0.2 * unit(rng), 0.0);
    const Pose pa = inPlane(angle_a, centre_a), pb = inPlane(angle_b, centre_b);
    const std::size_t before = shortcut.coplanarCylinderCount();
    const SignedDistance r = shortcut.compute(ConvexShape(a), pa, ConvexShape(b), pb);
    const bool took_shortcut = shortcut.coplanarCylinderCount() > before;
    // Witness points on the surfaces (penetrating pairs go to EPA, whose cylinder witnesses are
    // known to lie some µm off).
    if (took_shortcut) checked(shortcut, a, pa, b, pb, kCurved);
    const SignedDistance reference = gjk_only.compute(ConvexShape(a), pa, ConvexShape(b), pb);
    CHECK(r.distance == Approx(reference.distance).margin(kCurved));
    if (took_shortcut) {
      ++answered;
      CHECK(r.distance > 0.0);
      // Exact: the support gap along the normal (a lower bound) equals the witnesses' distance.
      const double gap = -supportAlong(a, pa, -r.normal) - supportAlong(b, pb, r.normal);
      CHECK(gap == Approx(r.distance).margin(1e-12));
      CHECK(std::abs(r.normal.dot(frame.linear().col(2))) < 1e-12);  // in the plane
    }
    separated += reference.distance > 0.0;
  }
  CHECK(gjk_only.coplanarCylinderCount() == 0);
  CHECK(answered == separated);  // every separated pair, and only those
  CHECK(separated > 500);
  // Axes that miss each other (skew) go to GJK.
  const Cylinder c{0.05, 0.2};
  Pose skew = Pose::Identity();
  skew.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  skew.translation() = Eigen::Vector3d(0.3, 0.0, 0.01);
  const std::size_t before = shortcut.coplanarCylinderCount();
  checked(shortcut, c, Pose::Identity(), c, skew, kCurved);
  CHECK(shortcut.coplanarCylinderCount() == before);
}

TEST_CASE("the box-face shortcut gives GJK's distances and valid witness points", "[distance]") {
  DistanceSolver shortcut, gjk_only;
  gjk_only.setBoxFaceShortcut(false);
  const std::vector<Shape> others{Box{Eigen::Vector3d(0.11, 0.04, 0.02)}, Sphere{0.05}, Cylinder{0.055, 0.2},
                                  Capsule{0.03, 0.1}, Box{Eigen::Vector3d(0.06, 0.06, 0.06)}};
  const Box slab{Eigen::Vector3d(0.8, 0.6, 0.04)};
  std::mt19937 rng(17);
  int answered = 0, separated = 0;
  for (int i = 0; i < 3000; ++i) {
    const Shape& other = others[static_cast<std::size_t>(i) % others.size()];
    const Pose box_pose = randomPose(rng, 0.2), other_pose = randomPose(rng, 0.7);
    const bool box_first = i % 2 == 0;
    const Shape& a = box_first ? Shape(slab) : other;
    const Shape& b = box_first ? other : Shape(slab);
    const Pose& pa = box_first ? box_pose : other_pose;
    const Pose& pb = box_first ? other_pose : box_pose;
    const std::size_t before = shortcut.boxFaceCount();
    const SignedDistance r = shortcut.compute(ConvexShape(a), pa, ConvexShape(b), pb);
    const bool took_shortcut = shortcut.boxFaceCount() > before;
    if (took_shortcut) checked(shortcut, a, pa, b, pb, kCurved);  // witness points on the surfaces
    const SignedDistance reference = gjk_only.compute(ConvexShape(a), pa, ConvexShape(b), pb);
    CHECK(r.distance == Approx(reference.distance).margin(std::holds_alternative<Box>(other) ? kTol : kCurved));
    if (took_shortcut) {
      ++answered;
      // The shortcut answers separated (or touching) pairs only, along a face normal of the slab.
      CHECK(r.distance >= 0.0);
      // (two boxes: a face of either)
      const double along_slab = (box_pose.linear().transpose() * r.normal).cwiseAbs().maxCoeff();
      const double along_other = (other_pose.linear().transpose() * r.normal).cwiseAbs().maxCoeff();
      CHECK(std::max(along_slab, std::holds_alternative<Box>(other) ? along_other : 0.0) == Approx(1.0).margin(1e-12));
    }
    separated += reference.distance > 0.0;
  }
  CHECK(gjk_only.boxFaceCount() == 0);
  // Shapes within the outline of the slab's large faces (about a quarter of the poses drawn).
  CHECK(answered > separated / 5);
  CHECK(answered < separated);
}
