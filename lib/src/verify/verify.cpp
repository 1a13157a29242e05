#include "dcgplan/verify/verify.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/io/world_layout.hpp"

#include <fmt/core.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <utility>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/distance.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/geometry/scene.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/geometry/world.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/model.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/scenario/scenario.hpp"
#include "stored_model.hpp"

namespace dcgplan::verify {

namespace {

constexpr double kRadToDeg = 180.0 / 3.14159265358979323846;

const char* faceLabel(const ObjectShape& object, int face) {
  return object.isFace(face) ? object.faceName(face).data() : "?";
}

double angleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

double rotationAngle(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle(); }

Eigen::Quaterniond expMap(const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle < 1e-300) return Eigen::Quaterniond::Identity();
  return Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle));
}

// ---------------------------------------------------------------------------------------------
// Violations, merged into runs of consecutive samples per (kind, subject).

class Recorder {
 public:
  Recorder(const Options& options, const Eigen::VectorXd& t) : options_(options), t_(t) {}

  template <class MessageFn>
  void add(ViolationKind kind, const std::string& subject, long sample, double excess, MessageFn&& message) {
    const int k = static_cast<int>(kind);
    ++counts_[k];
    const double t = (sample >= 0 && sample < t_.size()) ? t_[sample] : 0.0;
    auto key = std::make_pair(k, subject);
    auto it = open_.find(key);
    if (it != open_.end()) {
      Violation& v = runs_[k][it->second];
      if (sample >= 0 && (v.last_sample == sample || v.last_sample + 1 == sample)) {
        if (v.last_sample != sample) ++v.samples;
        v.last_sample = sample;
        v.t_last = t;
        if (excess > v.worst_excess) {
          v.worst_excess = excess;
          v.worst_t = t;
          v.message = message();
        }
        return;
      }
    }
    if (runs_[k].size() >= options_.max_runs_per_kind) return;
    Violation v;
    v.kind = kind;
    v.subject = subject;
    v.first_sample = v.last_sample = sample;
    v.t_first = v.t_last = v.worst_t = t;
    v.samples = sample >= 0 ? 1 : 0;
    v.worst_excess = excess;
    v.message = message();
    runs_[k].push_back(std::move(v));
    open_[key] = runs_[k].size() - 1;
  }

  void finish(Report& report) {
    for (int k = 0; k < kNumViolationKinds; ++k) {
      report.counts[k] = counts_[k];
      for (Violation& v : runs_[k]) report.violations.push_back(std::move(v));
    }
  }

 private:
  const Options& options_;
  const Eigen::VectorXd& t_;
  std::vector<Violation> runs_[kNumViolationKinds];
  std::size_t counts_[kNumViolationKinds] = {};
  std::map<std::pair<int, std::string>, std::size_t> open_;
};

// ---------------------------------------------------------------------------------------------
// Collision bodies built from the stored world, with the geometry module's scene: the same shapes
// and the same rule for the pairs that are never checked as the controllers' barriers.

struct RobotState {
  const RobotWorldData* world = nullptr;
  std::unique_ptr<kinematics::KinematicModel> model;
  std::unique_ptr<kinematics::KinematicData> data;
  Pose base = Pose::Identity();
  int offset = 0;  // first column in the trajectory
  int nq = 0;
  int tool_link = -1;
};

struct ModeInfo {
  bool valid = false;
  bool grasp = false;
  int surface = -1;
  int robot = -1;
  int face = 0;
  std::string name;
};

class Verifier {
 public:
  Verifier(const ResultFile& file, const Options& options)
      : file_(file), world_(file.world), object_(storedObjectShape(file.world)), tr_(file.trajectory), opt_(options),
        rec_(options, file.trajectory.t) {}

  Report run() {
    const auto start = std::chrono::steady_clock::now();
    report_.samples = tr_.size();
    report_.joints = tr_.joint_names.size();
    if (setup() && checkTrajectoryPresent()) {
      checkSamples();
      checkGoal();
    }
    rec_.finish(report_);
    report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return std::move(report_);
  }

 private:
  // --- setup ----------------------------------------------------------------------------------

  void structure(const std::string& subject, const std::string& message) {
    rec_.add(ViolationKind::kStructure, subject, -1, 1.0, [&] { return message; });
  }

  bool setup() {
    std::vector<std::string> joint_names;
    bool ok = setupRobots(joint_names);
    ok = checkTrajectoryShape(joint_names) && ok;
    ok = setupModes() && ok;
    if (world_.robots.size() > 31 || world_.surfaces.size() > 31) {
      structure("world", "more than 31 robots or surfaces are not supported by the verifier");
      ok = false;
    }
    return ok && buildBodies();
  }

  // The robots' models from their stored URDF; appends their joints' trajectory names.
  bool setupRobots(std::vector<std::string>& joint_names) {
    bool ok = true;
    int offset = 0;
    for (const RobotWorldData& rw : world_.robots) {
      RobotState r;
      r.world = &rw;
      r.model = std::make_unique<kinematics::KinematicModel>(verify::storedModel(rw));
      r.data = std::make_unique<kinematics::KinematicData>(*r.model);
      r.base = fromPoseVector(rw.base_pose);
      r.nq = r.model->nq();
      r.offset = offset;
      offset += r.nq;
      ok = checkRobot(r) && ok;
      for (const std::string& j : r.model->jointNames()) joint_names.push_back(rw.name + "/" + j);
      robots_.push_back(std::move(r));
    }
    return ok;
  }

  // The stored joints, limits and tool link against the model; sets the tool link.
  bool checkRobot(RobotState& r) {
    const RobotWorldData& rw = *r.world;
    bool ok = true;
    if (r.model->jointNames() != rw.joint_names) {
      structure(rw.name, "robot " + rw.name + ": the stored URDF's actuated joints differ from /world/robots/" +
                             rw.name + " joint_names");
      ok = false;
    }
    if (rw.position_lower.size() != r.nq || rw.position_upper.size() != r.nq || rw.velocity_limit.size() != r.nq ||
        rw.acceleration_limit.size() != r.nq || rw.effort_limit.size() != r.nq) {
      structure(rw.name, "robot " + rw.name + ": limits do not have one value per actuated joint");
      ok = false;
    }
    const std::optional<int> tool = r.model->findLink(rw.tool_link);
    if (!tool) {
      structure(rw.name, "robot " + rw.name + ": tool link '" + rw.tool_link + "' is not in its URDF");
      return false;
    }
    r.tool_link = *tool;
    return ok;
  }

  bool checkTrajectoryShape(const std::vector<std::string>& joint_names) {
    bool ok = true;
    if (tr_.joint_names != joint_names) {
      structure("trajectory",
                "/trajectory joint_names do not list the robots' actuated joints as robot/joint in order");
      ok = false;
    }
    const auto J = static_cast<Eigen::Index>(joint_names.size());
    const auto N = static_cast<Eigen::Index>(tr_.size());
    if (tr_.q.rows() != N || tr_.qd.rows() != N || tr_.u.rows() != N || tr_.object_pose.rows() != N ||
        tr_.object_twist.rows() != N || static_cast<Eigen::Index>(tr_.mode.size()) != N ||
        (N > 0 && (tr_.q.cols() != J || tr_.qd.cols() != J || tr_.u.cols() != J || tr_.object_pose.cols() != 7 ||
                   tr_.object_twist.cols() != 6))) {
      structure("trajectory", "/trajectory datasets differ in size");
      ok = false;
    }
    return ok;
  }

  // Each stored mode's support (a surface or a robot of the world) and face.
  bool setupModes() {
    const ModesData& m = file_.modes;
    for (std::size_t i = 0; i < m.name.size(); ++i) {
      ModeInfo info;
      info.name = m.name[i];
      info.face = i < m.face.size() ? m.face[i] : -1;
      const std::string support = i < m.support.size() ? m.support[i] : std::string();
      for (std::size_t s = 0; s < world_.surfaces.size(); ++s)
        if (world_.surfaces[s].name == support) info.surface = static_cast<int>(s);
      for (std::size_t r = 0; r < world_.robots.size(); ++r)
        if (world_.robots[r].name == support) info.robot = static_cast<int>(r);
      info.grasp = info.robot >= 0;
      info.valid = (info.surface >= 0) != (info.robot >= 0) && object_->isFace(info.face);
      if (!info.valid) {
        structure("modes", "mode " + std::to_string(i) + " (" + info.name + "): support '" + support +
                               "' is neither a surface nor a robot, or face out of range");
      }
      modes_.push_back(info);
    }
    if (static_cast<std::size_t>(m.adjacency.rows()) != m.name.size() ||
        static_cast<std::size_t>(m.adjacency.cols()) != m.name.size()) {
      structure("modes", "/modes/adjacency is not M x M");
      return false;
    }
    return true;
  }

  // The bodies as the controllers build them (geometry::buildWorld). An obstacle whose mesh has no
  // hull is reported and left out; a world that cannot be built at all fails the setup.
  bool buildBodies() {
    geometry::WorldLayout layout = storedWorldLayout(world_, [&](const ObstacleWorldData& o, const std::string& why) {
      structure(o.name, "obstacle " + o.name + ": " + why);
    });
    // The hands as the bodies rigid to their tool links: moving fingers stay checked against the
    // cube they hold (they may touch it, not reach into it).
    for (const RobotState& r : robots_) layout.robots.push_back({r.world->name, r.model.get(), r.tool_link, {}});
    try {
      geometry::MeshLoader loader;
      bodies_ = geometry::buildWorld(layout, loader);
    } catch (const std::invalid_argument& e) {
      structure("world", e.what());
      return false;
    }
    report_.bodies = bodies_.description->bodyCount();
    finger_reach_.assign(robots_.size(), std::nullopt);
    return true;
  }

  // Excludes the pairs touching at the start (the shared rule), then makes the scene that checks
  // every sample. Needs the first sample's poses (kinematics and object already read).
  void prepareCollisionScene() {
    bodies_.excludeTouchingAtStart([&](geometry::CollisionScene& start) { placeMovingBodies(start); },
                                   opt_.touching_tolerance);
    for (const geometry::BodyPair& pair : bodies_.description->acm().excludedPairs()) {
      const geometry::Exclusion reason = bodies_.description->acm().reason(pair.a, pair.b);
      const char* why = reason == geometry::Exclusion::kRigid      ? "rigid"
                        : reason == geometry::Exclusion::kAdjacent ? "adjacent"
                        : reason == geometry::Exclusion::kTouching ? "touching at start"
                                                                   : nullptr;
      if (why)
        report_.excluded_pairs.push_back(
            {bodies_.description->body(pair.a).name, bodies_.description->body(pair.b).name, why});
    }
    scene_.emplace(bodies_.description);
    bodies_.placeStaticBodies(*scene_);
    distances_.resize(scene_->maxPairs());
    report_.checked_pairs = scene_->maxPairs();
  }

  // Surfaces and obstacles: placed once per scene.
  // The poses at the current sample: robots (forward kinematics already computed), the object.
  void placeMovingBodies(geometry::CollisionScene& scene) const {
    for (std::size_t r = 0; r < robots_.size(); ++r)
      geometry::setRobotPoses(scene, bodies_.robots[r], *robots_[r].data);
    scene.setPose(bodies_.object, object_pose_);
  }

  bool checkTrajectoryPresent() {
    if (tr_.size() > 0) return true;
    rec_.add(ViolationKind::kNoTrajectory, "trajectory", -1, 1.0, [&] {
      return "the file holds no trajectory (status \"" + file_.result.status + "\"): nothing to verify";
    });
    return false;
  }

  // --- per sample -----------------------------------------------------------------------------

  double tol(double limit) const { return opt_.limit_relative_tolerance * std::max(std::abs(limit), 1.0); }

  void computeKinematics(long k) {
    for (RobotState& r : robots_)
      kinematics::forwardKinematics(*r.model, *r.data, tr_.q.row(k).segment(r.offset, r.nq).transpose(), r.base);
  }

  const ModeInfo* modeAt(long k) const {
    if (k < 0 || k >= static_cast<long>(tr_.size())) return nullptr;
    const std::int32_t m = at(tr_.mode, k);
    if (m < 0 || static_cast<std::size_t>(m) >= modes_.size() || !at(modes_, m).valid) return nullptr;
    return &at(modes_, m);
  }

  void readObject(long k) {
    const Eigen::Matrix<double, 7, 1> v = tr_.object_pose.row(k).transpose();
    Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!v.allFinite() || std::abs(norm - 1.0) > opt_.quaternion_norm_tolerance) {
      rec_.add(ViolationKind::kQuaternion, "object_pose", k, std::abs(norm - 1.0), [&] {
        return fmt::format("object_pose quaternion ({:.6g} {:.6g} {:.6g} {:.6g}) has norm {:.9g}, not 1", v[3], v[4],
                           v[5], v[6], norm);
      });
    }
    if (!(norm > 0.0) || !v.allFinite()) q = Eigen::Quaterniond::Identity();
    object_quat_prev_ = object_quat_;
    object_quat_ = q.normalized();
    object_pose_ = Pose::Identity();
    object_pose_.linear() = object_quat_.toRotationMatrix();
    object_pose_.translation() = v.head<3>().allFinite() ? Eigen::Vector3d(v.head<3>()) : Eigen::Vector3d::Zero();
  }

  void checkTime(long k) {
    const double t = tr_.t[k];
    if (!std::isfinite(t)) {
      rec_.add(ViolationKind::kTime, "t", k, 1.0, [&] { return fmt::format("t[{}] is not finite", k); });
    } else if (k > 0 && !(t > tr_.t[k - 1])) {
      rec_.add(ViolationKind::kTime, "t", k, tr_.t[k - 1] - t, [&] {
        return fmt::format("time not strictly increasing: t[{}] = {:.6f} s after t[{}] = {:.6f} s", k, t, k - 1,
                           tr_.t[k - 1]);
      });
    }
  }

  void checkJoints(long k) {
    const bool have_dt = k > 0 && tr_.t[k] > tr_.t[k - 1] && std::isfinite(tr_.t[k] - tr_.t[k - 1]);
    const double dt = have_dt ? tr_.t[k] - tr_.t[k - 1] : 0.0;
    for (const RobotState& r : robots_) {
      const RobotWorldData& w = *r.world;
      for (int j = 0; j < r.nq; ++j) {
        const Eigen::Index c = r.offset + j;
        const std::string& name = at(tr_.joint_names, c);
        const double q = tr_.q(k, c), qd = tr_.qd(k, c), u = tr_.u(k, c);
        const double lo = w.position_lower[j], hi = w.position_upper[j];
        if (!(q >= lo - tol(lo)) || !(q <= hi + tol(hi))) {
          const double by = std::isfinite(q) ? std::max(lo - q, q - hi) : INFINITY;
          rec_.add(ViolationKind::kPositionLimit, name, k, by, [&] {
            return fmt::format("{} position {:.4f} rad outside [{:.4f}, {:.4f}] by {:.4f}", name.c_str(), q, lo, hi,
                               by);
          });
        }
        const double vmax = w.velocity_limit[j];
        if (!(std::abs(qd) <= vmax + tol(vmax))) {
          const double by = std::abs(qd) - vmax;
          rec_.add(ViolationKind::kVelocityLimit, name, k, by, [&] {
            return fmt::format("{} velocity {:.3f} rad/s exceeds limit {:.3f} by {:.3f}", name.c_str(), qd, vmax, by);
          });
        }
        const double amax = w.acceleration_limit[j];
        if (!(std::abs(u) <= amax + tol(amax))) {
          const double by = std::abs(u) - amax;
          rec_.add(ViolationKind::kAccelerationLimit, name, k, by, [&] {
            return fmt::format("{} acceleration u {:.3f} rad/s^2 exceeds limit {:.3f} by {:.3f}", name.c_str(), u, amax,
                               by);
          });
        }
        if (have_dt) {
          const double a = (qd - tr_.qd(k - 1, c)) / dt;
          if (!(std::abs(a) <= amax + tol(amax))) {
            const double by = std::abs(a) - amax;
            rec_.add(ViolationKind::kAccelerationFromVelocity, name, k, by, [&] {
              return fmt::format(
                  "{} acceleration from velocities (qd[k]-qd[k-1])/dt = {:.3f} rad/s^2 exceeds limit {:.3f} by {:.3f}",
                  name.c_str(), a, amax, by);
            });
          }
          const double step = q - tr_.q(k - 1, c);
          const double predicted = 0.5 * dt * (qd + tr_.qd(k - 1, c));
          const double err = std::abs(step - predicted);
          if (!(err <= opt_.joint_continuity_tolerance)) {
            rec_.add(ViolationKind::kJointContinuity, name, k, err, [&] {
              return fmt::format("{} moved {:.6f} rad in one step, its velocities give {:.6f}: off by {:.2e}",
                                 name.c_str(), step, predicted, err);
            });
          }
        }
      }
    }
  }

  void checkObjectContinuity(long k) {
    if (k == 0) return;
    const double dt = tr_.t[k] - tr_.t[k - 1];
    if (!(dt > 0.0)) return;
    const Eigen::Vector3d p1 = object_pose_.translation();
    const Eigen::Vector3d p0 = tr_.object_pose.row(k - 1).head<3>().transpose();
    const Eigen::Vector3d v0 = tr_.object_twist.row(k - 1).head<3>().transpose();
    const Eigen::Vector3d v1 = tr_.object_twist.row(k).head<3>().transpose();
    const Eigen::Vector3d w0 = tr_.object_twist.row(k - 1).tail<3>().transpose();
    const Eigen::Vector3d w1 = tr_.object_twist.row(k).tail<3>().transpose();
    // Releasing onto a surface, the cube may settle (be put exactly at rest) within the placement
    // tolerances.
    const ModeInfo* before = modeAt(k - 1);
    const ModeInfo* after = modeAt(k);
    const bool release = before != nullptr && after != nullptr && before->grasp && !after->grasp;
    const double position_tolerance =
        release ? std::max(opt_.object_position_continuity_tolerance, opt_.release_settle_position_tolerance)
                : opt_.object_position_continuity_tolerance;
    const double angle_tolerance =
        release ? std::max(opt_.object_angle_continuity_tolerance, opt_.release_settle_angle_tolerance)
                : opt_.object_angle_continuity_tolerance;
    const Eigen::Vector3d predicted = 0.5 * dt * (v0 + v1);
    const double err = ((p1 - p0) - predicted).norm();
    if (!(err <= position_tolerance)) {
      rec_.add(ViolationKind::kObjectContinuity, "object position", k, err, [&] {
        return fmt::format("cube moved {:.4f} m in one step, its velocity gives {:.4f} m: off by {:.4f} m (teleport)",
                           (p1 - p0).norm(), predicted.norm(), err);
      });
    }
    const Eigen::Quaterniond predicted_q = expMap(0.5 * dt * (w0 + w1)) * object_quat_prev_;
    const double angle_err = predicted_q.angularDistance(object_quat_);
    if (!(angle_err <= angle_tolerance)) {
      rec_.add(ViolationKind::kObjectContinuity, "object orientation", k, angle_err, [&] {
        return fmt::format(
            "cube turned {:.3f} deg in one step, its angular velocity gives {:.3f} deg: off by {:.3f} deg",
            object_quat_prev_.angularDistance(object_quat_) * kRadToDeg, (0.5 * dt * (w0 + w1)).norm() * kRadToDeg,
            angle_err * kRadToDeg);
      });
    }
  }

  void checkStart() {
    for (const RobotState& r : robots_) {
      const RobotWorldData& w = *r.world;
      if (w.start.size() != r.nq) continue;
      for (int j = 0; j < r.nq; ++j) {
        const Eigen::Index c = r.offset + j;
        const double err = std::abs(tr_.q(0, c) - w.start[j]);
        const double vel = std::abs(tr_.qd(0, c));
        if (!(err <= opt_.start_position_tolerance)) {
          const std::string& name = at(tr_.joint_names, c);
          rec_.add(ViolationKind::kStartState, name, 0, err, [&] {
            return fmt::format("{} starts at {:.6f} rad, the scenario start is {:.6f}", name.c_str(), tr_.q(0, c),
                               w.start[j]);
          });
        }
        if (!(vel <= opt_.start_position_tolerance)) {
          const std::string& name = at(tr_.joint_names, c);
          rec_.add(ViolationKind::kStartState, name + " velocity", 0, vel, [&] {
            return fmt::format("{} starts with velocity {:.6f} rad/s, the scenario starts at rest", name.c_str(),
                               tr_.qd(0, c));
          });
        }
      }
    }
    const Eigen::Matrix<double, 7, 1>& s = world_.object_start_pose;
    if (s.segment<4>(3).norm() > 0.0) {  // stored (files of other writers may lack it)
      const Pose start = fromPoseVector(s);
      const double dp = (object_pose_.translation() - start.translation()).norm();
      const double da = Eigen::Quaterniond(start.linear()).angularDistance(object_quat_);
      if (!(dp <= opt_.start_position_tolerance) || !(da <= opt_.start_angle_tolerance)) {
        rec_.add(ViolationKind::kStartState, "object", 0, dp + da, [&] {
          return fmt::format("cube starts {:.2e} m / {:.2e} deg away from the scenario's start pose", dp,
                             da * kRadToDeg);
        });
      }
    }
    const ModeInfo* mode = modeAt(0);
    if (mode != nullptr && !world_.object_start_support.empty()) {
      const std::string support =
          mode->grasp ? at(world_.robots, mode->robot).name : at(world_.surfaces, mode->surface).name;
      if (support != world_.object_start_support) {
        rec_.add(ViolationKind::kStartState, "mode", 0, 1.0, [&] {
          return "first mode " + mode->name + " does not have the scenario's start support " +
                 world_.object_start_support;
        });
      }
    }
  }

  void checkMode(long k) {
    const std::int32_t m = at(tr_.mode, k);
    if (m < 0 || static_cast<std::size_t>(m) >= modes_.size()) {
      rec_.add(ViolationKind::kMode, "mode", k, 1.0, [&] { return fmt::format("mode index {} is not in /modes", m); });
      return;
    }
    if (k == 0) return;
    const std::int32_t prev = at(tr_.mode, k - 1);
    if (prev == m || prev < 0 || static_cast<std::size_t>(prev) >= modes_.size()) return;
    if (file_.modes.adjacency(prev, m) == 0) {
      rec_.add(ViolationKind::kMode, "mode switch", k, 1.0, [&] {
        return "mode switch " + at(modes_, prev).name + " -> " + at(modes_, m).name +
               " is not an edge of the mode graph";
      });
    }
  }

  void checkPlacement(long k, const ModeInfo& mode) {
    const SurfaceWorldData& s = at(world_.surfaces, mode.surface);
    const Pose surface = fromPoseVector(s.pose);
    const Eigen::Vector3d n = surface.linear().col(2);
    const Eigen::Vector3d down = object_pose_.linear() * object_->faceNormal(mode.face);
    const Eigen::Vector3d rel = object_pose_.translation() - surface.translation();
    const char* cube = world_.object_name.c_str();

    const double tilt = angleBetween(down, -n);
    if (!(tilt <= opt_.placement_tilt_tolerance)) {
      rec_.add(ViolationKind::kPlacementTilt, s.name, k, tilt - opt_.placement_tilt_tolerance, [&] {
        return fmt::format("{} on {} (face {} down): face tilted {:.3f} deg from the surface (tolerance {:.2f})", cube,
                           s.name.c_str(), faceLabel(*object_, mode.face), tilt * kRadToDeg,
                           opt_.placement_tilt_tolerance * kRadToDeg);
      });
    }
    const double height = rel.dot(n);
    const double resting = object_->restingHeight(mode.face);
    const double dh = height - resting;
    if (!(std::abs(dh) <= opt_.placement_height_tolerance)) {
      rec_.add(ViolationKind::kPlacementHeight, s.name, k, std::abs(dh) - opt_.placement_height_tolerance, [&] {
        return fmt::format("{} on {}: centre {:.4f} m above the surface, resting height {:.4f} m: {} by {:.2f} mm",
                           cube, s.name.c_str(), height, resting, dh < 0 ? "sunk in" : "floating", std::abs(dh) * 1e3);
      });
    }
    const Eigen::Vector3d local = surface.linear().transpose() * rel;
    const double outside = std::max(std::abs(local.x()) - 0.5 * s.extent.x(), std::abs(local.y()) - 0.5 * s.extent.y());
    if (!(outside <= opt_.placement_extent_tolerance)) {
      rec_.add(ViolationKind::kPlacementExtent, s.name, k, outside, [&] {
        return fmt::format("{} centre ({:.3f}, {:.3f}) is outside {}'s extent by {:.1f} mm", cube,
                           object_pose_.translation().x(), object_pose_.translation().y(), s.name.c_str(),
                           outside * 1e3);
      });
    }
    const Eigen::Vector3d v = tr_.object_twist.row(k).head<3>().transpose();
    const Eigen::Vector3d w = tr_.object_twist.row(k).tail<3>().transpose();
    const double slip = (v - s.velocity).norm();
    if (!(slip <= opt_.placement_velocity_tolerance)) {
      rec_.add(ViolationKind::kPlacementVelocity, s.name, k, slip - opt_.placement_velocity_tolerance, [&] {
        return fmt::format(
            "{} on {} moves at ({:.4f}, {:.4f}, {:.4f}) m/s, the surface at ({:.4f}, {:.4f}, {:.4f}): slips at {:.1f} "
            "mm/s",
            cube, s.name.c_str(), v.x(), v.y(), v.z(), s.velocity.x(), s.velocity.y(), s.velocity.z(), slip * 1e3);
      });
    }
    const double spin = w.norm();
    if (!(spin <= opt_.placement_spin_tolerance)) {
      rec_.add(ViolationKind::kPlacementSpin, s.name, k, spin - opt_.placement_spin_tolerance, [&] {
        return fmt::format("{} on {} turns at {:.4f} rad/s (tolerance {:.4f})", cube, s.name.c_str(), spin,
                           opt_.placement_spin_tolerance);
      });
    }
  }

  void checkGrasp(long k, const ModeInfo& mode) {
    const RobotState& r = at(robots_, mode.robot);
    const Pose& tool = at(r.data->link_pose, r.tool_link);
    const Pose relative = tool.inverse() * object_pose_;
    const char* cube = world_.object_name.c_str();
    const char* robot = r.world->name.c_str();
    const std::int32_t m = at(tr_.mode, k);
    if (k == 0 || at(tr_.mode, k - 1) != m || !grasp_reference_) {
      grasp_reference_ = relative;
      grasp_reference_t_ = tr_.t[k];
    }
    const double dp = (relative.translation() - grasp_reference_->translation()).norm();
    const double da = rotationAngle(grasp_reference_->linear().transpose() * relative.linear());
    if (!(dp <= opt_.grasp_position_tolerance) || !(da <= opt_.grasp_angle_tolerance)) {
      const double excess = std::max(dp / opt_.grasp_position_tolerance, da / opt_.grasp_angle_tolerance) - 1.0;
      rec_.add(ViolationKind::kGraspDrift, r.world->name, k, excess, [&] {
        return fmt::format(
            "{} held by {} moved {:.2f} mm / {:.3f} deg relative to the tool since the grasp began at t={:.3f} s "
            "(tolerance {:.1f} mm / {:.1f} deg)",
            cube, robot, dp * 1e3, da * kRadToDeg, grasp_reference_t_, opt_.grasp_position_tolerance * 1e3,
            opt_.grasp_angle_tolerance * kRadToDeg);
      });
    }
    // The tool frame is at the cube: across the palm's axis within the cube's sides, and along it
    // no farther out on the palm's side than the fingers reach beyond the tool origin (inside the
    // cube for a tool frame between the fingertips; behind it for a frame at the flange), never
    // beyond the far face. Its z axis (out of the palm) goes into the face.
    const Eigen::Vector3d tool_in_cube = object_pose_.inverse() * tool.translation();
    const Eigen::Vector3d half = 0.5 * world_.object_size;
    Eigen::Vector3d excess = tool_in_cube.cwiseAbs() - half;
    const int palm_axis = object_->axisOfFace(mode.face);
    const double out_of_palm_face = object_->faceNormal(mode.face).dot(tool_in_cube);  // > 0 on the palm's side
    const double short_by = out_of_palm_face - half[palm_axis] - fingerReach(mode.robot);
    excess[palm_axis] = std::max(-out_of_palm_face - half[palm_axis], short_by);
    const double outside = excess.maxCoeff() - opt_.grasp_reach_margin;
    if (outside > 0.0) {
      rec_.add(ViolationKind::kGraspGeometry, r.world->name + " reach", k, outside, [&] {
        if (excess.maxCoeff() == short_by)
          return fmt::format("{} held by {}: the fingers end {:.1f} mm short of the cube", cube, robot, short_by * 1e3);
        return fmt::format("{} held by {}: the tool frame is {:.1f} mm outside the cube", cube, robot,
                           excess.maxCoeff() * 1e3);
      });
    }
    const Eigen::Vector3d face_out = object_pose_.linear() * object_->faceNormal(mode.face);
    const double misalign = angleBetween(tool.linear().col(2), -face_out);
    if (!(misalign <= opt_.grasp_alignment_tolerance)) {
      rec_.add(ViolationKind::kGraspGeometry, r.world->name + " approach", k, misalign - opt_.grasp_alignment_tolerance,
               [&] {
                 return fmt::format(
                     "{} held by {} in mode {}: the palm axis is {:.2f} deg off the face {} (tolerance {:.1f})", cube,
                     robot, mode.name.c_str(), misalign * kRadToDeg, faceLabel(*object_, mode.face),
                     opt_.grasp_alignment_tolerance * kRadToDeg);
               });
    }
  }

  // How far robot r's gripper (the bodies rigid to its tool link) reaches beyond the tool origin
  // along the tool's z axis: its fingertips. At least 0 (a tool frame at the fingertips).
  double fingerReach(int r) {
    std::optional<double>& reach = at(finger_reach_, r);
    if (reach) return *reach;
    const RobotState& robot = at(robots_, r);
    double farthest = 0.0;
    for (const geometry::PlacedShape& shape : geometry::gripperShapes(*bodies_.description, at(bodies_.robots, r),
                                                                      *robot.model, robot.tool_link, *robot.data))
      farthest = std::max(farthest, geometry::supportAlong(shape.shape, shape.offset, Eigen::Vector3d::UnitZ()));
    reach = farthest;
    return farthest;
  }

  void checkCollisions(long k) {
    // Mode-dependent exclusions, from this sample's mode and its neighbours' (a switch sample
    // belongs to both modes: at a hand-over both grippers hold the cube).
    unsigned holding = 0, resting = 0;
    for (long j = k - 1; j <= k + 1; ++j) {
      const ModeInfo* m = modeAt(j);
      if (m == nullptr) continue;
      if (j != k && at(tr_.mode, j) == at(tr_.mode, k)) continue;
      if (m->grasp)
        holding |= 1u << m->robot;
      else
        resting |= 1u << m->surface;
    }
    mode_excluded_.clear();
    for (std::size_t r = 0; r < robots_.size(); ++r)
      if (holding & (1u << r)) geometry::appendHeldObjectPairs(bodies_.grippers[r], bodies_.object, mode_excluded_);
    for (std::size_t s = 0; s < bodies_.surfaces.size(); ++s)
      if (resting & (1u << s)) mode_excluded_.push_back({bodies_.object, bodies_.surfaces[s]});
    placeMovingBodies(*scene_);
    geometry::DistanceQuery query;
    query.activation_distance = opt_.clearance_margin;
    query.also_excluded = mode_excluded_;
    const std::size_t n = scene_->computeDistances(query, distances_);
    report_.distance_evaluations += scene_->lastNarrowPhaseCount();
    for (std::size_t i = 0; i < n; ++i) {
      const geometry::PairDistance& pair = distances_[i];
      const double d = pair.result.distance;
      const std::string& a = bodies_.description->body(pair.a).name;
      const std::string& b = bodies_.description->body(pair.b).name;
      if (d < report_.min_distance) {
        report_.min_distance = d;
        report_.min_distance_pair = a + " | " + b;
        report_.min_distance_t = tr_.t[k];
      }
      if (d < -opt_.penetration_tolerance) {
        rec_.add(ViolationKind::kCollision, a + " | " + b, k, -d - opt_.penetration_tolerance, [&] {
          return fmt::format("{} and {} penetrate by {:.1f} mm (tolerance {:.1f} mm)", a.c_str(), b.c_str(), -d * 1e3,
                             opt_.penetration_tolerance * 1e3);
        });
      }
    }
  }

  // |τ| <= τ_max + tolerance for every joint of a robot with inertials.
  void checkTorques(long k) {
    if (!opt_.check_torques) return;  // the planner's check of a run without torque limits
    for (int r = 0; r < static_cast<int>(robots_.size()); ++r) {
      const Eigen::VectorXd& tau = torques_->at(k, r);
      const RobotWorldData& w = *at(robots_, r).world;
      for (Eigen::Index j = 0; j < tau.size(); ++j) {
        const double limit = w.effort_limit[j];
        if (std::abs(tau[j]) <= limit + tol(limit)) continue;
        const std::string& name = at(tr_.joint_names, at(robots_, r).offset + j);
        const double by = std::abs(tau[j]) - limit;
        rec_.add(ViolationKind::kTorqueLimit, name, k, by, [&] {
          return fmt::format("{} torque {:.2f} N m exceeds its effort limit {:.2f} by {:.2f}", name.c_str(), tau[j],
                             limit, by);
        });
      }
    }
  }

  void checkSamples() {
    const long N = static_cast<long>(tr_.size());
    if (opt_.check_torques) torques_.emplace(file_);
    for (long k = 0; k < N; ++k) {
      checkTime(k);
      readObject(k);
      checkJoints(k);
      checkTorques(k);
      checkObjectContinuity(k);
      checkMode(k);
      computeKinematics(k);
      if (k == 0) {
        checkStart();
        prepareCollisionScene();
      }
      const ModeInfo* mode = modeAt(k);
      if (mode != nullptr) {
        if (mode->grasp)
          checkGrasp(k, *mode);
        else
          checkPlacement(k, *mode);
      }
      if (mode == nullptr || !mode->grasp) grasp_reference_.reset();
      checkCollisions(k);
    }
    if (opt_.check_torques) report_.torques = torques_->peaks();
  }

  void checkGoal() {
    const long k = static_cast<long>(tr_.size()) - 1;
    const ModeInfo* mode = modeAt(k);
    const double t = tr_.t[k];
    if (mode == nullptr) return;  // reported as a mode violation
    if (mode->grasp) {
      rec_.add(ViolationKind::kGoal, "goal support", k, 1.0, [&] {
        return fmt::format("final mode {} holds the cube in a gripper; the goal needs it resting on {}",
                           mode->name.c_str(), world_.goal_support.empty() ? "a surface" : world_.goal_support.c_str());
      });
    } else if (!world_.goal_support.empty() && at(world_.surfaces, mode->surface).name != world_.goal_support) {
      rec_.add(ViolationKind::kGoal, "goal support", k, 1.0, [&] {
        return "final mode " + mode->name + " rests on " + at(world_.surfaces, mode->surface).name +
               ", the goal support is " + world_.goal_support;
      });
    }
    const Eigen::Vector3d p = object_pose_.translation();
    const double outside =
        std::max((world_.goal_position_min - p).maxCoeff(), (p - world_.goal_position_max).maxCoeff());
    if (outside > 0.0) {
      rec_.add(ViolationKind::kGoal, "goal region", k, outside, [&] {
        return fmt::format(
            "final cube centre ({:.3f}, {:.3f}, {:.3f}) at t={:.3f} s is outside the goal box [{:.3f} {:.3f} "
            "{:.3f}]..[{:.3f} {:.3f} "
            "{:.3f}] "
            "by {:.1f} mm",
            p.x(), p.y(), p.z(), t, world_.goal_position_min.x(), world_.goal_position_min.y(),
            world_.goal_position_min.z(), world_.goal_position_max.x(), world_.goal_position_max.y(),
            world_.goal_position_max.z(), outside * 1e3);
      });
    }
    if (!mode->grasp) checkGoalOrientation(k, at(world_.surfaces, mode->surface));
  }

  // The goal's up face and yaw range, measured on the final pose against the surface it rests on.
  void checkGoalOrientation(long k, const SurfaceWorldData& surface) {
    const Eigen::Matrix3d surface_rotation = fromPoseVector(surface.pose).linear();
    const Eigen::Vector3d up_in_object = object_pose_.linear().transpose() * surface_rotation.col(2);
    const int up = object_->restingFace(up_in_object);  // the face whose normal points most nearly up
    if (!world_.goal_up_face.empty() && object_->faceName(up) != world_.goal_up_face) {
      const double tilt = std::acos(
          std::clamp(up_in_object.dot(object_->faceNormal(*objectFaceNamed(world_.goal_up_face))), -1.0, 1.0));
      rec_.add(ViolationKind::kGoal, "goal up face", k, tilt, [&] {
        return fmt::format("the cube ends with its {} face up; the goal wants {} up ({:.1f} degrees away)",
                           object_->faceName(up).data(), world_.goal_up_face.c_str(), tilt * 180.0 / M_PI);
      });
    }
    if (!world_.goal_yaw_range) return;
    GoalSpec goal;
    goal.yaw_range = world_.goal_yaw_range;
    const double yaw = GoalSpec::yawOn(object_pose_.linear(), surface_rotation);
    if (goal.yawAllowed(yaw)) return;
    const double lo = world_.goal_yaw_range->x(), hi = world_.goal_yaw_range->y();
    const double off =
        std::min(std::abs(std::remainder(yaw - lo, 2 * M_PI)), std::abs(std::remainder(yaw - hi, 2 * M_PI)));
    rec_.add(ViolationKind::kGoal, "goal yaw", k, off, [&] {
      return fmt::format(
          "the cube's final yaw on {} is {:.3f} rad, {:.1f} degrees outside the goal's range [{:.3f}, {:.3f}]",
          surface.name.c_str(), yaw, off * 180.0 / M_PI, lo, hi);
    });
  }

  std::optional<TorqueProfile> torques_;
  const ResultFile& file_;
  const WorldData& world_;
  const std::shared_ptr<const ObjectShape> object_;  // the stored object's shape
  const TrajectoryData& tr_;
  const Options& opt_;
  Recorder rec_;
  Report report_;
  std::vector<RobotState> robots_;
  std::vector<ModeInfo> modes_;
  geometry::World bodies_;                         // the collision bodies of the stored world
  std::optional<geometry::CollisionScene> scene_;  // made at the first sample
  std::vector<geometry::PairDistance> distances_;
  std::vector<geometry::BodyPair> mode_excluded_;
  Pose object_pose_ = Pose::Identity();
  Eigen::Quaterniond object_quat_ = Eigen::Quaterniond::Identity();
  Eigen::Quaterniond object_quat_prev_ = Eigen::Quaterniond::Identity();
  std::optional<Pose> grasp_reference_;
  std::vector<std::optional<double>> finger_reach_;  // per robot, once its first grasp is checked
  double grasp_reference_t_ = 0.0;
};

}  // namespace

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

Report verifyResult(const ResultFile& file, const Options& options) { return Verifier(file, options).run(); }

const Violation* firstViolation(const Report& report) {
  const Violation* first = nullptr;
  for (const Violation& v : report.violations)
    if (first == nullptr || (v.first_sample >= 0 && (first->first_sample < 0 || v.first_sample < first->first_sample)))
      first = &v;
  return first;
}

std::string verdictLine(const Report& report) {
  if (report.ok()) return "OK: no violations";
  std::string kinds;
  for (int k = 0; k < kNumViolationKinds; ++k) {
    if (report.counts[k] == 0) continue;
    kinds += (kinds.empty() ? "" : ", ") + std::string(kindName(static_cast<ViolationKind>(k)));
  }
  return "FAILED: " + std::to_string(report.totalViolations()) + " violating samples (" + kinds + ")";
}

std::string formatReport(const Report& report, std::size_t max_per_kind) {
  std::string out;
  out += fmt::format(
      "checked {} samples, {} joints, {} bodies, {} body pairs ({} narrow-phase shape pairs) in {:.3f} s\n",
      report.samples, report.joints, report.bodies, report.checked_pairs, report.distance_evaluations, report.seconds);
  if (report.min_distance < 1e299)
    out += fmt::format("closest approach: {:.1f} mm ({} at t={:.3f} s)\n", report.min_distance * 1e3,
                       report.min_distance_pair.c_str(), report.min_distance_t);
  for (const RobotTorques& r : report.torques) {
    if (!r.computed) {
      out += fmt::format("torques of {}: not checked, {}\n", r.robot.c_str(), r.reason.c_str());
      continue;
    }
    const auto peak = std::max_element(r.joints.begin(), r.joints.end(),
                                       [](const auto& a, const auto& b) { return a.ratio < b.ratio; });
    if (peak != r.joints.end())
      out += fmt::format("largest torque of {}: {:.2f} of its limit ({}, {:.1f} of {:.1f} N m at t={:.3f} s)\n",
                         r.robot.c_str(), peak->ratio, peak->joint.c_str(), peak->torque, peak->limit, peak->t);
  }
  if (report.ok()) {
    out += "OK: no violations\n";
    return out;
  }
  out += fmt::format("FAILED: {} violations\n", report.totalViolations());
  std::size_t index = 0;
  for (int k = 0; k < kNumViolationKinds; ++k) {
    const std::size_t count = report.counts[k];
    if (count == 0) continue;
    std::size_t runs = 0;
    std::size_t shown = 0;
    std::string lines;
    for (; index < report.violations.size() && static_cast<int>(report.violations[index].kind) == k; ++index) {
      const Violation& v = report.violations[index];
      ++runs;
      if (shown >= max_per_kind) continue;
      ++shown;
      if (v.first_sample < 0) {
        lines += "  " + v.message + "\n";
      } else if (v.samples <= 1) {
        lines += fmt::format("  t={:.3f} s: ", v.t_first) + v.message + "\n";
      } else {
        lines += fmt::format("  t={:.3f}-{:.3f} s ({} samples), worst at t={:.3f} s: ", v.t_first, v.t_last, v.samples,
                             v.worst_t) +
                 v.message + "\n";
      }
    }
    out += fmt::format("{}: {} violating samples in {} runs{}\n", kindName(static_cast<ViolationKind>(k)), count, runs,
                       runs > shown ? fmt::format(" (first {} shown)", shown).c_str() : "");
    out += lines;
  }
  return out;
}

}  // namespace dcgplan::verify
