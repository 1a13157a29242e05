#include <algorithm>
#include <cstdarg>
#include <cstdio>
#include <sstream>

#include "dcgplan/crosscheck/crosscheck.hpp"
#include "text.hpp"

namespace dcgplan::crosscheck {

std::string formatText(const char* pattern, ...) {
  va_list args;
  va_start(args, pattern);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, pattern, args);
  va_end(args);
  std::string text(n > 0 ? static_cast<std::size_t>(n) : 0, '\0');
  if (n > 0) std::vsnprintf(text.data(), text.size() + 1, pattern, again);
  va_end(again);
  return text;
}

const char* kindName(ViolationKind kind) {
  switch (kind) {
    case ViolationKind::kStructure: return "structure";
    case ViolationKind::kNoTrajectory: return "no_trajectory";
    case ViolationKind::kTime: return "time";
    case ViolationKind::kStartState: return "start_state";
    case ViolationKind::kPositionLimit: return "position_limit";
    case ViolationKind::kVelocityLimit: return "velocity_limit";
    case ViolationKind::kAccelerationLimit: return "acceleration_limit";
    case ViolationKind::kAccelerationFromVelocity: return "acceleration_from_velocity";
    case ViolationKind::kTorqueLimit: return "torque_limit";
    case ViolationKind::kJointContinuity: return "joint_continuity";
    case ViolationKind::kObjectContinuity: return "object_continuity";
    case ViolationKind::kQuaternion: return "quaternion";
    case ViolationKind::kMode: return "mode";
    case ViolationKind::kCollision: return "collision";
    case ViolationKind::kPlacementHeight: return "placement_height";
    case ViolationKind::kPlacementTilt: return "placement_tilt";
    case ViolationKind::kPlacementExtent: return "placement_extent";
    case ViolationKind::kPlacementVelocity: return "placement_velocity";
    case ViolationKind::kPlacementSpin: return "placement_spin";
    case ViolationKind::kGraspDrift: return "grasp_drift";
    case ViolationKind::kGraspGeometry: return "grasp_geometry";
    case ViolationKind::kGoal: return "goal";
  }
  return "?";
}

std::size_t Report::totalViolations() const {
  std::size_t n = 0;
  for (std::size_t c : counts) n += c;
  return n;
}

const Violation* firstViolation(const Report& report) {
  const Violation* first = nullptr;
  for (const Violation& v : report.violations) {
    if (first == nullptr)
      first = &v;
    else if (v.first_sample >= 0 && (first->first_sample < 0 || v.first_sample < first->first_sample))
      first = &v;
  }
  return first;
}

std::string formatReport(const Report& report, std::size_t max_per_kind) {
  std::ostringstream out;
  out << formatText(
      "checked %zu samples, %zu joints, %zu bodies, %zu body pairs (%zu FCL distance queries) in %.3f s\n",
      report.samples, report.joints, report.bodies, report.checked_pairs, report.distance_evaluations, report.seconds);
  if (report.min_distance < 1e299) {
    out << formatText("closest approach: %.1f mm (%s at t=%.3f s)", report.min_distance * 1e3,
                      report.min_distance_pair.c_str(), report.min_distance_t);
    if (!std::isnan(report.min_distance_mesh))
      out << formatText("; %.1f mm between the meshes themselves", report.min_distance_mesh * 1e3);
    out << "\n";
  }
  for (const RobotTorques& robot : report.torques) {
    if (!robot.computed) {
      out << formatText("torques of %s: not checked, %s\n", robot.robot.c_str(), robot.reason.c_str());
      continue;
    }
    const auto peak =
        std::max_element(robot.joints.begin(), robot.joints.end(),
                         [](const JointTorquePeak& a, const JointTorquePeak& b) { return a.ratio < b.ratio; });
    if (peak != robot.joints.end())
      out << formatText("largest torque of %s: %.2f of its limit (%s, %.1f of %.1f N m at t=%.3f s)\n",
                        robot.robot.c_str(), peak->ratio, peak->joint.c_str(), peak->torque, peak->limit, peak->t);
  }
  if (report.ok()) {
    out << "OK: no violations\n";
    return out.str();
  }
  out << formatText("FAILED: %zu violations\n", report.totalViolations());
  for (int k = 0; k < kNumViolationKinds; ++k) {
    if (report.counts[k] == 0) continue;
    std::size_t runs = 0, shown = 0;
    std::ostringstream lines;
    for (const Violation& v : report.violations) {
      if (static_cast<int>(v.kind) != k) continue;
      ++runs;
      if (shown == max_per_kind) continue;
      ++shown;
      if (v.first_sample < 0)
        lines << "  " << v.message << "\n";
      else if (v.samples <= 1)
        lines << formatText("  t=%.3f s: ", v.t_first) << v.message << "\n";
      else
        lines << formatText("  t=%.3f-%.3f s (%zu samples), worst at t=%.3f s: ", v.t_first, v.t_last, v.samples,
                            v.worst_t)
              << v.message << "\n";
    }
    out << formatText("%s: %zu violating samples in %zu runs", kindName(static_cast<ViolationKind>(k)),
                      report.counts[k], runs);
    if (runs > shown) out << formatText(" (first %zu shown)", shown);
    out << "\n" << lines.str();
  }
  return out.str();
}

}  // namespace dcgplan::crosscheck
