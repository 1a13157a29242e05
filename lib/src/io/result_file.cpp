#include "dcgplan/io/result_file.hpp"

#include <H5Cpp.h>
#include <fcntl.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstring>
#include <ctime>
#include <fstream>
#include <limits>
#include <optional>
#include <random>
#include <sstream>
#include <system_error>

#include "dcgplan/core/atomic_file.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/core/version.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "hdf5_util.hpp"

namespace dcgplan {

namespace fs = std::filesystem;
using namespace io;

namespace {

const std::vector<std::string> kPoseColumns = {"x", "y", "z", "qw", "qx", "qy", "qz"};
const std::vector<std::string> kTwistColumns = {"vx", "vy", "vz", "wx", "wy", "wz"};
const std::vector<std::string> kXyzColumns = {"x", "y", "z"};
const std::vector<std::string> kFaceColumns = {"v0", "v1", "v2"};

// --------------------------------------------------------------------------------------------
// Meshes of obstacles: the triangles the geometry module reads, scaled as the scenario says.

void loadObstacleMesh(const ObstacleSpec& spec, ObstacleWorldData& out) {
  const geometry::TriangleMesh mesh = geometry::readTriangleMesh(spec.mesh_path.string());
  const std::vector<Eigen::Vector3d>& vertices = mesh.vertices;
  const std::vector<Eigen::Vector3i>& faces = mesh.triangles;
  out.vertices.resize(static_cast<Eigen::Index>(vertices.size()), 3);
  for (std::size_t i = 0; i < vertices.size(); ++i)
    out.vertices.row(static_cast<Eigen::Index>(i)) = vertices[i].cwiseProduct(spec.mesh_scale).transpose();
  out.faces.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (std::size_t i = 0; i < faces.size(); ++i) out.faces.row(static_cast<Eigen::Index>(i)) = faces[i].transpose();
}

// --------------------------------------------------------------------------------------------
// Size checks before writing.

[[noreturn]] void sizeError(const std::string& what) { throw ResultWriteError("result data: " + what); }

void checkRows(const std::string& name, Eigen::Index rows, Eigen::Index cols, std::size_t n, std::size_t c) {
  if (static_cast<std::size_t>(rows) != n) {
    sizeError(name + " has " + std::to_string(rows) + " rows, expected " + std::to_string(n));
  }
  if (n > 0 && static_cast<std::size_t>(cols) != c) {
    sizeError(name + " has " + std::to_string(cols) + " columns, expected " + std::to_string(c));
  }
}

void checkSizes(const ResultFile& r) {
  const std::size_t J = r.trajectory.joint_names.size();
  const TrajectoryData& tr = r.trajectory;
  const std::size_t N = tr.size();
  checkRows("/trajectory/q", tr.q.rows(), tr.q.cols(), N, J);
  checkRows("/trajectory/qd", tr.qd.rows(), tr.qd.cols(), N, J);
  checkRows("/trajectory/u", tr.u.rows(), tr.u.cols(), N, J);
  checkRows("/trajectory/object_pose", tr.object_pose.rows(), tr.object_pose.cols(), N, 7);
  checkRows("/trajectory/object_twist", tr.object_twist.rows(), tr.object_twist.cols(), N, 6);
  if (tr.mode.size() != N)
    sizeError("/trajectory/mode has " + std::to_string(tr.mode.size()) + " entries, expected " + std::to_string(N));

  const PlanData& p = r.plan;
  const std::size_t K = p.kind.size();
  if (p.from_mode.size() != K || p.to_mode.size() != K || static_cast<std::size_t>(p.t_start.size()) != K ||
      static_cast<std::size_t>(p.t_end.size()) != K)
    sizeError("/plan: kind, from_mode, to_mode, t_start and t_end must have the same length");
  checkRows("/plan/target_q", p.target_q.rows(), p.target_q.cols(), K, J);
  if (p.duration.size() != 0 && static_cast<std::size_t>(p.duration.size()) != K)
    sizeError("/plan/duration has " + std::to_string(p.duration.size()) + " entries, expected " + std::to_string(K));

  for (const auto& [name, nodes] : {std::pair{"/tree", &r.tree}, std::pair{"/closest", &r.closest}}) {
    if (!*nodes) continue;
    const TreeData& t = **nodes;
    const std::size_t n = t.parent.size();
    if (t.mode.size() != n || static_cast<std::size_t>(t.t.size()) != n)
      sizeError(std::string(name) + ": parent, mode and t must have the same length");
    checkRows(std::string(name) + "/q", t.q.rows(), t.q.cols(), n, J);
    checkRows(std::string(name) + "/object_pose", t.object_pose.rows(), t.object_pose.cols(), n, 7);
    if (t.cost_to_go.size() != 0 && static_cast<std::size_t>(t.cost_to_go.size()) != n)
      sizeError(std::string(name) + "/cost_to_go must have one entry per node");
  }
  const ProgressData& g = r.progress;
  if (g.tree_nodes.size() != g.t_wall.size() || g.best_execution_time.size() != g.t_wall.size())
    sizeError("/progress: t_wall, tree_nodes and best_execution_time must have the same length");
  if (r.result.outcome_names.size() != r.result.outcome_counts.size())
    sizeError("/result: outcome_names and outcome_counts must have the same length");
  if (r.result.mode_pair_from.size() != r.result.mode_pair_to.size() ||
      static_cast<Eigen::Index>(r.result.mode_pair_from.size()) != r.result.mode_pair_outcomes.rows() ||
      (r.result.mode_pair_outcomes.rows() > 0 &&
       r.result.mode_pair_outcomes.cols() != static_cast<Eigen::Index>(r.result.outcome_names.size())))
    sizeError("/result: mode_pair_from, mode_pair_to and mode_pair_outcomes (rows x outcomes) must agree");
  if (!r.result.mode_pair_steps.empty() && r.result.mode_pair_steps.size() != r.result.mode_pair_from.size())
    sizeError("/result: mode_pair_steps must have one entry per mode pair (or none)");

  const std::size_t M = r.modes.name.size();
  if (r.modes.support.size() != M || r.modes.face.size() != M)
    sizeError("/modes: name, support and face must have the same length");
  if (static_cast<std::size_t>(r.modes.adjacency.rows()) != M ||
      static_cast<std::size_t>(r.modes.adjacency.cols()) != M)
    sizeError("/modes/adjacency must be M x M with M = " + std::to_string(M));

  for (const RobotWorldData& robot : r.world.robots) {
    const auto n = static_cast<Eigen::Index>(robot.joint_names.size());
    const std::string where = "/world/robots/" + robot.name;
    if (robot.position_lower.size() != n || robot.position_upper.size() != n || robot.velocity_limit.size() != n ||
        robot.acceleration_limit.size() != n || robot.effort_limit.size() != n)
      sizeError(where + ": one limit per actuated joint expected");
    if (robot.start.size() != 0 && robot.start.size() != n) sizeError(where + ": start must have one value per joint");
    if (robot.locked_values.size() != static_cast<Eigen::Index>(robot.locked_joints.size()))
      sizeError(where + ": locked_joints and locked_values differ in length");
    if (robot.gripper_open.size() != static_cast<Eigen::Index>(robot.gripper_joints.size()))
      sizeError(where + ": gripper_joints and gripper_open differ in length");
  }
  for (const ObstacleWorldData& o : r.world.obstacles) {
    if (o.shape != "box" && o.shape != "mesh") sizeError("/world/obstacles/" + o.name + ": shape must be box or mesh");
    if (o.shape == "mesh" && o.vertices.rows() > 0 && o.vertices.cols() != 3)
      sizeError("/world/obstacles/" + o.name + "/vertices must be V x 3");
  }
}

// --------------------------------------------------------------------------------------------
// Writing.

using h5::writeAttr;

Eigen::VectorXd toVector(const Eigen::Matrix<double, 7, 1>& v) { return Eigen::VectorXd(v); }
Eigen::VectorXd toVector(const Eigen::Vector3d& v) { return Eigen::VectorXd(v); }
Eigen::VectorXd toVector(const Eigen::Vector2d& v) { return Eigen::VectorXd(v); }

void writeWorld(H5::Group& root, const WorldData& world) {
  H5::Group w = root.createGroup("world");

  H5::Group robots = h5::createOrderedGroup(w, "robots");
  std::vector<std::string> robot_names;
  for (const RobotWorldData& r : world.robots) {
    robot_names.push_back(r.name);
    H5::Group g = robots.createGroup(r.name);
    writeAttr(g, "base_pose", toVector(r.base_pose));
    writeAttr(g, "tool_link", r.tool_link);
    writeAttr(g, "joint_names", r.joint_names);
    writeAttr(g, "position_lower", r.position_lower);
    writeAttr(g, "position_upper", r.position_upper);
    writeAttr(g, "velocity_limit", r.velocity_limit);
    writeAttr(g, "acceleration_limit", r.acceleration_limit);
    writeAttr(g, "effort_limit", r.effort_limit);
    writeAttr(g, "locked_joints", r.locked_joints);
    writeAttr(g, "locked_values", r.locked_values);
    writeAttr(g, "gripper_joints", r.gripper_joints);
    writeAttr(g, "gripper_open", r.gripper_open);
    writeAttr(g, "urdf_path", r.urdf_path);
    writeAttr(g, "package_paths", r.package_paths);
    writeAttr(g, "start", r.start);
    h5::writeString(g, "urdf", r.urdf);
  }
  writeAttr(robots, "names", robot_names);

  H5::Group object = w.createGroup("object");
  writeAttr(object, "size", toVector(world.object_size));
  writeAttr(object, "name", world.object_name);
  writeAttr(object, "start_pose", toVector(world.object_start_pose));
  writeAttr(object, "start_support", world.object_start_support);
  writeAttr(object, "mass", world.object_mass);
  writeAttr(object, "friction", world.object_friction);

  H5::Group goal = w.createGroup("goal");
  writeAttr(goal, "position_min", toVector(world.goal_position_min));
  writeAttr(goal, "position_max", toVector(world.goal_position_max));
  writeAttr(goal, "support", world.goal_support);
  writeAttr(goal, "up_face", world.goal_up_face);
  if (world.goal_yaw_range) writeAttr(goal, "yaw_range", Eigen::VectorXd(*world.goal_yaw_range));

  H5::Group surfaces = h5::createOrderedGroup(w, "surfaces");
  std::vector<std::string> surface_names;
  for (const SurfaceWorldData& s : world.surfaces) {
    surface_names.push_back(s.name);
    H5::Group g = surfaces.createGroup(s.name);
    writeAttr(g, "pose", toVector(s.pose));
    writeAttr(g, "extent", toVector(s.extent));
    writeAttr(g, "velocity", toVector(s.velocity));
  }
  writeAttr(surfaces, "names", surface_names);

  H5::Group obstacles = h5::createOrderedGroup(w, "obstacles");
  std::vector<std::string> obstacle_names;
  for (const ObstacleWorldData& o : world.obstacles) {
    obstacle_names.push_back(o.name);
    H5::Group g = obstacles.createGroup(o.name);
    writeAttr(g, "shape", o.shape);
    writeAttr(g, "pose", toVector(o.pose));
    if (o.shape == "box") {
      writeAttr(g, "size", toVector(o.size));
    } else {
      h5::writeMatrix(g, "vertices", o.vertices, kXyzColumns);
      const Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic> faces = o.faces;
      h5::writeMatrix(g, "faces", faces, kFaceColumns);
    }
  }
  writeAttr(obstacles, "names", obstacle_names);
}

void writeModes(H5::Group& root, const ModesData& modes) {
  H5::Group g = root.createGroup("modes");
  h5::writeStrings(g, "name", modes.name);
  h5::writeStrings(g, "support", modes.support);
  h5::writeVector(g, "face", modes.face);
  h5::writeMatrix(g, "adjacency", modes.adjacency, modes.name);
}

// The numeric attributes of /result, each under the name of its member (written and read alike).
constexpr std::pair<const char*, double RunStatistics::*> kResultSeconds[] = {
    {"planning_time_s", &RunStatistics::planning_time_s},
    {"execution_time_s", &RunStatistics::execution_time_s},
    {"first_solution_time_s", &RunStatistics::first_solution_time_s},
    {"qp_time_s", &RunStatistics::qp_time_s},
};
constexpr std::pair<const char*, std::int64_t RunStatistics::*> kResultCounts[] = {
    {"iterations", &RunStatistics::iterations},
    {"tree_nodes", &RunStatistics::tree_nodes},
    {"controllers_simulated", &RunStatistics::controllers_simulated},
    {"control_steps", &RunStatistics::control_steps},
    {"qp_solves", &RunStatistics::qp_solves},
    {"distance_queries", &RunStatistics::distance_queries},
};
// Added after the first files: older files have none of them (NaN and 0 when read).
constexpr std::pair<const char*, double RunStatistics::*> kResultSecondsSince02[] = {
    {"first_execution_time_s", &RunStatistics::first_execution_time_s},
};
constexpr std::pair<const char*, std::int64_t RunStatistics::*> kResultCountsSince02[] = {
    {"random_targets_sampled", &RunStatistics::random_targets_sampled},
    {"random_targets_rejected", &RunStatistics::random_targets_rejected},
};

void writeResult(H5::Group& root, const RunStatistics& s) {
  H5::Group g = root.createGroup("result");
  writeAttr(g, "status", s.status);
  for (const auto& [name, member] : kResultSeconds) writeAttr(g, name, s.*member);
  for (const auto& [name, member] : kResultCounts) writeAttr(g, name, s.*member);
  for (const auto& [name, member] : kResultSecondsSince02) writeAttr(g, name, s.*member);
  for (const auto& [name, member] : kResultCountsSince02) writeAttr(g, name, s.*member);
  h5::writeStrings(g, "outcome_names", s.outcome_names);
  h5::writeVector(g, "outcome_counts", s.outcome_counts);
  h5::writeVector(g, "mode_pair_from", s.mode_pair_from);
  h5::writeVector(g, "mode_pair_to", s.mode_pair_to);
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic> counts = s.mode_pair_outcomes;
  if (counts.rows() == 0) counts.resize(0, static_cast<Eigen::Index>(s.outcome_names.size()));
  h5::writeMatrix(g, "mode_pair_outcomes", counts, s.outcome_names);
  if (!s.mode_pair_steps.empty()) h5::writeVector(g, "mode_pair_steps", s.mode_pair_steps);
  if (!s.diagnosis.empty()) writeAttr(g, "diagnosis", s.diagnosis);
}

// A trial of dcgplan execute: attributes execution_* of /result.
void writeExecution(H5::Group& root, const ExecutionData& e) {
  H5::Group g = root.openGroup("result");
  writeAttr(g, "execution_plan_file", e.plan_file);
  writeAttr(g, "execution_mode", e.mode);
  writeAttr(g, "execution_replan", std::int32_t{e.replan ? 1 : 0});
  writeAttr(g, "execution_trial", e.trial);
  writeAttr(g, "execution_seed", std::uint64_t{e.seed});
  writeAttr(g, "execution_outcome", e.outcome);
  writeAttr(g, "execution_detail", e.detail);
  writeAttr(g, "execution_replans", e.replans);
  writeAttr(g, "execution_replanning_time_s", e.replanning_time_s);
  writeAttr(g, "execution_perturbation", e.perturbation);
  writeAttr(g, "execution_cube_offset", Eigen::VectorXd(e.cube_offset));
  writeAttr(g, "execution_cube_yaw", e.cube_yaw);
  writeAttr(g, "execution_belt_factor", e.belt_factor);
  writeAttr(g, "execution_start_offset", e.start_offset);
  writeAttr(g, "execution_redraws", e.redraws);
}

ExecutionData readExecution(const H5::Group& root) {
  const H5::Group g = root.openGroup("result");
  ExecutionData e;
  e.plan_file = h5::readStringAttr(g, "execution_plan_file");
  e.mode = h5::readStringAttr(g, "execution_mode");
  e.replan = h5::readInt64Attr(g, "execution_replan") != 0;
  e.trial = static_cast<std::int32_t>(h5::readInt64Attr(g, "execution_trial"));
  e.seed = h5::readUint64Attr(g, "execution_seed");
  e.outcome = h5::readStringAttr(g, "execution_outcome");
  e.detail = h5::readStringAttr(g, "execution_detail");
  e.replans = static_cast<std::int32_t>(h5::readInt64Attr(g, "execution_replans"));
  e.replanning_time_s = h5::readDoubleAttr(g, "execution_replanning_time_s");
  e.perturbation = h5::readStringAttr(g, "execution_perturbation");
  e.cube_offset = h5::readDoublesAttr(g, "execution_cube_offset", 2);
  e.cube_yaw = h5::readDoubleAttr(g, "execution_cube_yaw");
  e.belt_factor = h5::readDoubleAttr(g, "execution_belt_factor");
  e.start_offset = h5::readDoublesAttr(g, "execution_start_offset");
  e.redraws = static_cast<std::int32_t>(h5::readInt64Attr(g, "execution_redraws"));
  return e;
}

void writeTrajectory(H5::Group& root, const TrajectoryData& tr) {
  H5::Group g = root.createGroup("trajectory");
  writeAttr(g, "joint_names", tr.joint_names);
  h5::writeVector(g, "t", tr.t);
  h5::writeMatrix(g, "q", tr.q, tr.joint_names);
  h5::writeMatrix(g, "qd", tr.qd, tr.joint_names);
  h5::writeMatrix(g, "u", tr.u, tr.joint_names);
  h5::writeMatrix(g, "object_pose", tr.object_pose, kPoseColumns);
  h5::writeMatrix(g, "object_twist", tr.object_twist, kTwistColumns);
  h5::writeVector(g, "mode", tr.mode);
}

void writePlan(H5::Group& root, const PlanData& p, const std::vector<std::string>& joint_names) {
  H5::Group g = root.createGroup("plan");
  h5::writeStrings(g, "kind", p.kind);
  h5::writeVector(g, "from_mode", p.from_mode);
  h5::writeVector(g, "to_mode", p.to_mode);
  h5::writeVector(g, "t_start", p.t_start);
  h5::writeVector(g, "t_end", p.t_end);
  h5::writeMatrix(g, "target_q", p.target_q, joint_names);
  // A plan made without durations (a writer of synthetic files) ran every controller to its end.
  h5::writeVector(g, "duration",
                  p.duration.size() > 0 ? p.duration : Eigen::VectorXd::Zero(static_cast<Eigen::Index>(p.kind.size())));
  H5::Group controller = g.createGroup("controller");
  for (const auto& [key, value] : p.controller) writeAttr(controller, key, value);
}

// /tree or /closest.
void writeTree(H5::Group& root, const char* name, const TreeData& t, const std::vector<std::string>& joint_names) {
  H5::Group g = root.createGroup(name);
  h5::writeVector(g, "parent", t.parent);
  h5::writeVector(g, "mode", t.mode);
  h5::writeVector(g, "t", t.t);
  h5::writeMatrix(g, "q", t.q, joint_names);
  h5::writeMatrix(g, "object_pose", t.object_pose, kPoseColumns);
  if (t.cost_to_go.size() > 0) h5::writeVector(g, "cost_to_go", t.cost_to_go);
}

void writeProgress(H5::Group& root, const ProgressData& p) {
  H5::Group g = root.createGroup("progress");
  h5::writeVector(g, "t_wall", p.t_wall);
  h5::writeVector(g, "tree_nodes", p.tree_nodes);
  h5::writeVector(g, "best_execution_time", p.best_execution_time);
}

// The whole file is built in memory (HDF5's core driver, no backing store) and written to disk
// by writeImage: a full disk is then an ordinary failed write(). Through HDF5's own file driver a
// full disk left the library holding a file it could not flush, and it crashed at exit closing it.
std::vector<char> buildImage(const fs::path& name, const ResultFile& r, const ResultWriteOptions& options) {
  auto stage = [&](std::string_view part) {
    if (options.hook) options.hook(part);
  };
  H5::FileAccPropList in_memory;
  in_memory.setCore(std::size_t{1} << 20, false);
  H5::H5File h5file(name.string(), H5F_ACC_TRUNC, H5::FileCreatPropList::DEFAULT, in_memory);
  {
    H5::Group root = h5file.openGroup("/");
    writeAttr(root, "format", kResultFormatName);
    writeAttr(root, "format_version", std::int32_t{kResultFormatVersion});
    writeAttr(root, "dcgplan_version", r.info.dcgplan_version);
    writeAttr(root, "dcgplan_commit", r.info.dcgplan_commit);
    writeAttr(root, "preset", r.info.preset);
    writeAttr(root, "settings", r.info.settings);
    writeAttr(root, "scenario_name", r.info.scenario_name);
    writeAttr(root, "seed", std::uint64_t{r.info.seed});
    writeAttr(root, "threads", std::int32_t{r.info.threads});
    writeAttr(root, "planner", r.info.planner);
    writeAttr(root, "command_line", r.info.command_line);
    writeAttr(root, "scenario_file", r.info.scenario_file);
    writeAttr(root, "created_utc", r.info.created_utc.empty() ? currentUtcTimestamp() : r.info.created_utc);
    stage("/");
    h5::writeString(root, "scenario", r.scenario_yaml);
    stage("scenario");
    writeWorld(root, r.world);
    stage("world");
    writeModes(root, r.modes);
    stage("modes");
    writeResult(root, r.result);
    if (r.execution) writeExecution(root, *r.execution);
    stage("result");
    writeTrajectory(root, r.trajectory);
    stage("trajectory");
    writePlan(root, r.plan, r.trajectory.joint_names);
    stage("plan");
    if (r.tree) {
      writeTree(root, "tree", *r.tree, r.trajectory.joint_names);
      stage("tree");
    }
    if (r.closest) {
      writeTree(root, "closest", *r.closest, r.trajectory.joint_names);
      stage("closest");
    }
    writeProgress(root, r.progress);
    stage("progress");
  }
  h5file.flush(H5F_SCOPE_GLOBAL);
  const ssize_t size = H5Fget_file_image(h5file.getId(), nullptr, 0);
  std::vector<char> image(size > 0 ? static_cast<std::size_t>(size) : 0);
  if (size <= 0 || H5Fget_file_image(h5file.getId(), image.data(), image.size()) != size)
    throw std::runtime_error("H5Fget_file_image failed");
  h5file.close();
  return image;
}

// --------------------------------------------------------------------------------------------
// Reading.

[[noreturn]] void readFailure(const fs::path& path, const std::string& message) {
  Diagnostic d;
  d.file = path.string();
  d.message = message;
  throw InputError(std::move(d));
}

Eigen::Matrix<double, 7, 1> pose7(const H5::H5Object& obj, const std::string& name) {
  return h5::readDoublesAttr(obj, name, 7);
}
Eigen::Vector3d vec3(const H5::H5Object& obj, const std::string& name) { return h5::readDoublesAttr(obj, name, 3); }

std::vector<std::string> orderedMembers(const H5::Group& g) {
  if (h5::hasAttr(g, "names")) return h5::readStringsAttr(g, "names");
  return h5::memberNames(g);
}

// Sizes of shapes (the cube, surfaces, boxes): every value positive and finite, else the file
// is malformed (the shapes built from them would be invalid).
template <typename Vector>
Vector positiveSizes(Vector sizes, const std::string& object) {
  if (!(sizes.array() > 0.0).all() || !sizes.allFinite())
    throw h5::ReadError(object + ": sizes must be positive and finite");
  return sizes;
}

RobotWorldData readRobotWorld(const H5::Group& g, const std::string& name) {
  RobotWorldData r;
  r.name = name;
  r.base_pose = pose7(g, "base_pose");
  r.tool_link = h5::readStringAttr(g, "tool_link");
  r.joint_names = h5::readStringsAttr(g, "joint_names");
  const long n = static_cast<long>(r.joint_names.size());
  r.position_lower = h5::readDoublesAttr(g, "position_lower", n);
  r.position_upper = h5::readDoublesAttr(g, "position_upper", n);
  r.velocity_limit = h5::readDoublesAttr(g, "velocity_limit", n);
  r.acceleration_limit = h5::readDoublesAttr(g, "acceleration_limit", n);
  r.effort_limit = h5::hasAttr(g, "effort_limit")
                       ? h5::readDoublesAttr(g, "effort_limit", n)
                       : Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  r.locked_joints = h5::readStringsAttr(g, "locked_joints");
  r.locked_values = h5::readDoublesAttr(g, "locked_values", static_cast<long>(r.locked_joints.size()));
  if (h5::hasAttr(g, "gripper_joints")) {
    r.gripper_joints = h5::readStringsAttr(g, "gripper_joints");
    r.gripper_open = h5::readDoublesAttr(g, "gripper_open", static_cast<long>(r.gripper_joints.size()));
  }
  r.urdf_path = h5::readStringAttr(g, "urdf_path");
  r.package_paths = h5::readStringsAttr(g, "package_paths");
  if (h5::hasAttr(g, "start")) r.start = h5::readDoublesAttr(g, "start");
  r.urdf = h5::readString(g, "urdf");
  return r;
}

SurfaceWorldData readSurfaceWorld(const H5::Group& g, const std::string& name) {
  SurfaceWorldData s;
  s.name = name;
  s.pose = pose7(g, "pose");
  s.extent = positiveSizes(h5::readDoublesAttr(g, "extent", 2), "/world/surfaces/" + name + " attribute 'extent'");
  s.velocity = vec3(g, "velocity");
  return s;
}

ObstacleWorldData readObstacleWorld(const H5::Group& g, const std::string& name) {
  ObstacleWorldData o;
  o.name = name;
  o.shape = h5::readStringAttr(g, "shape");
  o.pose = pose7(g, "pose");
  if (o.shape == "box") {
    o.size = positiveSizes(vec3(g, "size"), "/world/obstacles/" + name + " attribute 'size'");
  } else if (o.shape == "mesh") {
    o.vertices = h5::readMatrix(g, "vertices", 3);
    o.faces = h5::readMatrixInt32(g, "faces", 3);
  } else {
    throw h5::ReadError("/world/obstacles/" + name + ": shape '" + o.shape + "' is neither box nor mesh");
  }
  return o;
}

WorldData readWorld(const H5::Group& root) {
  WorldData world;
  const H5::Group w = root.openGroup("world");
  const H5::Group robots = w.openGroup("robots");
  for (const std::string& name : orderedMembers(robots))
    world.robots.push_back(readRobotWorld(robots.openGroup(name), name));

  const H5::Group object = w.openGroup("object");
  world.object_size = positiveSizes(vec3(object, "size"), "/world/object attribute 'size'");
  if (h5::hasAttr(object, "name")) world.object_name = h5::readStringAttr(object, "name");
  if (h5::hasAttr(object, "start_pose")) world.object_start_pose = pose7(object, "start_pose");
  if (h5::hasAttr(object, "start_support")) world.object_start_support = h5::readStringAttr(object, "start_support");
  if (h5::hasAttr(object, "mass")) world.object_mass = h5::readDoubleAttr(object, "mass");
  if (h5::hasAttr(object, "friction")) world.object_friction = h5::readDoubleAttr(object, "friction");

  const H5::Group goal = w.openGroup("goal");
  world.goal_position_min = vec3(goal, "position_min");
  world.goal_position_max = vec3(goal, "position_max");
  world.goal_support = h5::readStringAttr(goal, "support");
  if (h5::hasAttr(goal, "up_face")) world.goal_up_face = h5::readStringAttr(goal, "up_face");
  if (!world.goal_up_face.empty() && !objectFaceNamed(world.goal_up_face))
    throw h5::ReadError("/world/goal/up_face is '" + world.goal_up_face +
                        "', not a face of the cube (+x, -x, +y, -y, +z, -z)");
  if (h5::hasAttr(goal, "yaw_range")) {
    const Eigen::VectorXd range = h5::readDoublesAttr(goal, "yaw_range", 2);
    world.goal_yaw_range = Eigen::Vector2d(range[0], range[1]);
  }

  const H5::Group surfaces = w.openGroup("surfaces");
  for (const std::string& name : orderedMembers(surfaces))
    world.surfaces.push_back(readSurfaceWorld(surfaces.openGroup(name), name));

  const H5::Group obstacles = w.openGroup("obstacles");
  for (const std::string& name : orderedMembers(obstacles))
    world.obstacles.push_back(readObstacleWorld(obstacles.openGroup(name), name));
  return world;
}

ModesData readModes(const H5::Group& root) {
  ModesData m;
  const H5::Group g = root.openGroup("modes");
  m.name = h5::readStrings(g, "name");
  m.support = h5::readStrings(g, "support");
  m.face = h5::readInt32s(g, "face");
  const long M = static_cast<long>(m.name.size());
  m.adjacency = h5::readMatrixUint8(g, "adjacency", M);
  if (m.support.size() != m.name.size() || m.face.size() != m.name.size() || m.adjacency.rows() != M)
    throw h5::ReadError("/modes: name, support, face and adjacency differ in size");
  return m;
}

RunStatistics readResult(const H5::Group& root) {
  RunStatistics s;
  const H5::Group g = root.openGroup("result");
  s.status = h5::readStringAttr(g, "status");
  for (const auto& [name, member] : kResultSeconds) s.*member = h5::readDoubleAttr(g, name);
  for (const auto& [name, member] : kResultCounts) s.*member = h5::readInt64Attr(g, name);
  for (const auto& [name, member] : kResultSecondsSince02)
    if (g.attrExists(name)) s.*member = h5::readDoubleAttr(g, name);
  for (const auto& [name, member] : kResultCountsSince02)
    if (g.attrExists(name)) s.*member = h5::readInt64Attr(g, name);
  if (g.attrExists("diagnosis")) s.diagnosis = h5::readStringAttr(g, "diagnosis");
  if (g.nameExists("outcome_names")) {
    s.outcome_names = h5::readStrings(g, "outcome_names");
    s.outcome_counts = h5::readInt64s(g, "outcome_counts");
    if (s.outcome_counts.size() != s.outcome_names.size())
      throw h5::ReadError("/result: outcome_names and outcome_counts differ in length");
    if (g.nameExists("mode_pair_outcomes")) {
      s.mode_pair_from = h5::readInt32s(g, "mode_pair_from");
      s.mode_pair_to = h5::readInt32s(g, "mode_pair_to");
      s.mode_pair_outcomes = h5::readMatrixInt32(g, "mode_pair_outcomes", static_cast<long>(s.outcome_names.size()));
      if (s.mode_pair_from.size() != s.mode_pair_to.size() ||
          static_cast<Eigen::Index>(s.mode_pair_from.size()) != s.mode_pair_outcomes.rows())
        throw h5::ReadError("/result: mode_pair_from, mode_pair_to and mode_pair_outcomes differ in length");
      if (g.nameExists("mode_pair_steps")) {
        s.mode_pair_steps = h5::readInt64s(g, "mode_pair_steps");
        if (s.mode_pair_steps.size() != s.mode_pair_from.size())
          throw h5::ReadError("/result: mode_pair_steps and mode_pair_from differ in length");
      }
    }
  }
  return s;
}

void checkLength(const std::string& what, std::size_t n, std::size_t expected) {
  if (n != expected)
    throw h5::ReadError(what + " has " + std::to_string(n) + " rows, expected " + std::to_string(expected));
}

TrajectoryData readTrajectory(const H5::Group& root) {
  TrajectoryData tr;
  const H5::Group g = root.openGroup("trajectory");
  tr.joint_names = h5::readStringsAttr(g, "joint_names");
  const long J = static_cast<long>(tr.joint_names.size());
  tr.t = h5::readVector(g, "t");
  const std::size_t N = tr.size();
  tr.q = h5::readMatrix(g, "q", J);
  tr.qd = h5::readMatrix(g, "qd", J);
  tr.u = h5::readMatrix(g, "u", J);
  tr.object_pose = h5::readMatrix(g, "object_pose", 7);
  tr.object_twist = h5::readMatrix(g, "object_twist", 6);
  tr.mode = h5::readInt32s(g, "mode");
  checkLength("/trajectory/q", static_cast<std::size_t>(tr.q.rows()), N);
  checkLength("/trajectory/qd", static_cast<std::size_t>(tr.qd.rows()), N);
  checkLength("/trajectory/u", static_cast<std::size_t>(tr.u.rows()), N);
  checkLength("/trajectory/object_pose", static_cast<std::size_t>(tr.object_pose.rows()), N);
  checkLength("/trajectory/object_twist", static_cast<std::size_t>(tr.object_twist.rows()), N);
  checkLength("/trajectory/mode", tr.mode.size(), N);
  return tr;
}

PlanData readPlan(const H5::Group& root, long J) {
  PlanData p;
  const H5::Group g = root.openGroup("plan");
  p.kind = h5::readStrings(g, "kind");
  p.from_mode = h5::readInt32s(g, "from_mode");
  p.to_mode = h5::readInt32s(g, "to_mode");
  p.t_start = h5::readVector(g, "t_start");
  p.t_end = h5::readVector(g, "t_end");
  p.target_q = h5::readMatrix(g, "target_q", J);
  const std::size_t K = p.kind.size();
  if (g.nameExists("duration")) p.duration = h5::readVector(g, "duration");  // older files lack them
  if (g.nameExists("controller")) {
    const H5::Group controller = g.openGroup("controller");
    for (int i = 0; i < controller.getNumAttrs(); ++i) {
      const std::string name = controller.openAttribute(static_cast<unsigned>(i)).getName();
      p.controller.emplace_back(name, h5::readDoubleAttr(controller, name));  // a scalar number, checked
    }
  }
  checkLength("/plan/from_mode", p.from_mode.size(), K);
  checkLength("/plan/to_mode", p.to_mode.size(), K);
  checkLength("/plan/t_start", static_cast<std::size_t>(p.t_start.size()), K);
  checkLength("/plan/t_end", static_cast<std::size_t>(p.t_end.size()), K);
  checkLength("/plan/target_q", static_cast<std::size_t>(p.target_q.rows()), K);
  if (p.duration.size() > 0) checkLength("/plan/duration", static_cast<std::size_t>(p.duration.size()), K);
  return p;
}

TreeData readTree(const H5::Group& root, const std::string& name, long J) {
  TreeData t;
  const H5::Group g = root.openGroup(name);
  t.parent = h5::readInt64s(g, "parent");
  t.mode = h5::readInt32s(g, "mode");
  t.t = h5::readVector(g, "t");
  t.q = h5::readMatrix(g, "q", J);
  t.object_pose = h5::readMatrix(g, "object_pose", 7);
  const std::size_t n = t.parent.size();
  checkLength("/" + name + "/mode", t.mode.size(), n);
  checkLength("/" + name + "/t", static_cast<std::size_t>(t.t.size()), n);
  checkLength("/" + name + "/q", static_cast<std::size_t>(t.q.rows()), n);
  checkLength("/" + name + "/object_pose", static_cast<std::size_t>(t.object_pose.rows()), n);
  if (g.nameExists("cost_to_go")) {
    t.cost_to_go = h5::readVector(g, "cost_to_go");
    checkLength("/" + name + "/cost_to_go", static_cast<std::size_t>(t.cost_to_go.size()), n);
  }
  return t;
}

ProgressData readProgress(const H5::Group& root) {
  ProgressData p;
  const H5::Group g = root.openGroup("progress");
  p.t_wall = h5::readDoubles(g, "t_wall");
  p.tree_nodes = h5::readInt64s(g, "tree_nodes");
  p.best_execution_time = h5::readDoubles(g, "best_execution_time");
  checkLength("/progress/tree_nodes", p.tree_nodes.size(), p.t_wall.size());
  checkLength("/progress/best_execution_time", p.best_execution_time.size(), p.t_wall.size());
  return p;
}

// Names the group that is missing instead of HDF5's generic message.
void requireGroups(const H5::Group& root) {
  for (const char* name : {"world", "world/robots", "world/object", "world/goal", "world/surfaces", "world/obstacles",
                           "modes", "result", "trajectory", "plan", "progress"}) {
    // nameExists needs the parents to exist: they are checked first, in this order.
    if (!root.nameExists(name)) throw h5::ReadError(std::string("missing group /") + name);
  }
  if (!root.nameExists("scenario")) throw h5::ReadError("missing dataset /scenario");
}

}  // namespace

// ----------------------------------------------------------------------------------------------

WorldData makeWorldData(const Scenario& scenario) {
  WorldData world;
  for (const RobotSpec& spec : scenario.robots) {
    RobotWorldData r;
    r.name = spec.name;
    r.base_pose = toPoseVector(spec.base_pose);
    r.tool_link = spec.tool_link;
    r.joint_names = spec.model->jointNames();
    r.position_lower = spec.position_lower;
    r.position_upper = spec.position_upper;
    r.velocity_limit = spec.velocity_limit;
    r.acceleration_limit = spec.acceleration_limit;
    r.effort_limit = spec.effort_limit;
    r.locked_values.resize(static_cast<Eigen::Index>(spec.locked_joints.size()));
    Eigen::Index i = 0;
    for (const auto& [joint, value] : spec.locked_joints) {
      r.locked_joints.push_back(joint);
      r.locked_values[i++] = value;
    }
    if (spec.gripper) {
      r.gripper_joints = spec.gripper->joints;
      r.gripper_open = spec.gripper->open;
    }
    r.urdf_path = spec.urdf_path.string();
    for (const fs::path& p : scenario.package_paths) r.package_paths.push_back(p.string());
    r.urdf = spec.urdf_text;
    r.start = spec.start;
    world.robots.push_back(std::move(r));
  }
  world.object_name = scenario.object.name;
  world.object_size = scenario.object.size;
  world.object_start_pose = toPoseVector(scenario.object.start_pose);
  world.object_start_support = scenario.object.start_support;
  world.object_mass = scenario.object.mass;
  world.object_friction = scenario.object.friction;
  world.goal_position_min = scenario.goal.position_min;
  world.goal_position_max = scenario.goal.position_max;
  world.goal_support = scenario.goal.support;
  world.goal_up_face = scenario.goal.up_face < 0 ? "" : std::string(objectFaceName(scenario.goal.up_face));
  world.goal_yaw_range = scenario.goal.yaw_range;
  for (const SurfaceSpec& spec : scenario.surfaces) {
    SurfaceWorldData s;
    s.name = spec.name;
    s.pose = toPoseVector(spec.pose);
    s.extent = spec.extent;
    s.velocity = spec.velocity;
    world.surfaces.push_back(std::move(s));
  }
  for (const ObstacleSpec& spec : scenario.obstacles) {
    ObstacleWorldData o;
    o.name = spec.name;
    o.pose = toPoseVector(spec.pose);
    if (spec.shape == ObstacleSpec::Shape::kBox) {
      o.shape = "box";
      o.size = spec.size;
    } else {
      o.shape = "mesh";
      loadObstacleMesh(spec, o);
    }
    world.obstacles.push_back(std::move(o));
  }
  return world;
}

ModesData makeModesData(const ModeGraph& graph) {
  ModesData m;
  const int M = graph.numModes();
  m.adjacency.setZero(M, M);
  for (int i = 0; i < M; ++i) {
    const Mode& mode = graph.mode(i);
    m.name.push_back(mode.name);
    m.support.push_back(graph.supportOf(i).name);
    m.face.push_back(mode.face);
    for (int j = 0; j < M; ++j) m.adjacency(i, j) = graph.adjacent(i, j) ? 1 : 0;
  }
  return m;
}

std::vector<std::string> trajectoryJointNames(const WorldData& world) {
  std::vector<std::string> names;
  for (const RobotWorldData& r : world.robots)
    for (const std::string& j : r.joint_names) names.push_back(r.name + "/" + j);
  return names;
}

std::string currentUtcTimestamp() {
  const std::time_t now = std::chrono::system_clock::to_time_t(std::chrono::system_clock::now());
  std::tm tm{};
  gmtime_r(&now, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

ResultFile makeResultSkeleton(const Scenario& scenario, const ModeGraph& graph) {
  ResultFile r;
  r.info.dcgplan_version = kVersion;
  r.info.dcgplan_commit = kCommit;
  r.info.preset = presetName(scenario.planner.preset);
  r.info.scenario_name = scenario.name;
  r.info.scenario_file = scenario.file.string();
  r.info.seed = scenario.planner.seed;
  r.info.created_utc = currentUtcTimestamp();
  r.scenario_yaml = scenario.yaml_text;
  r.world = makeWorldData(scenario);
  r.modes = makeModesData(graph);
  r.trajectory.joint_names = trajectoryJointNames(r.world);
  const auto J = static_cast<Eigen::Index>(r.trajectory.joint_names.size());
  r.trajectory.resize(0, J);
  r.plan.target_q.resize(0, J);
  return r;
}

void checkResultFileWritable(const fs::path& path) {
  std::error_code ec;
  const fs::path folder = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  auto bad = [&](const std::string& message) {
    Diagnostic d;
    d.file = path.string();
    d.message = message;
    throw InputError(std::move(d));
  };
  if (path.filename().empty()) bad("output file name is empty");
  if (!fs::is_directory(folder, ec)) bad("cannot write result file: folder '" + folder.string() + "' does not exist");
  if (fs::is_directory(path, ec)) bad("cannot write result file: it is a folder");
  if (::access(folder.c_str(), W_OK) != 0)
    bad("cannot write result file: folder '" + folder.string() + "' is not writable");
  // The temporary file written first is named ".NAME.tmp-PID-COUNT-RANDOM" (core/atomic_file.cpp).
  constexpr std::size_t kTemporaryAdditions = 40;
  const long name_max = ::pathconf(folder.c_str(), _PC_NAME_MAX);
  const std::size_t length = path.filename().string().size();
  if (name_max > 0 && length + kTemporaryAdditions > static_cast<std::size_t>(name_max))
    bad("cannot write result file: its name has " + std::to_string(length) + " characters; this file system allows " +
        std::to_string(name_max - static_cast<long>(kTemporaryAdditions)) + " for a result (" +
        std::to_string(name_max) + " for any file name, less the temporary file's additions)");
}

std::optional<fs::path> writeResultFileElsewhere(const fs::path& wanted, const ResultFile& result) {
  const std::time_t now = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&now, &utc);
  char stamp[32];
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const std::string name = std::string("dcgplan-result-") + stamp + "-" + std::to_string(::getpid()) + ".h5";
  std::error_code ec;
  const fs::path folder = wanted.parent_path().empty() ? fs::path(".") : wanted.parent_path();
  for (const fs::path& candidate : {folder / name, fs::temp_directory_path(ec) / name}) {
    try {
      writeResultFile(candidate, result);
      return candidate;
    } catch (const ResultWriteError&) {
      // the next place
    }
  }
  return std::nullopt;
}

void writeResultFile(const fs::path& path, const ResultFile& result, const ResultWriteOptions& options) {
  checkSizes(result);
  if (path.filename().empty()) throw ResultWriteError("cannot write result file: empty file name");
  H5::Exception::dontPrint();
  const auto failure = [&](const std::string& reason) {
    return ResultWriteError("cannot write result file " + path.string() + ": " + reason);
  };
  try {
    // Built in memory (under a name of its own), then written as any file is (core/atomic_file).
    const std::vector<char> image = buildImage(temporaryPathNextTo(path), result, options);
    writeFileAtomically(path, std::string_view(image.data(), image.size()), [&] {
      if (options.hook) options.hook("close");
    });
  } catch (const H5::Exception& e) {
    throw failure(e.getDetailMsg());
  } catch (const FileWriteError& e) {
    throw failure(e.reason());
  } catch (const std::exception& e) {
    throw failure(e.what());
  }
}

ResultFile readResultFile(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) readFailure(path, "no such file");
  if (fs::is_directory(path, ec)) readFailure(path, "is a folder, not a result file");
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) readFailure(path, "cannot open the file for reading");
  }
  H5::Exception::dontPrint();
  htri_t is_hdf5 = 0;
  H5E_BEGIN_TRY { is_hdf5 = H5Fis_hdf5(path.c_str()); }
  H5E_END_TRY;
  if (is_hdf5 <= 0) readFailure(path, "not an HDF5 file (a dcgplan result file is HDF5)");

  try {
    std::optional<H5::H5File> opened;
    try {
      opened.emplace(path.string(), H5F_ACC_RDONLY);
    } catch (const H5::Exception&) {
      // The signature is there but the file cannot be opened: cut off while copying, or damaged.
      readFailure(path, "cannot open it as HDF5: the file is truncated or damaged");
    }
    H5::H5File& file = *opened;
    const H5::Group root = file.openGroup("/");
    if (!h5::hasAttr(root, "format")) readFailure(path, "not a dcgplan result file (no root attribute 'format')");
    const std::string format = h5::readStringAttr(root, "format");
    if (format != kResultFormatName)
      readFailure(path, "not a dcgplan result file (format is '" + format + "', expected '" + kResultFormatName + "')");
    const std::int64_t version = h5::readInt64Attr(root, "format_version");
    if (version != kResultFormatVersion)
      readFailure(path, "result format_version " + std::to_string(version) + " is not supported (this dcgplan reads " +
                            std::to_string(kResultFormatVersion) + ")");
    requireGroups(root);

    ResultFile r;
    r.info.dcgplan_version = h5::readStringAttr(root, "dcgplan_version");
    for (auto [name, field] : {std::pair{"dcgplan_commit", &r.info.dcgplan_commit},
                               {"preset", &r.info.preset},
                               {"settings", &r.info.settings}})
      if (h5::hasAttr(root, name)) *field = h5::readStringAttr(root, name);  // files before 0.1.0's provenance: ""
    r.info.scenario_name = h5::readStringAttr(root, "scenario_name");
    r.info.seed = h5::readUint64Attr(root, "seed");
    r.info.threads = static_cast<std::int32_t>(h5::readInt64Attr(root, "threads"));
    if (h5::hasAttr(root, "planner")) r.info.planner = h5::readStringAttr(root, "planner");  // files before 0.2: dcg
    r.info.command_line = h5::readStringAttr(root, "command_line");
    if (h5::hasAttr(root, "scenario_file")) r.info.scenario_file = h5::readStringAttr(root, "scenario_file");
    r.info.created_utc = h5::readStringAttr(root, "created_utc");
    r.scenario_yaml = h5::readString(root, "scenario");
    r.world = readWorld(root);
    r.modes = readModes(root);
    r.result = readResult(root);
    if (root.openGroup("result").attrExists("execution_mode")) r.execution = readExecution(root);
    r.trajectory = readTrajectory(root);
    const long J = static_cast<long>(r.trajectory.joint_names.size());
    r.plan = readPlan(root, J);
    if (root.nameExists("tree")) r.tree = readTree(root, "tree", J);
    if (root.nameExists("closest")) r.closest = readTree(root, "closest", J);
    r.progress = readProgress(root);
    return r;
  } catch (const InputError&) {
    throw;
  } catch (const h5::ReadError& e) {
    readFailure(path, std::string("malformed result file: ") + e.what());
  } catch (const H5::Exception& e) {
    readFailure(path, "cannot read result file: " + e.getFuncName() + ": " + e.getDetailMsg());
  }
}

}  // namespace dcgplan
