#pragma once
// Independent re-check of a planned trajectory (the checks are listed in docs/result-format.md, "dcgplan verify").
//
// Uses only what the result file stores about the problem (/world, /modes) and the trajectory
// itself (/trajectory): kinematic models are rebuilt from the stored URDF text, the collision
// bodies from the stored world with the geometry module's convex shapes and signed distances. No
// planner code and none of the planner's bookkeeping (tree, plan, statistics) decides anything.
//
//   const ResultFile file = readResultFile("out.h5");
//   const verify::Report report = verify::verifyResult(file);
//   std::cout << verify::formatReport(report);
//   return report.ok() ? 0 : 1;
//
// Checked at every sample k (see docs/result-format.md, "dcgplan verify"):
// - time strictly increasing; the first sample is the scenario start (q, object pose, support);
// - joint positions, velocities and accelerations (u, and (qd[k]-qd[k-1])/dt) within the limits;
// - joint torques M(q) u + h(q, q̇) within the effort limits, for robots whose URDF has inertials
//   (the held cube's mass on the holder's tool);
// - continuity: |q[k]-q[k-1]-dt (qd[k-1]+qd[k])/2| small, the same for the cube's position with
//   its linear velocity and its orientation with its angular velocity (no teleporting; at the step
//   from a grasp to a placement the cube may settle onto the surface within 0.5 mm / 0.5 deg);
// - mode indices valid; a mode change follows an edge of /modes/adjacency;
// - signed distance >= -1 mm between all non-excluded body pairs (surfaces as 0.02 m slabs);
// - placement mode: the cube rests on its face (height, tilt), centre inside the extent, moves
//   with the surface, no spin;
// - grasp mode: the tool-cube relative pose is constant over each contiguous grasp segment; the
//   tool frame is at the cube (inside it) and the palm approaches the mode's face;
// - the final sample: the cube in the goal box, resting on the goal support (any surface if "").

#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/verify/torques.hpp"

namespace dcgplan::verify {

enum class ViolationKind : std::uint8_t {
  kStructure,     // the file's parts do not fit together (names, sizes, unknown links)
  kNoTrajectory,  // nothing to verify (e.g. a run that found no solution)
  kTime,          // t not finite or not strictly increasing
  kStartState,    // first sample differs from the scenario start
  kPositionLimit,
  kVelocityLimit,
  kAccelerationLimit,         // u
  kAccelerationFromVelocity,  // (qd[k] - qd[k-1]) / dt
  kTorqueLimit,               // |τ| = |M(q) u + h(q, q̇)| above the effort limit (robots with inertials)
  kJointContinuity,           // q inconsistent with qd
  kObjectContinuity,          // the cube's pose inconsistent with its twist (teleport)
  kQuaternion,                // object orientation not a unit quaternion (or not finite)
  kMode,                      // mode index out of range, or a change that is not an edge of the graph
  kCollision,                 // penetration beyond the tolerance
  kPlacementHeight,
  kPlacementTilt,
  kPlacementExtent,
  kPlacementVelocity,
  kPlacementSpin,
  kGraspDrift,     // tool-cube relative pose changed within a grasp segment
  kGraspGeometry,  // tool frame not at the cube, or the palm not at the mode's face
  kGoal,
};
inline constexpr int kNumViolationKinds = static_cast<int>(ViolationKind::kGoal) + 1;

// Stable identifier, e.g. "velocity_limit", "collision".
const char* kindName(ViolationKind kind);

// A run of consecutive samples with the same kind of violation on the same subject (a joint, a
// body pair, the cube...), described at its worst sample.
struct Violation {
  ViolationKind kind = ViolationKind::kStructure;
  std::string subject;     // e.g. "A/joint_4", "A/link_5 | lower_wall", "cube"
  long first_sample = -1;  // -1: not tied to a sample
  long last_sample = -1;
  double t_first = 0.0, t_last = 0.0;
  std::size_t samples = 0;  // violating samples in the run
  double worst_t = 0.0;
  double worst_excess = 0.0;  // by how much the tolerance is exceeded at the worst sample
  std::string message;        // at the worst sample, e.g. "A/joint_4 velocity 1.41 rad/s exceeds limit 1.31 by 0.10"
};

struct Options {
  double limit_relative_tolerance = 1e-6;  // limits x with |v| <= x + tol * max(|x|, 1)
  double penetration_tolerance = 1e-3;     // signed distance >= -this
  double touching_tolerance = 1e-3;        // pairs with distance <= this at the start are excluded
  double placement_height_tolerance = 5e-4;
  double placement_tilt_tolerance = 0.5 * 3.14159265358979323846 / 180.0;
  double placement_extent_tolerance = 1e-9;
  double placement_velocity_tolerance = 1e-3;  // m/s
  double placement_spin_tolerance = 1e-3;      // rad/s
  double grasp_position_tolerance = 5e-4;
  double grasp_angle_tolerance = 0.5 * 3.14159265358979323846 / 180.0;
  double grasp_reach_margin = 2e-3;                                         // tool origin within the cube grown by this
  double grasp_alignment_tolerance = 2.0 * 3.14159265358979323846 / 180.0;  // palm axis vs face normal
  double joint_continuity_tolerance = 1e-5;                                 // rad (or m) per step
  double object_position_continuity_tolerance = 1e-4;                       // m per step
  double object_angle_continuity_tolerance = 1e-3;                          // rad per step
  // At the step where a grasp ends in a placement the cube may settle onto the surface by this
  // much (the planner puts it exactly at rest; the checks allow 0.5 mm / 0.5 deg from resting).
  double release_settle_position_tolerance = 5e-4;
  double release_settle_angle_tolerance = 0.5 * 3.14159265358979323846 / 180.0;
  double start_position_tolerance = 1e-6;  // joint values (rad) and object position (m)
  double start_angle_tolerance = 1e-5;     // object orientation (rad)
  double quaternion_norm_tolerance = 1e-6;
  double clearance_margin = 5e-3;        // pairs closer than this (bounds) are measured for statistics
  std::size_t max_runs_per_kind = 1000;  // violation runs stored per kind (all are counted)
  // The torque_limit check (robots with inertials). The planner's check of its own plans turns it
  // off when the run has no torque limits (--no-torque-limits); `dcgplan verify` always checks.
  bool check_torques = true;
};

struct ExcludedPair {
  std::string a, b;
  std::string reason;  // "rigid", "adjacent", "touching at start"
};

struct Report {
  std::size_t samples = 0;
  std::size_t joints = 0;
  std::size_t bodies = 0;
  std::size_t checked_pairs = 0;             // pairs checked at every sample (before mode exclusions)
  std::size_t distance_evaluations = 0;      // narrow-phase shape pairs (CollisionScene::lastNarrowPhaseCount)
  std::vector<ExcludedPair> excluded_pairs;  // static exclusions (not mode-dependent)
  double min_distance = 1e300;               // smallest signed distance measured (pairs near each other)
  std::string min_distance_pair;
  double min_distance_t = 0.0;
  std::vector<Violation> violations;  // runs, grouped by kind (kind order), in time order
  // The largest joint torques per robot (the torque_limit check; not computed for a robot
  // without inertials, which the report says; empty when Options::check_torques is off).
  std::vector<RobotTorques> torques;
  std::size_t counts[kNumViolationKinds] = {};  // violating samples per kind (all of them)
  double seconds = 0.0;                         // time spent checking

  std::size_t totalViolations() const;
  bool ok() const { return totalViolations() == 0; }
  std::size_t count(ViolationKind kind) const { return counts[static_cast<int>(kind)]; }
};

// Checks the stored trajectory against the stored world. Throws InputError when the stored
// robot descriptions cannot be rebuilt (malformed URDF text, a collision mesh that is missing).
Report verifyResult(const ResultFile& file, const Options& options = {});

// The earliest violation of a report (one not tied to a sample when there is no other; nullptr
// when it has none): what a check that needs one finding reports.
const Violation* firstViolation(const Report& report);

// Human-readable report: a summary line, then per kind the first `max_per_kind` runs and a count
// of the rest.
std::string formatReport(const Report& report, std::size_t max_per_kind = 5);
// The verdict in one line: "OK: no violations", or "FAILED: N violating samples (kinds)".
std::string verdictLine(const Report& report);

}  // namespace dcgplan::verify
