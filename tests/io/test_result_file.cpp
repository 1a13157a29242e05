// Result file (docs/result-format.md): field-by-field round trip, the layout as seen by the plain HDF5 C
// API (names, types, `columns` attributes), empty datasets, the atomic write and reader errors.
#include <H5Cpp.h>
#include <hdf5.h>
#include <unistd.h>
#include "temp_dir.hpp"

#include <catch2/catch.hpp>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <random>
#include <set>

#include "dcgplan/core/error.hpp"
#include "synthetic_result.hpp"

using namespace dcgplan;
namespace fs = std::filesystem;

namespace {

// A fresh folder under the system temp dir, removed at the end of the test.

bool same(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

template <class A, class B>
void requireSameMatrix(const A& a, const B& b, const std::string& what) {
  INFO(what);
  REQUIRE(a.rows() == b.rows());
  if (a.rows() == 0) return;
  REQUIRE(a.cols() == b.cols());
  for (Eigen::Index i = 0; i < a.rows(); ++i)
    for (Eigen::Index j = 0; j < a.cols(); ++j) {
      INFO(what << "(" << i << "," << j << ")");
      REQUIRE(same(static_cast<double>(a(i, j)), static_cast<double>(b(i, j))));
    }
}

template <class V>
void requireSameVector(const V& a, const V& b, const std::string& what) {
  INFO(what);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < static_cast<std::size_t>(a.size()); ++i) {
    INFO(what << "[" << i << "]");
    REQUIRE(same(static_cast<double>(a[static_cast<Eigen::Index>(i)]),
                 static_cast<double>(b[static_cast<Eigen::Index>(i)])));
  }
}
template <class T>
void requireSameStd(const std::vector<T>& a, const std::vector<T>& b, const std::string& what) {
  INFO(what);
  REQUIRE(a.size() == b.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    INFO(what << "[" << i << "]");
    if constexpr (std::is_floating_point_v<T>)
      REQUIRE(same(a[i], b[i]));
    else
      REQUIRE(a[i] == b[i]);
  }
}

void requireSameResult(const ResultFile& a, const ResultFile& b) {
  CHECK(a.info.dcgplan_version == b.info.dcgplan_version);
  CHECK(a.info.scenario_name == b.info.scenario_name);
  CHECK(a.info.seed == b.info.seed);
  CHECK(a.info.threads == b.info.threads);
  CHECK(a.info.command_line == b.info.command_line);
  CHECK(a.info.created_utc == b.info.created_utc);
  CHECK(a.scenario_yaml == b.scenario_yaml);

  REQUIRE(a.world.robots.size() == b.world.robots.size());
  for (std::size_t i = 0; i < a.world.robots.size(); ++i) {
    const RobotWorldData &x = a.world.robots[i], &y = b.world.robots[i];
    INFO("robot " << x.name);
    CHECK(x.name == y.name);
    requireSameVector(x.base_pose, y.base_pose, "base_pose");
    CHECK(x.tool_link == y.tool_link);
    requireSameStd(x.joint_names, y.joint_names, "joint_names");
    requireSameVector(x.position_lower, y.position_lower, "position_lower");
    requireSameVector(x.position_upper, y.position_upper, "position_upper");
    requireSameVector(x.velocity_limit, y.velocity_limit, "velocity_limit");
    requireSameVector(x.acceleration_limit, y.acceleration_limit, "acceleration_limit");
    requireSameStd(x.locked_joints, y.locked_joints, "locked_joints");
    requireSameVector(x.locked_values, y.locked_values, "locked_values");
    CHECK(x.urdf_path == y.urdf_path);
    requireSameStd(x.package_paths, y.package_paths, "package_paths");
    CHECK(x.urdf == y.urdf);
    requireSameVector(x.start, y.start, "start");
  }
  CHECK(a.world.object_name == b.world.object_name);
  requireSameVector(a.world.object_size, b.world.object_size, "object size");
  requireSameVector(a.world.object_start_pose, b.world.object_start_pose, "object start_pose");
  CHECK(a.world.object_start_support == b.world.object_start_support);
  requireSameVector(a.world.goal_position_min, b.world.goal_position_min, "goal min");
  requireSameVector(a.world.goal_position_max, b.world.goal_position_max, "goal max");
  CHECK(a.world.goal_support == b.world.goal_support);
  REQUIRE(a.world.surfaces.size() == b.world.surfaces.size());
  for (std::size_t i = 0; i < a.world.surfaces.size(); ++i) {
    const SurfaceWorldData &x = a.world.surfaces[i], &y = b.world.surfaces[i];
    CHECK(x.name == y.name);
    requireSameVector(x.pose, y.pose, "surface pose");
    requireSameVector(x.extent, y.extent, "surface extent");
    requireSameVector(x.velocity, y.velocity, "surface velocity");
  }
  REQUIRE(a.world.obstacles.size() == b.world.obstacles.size());
  for (std::size_t i = 0; i < a.world.obstacles.size(); ++i) {
    const ObstacleWorldData &x = a.world.obstacles[i], &y = b.world.obstacles[i];
    CHECK(x.name == y.name);
    CHECK(x.shape == y.shape);
    requireSameVector(x.pose, y.pose, "obstacle pose");
    if (x.shape == "box") requireSameVector(x.size, y.size, "obstacle size");
    requireSameMatrix(x.vertices, y.vertices, "obstacle vertices");
    requireSameMatrix(x.faces, y.faces, "obstacle faces");
  }

  requireSameStd(a.modes.name, b.modes.name, "mode names");
  requireSameStd(a.modes.support, b.modes.support, "mode supports");
  requireSameStd(a.modes.face, b.modes.face, "mode faces");
  requireSameMatrix(a.modes.adjacency, b.modes.adjacency, "adjacency");

  const RunStatistics &s = a.result, &t = b.result;
  CHECK(s.status == t.status);
  CHECK(same(s.planning_time_s, t.planning_time_s));
  CHECK(same(s.execution_time_s, t.execution_time_s));
  CHECK(same(s.first_execution_time_s, t.first_execution_time_s));
  CHECK(same(s.first_solution_time_s, t.first_solution_time_s));
  CHECK(s.iterations == t.iterations);
  CHECK(s.tree_nodes == t.tree_nodes);
  CHECK(s.controllers_simulated == t.controllers_simulated);
  CHECK(s.control_steps == t.control_steps);
  CHECK(s.qp_solves == t.qp_solves);
  CHECK(same(s.qp_time_s, t.qp_time_s));
  CHECK(s.distance_queries == t.distance_queries);
  requireSameStd(s.outcome_names, t.outcome_names, "outcome_names");
  requireSameStd(s.outcome_counts, t.outcome_counts, "outcome_counts");
  requireSameStd(s.mode_pair_from, t.mode_pair_from, "mode_pair_from");
  requireSameStd(s.mode_pair_to, t.mode_pair_to, "mode_pair_to");
  requireSameMatrix(s.mode_pair_outcomes, t.mode_pair_outcomes, "mode_pair_outcomes");
  requireSameStd(s.mode_pair_steps, t.mode_pair_steps, "mode_pair_steps");
  CHECK(s.random_targets_sampled == t.random_targets_sampled);
  CHECK(s.random_targets_rejected == t.random_targets_rejected);

  requireSameStd(a.trajectory.joint_names, b.trajectory.joint_names, "trajectory joint_names");
  requireSameVector(a.trajectory.t, b.trajectory.t, "t");
  requireSameMatrix(a.trajectory.q, b.trajectory.q, "q");
  requireSameMatrix(a.trajectory.qd, b.trajectory.qd, "qd");
  requireSameMatrix(a.trajectory.u, b.trajectory.u, "u");
  requireSameMatrix(a.trajectory.object_pose, b.trajectory.object_pose, "object_pose");
  requireSameMatrix(a.trajectory.object_twist, b.trajectory.object_twist, "object_twist");
  requireSameStd(a.trajectory.mode, b.trajectory.mode, "mode");

  requireSameStd(a.plan.kind, b.plan.kind, "plan kind");
  requireSameStd(a.plan.from_mode, b.plan.from_mode, "plan from_mode");
  requireSameStd(a.plan.to_mode, b.plan.to_mode, "plan to_mode");
  requireSameVector(a.plan.t_start, b.plan.t_start, "plan t_start");
  requireSameVector(a.plan.t_end, b.plan.t_end, "plan t_end");
  requireSameMatrix(a.plan.target_q, b.plan.target_q, "plan target_q");

  REQUIRE(a.tree.has_value() == b.tree.has_value());
  if (a.tree) {
    requireSameStd(a.tree->parent, b.tree->parent, "tree parent");
    requireSameStd(a.tree->mode, b.tree->mode, "tree mode");
    requireSameVector(a.tree->t, b.tree->t, "tree t");
    requireSameMatrix(a.tree->q, b.tree->q, "tree q");
    requireSameMatrix(a.tree->object_pose, b.tree->object_pose, "tree object_pose");
  }
  requireSameStd(a.progress.t_wall, b.progress.t_wall, "progress t_wall");
  requireSameStd(a.progress.tree_nodes, b.progress.tree_nodes, "progress tree_nodes");
  requireSameStd(a.progress.best_execution_time, b.progress.best_execution_time, "progress best_execution_time");
}

// A result with every part filled: the benchmark 2 world (a box obstacle) plus a mesh obstacle,
// a synthetic trajectory, statistics, outcomes, a plan, a tree and progress.
ResultFile fullResult() {
  testing::Synthetic s = testing::skeleton("benchmark2");
  ResultFile r = s.result;
  r.info.command_line = "dcgplan run benchmark2.yaml --seed 7 -o \"out θ.h5\"";  // UTF-8 survives
  ObstacleWorldData mesh;
  mesh.name = "tetra";
  mesh.shape = "mesh";
  mesh.pose << 0.3, -0.4, 0.1, std::sqrt(0.5), 0.0, 0.0, std::sqrt(0.5);
  mesh.vertices.resize(4, 3);
  mesh.vertices << 0, 0, 0, 0.1, 0, 0, 0, 0.1, 0, 0, 0, 0.1;
  mesh.faces.resize(4, 3);
  mesh.faces << 0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3;
  r.world.obstacles.push_back(mesh);

  const auto J = static_cast<Eigen::Index>(r.trajectory.joint_names.size());
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(J);
  delta[testing::column(r, "A/joint_2")] = 0.2;
  delta[testing::column(r, "B/joint_7")] = -0.3;
  testing::setJointMotion(r, delta, 20, 10);
  testing::setCubeResting(r);

  r.result.status = "solved";
  r.result.planning_time_s = 1.25;
  r.result.execution_time_s = r.trajectory.t[r.trajectory.t.size() - 1];
  r.result.first_solution_time_s = 1.25;
  r.result.first_execution_time_s = 14.5;
  r.result.iterations = 123;
  r.result.tree_nodes = 456;
  r.result.controllers_simulated = 789;
  r.result.control_steps = 123456789012LL;
  r.result.qp_solves = 98765;
  r.result.qp_time_s = 0.5;
  r.result.distance_queries = 4321;
  r.result.outcome_names = {"converged", "switched", "collision", "infeasible_qp", "timeout"};
  r.result.outcome_counts = {400, 89, 250, 0, 50};
  r.result.mode_pair_from = {5, 5, 16};
  r.result.mode_pair_to = {5, 16, 22};
  r.result.mode_pair_outcomes.resize(3, 5);
  r.result.mode_pair_outcomes << 300, 0, 100, 0, 10, 100, 80, 150, 0, 40, 0, 9, 0, 0, 0;
  r.result.mode_pair_steps = {41000, 52000, 900};
  r.result.random_targets_sampled = 512;
  r.result.random_targets_rejected = 100;

  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.plan.kind = {"random", "transition", "random"};
  r.plan.from_mode = {0, 0, 12};
  r.plan.to_mode = {0, 12, 12};
  r.plan.t_start = Eigen::Vector3d(0.0, 0.1, 0.2);
  r.plan.t_end = Eigen::Vector3d(0.1, 0.2, 0.5);
  r.plan.target_q.resize(3, J);
  r.plan.target_q.row(0) = r.trajectory.q.row(10);
  r.plan.target_q.row(1).setConstant(nan);
  r.plan.target_q.row(2) = r.trajectory.q.row(50);

  TreeData tree;
  tree.parent = {-1, 0, 0, 1};
  tree.mode = {0, 0, 12, 12};
  tree.t = Eigen::Vector4d(0.0, 0.1, 0.1, 0.3);
  tree.q = r.trajectory.q.topRows(4);
  tree.object_pose = r.trajectory.object_pose.topRows(4);
  r.tree = tree;

  r.progress.t_wall = {1.0, 2.0, 3.0};
  r.progress.tree_nodes = {100, 250, 456};
  r.progress.best_execution_time = {nan, 0.5, 0.5};
  return r;
}

// --- plain C API inspection -----------------------------------------------------------------

struct Inspector {
  std::set<std::string> groups, datasets;
  std::vector<std::string> problems;
};

herr_t visit(hid_t root, const char* name, const H5O_info_t* info, void* data) {
  auto& ins = *static_cast<Inspector*>(data);
  const std::string path = std::string("/") + (std::string(name) == "." ? "" : name);
  if (info->type == H5O_TYPE_GROUP) {
    ins.groups.insert(path);
    return 0;
  }
  if (info->type != H5O_TYPE_DATASET) return 0;
  ins.datasets.insert(path);
  const hid_t ds = H5Dopen2(root, name, H5P_DEFAULT);
  const hid_t space = H5Dget_space(ds);
  const int rank = H5Sget_simple_extent_ndims(space);
  hsize_t dims[2] = {0, 0};
  H5Sget_simple_extent_dims(space, dims, nullptr);
  const hid_t type = H5Dget_type(ds);
  if (H5Tget_class(type) == H5T_STRING && (H5Tis_variable_str(type) <= 0 || H5Tget_cset(type) != H5T_CSET_UTF8))
    ins.problems.push_back(path + ": string dataset is not variable-length UTF-8");
  if (rank == 2) {
    if (H5Aexists(ds, "columns") <= 0) {
      ins.problems.push_back(path + ": 2-D dataset without 'columns'");
    } else {
      const hid_t attr = H5Aopen(ds, "columns", H5P_DEFAULT);
      const hid_t aspace = H5Aget_space(attr);
      const hid_t atype = H5Aget_type(attr);
      hsize_t n = 0;
      if (H5Sget_simple_extent_ndims(aspace) != 1) ins.problems.push_back(path + ": 'columns' is not 1-D");
      H5Sget_simple_extent_dims(aspace, &n, nullptr);
      if (n != dims[1])
        ins.problems.push_back(path + ": 'columns' has " + std::to_string(n) + " names for " + std::to_string(dims[1]) +
                               " columns");
      if (H5Tget_class(atype) != H5T_STRING || H5Tis_variable_str(atype) <= 0 || H5Tget_cset(atype) != H5T_CSET_UTF8)
        ins.problems.push_back(path + ": 'columns' is not a list of variable-length UTF-8 strings");
      H5Tclose(atype);
      H5Sclose(aspace);
      H5Aclose(attr);
    }
  }
  H5Tclose(type);
  H5Sclose(space);
  H5Dclose(ds);
  return 0;
}

Inspector inspect(const fs::path& file) {
  Inspector ins;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  H5Ovisit(f, H5_INDEX_NAME, H5_ITER_INC, visit, &ins);
  H5Fclose(f);
  return ins;
}

// Class and, for strings, whether the attribute is a vlen UTF-8 string; rank and length.
struct AttrInfo {
  bool exists = false;
  H5T_class_t cls = H5T_NO_CLASS;
  bool vlen_utf8 = false;
  int rank = -1;
  hsize_t length = 0;
};
AttrInfo attrInfo(const fs::path& file, const std::string& object, const std::string& name) {
  AttrInfo info;
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  const hid_t obj = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  if (obj >= 0 && H5Aexists(obj, name.c_str()) > 0) {
    info.exists = true;
    const hid_t a = H5Aopen(obj, name.c_str(), H5P_DEFAULT);
    const hid_t t = H5Aget_type(a);
    const hid_t s = H5Aget_space(a);
    info.cls = H5Tget_class(t);
    info.vlen_utf8 = info.cls == H5T_STRING && H5Tis_variable_str(t) > 0 && H5Tget_cset(t) == H5T_CSET_UTF8;
    info.rank = H5Sget_simple_extent_ndims(s);
    if (info.rank == 1) H5Sget_simple_extent_dims(s, &info.length, nullptr);
    H5Sclose(s);
    H5Tclose(t);
    H5Aclose(a);
  }
  if (obj >= 0) H5Oclose(obj);
  H5Fclose(f);
  return info;
}

// The interpreter found at configure time ("" when none has h5py).
const std::string kPython = DCGPLAN_PYTHON;

bool underCi() {
  const char* ci = std::getenv("CI");
  return ci != nullptr && std::string(ci) == "true";
}

}  // namespace

TEST_CASE("skeleton: the world and modes of benchmark 2 as the planner uses them", "[io]") {
  const testing::Synthetic s = testing::skeleton("benchmark2");
  const ResultFile& r = s.result;
  REQUIRE(r.world.robots.size() == 2);
  const RobotWorldData& a = r.world.robots[0];
  CHECK(a.name == "A");
  CHECK(a.base_pose[0] == Approx(-0.55));
  CHECK(a.base_pose[3] == Approx(1.0));
  CHECK(a.tool_link == "tool");
  CHECK(a.joint_names.size() == 7);
  CHECK(a.joint_names.front() == "joint_1");
  CHECK(fs::path(a.urdf_path).is_absolute());
  CHECK(a.urdf.find("<robot") != std::string::npos);
  CHECK(a.position_upper[0] == Approx(170.0 * M_PI / 180.0).epsilon(1e-6));
  CHECK(a.velocity_limit[0] == Approx(85.0 * M_PI / 180.0).epsilon(1e-4));
  CHECK(a.acceleration_limit.size() == 7);
  CHECK(a.start.size() == 7);
  CHECK(r.trajectory.joint_names.size() == 14);
  CHECK(r.trajectory.joint_names[0] == "A/joint_1");
  CHECK(r.trajectory.joint_names[13] == "B/joint_7");
  CHECK(r.world.object_size == Eigen::Vector3d::Constant(0.06));
  CHECK(r.world.object_start_support == "table");
  CHECK(r.world.object_start_pose[1] == Approx(0.55));
  REQUIRE(r.world.surfaces.size() == 2);
  CHECK(r.world.surfaces[0].name == "table");
  CHECK(r.world.surfaces[0].extent == Eigen::Vector2d(1.6, 1.8));
  REQUIRE(r.world.obstacles.size() == 1);
  CHECK(r.world.obstacles[0].shape == "box");
  CHECK(r.world.obstacles[0].size == Eigen::Vector3d(0.04, 2.5, 0.25));
  CHECK(r.world.goal_support == "table");
  CHECK(r.modes.name.size() == 24);
  CHECK(r.modes.name[0] == "table:+x");
  CHECK(r.modes.support[12] == "A");
  CHECK(r.modes.adjacency.rows() == 24);
  CHECK(r.scenario_yaml == s.scenario.yaml_text);
  CHECK(r.info.scenario_name == "benchmark2");
  CHECK(r.info.created_utc.size() == 20);
  CHECK(r.trajectory.q.rows() == 0);
  CHECK(r.trajectory.q.cols() == 14);
}

TEST_CASE("skeleton: a mesh obstacle is stored as scaled vertices and triangles", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  {
    std::ofstream obj(dir.path() / "rock.obj");
    obj << "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 0 0 1\nf 1 3 2\nf 1 2 4\nf 1 4 3\nf 2 3 4\n";
  }
  std::ifstream in(testing::scenarioPath("benchmark1"));
  std::string yaml((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string urdf = std::string(DCGPLAN_SOURCE_DIR) + "/scenarios/robots/iiwa14_gripper.urdf";
  const std::string relative = "urdf: robots/iiwa14_gripper.urdf";
  for (std::size_t p = 0; (p = yaml.find(relative, p)) != std::string::npos; p += urdf.size())
    yaml.replace(p, relative.size(), "urdf: " + urdf);
  const std::string obstacles =
      "obstacles:\n  - name: rock\n    pose: {position: [0.0, -0.4, 0.0]}\n    mesh: {file: rock.obj, scale: [0.1, "
      "0.2, 0.3]}\n";
  const std::size_t at = yaml.find("obstacles: []\n");
  REQUIRE(at != std::string::npos);
  yaml.replace(at, 14, obstacles);
  const Scenario scenario = parseScenario(yaml, dir.path() / "rock.yaml");
  const WorldData world = makeWorldData(scenario);
  REQUIRE(world.obstacles.size() == 1);
  const ObstacleWorldData& o = world.obstacles[0];
  CHECK(o.shape == "mesh");
  REQUIRE(o.vertices.rows() == 4);
  REQUIRE(o.faces.rows() == 4);
  CHECK(o.vertices.colwise().maxCoeff().transpose().isApprox(Eigen::Vector3d(0.1, 0.2, 0.3)));
  CHECK(o.faces.maxCoeff() == 3);
  CHECK(o.pose[1] == Approx(-0.4));
}

TEST_CASE("round trip: every field written is read back unchanged", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  const ResultFile written = fullResult();
  const fs::path file = dir.path() / "full.h5";
  writeResultFile(file, written);
  REQUIRE(fs::exists(file));
  CHECK(dir.entries() == std::vector<std::string>{"full.h5"});
  const ResultFile read = readResultFile(file);
  requireSameResult(written, read);
  CHECK(read.trajectory.size() == 51);
  CHECK(std::isnan(read.plan.target_q(1, 3)));
  CHECK(read.world.obstacles[1].name == "tetra");  // order kept
}

TEST_CASE("layout: names, types and columns as docs/result-format.md says (plain HDF5 C API)", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  const fs::path file = dir.path() / "layout.h5";
  writeResultFile(file, fullResult());
  const Inspector ins = inspect(file);
  INFO([&] {
    std::string s;
    for (const auto& p : ins.problems) s += p + "\n";
    return s;
  }());
  CHECK(ins.problems.empty());
  for (const char* g : {"/world", "/world/robots", "/world/robots/A", "/world/robots/B", "/world/object", "/world/goal",
                        "/world/surfaces", "/world/surfaces/table", "/world/surfaces/belt", "/world/obstacles",
                        "/world/obstacles/lower_wall", "/world/obstacles/tetra", "/modes", "/result", "/trajectory",
                        "/plan", "/tree", "/progress"}) {
    INFO(g);
    CHECK(ins.groups.count(g) == 1);
  }
  for (const char* d : {"/scenario",
                        "/world/robots/A/urdf",
                        "/world/robots/B/urdf",
                        "/world/obstacles/tetra/vertices",
                        "/world/obstacles/tetra/faces",
                        "/modes/name",
                        "/modes/support",
                        "/modes/face",
                        "/modes/adjacency",
                        "/result/outcome_names",
                        "/result/outcome_counts",
                        "/trajectory/t",
                        "/trajectory/q",
                        "/trajectory/qd",
                        "/trajectory/u",
                        "/trajectory/object_pose",
                        "/trajectory/object_twist",
                        "/trajectory/mode",
                        "/plan/kind",
                        "/plan/from_mode",
                        "/plan/to_mode",
                        "/plan/t_start",
                        "/plan/t_end",
                        "/plan/target_q",
                        "/tree/parent",
                        "/tree/mode",
                        "/tree/t",
                        "/tree/q",
                        "/tree/object_pose",
                        "/progress/t_wall",
                        "/progress/tree_nodes",
                        "/progress/best_execution_time"}) {
    INFO(d);
    CHECK(ins.datasets.count(d) == 1);
  }
  // Root attributes.
  for (const char* name : {"format", "dcgplan_version", "scenario_name", "command_line", "created_utc"}) {
    INFO(name);
    CHECK(attrInfo(file, "/", name).vlen_utf8);
  }
  CHECK(attrInfo(file, "/", "format_version").cls == H5T_INTEGER);
  CHECK(attrInfo(file, "/", "seed").cls == H5T_INTEGER);
  CHECK(attrInfo(file, "/", "threads").cls == H5T_INTEGER);
  // Robot attributes.
  const AttrInfo base = attrInfo(file, "/world/robots/A", "base_pose");
  CHECK((base.cls == H5T_FLOAT && base.rank == 1 && base.length == 7));
  const AttrInfo joints = attrInfo(file, "/world/robots/A", "joint_names");
  CHECK((joints.vlen_utf8 && joints.rank == 1 && joints.length == 7));
  for (const char* name : {"position_lower", "position_upper", "velocity_limit", "acceleration_limit"}) {
    const AttrInfo i = attrInfo(file, "/world/robots/A", name);
    INFO(name);
    CHECK((i.cls == H5T_FLOAT && i.length == 7));
  }
  const AttrInfo locked = attrInfo(file, "/world/robots/A", "locked_joints");
  CHECK((locked.vlen_utf8 && locked.rank == 1 && locked.length == 0));  // an empty list is still a list
  CHECK(attrInfo(file, "/world/robots/A", "locked_values").exists);
  CHECK(attrInfo(file, "/world/robots/A", "urdf_path").vlen_utf8);
  CHECK(attrInfo(file, "/world/robots/A", "package_paths").rank == 1);
  CHECK(attrInfo(file, "/world/robots/A", "tool_link").vlen_utf8);
  CHECK(attrInfo(file, "/world/object", "size").length == 3);
  CHECK(attrInfo(file, "/world/goal", "position_min").length == 3);
  CHECK(attrInfo(file, "/world/goal", "position_max").length == 3);
  CHECK(attrInfo(file, "/world/goal", "support").vlen_utf8);
  CHECK(attrInfo(file, "/world/surfaces/belt", "pose").length == 7);
  CHECK(attrInfo(file, "/world/surfaces/belt", "extent").length == 2);
  CHECK(attrInfo(file, "/world/surfaces/belt", "velocity").length == 3);
  CHECK(attrInfo(file, "/world/obstacles/lower_wall", "shape").vlen_utf8);
  CHECK(attrInfo(file, "/world/obstacles/lower_wall", "size").length == 3);
  CHECK(attrInfo(file, "/world/obstacles/lower_wall", "pose").length == 7);
  CHECK(attrInfo(file, "/world/obstacles/tetra", "pose").length == 7);
  CHECK(attrInfo(file, "/result", "status").vlen_utf8);
  for (const char* name : {"planning_time_s", "execution_time_s", "first_solution_time_s", "qp_time_s"}) {
    INFO(name);
    CHECK(attrInfo(file, "/result", name).cls == H5T_FLOAT);
  }
  for (const char* name :
       {"iterations", "tree_nodes", "controllers_simulated", "control_steps", "qp_solves", "distance_queries"}) {
    INFO(name);
    CHECK(attrInfo(file, "/result", name).cls == H5T_INTEGER);
  }
  const AttrInfo tj = attrInfo(file, "/trajectory", "joint_names");
  CHECK((tj.vlen_utf8 && tj.length == 14));

  // The values of a few items through the C++ API, as a reader without dcgplan sees them.
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  H5::Attribute format = f.openGroup("/").openAttribute("format");
  std::string text;
  format.read(format.getStrType(), text);
  CHECK(text == "dcgplan-result");
  H5::DataSet mode = f.openDataSet("/modes/face");
  CHECK(mode.getDataType().getSize() == 4);
  H5::DataSet adjacency = f.openDataSet("/modes/adjacency");
  CHECK(adjacency.getDataType().getSize() == 1);
  hsize_t dims[2];
  f.openDataSet("/trajectory/q").getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 51);
  CHECK(dims[1] == 14);
}

TEST_CASE("empty trajectory, plan and progress of a failed run round-trip with their column counts", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  ResultFile r = testing::skeleton("benchmark1").result;
  r.result.status = "time_limit";
  r.result.execution_time_s = std::numeric_limits<double>::quiet_NaN();
  r.result.planning_time_s = 60.0;
  const fs::path file = dir.path() / "failed.h5";
  writeResultFile(file, r);
  const ResultFile back = readResultFile(file);
  requireSameResult(r, back);
  CHECK(back.trajectory.size() == 0);
  CHECK(back.trajectory.q.rows() == 0);
  CHECK(back.trajectory.q.cols() == 14);
  CHECK(back.trajectory.object_pose.cols() == 7);
  CHECK(back.plan.target_q.cols() == 14);
  CHECK_FALSE(back.tree.has_value());
  const Inspector ins = inspect(file);
  CHECK(ins.problems.empty());
  CHECK(ins.groups.count("/world/obstacles") == 1);  // exists, empty
  CHECK(ins.groups.count("/tree") == 0);
  hsize_t dims[2];
  H5::H5File f(file.string(), H5F_ACC_RDONLY);
  f.openDataSet("/trajectory/object_twist").getSpace().getSimpleExtentDims(dims);
  CHECK(dims[0] == 0);
  CHECK(dims[1] == 6);

  // A 0 x 0 matrix from a planner that never touched the trajectory is written as 0 x J too.
  ResultFile untouched = r;
  untouched.trajectory.q = Eigen::MatrixXd();
  untouched.trajectory.object_pose = Eigen::MatrixXd();
  writeResultFile(dir.path() / "untouched.h5", untouched);
  CHECK(readResultFile(dir.path() / "untouched.h5").trajectory.q.cols() == 14);
}

TEST_CASE("atomic write: a failure mid-write leaves no file under the final name and no temporary", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  const ResultFile r = fullResult();
  const fs::path file = dir.path() / "out.h5";
  for (const char* stage : {"/", "world", "trajectory", "progress", "close"}) {
    INFO(stage);
    ResultWriteOptions options;
    options.hook = [&](std::string_view s) {
      if (s == stage) throw std::runtime_error("simulated crash");
    };
    CHECK_THROWS_AS(writeResultFile(file, r, options), ResultWriteError);
    CHECK(dir.entries().empty());
  }

  // An existing result under the final name is kept as it was when the new write fails.
  ResultFile old = r;
  old.info.seed = 1;
  writeResultFile(file, old);
  ResultWriteOptions failing;
  failing.hook = [](std::string_view s) {
    if (s == "plan") throw std::runtime_error("disk full");
  };
  ResultFile newer = r;
  newer.info.seed = 2;
  try {
    writeResultFile(file, newer, failing);
    FAIL("no exception");
  } catch (const ResultWriteError& e) {
    CHECK(std::string(e.what()).find("disk full") != std::string::npos);
  }
  CHECK(dir.entries() == std::vector<std::string>{"out.h5"});
  CHECK(readResultFile(file).info.seed == 1);
  // A successful write replaces it.
  writeResultFile(file, newer);
  CHECK(readResultFile(file).info.seed == 2);
  CHECK(dir.entries() == std::vector<std::string>{"out.h5"});
}

TEST_CASE("atomic write: unwritable targets fail cleanly", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  const ResultFile r = testing::skeleton("benchmark1").result;
  CHECK_THROWS_AS(writeResultFile(dir.path() / "missing-folder" / "out.h5", r), ResultWriteError);
  CHECK(dir.entries().empty());
  CHECK_THROWS_AS(checkResultFileWritable(dir.path() / "missing-folder" / "out.h5"), InputError);

  // The target is a folder: the rename fails, the temporary is removed, the folder stays.
  fs::create_directory(dir.path() / "taken.h5");
  CHECK_THROWS_AS(writeResultFile(dir.path() / "taken.h5", r), ResultWriteError);
  CHECK(dir.entries() == std::vector<std::string>{"taken.h5"});
  CHECK(fs::is_directory(dir.path() / "taken.h5"));
  CHECK_THROWS_AS(checkResultFileWritable(dir.path() / "taken.h5"), InputError);
  CHECK_NOTHROW(checkResultFileWritable(dir.path() / "fine.h5"));

  // Inconsistent sizes are refused before anything is created.
  ResultFile bad = r;
  bad.trajectory.t = Eigen::VectorXd::Zero(3);
  CHECK_THROWS_AS(writeResultFile(dir.path() / "bad.h5", bad), ResultWriteError);
  CHECK(dir.entries() == std::vector<std::string>{"taken.h5"});
}

TEST_CASE("reader: clear errors for missing, non-HDF5 and foreign files", "[io]") {
  TempDir dir{"dcgplan-test-io"};
  auto message = [](const fs::path& p) {
    try {
      readResultFile(p);
    } catch (const InputError& e) {
      return e.diagnostics().front().format();
    }
    return std::string("no error");
  };
  CHECK_THAT(message(dir.path() / "nope.h5"), Catch::Contains("no such file"));
  {
    std::ofstream text(dir.path() / "text.h5");
    text << "this is not HDF5\n";
  }
  CHECK_THAT(message(dir.path() / "text.h5"), Catch::Contains("not an HDF5 file"));
  {
    H5::H5File f((dir.path() / "foreign.h5").string(), H5F_ACC_TRUNC);
    f.createGroup("/data");
  }
  CHECK_THAT(message(dir.path() / "foreign.h5"), Catch::Contains("not a dcgplan result file"));
  {
    H5::H5File f((dir.path() / "other.h5").string(), H5F_ACC_TRUNC);
    H5::StrType t(H5::PredType::C_S1, H5T_VARIABLE);
    f.openGroup("/").createAttribute("format", t, H5::DataSpace(H5S_SCALAR)).write(t, std::string("something-else"));
  }
  CHECK_THAT(message(dir.path() / "other.h5"), Catch::Contains("format is 'something-else'"));

  // The first 20 kB of a real result file: the HDF5 signature, then nothing where the rest was.
  writeResultFile(dir.path() / "whole.h5", fullResult());
  {
    std::ifstream in(dir.path() / "whole.h5", std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    REQUIRE(bytes.size() > 20000);
    std::ofstream(dir.path() / "truncated.h5", std::ios::binary) << bytes.substr(0, 20000);
  }
  CHECK_THAT(message(dir.path() / "truncated.h5"), Catch::Contains("truncated or damaged"));
  // A result file with a part removed names the part.
  writeResultFile(dir.path() / "cut.h5", testing::skeleton("benchmark1").result);
  {
    H5::H5File f((dir.path() / "cut.h5").string(), H5F_ACC_RDWR);
    f.unlink("/trajectory/qd");
  }
  CHECK_THAT(message(dir.path() / "cut.h5"), Catch::Contains("/trajectory/qd"));
  // A newer format version is refused.
  writeResultFile(dir.path() / "newer.h5", testing::skeleton("benchmark1").result);
  {
    H5::H5File f((dir.path() / "newer.h5").string(), H5F_ACC_RDWR);
    H5::Group root = f.openGroup("/");
    root.removeAttr("format_version");
    const int v = 2;
    root.createAttribute("format_version", H5::PredType::STD_I32LE, H5::DataSpace(H5S_SCALAR))
        .write(H5::PredType::NATIVE_INT, &v);
  }
  CHECK_THAT(message(dir.path() / "newer.h5"), Catch::Contains("format_version 2"));
  // A goal face that is not a face of the cube is refused where it is read (the fuzzer's finding:
  // verify took it for one).
  ResultFile sideways = testing::skeleton("benchmark1").result;
  sideways.world.goal_up_face = "sideways";
  writeResultFile(dir.path() / "sideways.h5", sideways);
  CHECK_THAT(message(dir.path() / "sideways.h5"),
             Catch::Contains("/world/goal/up_face") && Catch::Contains("sideways"));
  sideways.world.goal_up_face = "-y";
  writeResultFile(dir.path() / "minus_y.h5", sideways);
  CHECK(readResultFile(dir.path() / "minus_y.h5").world.goal_up_face == "-y");
}

TEST_CASE("h5py reads the file without dcgplan", "[io][python]") {
  if (kPython.empty()) {
    // In CI a missing prerequisite is a failure, never a pass.
    if (underCi()) FAIL("no Python with h5py and numpy was found at configure time (install python3-h5py)");
    WARN("no Python with h5py and numpy was found at configure time: not run");
    return;
  }
  TempDir dir{"dcgplan-test-io"};
  writeResultFile(dir.path() / "full.h5", fullResult());
  ResultFile failed = testing::skeleton("benchmark1").result;
  failed.result.status = "time_limit";
  writeResultFile(dir.path() / "failed.h5", failed);
  const std::string script = std::string(DCGPLAN_SOURCE_DIR) + "/tests/io/read_with_h5py.py";
  const std::string command =
      kPython + " " + script + " " + (dir.path() / "full.h5").string() + " " + (dir.path() / "failed.h5").string();
  CHECK(std::system(command.c_str()) == 0);
}
