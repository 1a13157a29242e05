// The animated scene: frames, link poses against the project's forward kinematics, the object's
// poses, the static world, visual geometry, the start state of a scenario, mode labels.
#include <catch2/catch.hpp>

#include "dcgplan/core/error.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/view/scene.hpp"
#include "synthetic_result.hpp"

using namespace dcgplan;

namespace {

const view::Body& bodyNamed(const view::AnimatedScene& scene, const std::string& name) {
  for (const view::Body& body : scene.bodies)
    if (body.name == name) return body;
  FAIL("no body " << name);
  throw std::logic_error("unreachable");
}

double poseDistance(const Pose& a, const Pose& b) {
  return (a.translation() - b.translation()).norm() + (a.linear() - b.linear()).norm();
}

}  // namespace

TEST_CASE("frame samples keep the first and last row and one row per frame period") {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(101, 0.0, 1.0);  // dt = 0.01
  const std::vector<Eigen::Index> rows = view::frameSamples(t, 10.0);
  REQUIRE(rows.front() == 0);
  REQUIRE(rows.back() == 100);
  REQUIRE(rows.size() == 11);
  for (std::size_t i = 1; i < rows.size(); ++i) {
    CHECK(rows[i] > rows[i - 1]);
    CHECK(t[rows[i]] >= 0.1 * static_cast<double>(i) - 1e-9);
  }
  // Faster than the samples: every row once.
  CHECK(view::frameSamples(t, 1000.0).size() == 101);
  CHECK(view::frameSamples(Eigen::VectorXd::Zero(1), 30.0) == std::vector<Eigen::Index>{0});
}

TEST_CASE("link poses are the forward kinematics of the trajectory's joints at each frame") {
  const testing::Synthetic s = testing::benchmark1Clean();
  const ResultFile& r = s.result;
  const view::AnimatedScene scene = view::buildScene(r, view::SceneOptions{20.0});
  REQUIRE(scene.frame_times.size() == scene.frame_samples.size());
  REQUIRE(scene.frame_times.size() == 31);  // 1.5 s at 20 frames per second, and the first frame

  Eigen::Index offset = 0;
  int links_checked = 0;
  for (const RobotWorldData& robot : r.world.robots) {
    const auto model =
        kinematics::KinematicModel::fromUrdfString(robot.urdf, std::filesystem::path(robot.urdf_path).parent_path());
    kinematics::KinematicData data(model);
    for (std::size_t f = 0; f < scene.frame_samples.size(); ++f) {
      const Eigen::VectorXd q = r.trajectory.q.row(scene.frame_samples[f]).segment(offset, model.nq()).transpose();
      kinematics::forwardKinematics(model, data, q, fromPoseVector(robot.base_pose));
      for (int l = 0; l < model.numLinks(); ++l) {
        if (model.link(l).collisions.empty()) continue;
        const view::Body& body = bodyNamed(scene, robot.name + "/" + model.link(l).name);
        REQUIRE(body.track >= 0);
        CHECK(poseDistance(scene.tracks[static_cast<std::size_t>(body.track)][f],
                           data.link_pose[static_cast<std::size_t>(l)]) < 1e-12);
        ++links_checked;
      }
    }
    offset += model.nq();
  }
  CHECK(links_checked > 100);
  // A's links move, B's do not.
  const view::Body& a_tool = bodyNamed(scene, "A/link_7");
  const auto& track = scene.tracks[static_cast<std::size_t>(a_tool.track)];
  CHECK(poseDistance(track.front(), track.back()) > 0.05);
}

TEST_CASE("the object follows /trajectory/object_pose, the static world is where /world puts it") {
  testing::Synthetic s = testing::pickAndPlace();
  const ResultFile& r = s.result;
  const view::AnimatedScene scene = view::buildScene(r);
  const view::Body& cube = bodyNamed(scene, r.world.object_name);
  REQUIRE(cube.kind == view::BodyKind::kObject);
  REQUIRE(cube.mesh.triangles() == 12);
  for (std::size_t f = 0; f < scene.frame_samples.size(); ++f) {
    const Pose expected = fromPoseVector(r.trajectory.object_pose.row(scene.frame_samples[f]).transpose());
    CHECK(poseDistance(scene.tracks[static_cast<std::size_t>(cube.track)][f], expected) < 1e-12);
  }
  // The cube's mesh spans its size.
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(1e9), hi = -lo;
  for (const Eigen::Vector3f& p : cube.mesh.positions) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CHECK(((hi - lo).cast<double>() - r.world.object_size).norm() < 1e-6);

  const view::Body& table = bodyNamed(scene, "surface/table");
  CHECK(table.track == -1);
  CHECK(table.pose.translation().z() == Approx(-0.01));  // a 2 cm slab under the top face
  const view::Body& goal = bodyNamed(scene, "goal");
  CHECK(goal.opacity < 1.0f);
  CHECK((goal.pose.translation() - 0.5 * (r.world.goal_position_min + r.world.goal_position_max)).norm() < 1e-12);
  for (const ObstacleWorldData& o : r.world.obstacles)
    CHECK(bodyNamed(scene, "obstacle/" + o.name).mesh.triangles() > 0);
}

TEST_CASE("a moving surface is listed with its velocity for the stripes") {
  testing::Synthetic s = testing::benchmark1Clean();
  s.result.world.surfaces.back().velocity = Eigen::Vector3d(0, 0.1, 0);
  const view::AnimatedScene scene = view::buildScene(s.result);
  REQUIRE(scene.moving_surfaces.size() == 1);
  CHECK(scene.moving_surfaces[0].name == s.result.world.surfaces.back().name);
  CHECK(scene.moving_surfaces[0].velocity.y() == 0.1);
}

TEST_CASE("an empty trajectory or one that does not fit the robots is an input error") {
  testing::Synthetic s = testing::benchmark1Clean();
  ResultFile empty = s.result;
  empty.trajectory.t.resize(0);
  empty.trajectory.q.resize(0, 14);
  CHECK_THROWS_AS(view::buildScene(empty), InputError);
  ResultFile narrow = s.result;
  narrow.trajectory.q = narrow.trajectory.q.leftCols(10).eval();
  CHECK_THROWS_WITH(view::buildScene(narrow), Catch::Contains("too few for robot B"));
}

TEST_CASE("visual geometry: shapes, origins and colours from <visual>, collision shapes where there is none") {
  const std::string urdf = R"(<robot name="r">
    <material name="blue"><color rgba="0 0 1 1"/></material>
    <link name="base">
      <visual><origin xyz="0 0 0.5"/><geometry><box size="1 2 3"/></geometry><material name="blue"/></visual>
      <visual><geometry><mesh filename="package://nowhere/x.dae"/></geometry></visual>
    </link>
    <link name="arm"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
    <joint name="j" type="revolute"><parent link="base"/><child link="arm"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" velocity="1" effort="1"/></joint>
  </robot>)";
  const auto model = kinematics::KinematicModel::fromUrdfString(urdf, ".", {});
  const kinematics::Link& base = model.link(model.linkIndex("base"));
  REQUIRE(base.visuals.size() == 2);
  CHECK(std::get<kinematics::Box>(base.visuals[0].geometry).size == Eigen::Vector3d(1, 2, 3));
  CHECK(base.visuals[0].origin.translation() == Eigen::Vector3d(0, 0, 0.5));
  REQUIRE(base.visuals[0].color.has_value());
  CHECK(*base.visuals[0].color == Eigen::Vector4d(0, 0, 1, 1));
  const auto& mesh = std::get<kinematics::Mesh>(base.visuals[1].geometry);
  CHECK(mesh.path.empty());  // unresolved: not an error for planning
  CHECK(mesh.uri == "package://nowhere/x.dae");
  CHECK(model.link(model.linkIndex("arm")).visuals.empty());
}

TEST_CASE("the start state of a scenario as a result of one sample") {
  const Scenario scenario = loadScenario(testing::scenarioPath("benchmark3"));
  const ResultFile r = view::startStateResult(scenario);
  REQUIRE(r.trajectory.size() == 1);
  CHECK(r.result.status == "not planned");
  CHECK(r.trajectory.q.row(0).head(7).transpose() == scenario.robots[0].start);
  CHECK(r.trajectory.q.row(0).tail(7).transpose() == scenario.robots[1].start);
  CHECK((r.trajectory.object_pose.row(0).head(3).transpose() - Eigen::Vector3d(-0.55, 0.55, 0.03)).norm() < 1e-12);
  CHECK(r.modes.name[static_cast<std::size_t>(r.trajectory.mode[0])] == "table:-z");
  const view::AnimatedScene scene = view::buildScene(r);
  CHECK(scene.frame_times.size() == 1);
  CHECK(scene.bodies.size() > 20);
}

TEST_CASE("mode labels say who holds or carries the cube and which face") {
  const ResultFile r = testing::benchmark1Clean().result;
  CHECK(view::modeLabel(r, static_cast<std::size_t>(testing::modeIndex(r, "table:-z"))) == "on table, \u2212z face");
  CHECK(view::modeLabel(r, static_cast<std::size_t>(testing::modeIndex(r, "A:+x"))) == "A holds, +x face");
  CHECK(view::modeLabel(r, 999) == "mode 999");
}

#ifdef DCGPLAN_TEST_ROBOTS
TEST_CASE("the Panda's visual COLLADA meshes are read with their materials' colours") {
  const std::string robots = DCGPLAN_ROBOTS_DIR;
  kinematics::ModelOptions options;
  options.package_paths = {robots};
  const auto model = kinematics::KinematicModel::fromUrdfFile(
      robots + "/example-robot-data/robots/panda_description/urdf/panda.urdf", options);
  const kinematics::Link& link = model.link(model.linkIndex("panda_link1"));
  REQUIRE(!link.visuals.empty());
  const auto& mesh = std::get<kinematics::Mesh>(link.visuals[0].geometry);
  CHECK(mesh.path.extension() == ".dae");
  const geometry::TriangleMesh file = geometry::readTriangleMesh(mesh.path.string());
  CHECK(file.triangles.size() > 1000);
  REQUIRE(file.vertex_colors.size() == file.vertices.size());
}
#endif

TEST_CASE("a mesh obstacle is drawn with its stored triangles, a bad vertex index is an input error") {
  testing::Synthetic s = testing::benchmark1Clean();
  ObstacleWorldData tetrahedron;
  tetrahedron.name = "tetra";
  tetrahedron.shape = "mesh";
  tetrahedron.pose << 0.3, 0.2, 0.1, 1, 0, 0, 0;
  tetrahedron.vertices.resize(4, 3);
  tetrahedron.vertices << 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1;
  tetrahedron.faces.resize(4, 3);
  tetrahedron.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  s.result.world.obstacles.push_back(tetrahedron);
  const view::AnimatedScene scene = view::buildScene(s.result);
  const view::Body& body = bodyNamed(scene, "obstacle/tetra");
  CHECK(body.mesh.positions.size() == 4);
  CHECK(body.mesh.triangles() == 4);
  CHECK(body.pose.translation() == Eigen::Vector3d(0.3, 0.2, 0.1));
  s.result.world.obstacles.back().faces(3, 2) = 4;
  CHECK_THROWS_WITH(view::buildScene(s.result), Catch::Contains("/world/obstacles/tetra/faces"));
}

TEST_CASE("the start state stored in /world is the first sample of a plan that starts there") {
  const testing::Synthetic s = testing::pickAndPlace();
  const TrajectoryData start = view::startTrajectory(s.result);
  REQUIRE(start.size() == 1);
  CHECK(start.joint_names == s.result.trajectory.joint_names);
  CHECK((start.q.row(0) - s.result.trajectory.q.row(0)).norm() < 1e-12);
  CHECK((start.object_pose.row(0) - s.result.trajectory.object_pose.row(0)).norm() < 1e-12);
  CHECK(start.mode[0] == s.result.trajectory.mode[0]);
}
