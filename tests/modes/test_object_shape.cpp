// The object model (modes/object_shape.hpp): the contract every ObjectShape keeps, checked on
// boxes of several sizes against the collision shape it reports (support functions), and the box's
// own numbering, inertia and shapes seen from turned frames.
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <catch2/catch.hpp>
#include <random>
#include <set>
#include <string>

#include "dcgplan/modes/object_shape.hpp"
#include "dcgplan/scenario/scenario.hpp"

using namespace dcgplan;

namespace {

Eigen::Matrix3d randomRotation(std::mt19937& rng) {
  std::normal_distribution<double> normal;
  return Eigen::Quaterniond(normal(rng), normal(rng), normal(rng), normal(rng)).normalized().toRotationMatrix();
}

// What any shape promises the modes, the controllers and the verifier: the properties it breaks,
// each named once (empty when it keeps them all).
std::set<std::string> contractBroken(const ObjectShape& object) {
  std::set<std::string> broken;
  const auto expect = [&](bool holds, const std::string& what) {
    if (!holds) broken.insert(what);
  };
  const auto near = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  const geometry::Shape shape = object.collisionShape();
  const Pose centred = Pose::Identity();
  std::set<std::string_view> names;
  for (int face = 0; face < object.faceCount(); ++face) {
    const Eigen::Vector3d n = object.faceNormal(face);
    expect(near(n.norm(), 1.0), "unit normals");
    names.insert(object.faceName(face));
    // The opposite face is parallel, on the other side.
    expect(object.faceNormal(object.oppositeFace(face)).isApprox(-n), "opposite faces");
    expect(object.oppositeFace(object.oppositeFace(face)) == face, "opposite faces");
    // A face is flat at its resting height: the shape reaches exactly that far along its normal.
    expect(near(geometry::supportAlong(shape, centred, n), object.restingHeight(face)), "resting heights");
    expect(object.restingHeight(face) <= object.largestRestingHeight(), "largest resting height");
    expect(object.restingHeight(face) >= object.smallestRestingHeight(), "smallest resting height");
    // Its axis is the one it is normal to.
    expect(near(std::abs(object.axisDirection(object.axisOfFace(face)).dot(n)), 1.0), "face axes");
    // Resting on a face means that face points down.
    expect(object.restingFace(n) == face, "resting face");
    for (double yaw : {-2.0, 0.0, 0.7}) {
      const Eigen::Matrix3d turned = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitX()).toRotationMatrix();
      const Eigen::Matrix3d resting = object.restingRotation(face, yaw, turned);
      expect((resting * n).isApprox(-turned.col(2), 1e-12), "resting rotation");
      expect(std::abs(std::remainder(GoalSpec::yawOn(resting, turned) - yaw, 2 * M_PI)) < 1e-9, "resting yaw");
    }
    // Grasp frames: a rotation whose z goes into the face and whose x is the closing axis.
    for (int closing = 0; closing < object.axisCount(); ++closing) {
      if (closing == object.axisOfFace(face)) continue;
      for (double sign : {1.0, -1.0}) {
        const Eigen::Matrix3d frame = object.graspFrame(face, closing, sign);
        expect(
            (frame.transpose() * frame).isApprox(Eigen::Matrix3d::Identity(), 1e-12) && near(frame.determinant(), 1.0),
            "grasp frames are rotations");
        expect(frame.col(2).isApprox(-n) && frame.col(0).isApprox(sign * object.axisDirection(closing)),
               "grasp frames");
      }
      // The faces it leaves free: all but the palm's and those the fingers close on.
      const std::vector<int> free = object.freeFaces(face, closing);
      const AxisSet used = object.graspAxes(face, closing);
      for (int other = 0; other < object.faceCount(); ++other) {
        const bool is_free = std::find(free.begin(), free.end(), other) != free.end();
        expect(is_free == (other != face && object.axisOfFace(other) != closing), "free faces");
        expect(!is_free || other == object.oppositeFace(face) || !used.contains(object.axisOfFace(other)),
               "free faces");
      }
    }
  }
  expect(static_cast<int>(names.size()) == object.faceCount(), "unique face names");
  // The shape seen from a turned frame reaches, along each direction of that frame, as far as the
  // shape itself along the same direction in the object's frame; the bounding radius holds it.
  std::mt19937 rng(7);
  std::normal_distribution<double> normal;
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::Matrix3d frame = randomRotation(rng);
    const geometry::Shape seen = object.collisionShapeIn(frame);
    for (int k = 0; k < 10; ++k) {
      const Eigen::Vector3d d = Eigen::Vector3d(normal(rng), normal(rng), normal(rng)).normalized();
      expect(near(geometry::supportAlong(seen, centred, d), geometry::supportAlong(shape, centred, frame * d)),
             "shape in a turned frame");
      expect(geometry::supportAlong(shape, centred, d) <= object.boundingRadius() + 1e-12, "bounding radius");
    }
  }
  // Inertia: symmetric, positive definite, linear in the mass, principal moments a triangle.
  const Eigen::Matrix3d inertia = object.inertia(0.5);
  const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(inertia).eigenvalues();
  expect(inertia.isApprox(inertia.transpose()) && moments.minCoeff() > 0.0 &&
             moments[0] + moments[1] >= moments[2] * (1 - 1e-12) && object.inertia(1.0).isApprox(2.0 * inertia),
         "inertia");
  return broken;
}

// A box that claims a resting height 1 mm short on one face: the contract check must catch it.
class ShortFace final : public ObjectShape {
 public:
  explicit ShortFace(const Eigen::Vector3d& size) : box_(size) {}
  std::string_view kind() const override { return "broken box"; }
  int faceCount() const override { return box_.faceCount(); }
  std::string_view faceName(int face) const override { return box_.faceName(face); }
  Eigen::Vector3d faceNormal(int face) const override { return box_.faceNormal(face); }
  int oppositeFace(int face) const override { return box_.oppositeFace(face); }
  double restingHeight(int face) const override { return box_.restingHeight(face) - (face == 3 ? 0.001 : 0.0); }
  int axisCount() const override { return box_.axisCount(); }
  int axisOfFace(int face) const override { return box_.axisOfFace(face); }
  Eigen::Vector3d axisDirection(int axis) const override { return box_.axisDirection(axis); }
  geometry::Shape collisionShape() const override { return box_.collisionShape(); }
  geometry::Shape collisionShapeIn(const Eigen::Matrix3d& frame) const override { return box_.collisionShapeIn(frame); }
  double boundingRadius() const override { return box_.boundingRadius(); }
  Eigen::Matrix3d inertia(double mass) const override { return box_.inertia(mass); }

 private:
  BoxShape box_;
};

}  // namespace

TEST_CASE("the object contract holds for boxes: faces, resting, grasp frames, turned shapes, inertia") {
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(0.06, 0.06, 0.06), Eigen::Vector3d(0.04, 0.06, 0.10), Eigen::Vector3d(0.2, 0.01, 0.05)}) {
    CAPTURE(size.transpose());
    CHECK(contractBroken(BoxShape(size)).empty());
  }
  // The test of the test: a face whose resting height is wrong by 1 mm is found, and only that.
  CHECK(contractBroken(ShortFace(Eigen::Vector3d(0.04, 0.06, 0.10))) == std::set<std::string>{"resting heights"});
}

TEST_CASE("box faces are numbered by outward normal +x -x +y -y +z -z") {
  const BoxShape box(Eigen::Vector3d(0.04, 0.06, 0.10));
  const char* names[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  REQUIRE(box.faceCount() == 6);
  REQUIRE(box.axisCount() == 3);
  for (int f = 0; f < 6; ++f) {
    CHECK(box.faceName(f) == names[f]);
    CHECK(box.faceNormal(f) == (f % 2 == 0 ? 1.0 : -1.0) * Eigen::Vector3d::Unit(f / 2));
    CHECK(box.restingHeight(f) == box.size()[f / 2] / 2);
  }
  CHECK_THROWS_AS(box.faceName(6), std::out_of_range);
  CHECK_FALSE(box.isFace(6));
  CHECK(box.largestRestingHeight() == 0.05);
  CHECK(box.smallestRestingHeight() == 0.02);
  CHECK(box.boundingRadius() == Approx(0.5 * std::sqrt(0.04 * 0.04 + 0.06 * 0.06 + 0.1 * 0.1)));
  // The palm on +z with the fingers along x leaves y's two faces and the bottom.
  CHECK(box.freeFaces(4, 0) == std::vector<int>{2, 3, 5});
}

TEST_CASE("a box seen from a frame along its axes is a box with its edges in that frame's order, exactly") {
  const BoxShape box(Eigen::Vector3d(0.04, 0.06, 0.10));
  Eigen::Matrix3d frame;  // the frame's x along the box's -z, y along x, z along -y
  frame.col(0) = -Eigen::Vector3d::UnitZ();
  frame.col(1) = Eigen::Vector3d::UnitX();
  frame.col(2) = -Eigen::Vector3d::UnitY();
  const geometry::Shape seen = box.collisionShapeIn(frame);
  REQUIRE(std::holds_alternative<geometry::Box>(seen));
  CHECK(std::get<geometry::Box>(seen).size == Eigen::Vector3d(0.10, 0.04, 0.06));
  const Eigen::Matrix3d turned = Eigen::AngleAxisd(0.4, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  CHECK(std::holds_alternative<geometry::ConvexHull>(box.collisionShapeIn(turned)));
}

TEST_CASE("the box's inertia equals a numerical integration over its volume") {
  const Eigen::Vector3d size(0.04, 0.06, 0.10);
  const double mass = 0.3;
  const int n = 60;  // midpoint rule on an n^3 grid
  Eigen::Matrix3d integrated = Eigen::Matrix3d::Zero();
  const double cell_mass = mass / (n * n * n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      for (int k = 0; k < n; ++k) {
        const Eigen::Vector3d p =
            (Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5) / n - Eigen::Vector3d::Constant(0.5)).cwiseProduct(size);
        integrated += cell_mass * (p.squaredNorm() * Eigen::Matrix3d::Identity() - p * p.transpose());
      }
  const Eigen::Matrix3d inertia = BoxShape(size).inertia(mass);
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) CHECK(inertia(r, c) == Approx(integrated(r, c)).epsilon(1e-3).margin(1e-12));
}

TEST_CASE("a scenario's object is a box of its size") {
  ObjectSpec spec;
  spec.size = Eigen::Vector3d(0.05, 0.07, 0.09);
  const std::shared_ptr<const ObjectShape> object = makeObjectShape(spec);
  CHECK(object->kind() == "box");
  REQUIRE(std::holds_alternative<geometry::Box>(object->collisionShape()));
  CHECK(std::get<geometry::Box>(object->collisionShape()).size == spec.size);
}
