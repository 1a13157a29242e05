#pragma once
// The immutable, fully resolved and checked description of a planning problem, as read from a
// scenario file (see docs/scenario-format.md and schemas/scenario.schema.json). Every default is
// filled in, every path is absolute and every robot's kinematic model is loaded.

#include <Eigen/Core>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/kinematics/dynamics.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan {

// A gripper whose fingers move on joints of their own (robots[i].gripper): they open for the
// approach and close on the object in a grasp, as joints of the controllers' QP.
struct GripperSpec {
  std::vector<std::string> joints;  // independent finger joints; their mimics follow them
  std::vector<int> coordinates;     // their entries in the robot's configuration (start, limits)
  Eigen::VectorXd open;             // one value per finger joint
  // Where the fingers are sent to close; they stop where they touch the object. Nothing:
  // "contact", towards the limit farther from `open` (fingers that close until they touch).
  std::optional<Eigen::VectorXd> closed;
};

struct RobotSpec {
  std::string name;
  std::filesystem::path urdf_path;  // absolute
  std::string urdf_text;            // the URDF exactly as read
  Pose base_pose = Pose::Identity();
  std::string tool_link;
  std::shared_ptr<const kinematics::KinematicModel> model;  // locked joints already applied
  Eigen::VectorXd start;                                    // one value per actuated joint (model->nq())
  std::map<std::string, double, std::less<>> locked_joints;
  std::optional<GripperSpec> gripper;  // moving fingers; without it any fingers are rigid (locked)
  // Limits per actuated joint as the planner uses them.
  Eigen::VectorXd position_lower, position_upper, velocity_limit, acceleration_limit;
  // Joint torque (force) limits: the URDF's effort, or limits.effort; +inf where neither gives one.
  Eigen::VectorXd effort_limit;
};

struct ObjectSpec {
  std::string name = "cube";
  std::string pointer = "/object";  // where it is in the file: /object, or /objects/K
  Eigen::Vector3d size = Eigen::Vector3d::Constant(0.06);
  Pose start_pose = Pose::Identity();
  std::string start_support;
  double mass = 0.2;      // kg, uniform: a load on the holder's torques, a body in simulate
  double friction = 0.5;  // Coulomb coefficient against every surface (simulate)

  // Inertia about the centre of mass, in the object's frame (a uniform box).
  Eigen::Matrix3d inertia() const { return kinematics::boxInertia(mass, size); }

  // How far inside a surface's edges a placement needs the cube's centre: half its longest edge
  // (the planner's placements, the goal targets and the goal region's check all use this).
  double placementRoom() const { return size.maxCoeff() / 2.0; }
};

struct SurfaceSpec {
  static constexpr double kSlabThickness = 0.02;  // collision slab under the top face
  std::string name;
  Pose pose = Pose::Identity();  // centre of the top face; z axis = normal
  Eigen::Vector2d extent = Eigen::Vector2d::Zero();
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();

  // Whether a point's projection onto the surface lies at least `margin` inside its edges.
  bool isOver(const Eigen::Vector3d& point, double margin = 0.0) const {
    const Eigen::Vector3d local = pose.inverse() * point;
    return std::abs(local.x()) <= extent.x() / 2 - margin && std::abs(local.y()) <= extent.y() / 2 - margin;
  }
  double heightAbove(const Eigen::Vector3d& point) const { return (pose.inverse() * point).z(); }
};

struct ObstacleSpec {
  enum class Shape { kBox, kMesh };
  std::string name;
  Shape shape = Shape::kBox;
  Pose pose = Pose::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box
  std::filesystem::path mesh_path;                 // mesh, absolute
  Eigen::Vector3d mesh_scale = Eigen::Vector3d::Ones();
};

// The object's faces by their outward normal in its frame: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z
// (the numbering BoxShape and the mode graph use). The name of a face, and back (nothing for
// another word).
std::string_view objectFaceName(int face);
std::optional<int> objectFaceNamed(std::string_view name);

struct GoalSpec {
  std::string pointer = "/goal";  // where it is in the file: /goal, or /objects/K/goal
  Eigen::Vector3d position_min = Eigen::Vector3d::Zero();
  Eigen::Vector3d position_max = Eigen::Vector3d::Zero();
  std::string support;  // empty: any surface
  int up_face = -1;     // the object's face that points up at the end (objectFaceName), -1: any
  // rad: the object's yaw at the end (yawOn) lies in [lo, hi], modulo a full turn; none: any.
  std::optional<Eigen::Vector2d> yaw_range;

  // The yaw of an object about the normal of the surface it rests on, relative to that surface's
  // x axis: the angle of the object's x axis projected onto the surface (its y axis when x is the
  // axis nearest the normal, i.e. when +x or -x points up).
  static double yawOn(const Eigen::Matrix3d& object_rotation, const Eigen::Matrix3d& surface_rotation);
  // Whether a yaw lies in yaw_range shrunk by `inset` at both ends (at most a quarter of its
  // width); true without a range.
  bool yawAllowed(double yaw, double inset = 0.0) const;
  // Whether an object resting on `face` (the face down, BoxShape's numbering) has the goal's face up.
  bool restsWithUpFace(int resting_face) const { return up_face < 0 || (up_face ^ 1) == resting_face; }
};

// How the search picks the node to expand.
enum class NodeSelection {
  kUniform,   // every node equally likely (the paper's choice)
  kInformed,  // weight exp(-c) / (1 + expansions), c = mode switches still needed, the cube's
              // distance to the goal and the node's time (see docs/planner.md)
};
// How a random controller's target configuration is chosen.
enum class TargetSampling {
  kUniform,   // uniform within the joint limits (the paper's choice)
  kInformed,  // mostly task-space targets solved by IK: the held cube above the goal or between
              // the robots, a free gripper near (or ahead of) a resting cube; uniform otherwise
};
// Either choice as "uniform" or "informed", and back (nothing for another name).
template <class Choice>
const char* strategyName(Choice choice) {
  return choice == Choice::kUniform ? "uniform" : "informed";
}
template <class Choice>
std::optional<Choice> strategyNamed(std::string_view name) {
  if (name == "uniform") return Choice::kUniform;
  if (name == "informed") return Choice::kInformed;
  return std::nullopt;
}

// The parts of the informed targets (docs/planner.md); a part switched off leaves its share of
// the draws to the fallback, a random subset of the robots moving to uniform joint values.
struct InformedTargets {
  bool goal = true;      // the held cube just above the goal region, a free face down
  bool handover = true;  // hand-over poses between the robots' reaches, or relay placements
  bool grasp = true;     // a free gripper above the resting cube (ahead of it on a moving surface)
  bool operator==(const InformedTargets&) const = default;
};
// The names of the parts on, in the order goal, handover, grasp; and back (nothing for another
// name or a part named twice).
std::vector<std::string> informedTargetsParts(const InformedTargets& parts);
std::optional<InformedTargets> informedTargetsFromParts(const std::vector<std::string>& names);
// The same as one word: the names comma-separated, or "none" when all are off.
std::string informedTargetsName(const InformedTargets& parts);
std::optional<InformedTargets> informedTargetsNamed(std::string_view list);

// A set of the planner's choices: ours, every choice as the paper makes it (docs/planner.md,
// "The paper's method"), or that with every departure that has a switch turned off as well (the
// fail-fast rules, the barriers left out for pairs the joint limits keep apart). Keys given next
// to a preset override it.
enum class PlannerPreset { kDefault, kPaper, kPaperStrict };

// The search's choices common to every run: the scenario's `planner:` keys, with a run's choices
// applied over them (run::applyChoices), and planning::PlannerOptions::search.
struct PlannerParameters {
  double time_limit = 60.0;  // s of wall time
  unsigned long long seed = 1;
  PlannerPreset preset = PlannerPreset::kDefault;
  NodeSelection selection = NodeSelection::kInformed;  // the scenario key `strategy`
  TargetSampling targets = TargetSampling::kInformed;  // random controllers' targets
  InformedTargets informed_targets;                    // with informed targets: which parts (the others fall back)
  // The paper's loop simulates the transitions at every expansion of a node; they are
  // deterministic, so dcgplan simulates them at the first one. With this set the later expansions
  // add the same new nodes again (from the first one's results, without simulating): the tree
  // the paper's loop grows, at no extra simulation.
  bool repeat_transitions = false;
  double min_random_duration = 0.1;  // s: shorter random motions add no node (the paper: 0)
  // Shorten the plans found by dropping a block of their controllers and simulating the rest
  // from where the block began (docs/planner.md): each new best plan during an optimisation
  // window, else the first plan until no shortcut helps.
  bool shortcut = true;
  // Branch and bound once a plan is found: a node whose time is no earlier than the best plan's is
  // never expanded again (everything below it ends later; the nodes in the goal are such nodes).
  bool prune = true;
  // m: the planner's goal test wants the cube's centre this far inside the goal region (x and y
  // shrunk by it, at most by a quarter of the region's size), so that a plan still ends in the
  // region when the world differs a little (docs/execution.md); verify checks the region.
  double goal_margin = 0.02;
};

enum class RandomMotion { kTimed, kPd };

struct ControllerParameters {
  double dt = 0.01;
  double horizon = 5.0;
  double collision_margin = 0.01;
  double gripper_object_margin = 0.001;
  double activation_distance = 0.1;
  double kp = 400.0;  // critically damped at 20 rad/s: a 10 ms step is a fifth of its time constant
  double kd = 40.0;
  double switch_position_tolerance = 0.001;
  double switch_angle_tolerance = 0.0087;
  double switch_velocity_tolerance = 0.001;
  double switch_angular_velocity_tolerance = 0.0087;
  // End a transition as soon as it is known to be useless: a grasp pose out of the robot's reach,
  // a placement needing a large tilt, a residual that stopped shrinking (docs/planner.md). Off:
  // such transitions run until they collide, stall or time out.
  bool fail_fast = true;
  // Keep every joint torque within its effort limit: τ = M(q) u + h(q, q̇) bounded in every
  // control step's QP (docs/dynamics.md). The loader turns it on by default when every robot's
  // URDF has inertials, and off otherwise; the paper preset turns it off.
  bool torque_limits = true;
  // The fraction of every effort limit the torque rows keep free: τ is bounded at the control
  // steps only, and between two steps (and under a feedback controller) it moves a little.
  double torque_margin = 0.02;
  // With fail_fast: a hand-over whose taker cannot reach the cube where the holder has it now
  // ends as unreachable, although the holder could bring it closer in the same QP.
  bool handover_reach_check = true;
  // Leave out of the barriers the pairs of one robot's links that its joint limits keep at least
  // collision_margin apart (geometry/kept_apart.hpp); the verifier still checks them.
  bool skip_kept_apart_pairs = true;
  // How the random controller moves to its target: tracking a straight line in joint space timed
  // at the velocity and acceleration bounds (kTimed), or pulled by a joint-space PD law (kPd).
  RandomMotion random_motion = RandomMotion::kTimed;
  // rad, with kPd: the PD error is clamped to this, so that it moves at about 1.25 rad/s (Kp/Kd
  // times it) rather than at the limits; 0: not clamped.
  double random_max_error = 0.25;
};

// Every controller parameter as a number under its scenario key (`controller:` in the file; the
// flags as 0 or 1, random_motion as 0 timed / 1 pd), so that a result file can record the
// parameters a plan was simulated with and an execution can rebuild its controllers.
std::vector<std::pair<std::string, double>> controllerParameterValues(const ControllerParameters& parameters);
// Sets the parameter of that key; false for a key that is not one.
bool setControllerParameter(ControllerParameters& parameters, std::string_view key, double value);

// Sets the choices of `preset` (the time limit, the seed and the controller's gains stay).
void applyPreset(PlannerPreset preset, PlannerParameters& planner, ControllerParameters& controller);
const char* presetName(PlannerPreset preset);  // "default" | "paper" | "paper-strict"
std::optional<PlannerPreset> presetNamed(std::string_view name);

// The default acceleration limit of every joint (URDF has none), rad/s^2.
inline constexpr double kDefaultAccelerationLimit = 8.0;

struct Scenario {
  std::string name;
  std::string description;
  std::filesystem::path file;                        // absolute path of the scenario file
  std::string display_name;                          // the file as it was named (in messages)
  std::string yaml_text;                             // the file exactly as read
  std::vector<std::filesystem::path> package_paths;  // absolute
  std::vector<RobotSpec> robots;
  ObjectSpec object;  // the object (the first of an objects: list)
  std::vector<SurfaceSpec> surfaces;
  std::vector<ObstacleSpec> obstacles;
  GoalSpec goal;  // the object's goal
  // The objects after the first of an objects: list, each with its goal. The planner plans one
  // object: System refuses a scenario with more (dcgplan validate and modes read them).
  struct FurtherObject {
    ObjectSpec object;
    GoalSpec goal;
  };
  std::vector<FurtherObject> further_objects;
  int numObjects() const { return 1 + static_cast<int>(further_objects.size()); }
  // This scenario with object `k` (0: the first) and its goal as its one object.
  Scenario withOnlyObject(int k) const;
  PlannerParameters planner;
  ControllerParameters controller;

  // Where each value starts in the file (JSON pointer, e.g. "/robots/0/start" -> line, column),
  // so that checks after loading can still say FILE:LINE:COLUMN.
  std::map<std::string, std::pair<int, int>> source_marks;

  const SurfaceSpec* findSurface(const std::string& surface_name) const;
  const RobotSpec* findRobot(const std::string& robot_name) const;
  // A diagnostic at the value of `pointer` (or the nearest enclosing one that has a mark), with
  // its dotted key (robots[0].start).
  Diagnostic diagnosticAt(const std::string& pointer, std::string message) const;
};

// Why the scenario's robots cannot have torque limits (a robot without inertials, a joint without
// an effort limit), or nullopt when they can.
std::optional<std::string> torqueLimitsUnavailable(const Scenario& scenario);

}  // namespace dcgplan
