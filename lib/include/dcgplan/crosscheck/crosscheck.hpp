#pragma once
// A second, independent verifier of a result file (`dcgplan verify --independent`; the checks and
// what it shares with the planner are in docs/result-format.md, "dcgplan verify --independent").
//
// It makes the same checks as verify::verifyResult with none of the planner's code: forward
// kinematics and joint torques are KDL's (the tree kdl_parser makes of the stored URDF text),
// distances are FCL's (URDF primitives as FCL primitives, meshes as convex hulls computed here
// from the mesh files read with assimp), the pairs it checks follow its own reading of the URDF's
// tree, and the modes, contacts and the goal are read from the file's raw fields. The only code it
// has in common with the planner is the result file's reader, which fills the ResultFile it checks.
//
//   const ResultFile file = readResultFile("out.h5");
//   const crosscheck::Report report = crosscheck::crosscheckResult(file);
//   std::cout << crosscheck::formatReport(report);
//   return report.ok() ? 0 : 1;

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"

namespace dcgplan::crosscheck {

// The checks, with the names `dcgplan verify` uses for them (kindName).
enum class ViolationKind : std::uint8_t {
  kStructure,     // the file's parts do not fit together
  kNoTrajectory,  // nothing to check
  kTime,          // t not finite or not strictly increasing
  kStartState,    // the first sample is not the scenario's start
  kPositionLimit,
  kVelocityLimit,
  kAccelerationLimit,         // u
  kAccelerationFromVelocity,  // (qd[k] - qd[k-1]) / dt
  kTorqueLimit,               // KDL's inverse dynamics above the effort limit
  kJointContinuity,           // q does not follow from qd
  kObjectContinuity,          // the cube's pose does not follow from its twist (a teleport)
  kQuaternion,                // the cube's orientation is not a unit quaternion
  kMode,                      // a mode index out of range, or a change that is not an edge
  kCollision,                 // penetration beyond the tolerance
  kPlacementHeight,
  kPlacementTilt,
  kPlacementExtent,
  kPlacementVelocity,
  kPlacementSpin,
  kGraspDrift,     // the cube moved relative to the tool during a grasp
  kGraspGeometry,  // the tool is not at the cube, or the palm not at the mode's face
  kGoal,
};
inline constexpr int kNumViolationKinds = static_cast<int>(ViolationKind::kGoal) + 1;

// "collision", "object_continuity", ... (the names of verify::kindName).
const char* kindName(ViolationKind kind);

// The tolerances of the checks: the values of verify::Options, defined here again.
struct Tolerances {
  static constexpr double kDegree = 3.14159265358979323846 / 180.0;
  double limit_relative = 1e-6;  // |v| <= limit + this * max(|limit|, 1)
  double penetration = 1e-3;     // signed distance >= -this
  double touching = 1e-3;        // pairs within +-this at the start are never checked
  double placement_height = 5e-4;
  double placement_tilt = 0.5 * kDegree;
  double placement_extent = 1e-9;
  double placement_velocity = 1e-3;  // m/s
  double placement_spin = 1e-3;      // rad/s
  double grasp_position = 5e-4;
  double grasp_angle = 0.5 * kDegree;
  double grasp_reach_margin = 2e-3;          // the tool frame within the cube grown by this
  double grasp_alignment = 2.0 * kDegree;    // the palm's axis against the face's normal
  double joint_continuity = 1e-5;            // rad (or m) per step
  double object_position_continuity = 1e-4;  // m per step
  double object_angle_continuity = 1e-3;     // rad per step
  double release_settle_position = 5e-4;     // the step from a grasp to a placement
  double release_settle_angle = 0.5 * kDegree;
  double start_position = 1e-6;  // joint values, the cube's position
  double start_angle = 1e-5;     // the cube's orientation
  double quaternion_norm = 1e-6;
  double clearance_margin = 5e-3;  // pairs nearer than this count for the closest approach
};

struct Options {
  Tolerances tolerances;
  bool check_torques = true;             // off for a run without torque limits (no promise made)
  std::size_t max_runs_per_kind = 1000;  // violation runs kept per kind (all are counted)
};

// Consecutive samples with the same violation of the same subject, told at the worst of them.
struct Violation {
  ViolationKind kind = ViolationKind::kStructure;
  std::string subject;     // "A/joint_4", "A/link_5 | obstacle/lower_wall", "object position", ...
  long first_sample = -1;  // -1: not tied to a sample
  long last_sample = -1;
  double t_first = 0.0, t_last = 0.0;
  std::size_t samples = 0;
  double worst_t = 0.0;
  double worst_excess = 0.0;  // beyond the tolerance, at the worst sample
  std::string message;        // at the worst sample
};

struct ExcludedPair {
  std::string a, b;    // body names, a before b in body order
  std::string reason;  // "rigid", "adjacent", "touching at start"
};

struct JointTorquePeak {
  std::string joint;  // "robot/joint"
  double limit = 0.0;
  double torque = 0.0;  // the torque of the largest |torque| / limit
  double ratio = 0.0;
  double t = 0.0;
};

struct RobotTorques {
  std::string robot;
  bool computed = false;  // false: the URDF lacks inertials (`reason`)
  std::string reason;
  std::vector<JointTorquePeak> joints;
};

struct Report {
  std::size_t samples = 0;
  std::size_t joints = 0;
  std::size_t bodies = 0;
  std::size_t checked_pairs = 0;         // pairs checked at every sample (before the mode's exclusions)
  std::size_t distance_evaluations = 0;  // FCL distance queries (shape pairs whose boxes were near)
  std::vector<ExcludedPair> excluded_pairs;
  // The smallest signed distance of a checked pair nearer than the clearance margin, with the
  // convex hulls of meshes, and its pair ("a | b") and time; 1e300 when no pair came that near.
  double min_distance = 1e300;
  std::string min_distance_pair;
  double min_distance_t = 0.0;
  // The same pair at the same time with the meshes themselves (FCL's BVH of the triangles): never
  // less than min_distance (a hull holds its mesh). NaN when neither body of the pair is a mesh.
  double min_distance_mesh = std::numeric_limits<double>::quiet_NaN();
  std::vector<Violation> violations;            // grouped by kind (in kind order), in time order
  std::vector<RobotTorques> torques;            // empty when torques are not checked
  std::size_t counts[kNumViolationKinds] = {};  // violating samples per kind
  double seconds = 0.0;

  std::size_t totalViolations() const;
  bool ok() const { return totalViolations() == 0; }
  std::size_t count(ViolationKind kind) const { return counts[static_cast<int>(kind)]; }
};

// Checks the stored trajectory against the stored world. Throws InputError when a stored robot
// cannot be rebuilt: URDF text that does not parse, a collision mesh that is missing or unreadable.
Report crosscheckResult(const ResultFile& file, const Options& options = {});

// The earliest violation (a sample-less one only when there is no other); nullptr for none.
const Violation* firstViolation(const Report& report);

// The report as `dcgplan verify` prints its own: a summary, the closest approach, the torques,
// then per kind its first `max_per_kind` runs.
std::string formatReport(const Report& report, std::size_t max_per_kind = 5);

}  // namespace dcgplan::crosscheck
