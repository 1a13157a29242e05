#pragma once
// The content of a result file (docs/result-format.md) as plain data: what the
// planner fills in, what the writer stores and what the reader gives back to `info` and `verify`.
// Matrices are N x columns, one row per sample; poses are x y z qw qx qy qz.

#include <Eigen/Core>
#include <cstdint>
#include <limits>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dcgplan {

struct RobotWorldData {
  std::string name;
  Eigen::Matrix<double, 7, 1> base_pose = Eigen::Matrix<double, 7, 1>::Zero();  // of the URDF root
  std::string tool_link;
  std::vector<std::string> joint_names;  // actuated joints, root to tip
  Eigen::VectorXd position_lower, position_upper, velocity_limit, acceleration_limit;
  // Joint torque limits (attr effort_limit; +inf where none is known). Files from before it was
  // written read as all +inf; size 0 never.
  Eigen::VectorXd effort_limit;
  std::vector<std::string> locked_joints;
  Eigen::VectorXd locked_values;
  // Moving fingers (robots[i].gripper): the finger joints and their opening; empty without.
  std::vector<std::string> gripper_joints;
  Eigen::VectorXd gripper_open;
  std::string urdf_path;  // absolute, as resolved
  std::vector<std::string> package_paths;
  std::string urdf;       // the URDF text
  Eigen::VectorXd start;  // start configuration, one value per actuated joint (attr `start`)
};

struct SurfaceWorldData {
  std::string name;
  Eigen::Matrix<double, 7, 1> pose = Eigen::Matrix<double, 7, 1>::Zero();  // centre of the top face
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();
};

struct ObstacleWorldData {
  std::string name;
  std::string shape;  // "box" | "mesh"
  Eigen::Matrix<double, 7, 1> pose = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();        // box
  Eigen::MatrixXd vertices;                              // mesh: V x 3, scaled, in the obstacle frame
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, 3> faces;  // mesh: F x 3 vertex indices
};

struct WorldData {
  std::vector<RobotWorldData> robots;
  std::string object_name = "cube";
  Eigen::Vector3d object_size = Eigen::Vector3d::Zero();
  // Start state of the object (attrs start_pose, start_support of /world/object).
  Eigen::Matrix<double, 7, 1> object_start_pose = Eigen::Matrix<double, 7, 1>::Zero();
  std::string object_start_support;
  double object_mass = 0.2, object_friction = 0.5;  // attrs mass (kg), friction (Coulomb)
  Eigen::Vector3d goal_position_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d goal_position_max = Eigen::Vector3d::Zero();
  std::string goal_support;                       // "" for any surface
  std::string goal_up_face;                       // attr up_face: "+x" ... "-z", "" for any
  std::optional<Eigen::Vector2d> goal_yaw_range;  // attr yaw_range [lo, hi] rad, absent for any yaw
  std::vector<SurfaceWorldData> surfaces;
  std::vector<ObstacleWorldData> obstacles;
};

struct ModesData {
  std::vector<std::string> name;
  std::vector<std::string> support;  // a surface's name or the robot holding the cube
  std::vector<std::int32_t> face;    // 0..5: +x -x +y -y +z -z
  Eigen::Matrix<std::uint8_t, Eigen::Dynamic, Eigen::Dynamic> adjacency;
};

// Totals of a run (/result attributes) plus where the time went.
struct RunStatistics {
  std::string status = "failed";  // "solved" | "time_limit" | "interrupted" | "failed"
  double planning_time_s = 0.0;   // wall time until the first solution (or the end, if none)
  double execution_time_s = 0.0;  // duration of the planned trajectory (NaN when not solved)
  double first_solution_time_s = 0.0;
  double first_execution_time_s = std::numeric_limits<double>::quiet_NaN();  // of the first plan found
  std::int64_t iterations = 0;
  std::int64_t tree_nodes = 0;
  std::int64_t controllers_simulated = 0;
  std::int64_t control_steps = 0;
  std::int64_t qp_solves = 0;
  double qp_time_s = 0.0;
  std::int64_t distance_queries = 0;
  // Targets of random controllers drawn and, with uniform targets, refused because the
  // configuration violates its mode (a collision, the held cube below a surface).
  std::int64_t random_targets_sampled = 0;
  std::int64_t random_targets_rejected = 0;
  // Outcome of every simulated controller, counted by cause ("converged", "switched",
  // "collision", "infeasible_qp", "cube_lost", "limit", "stalled", "hopeless", "timeout").
  std::vector<std::string> outcome_names;
  std::vector<std::int64_t> outcome_counts;
  // The same per mode pair: row i counts the controllers simulated from mode
  // mode_pair_from[i] towards mode_pair_to[i] (equal for random controllers), one column per
  // entry of outcome_names. Only pairs that were tried have a row.
  std::vector<std::int32_t> mode_pair_from, mode_pair_to;
  Eigen::Matrix<std::int32_t, Eigen::Dynamic, Eigen::Dynamic> mode_pair_outcomes;
  std::vector<std::int64_t> mode_pair_steps;  // control steps simulated, per row (where the time went)
  // Why a run ended without a plan, in words (attr `diagnosis`, run::diagnoseNoPlan); "" when it
  // found one, and in older files.
  std::string diagnosis;
};

struct TrajectoryData {
  std::vector<std::string> joint_names;  // "robot/joint", robots in scenario order
  Eigen::VectorXd t;                     // N
  Eigen::MatrixXd q, qd, u;              // N x J
  Eigen::MatrixXd object_pose;           // N x 7
  Eigen::MatrixXd object_twist;          // N x 6: vx vy vz wx wy wz (world, at the centre)
  std::vector<std::int32_t> mode;        // N, index into ModesData
  std::size_t size() const { return static_cast<std::size_t>(t.size()); }
  // Every per-sample array sized for `samples` samples of `joints` joints (the cube's twist zero,
  // every mode 0; the other values are left for the caller to fill).
  void resize(Eigen::Index samples, Eigen::Index joints) {
    t.resize(samples);
    q.resize(samples, joints);
    qd.resize(samples, joints);
    u.resize(samples, joints);
    object_pose.resize(samples, 7);
    object_twist.setZero(samples, 6);
    mode.assign(static_cast<std::size_t>(samples), 0);
  }
};

struct PlanData {                 // one row per controller on the solution path
  std::vector<std::string> kind;  // "random" | "transition"
  std::vector<std::int32_t> from_mode, to_mode;
  Eigen::VectorXd t_start, t_end;
  Eigen::MatrixXd target_q;  // K x J, NaN for transitions
  // s: where a controller was stopped wherever the motion was (a random motion cut short by a
  // shortcut), 0 where it ran until it ended by itself. Older files lack it (empty).
  Eigen::VectorXd duration;
  // The controller parameters the plan was simulated with, under their scenario keys (attributes
  // of /plan/controller; empty in older files): with /plan they rebuild the controllers.
  std::vector<std::pair<std::string, double>> controller;
};

struct TreeData {
  std::vector<std::int64_t> parent;  // -1 for the root
  std::vector<std::int32_t> mode;
  Eigen::VectorXd t;
  Eigen::MatrixXd q;            // Nn x J
  Eigen::MatrixXd object_pose;  // Nn x 7
  // /closest only: the switches still needed plus 2/m x the cube's distance to the goal centre.
  Eigen::VectorXd cost_to_go;
};

struct ProgressData {
  std::vector<double> t_wall;
  std::vector<std::int64_t> tree_nodes;
  std::vector<double> best_execution_time;  // NaN until a solution exists
};

// A trial of `dcgplan execute` (attributes execution_* of /result): which plan it executed in
// which mode, the differences drawn, and how it ended.
struct ExecutionData {
  std::string plan_file;  // the result file whose plan was executed
  std::string mode;       // "closed-loop" | "open-loop"
  bool replan = false;
  std::int32_t trial = 0;
  std::uint64_t seed = 0;  // of the execution (each trial draws from its own stream of it)
  std::string outcome;     // "succeeded" or the cause of the failure ("hopeless", "missed_grasp", ...)
  std::string detail;      // what went wrong, in words ("" on success)
  std::int32_t replans = 0;
  double replanning_time_s = 0.0;
  std::string perturbation;                               // the sizes, "cube_position=0.02 cube_yaw=0.17" or "none"
  Eigen::Vector2d cube_offset = Eigen::Vector2d::Zero();  // drawn: m in the support's x, y
  double cube_yaw = 0.0;                                  // drawn: rad about the support's normal
  double belt_factor = 1.0;                               // drawn: moving surfaces' speed factor
  Eigen::VectorXd start_offset;                           // drawn: rad per joint
  std::int32_t redraws = 0;                               // draws refused (invalid start state)
};

struct RunInfo {
  std::string dcgplan_version;
  std::string dcgplan_commit;  // `git describe` of the build ("" in older files)
  std::string preset;          // the planner preset the run used: default, paper, paper-strict ("" in older files)
  // Every planner and controller setting that differs from the preset's, as `key=value` words
  // separated by spaces (e.g. "optimize=30 fail_fast=0"); "" when none does.
  std::string settings;
  std::string scenario_name;
  std::uint64_t seed = 0;
  std::int32_t threads = 1;
  std::string planner = "dcg";  // the --planner that wrote the file
  std::string command_line;
  std::string scenario_file;  // absolute path of the scenario file as read ("" in older files)
  std::string created_utc;    // ISO 8601, e.g. 2026-12-12T20:15:00Z
};

struct ResultFile {
  RunInfo info;
  std::string scenario_yaml;  // the scenario exactly as read
  WorldData world;
  ModesData modes;
  RunStatistics result;
  TrajectoryData trajectory;
  PlanData plan;
  std::optional<TreeData> tree;  // --save-tree
  // A run without a plan: the tree's nodes nearest the goal (at most 10), nearest first.
  std::optional<TreeData> closest;
  ProgressData progress;
  std::optional<ExecutionData> execution;  // a trial of dcgplan execute
};

}  // namespace dcgplan
