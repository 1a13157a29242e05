// Mesh loading: real robots' STL, OBJ and DAE files become plausible convex hulls.

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>

#include "dcgplan/core/error.hpp"
#include "dcgplan/geometry/distance.hpp"
#include "dcgplan/geometry/shapes.hpp"

using namespace dcgplan;
using namespace dcgplan::geometry;

namespace {
const std::string kRobots = DCGPLAN_ROBOTS_DIR;
const std::string kPanda = kRobots + "/example-robot-data/robots/panda_description/meshes/";
const std::string kIiwa = kRobots + "/kuka_iiwa/meshes/";

Eigen::Vector3d extent(const ConvexHull& h) {
  const Aabb b = localBounds(h);
  return b.max - b.min;
}
}  // namespace

TEST_CASE("meshes of the Panda and the iiwa: STL, DAE, OBJ", "[mesh]") {
  MeshLoader loader;
  for (const char* name : {"link0", "link1", "link4", "hand"}) {
    const ConvexHull stl = loader.load(kPanda + "collision/" + std::string(name) + ".stl");
    const ConvexHull dae = loader.load(kPanda + "visual/" + std::string(name) + ".dae");
    INFO(name);
    REQUIRE(stl.vertices);
    CHECK(stl.vertices->size() >= 8);
    CHECK(dae.vertices->size() >= 8);
    CHECK(extent(stl).maxCoeff() > 0.05);
    CHECK(extent(stl).maxCoeff() < 0.5);
    // The collision mesh wraps the visual one (same frame, z up, metres): bounds agree to 2 cm.
    const Aabb bs = localBounds(stl), bd = localBounds(dae);
    CHECK((bs.min - bd.min).cwiseAbs().maxCoeff() < 0.02);
    CHECK((bs.max - bd.max).cwiseAbs().maxCoeff() < 0.02);
  }
  for (const char* name : {"link_0", "link_3", "link_7"}) {
    const ConvexHull stl = loader.load(kIiwa + std::string(name) + ".stl");
    const ConvexHull obj = loader.load(kIiwa + std::string(name) + ".obj");
    INFO(name);
    CHECK(extent(stl).maxCoeff() > 0.05);
    CHECK(extent(stl).maxCoeff() < 0.5);
    const Aabb bs = localBounds(stl), bo = localBounds(obj);
    CHECK((bs.min - bo.min).cwiseAbs().maxCoeff() < 0.02);
    CHECK((bs.max - bo.max).cwiseAbs().maxCoeff() < 0.02);
  }
  // Cached per file; scaled copies are scaled hulls.
  const std::size_t files = loader.cachedFiles();
  const ConvexHull again = loader.load(kPanda + "collision/link0.stl");
  CHECK(loader.cachedFiles() == files);
  CHECK(again.vertices == loader.load(kPanda + "collision/link0.stl").vertices);
  const ConvexHull scaled = loader.load(kPanda + "collision/link0.stl", Eigen::Vector3d(2, 1, 0.5));
  CHECK(extent(scaled).x() == Approx(2 * extent(again).x()));
  CHECK(extent(scaled).z() == Approx(0.5 * extent(again).z()));

  SECTION("a hull is a usable convex shape: distance to a sphere above it") {
    ConvexShape hull(again);
    ConvexShape sphere(Sphere{0.05});
    DistanceSolver solver;
    Pose above = Pose::Identity();
    above.translation() = Eigen::Vector3d(0, 0, localBounds(again).max.z() + 0.15);
    const SignedDistance d = solver.compute(sphere, above, hull, Pose::Identity());
    CHECK(d.distance > 0.05);
    CHECK(d.distance <= 0.1 + 1e-9);
    CHECK(d.normal.z() > 0.5);
  }
}

TEST_CASE("bad or missing mesh files are input errors", "[mesh]") {
  MeshLoader loader;
  CHECK_THROWS_AS(loader.load("/nonexistent/mesh.stl"), InputError);
  const auto dir = std::filesystem::temp_directory_path() / "dcgplan_test_geometry";
  std::filesystem::create_directories(dir);
  const auto garbage = dir / "garbage.stl";
  std::ofstream(garbage) << "solid nothing\nthis is not an stl file\n";
  const auto flat = dir / "flat.obj";
  std::ofstream(flat) << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 1 1 0\nf 1 2 3\nf 2 4 3\n";
  const auto unknown = dir / "mesh.xyz123";
  std::ofstream(unknown) << "hello\n";
  for (const auto& path : {garbage, flat, unknown}) {
    INFO(path);
    try {
      loader.load(path.string());
      FAIL("no error");
    } catch (const InputError& e) {
      CHECK(e.diagnostics().front().file == path.string());
      CHECK(!e.diagnostics().front().message.empty());
    }
  }
  std::filesystem::remove_all(dir);
}
