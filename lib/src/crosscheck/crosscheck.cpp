#include "dcgplan/crosscheck/crosscheck.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>

#include "collision_world.hpp"
#include "dcgplan/core/error.hpp"
#include "joint_torques.hpp"
#include "stored_robot.hpp"
#include "text.hpp"
#include "violation_log.hpp"

namespace dcgplan::crosscheck {

namespace {

constexpr double kDeg = 180.0 / 3.14159265358979323846;

// The cube's faces as /modes numbers them: 0..5 = +x -x +y -y +z -z.
const char* faceText(int face) {
  static const char* const kNames[6] = {"+x", "-x", "+y", "-y", "+z", "-z"};
  return face >= 0 && face < 6 ? kNames[face] : "?";
}
Eigen::Vector3d outwardNormal(int face) {
  Eigen::Vector3d n = Eigen::Vector3d::Zero();
  n[face / 2] = face % 2 == 0 ? 1.0 : -1.0;
  return n;
}

double angleOf(const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return std::atan2(a.cross(b).norm(), a.dot(b)); }

// The rotation by `v` (axis times angle) as a quaternion.
Eigen::Quaterniond rotationBy(const Eigen::Vector3d& v) {
  const double angle = v.norm();
  return angle > 0.0 ? Eigen::Quaterniond(Eigen::AngleAxisd(angle, v / angle)) : Eigen::Quaterniond::Identity();
}

struct StoredMode {
  std::string name;
  int surface = -1, robot = -1;  // the support: one of them
  int face = -1;
  bool usable() const { return (surface >= 0) != (robot >= 0) && face >= 0 && face < 6; }
  bool held() const { return robot >= 0; }
};

class Checker {
 public:
  Checker(const ResultFile& file, const Options& options)
      : file_(file), world_(file.world), tr_(file.trajectory), tol_(options.tolerances), options_(options),
        log_(file.trajectory.t, options.max_runs_per_kind) {}

  Report run() {
    const auto started = std::chrono::steady_clock::now();
    report_.samples = tr_.size();
    report_.joints = tr_.joint_names.size();
    if (setUp() && hasTrajectory()) {
      for (long k = 0; k < static_cast<long>(tr_.size()); ++k) checkSample(k);
      checkGoal();
      closestWithMeshes();
    }
    log_.moveInto(report_);
    report_.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
    return std::move(report_);
  }

 private:
  void structure(const std::string& subject, const std::string& message) {
    log_.add(ViolationKind::kStructure, subject, -1, 1.0, [&] { return message; });
  }
  double slack(double limit) const { return tol_.limit_relative * std::max(std::abs(limit), 1.0); }
  const std::string& column(Eigen::Index c) const { return tr_.joint_names[static_cast<std::size_t>(c)]; }

  // --- what the file stores ---------------------------------------------------------------------

  bool setUp() {
    std::vector<std::string> expected_columns;
    int offset = 0;
    robots_.reserve(world_.robots.size());  // the torque models refer to them
    for (const RobotWorldData& stored : world_.robots) {
      robots_.emplace_back(stored);
      for (const std::string& problem : robots_.back().problems()) structure(stored.name, problem);
      offsets_.push_back(offset);
      offset += robots_.back().joints();
      for (const std::string& j : stored.joint_names) expected_columns.push_back(stored.name + "/" + j);
    }
    bool ok = std::all_of(robots_.begin(), robots_.end(), [](const StoredRobot& r) { return r.problems().empty(); });
    if (tr_.joint_names != expected_columns) {
      structure("trajectory", "/trajectory's joint_names are not the robots' joints as robot/joint, in order");
      ok = false;
    }
    const auto n = static_cast<Eigen::Index>(tr_.size());
    const auto j = static_cast<Eigen::Index>(expected_columns.size());
    if (tr_.q.rows() != n || tr_.qd.rows() != n || tr_.u.rows() != n || tr_.object_pose.rows() != n ||
        tr_.object_twist.rows() != n || static_cast<Eigen::Index>(tr_.mode.size()) != n ||
        (n > 0 && (tr_.q.cols() != j || tr_.qd.cols() != j || tr_.u.cols() != j || tr_.object_pose.cols() != 7 ||
                   tr_.object_twist.cols() != 6))) {
      structure("trajectory", "the /trajectory datasets do not all have one row per sample and their columns");
      ok = false;
    }
    ok = readModes() && ok;
    ok = checkWorldValues() && ok;
    if (world_.robots.size() > 31 || world_.surfaces.size() > 31) {
      structure("world", "more than 31 robots or surfaces");
      ok = false;
    }
    if (!ok) return false;
    std::vector<std::string> bad_obstacles;
    bodies_.emplace(world_, robots_, bad_obstacles);
    for (const std::string& why : bad_obstacles) structure("world", why);
    report_.bodies = bodies_->bodies().size();
    poses_.resize(robots_.size());
    reach_.assign(robots_.size(), std::nullopt);
    if (options_.check_torques) setUpTorques();
    return true;
  }

  // Poses finite and sizes positive: FCL is not asked about shapes no world can have.
  bool checkWorldValues() {
    bool ok = true;
    auto require = [&](bool holds, const std::string& subject, const std::string& what) {
      if (!holds) structure(subject, what);
      ok = ok && holds;
    };
    // Sizes from 1 µm to 10 km, positions within 10 km of the origin: beyond them FCL's GJK and
    // EPA lose every digit, and throw or crash (a fuzzed cube of 1e188 m).
    const auto positive = [](const auto& size) {
      return size.allFinite() && (size.array() >= 1e-6).all() && (size.array() <= 1e4).all();
    };
    const auto pose = [](const Eigen::Matrix<double, 7, 1>& v) {
      return v.allFinite() && v.head<3>().cwiseAbs().maxCoeff() <= 1e4 && v.tail<4>().norm() > 1e-9;
    };
    require(positive(world_.object_size), world_.object_name, "the object's size is not between 1 µm and 10 km");
    for (const RobotWorldData& r : world_.robots)
      require(pose(r.base_pose), r.name, "robot " + r.name + ": its base pose is not a finite pose near the origin");
    for (const SurfaceWorldData& s : world_.surfaces)
      require(pose(s.pose) && positive(s.extent), "surface/" + s.name,
              "surface " + s.name +
                  ": its pose is not a finite pose near the origin or its extent not between 1 µm and 10 km");
    for (const ObstacleWorldData& o : world_.obstacles)
      require(
          pose(o.pose) && (o.shape == "box" ? positive(o.size)
                                            : o.vertices.allFinite() &&
                                                  (o.vertices.size() == 0 || o.vertices.cwiseAbs().maxCoeff() <= 1e4)),
          "obstacle/" + o.name,
          "obstacle " + o.name +
              ": its pose is not a finite pose near the origin, or its size or vertices not between 1 µm and 10 km");
    return ok;
  }

  bool readModes() {
    const ModesData& m = file_.modes;
    bool ok = true;
    for (std::size_t i = 0; i < m.name.size(); ++i) {
      StoredMode mode;
      mode.name = m.name[i];
      mode.face = i < m.face.size() ? m.face[i] : -1;
      const std::string support = i < m.support.size() ? m.support[i] : "";
      for (std::size_t s = 0; s < world_.surfaces.size(); ++s)
        if (world_.surfaces[s].name == support) mode.surface = static_cast<int>(s);
      for (std::size_t r = 0; r < world_.robots.size(); ++r)
        if (world_.robots[r].name == support) mode.robot = static_cast<int>(r);
      if (!mode.usable())
        structure(
            "modes",
            formatText(
                "mode %zu (%s): its support '%s' is not one surface or robot of /world, or its face %d is not 0..5", i,
                mode.name.c_str(), support.c_str(), mode.face));
      modes_.push_back(mode);
    }
    if (static_cast<std::size_t>(m.adjacency.rows()) != m.name.size() ||
        static_cast<std::size_t>(m.adjacency.cols()) != m.name.size()) {
      structure("modes", "/modes/adjacency is not one row and column per mode");
      ok = false;
    }
    return ok;
  }

  bool hasTrajectory() {
    if (tr_.size() > 0) return true;
    log_.add(ViolationKind::kNoTrajectory, "trajectory", -1, 1.0,
             [&] { return "the file holds no trajectory (status \"" + file_.result.status + "\"): nothing to check"; });
    return false;
  }

  void setUpTorques() {
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      RobotTorques peaks;
      peaks.robot = robots_[r].name();
      peaks.computed = robots_[r].hasInertia();
      if (peaks.computed) {
        torques_.push_back(std::make_unique<JointTorques>(robots_[r], world_.object_mass, world_.object_size));
        const RobotWorldData& stored = robots_[r].stored();
        for (std::size_t j = 0; j < stored.joint_names.size(); ++j)
          peaks.joints.push_back(
              {stored.name + "/" + stored.joint_names[j], stored.effort_limit[static_cast<Eigen::Index>(j)]});
      } else {
        torques_.push_back(nullptr);
        peaks.reason = "its URDF has no <inertial> with mass on every moving body";
      }
      report_.torques.push_back(std::move(peaks));
    }
  }

  // --- one sample -------------------------------------------------------------------------------

  const StoredMode* modeAt(long k) const {
    if (k < 0 || k >= static_cast<long>(tr_.size())) return nullptr;
    const std::int32_t m = tr_.mode[static_cast<std::size_t>(k)];
    if (m < 0 || static_cast<std::size_t>(m) >= modes_.size() || !modes_[static_cast<std::size_t>(m)].usable())
      return nullptr;
    return &modes_[static_cast<std::size_t>(m)];
  }

  Eigen::VectorXd robotColumns(const Eigen::MatrixXd& m, long k, std::size_t r) const {
    return m.row(k).segment(offsets_[r], robots_[r].joints()).transpose();
  }

  void checkSample(long k) {
    checkTime(k);
    readCube(k);
    checkJoints(k);
    checkCubeMotion(k);
    checkMode(k);
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      robots_[r].linkPoses(robotColumns(tr_.q, k, r), poses_[r]);
      bodies_->setRobotPoses(static_cast<int>(r), poses_[r]);
    }
    bodies_->setPose(bodies_->object(), cube_);
    if (k == 0) {
      checkStart();
      bodies_->excludeTouching(tol_.touching);
      listExcludedPairs();
    }
    checkTorques(k);
    const StoredMode* mode = modeAt(k);
    if (mode != nullptr && mode->held())
      checkGrasp(k, *mode);
    else
      grasp_start_.reset();
    if (mode != nullptr && !mode->held()) checkPlacement(k, *mode);
    checkCollisions(k);
  }

  void checkTime(long k) {
    const double t = tr_.t[k];
    if (!std::isfinite(t)) {
      log_.add(ViolationKind::kTime, "t", k, 1.0, [&] { return formatText("t[%ld] is not finite", k); });
    } else if (k > 0 && !(t > tr_.t[k - 1])) {
      log_.add(ViolationKind::kTime, "t", k, tr_.t[k - 1] - t, [&] {
        return formatText("time does not increase: t[%ld] = %.6f s follows t[%ld] = %.6f s", k, t, k - 1, tr_.t[k - 1]);
      });
    }
  }

  void readCube(long k) {
    const Eigen::Matrix<double, 7, 1> v = tr_.object_pose.row(k).transpose();
    const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
    const double norm = q.norm();
    if (!v.allFinite() || !(std::abs(norm - 1.0) <= tol_.quaternion_norm)) {
      log_.add(ViolationKind::kQuaternion, "object_pose", k, std::abs(norm - 1.0), [&] {
        return formatText("the cube's orientation (%.6g %.6g %.6g %.6g) has norm %.9g, not 1", v[3], v[4], v[5], v[6],
                          norm);
      });
    }
    cube_rotation_before_ = cube_rotation_;
    cube_rotation_ = v.allFinite() && norm > 0.0 ? q.normalized() : Eigen::Quaterniond::Identity();
    cube_ = Eigen::Isometry3d::Identity();
    cube_.linear() = cube_rotation_.toRotationMatrix();
    if (v.head<3>().allFinite()) cube_.translation() = v.head<3>();
  }

  void checkJoints(long k) {
    const bool stepped = k > 0 && tr_.t[k] > tr_.t[k - 1] && std::isfinite(tr_.t[k] - tr_.t[k - 1]);
    const double dt = stepped ? tr_.t[k] - tr_.t[k - 1] : 0.0;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      const RobotWorldData& stored = robots_[r].stored();
      for (int j = 0; j < robots_[r].joints(); ++j) {
        const Eigen::Index c = offsets_[r] + j;
        const std::string& name = column(c);
        const double q = tr_.q(k, c), qd = tr_.qd(k, c), u = tr_.u(k, c);
        const double lower = stored.position_lower[j], upper = stored.position_upper[j];
        if (!(q >= lower - slack(lower) && q <= upper + slack(upper))) {
          const double by = std::isfinite(q) ? std::max(lower - q, q - upper) : INFINITY;
          log_.add(ViolationKind::kPositionLimit, name, k, by, [&] {
            return formatText("%s at %.4f rad is outside [%.4f, %.4f] by %.4f", name.c_str(), q, lower, upper, by);
          });
        }
        const double vmax = stored.velocity_limit[j];
        if (!(std::abs(qd) <= vmax + slack(vmax))) {
          log_.add(ViolationKind::kVelocityLimit, name, k, std::abs(qd) - vmax, [&] {
            return formatText("%s velocity %.3f rad/s exceeds limit %.3f by %.3f", name.c_str(), qd, vmax,
                              std::abs(qd) - vmax);
          });
        }
        const double amax = stored.acceleration_limit[j];
        if (!(std::abs(u) <= amax + slack(amax))) {
          log_.add(ViolationKind::kAccelerationLimit, name, k, std::abs(u) - amax, [&] {
            return formatText("%s acceleration u %.3f rad/s^2 exceeds limit %.3f by %.3f", name.c_str(), u, amax,
                              std::abs(u) - amax);
          });
        }
        if (!stepped) continue;
        const double a = (qd - tr_.qd(k - 1, c)) / dt;
        if (!(std::abs(a) <= amax + slack(amax))) {
          log_.add(ViolationKind::kAccelerationFromVelocity, name, k, std::abs(a) - amax, [&] {
            return formatText("%s velocity changes at %.3f rad/s^2 (qd[k]-qd[k-1])/dt, over limit %.3f by %.3f",
                              name.c_str(), a, amax, std::abs(a) - amax);
          });
        }
        // Exact for an acceleration constant over the step: the mean of the two velocities.
        const double moved = q - tr_.q(k - 1, c);
        const double expected = 0.5 * dt * (qd + tr_.qd(k - 1, c));
        const double off = std::abs(moved - expected);
        if (!(off <= tol_.joint_continuity)) {
          log_.add(ViolationKind::kJointContinuity, name, k, off, [&] {
            return formatText("%s moved %.6f rad in one step where its velocities give %.6f: off by %.2e", name.c_str(),
                              moved, expected, off);
          });
        }
      }
    }
  }

  void checkCubeMotion(long k) {
    if (k == 0) return;
    const double dt = tr_.t[k] - tr_.t[k - 1];
    if (!(dt > 0.0)) return;
    const Eigen::Vector3d before = tr_.object_pose.row(k - 1).head<3>().transpose();
    const Eigen::Vector3d v_mean =
        0.5 * (tr_.object_twist.row(k - 1).head<3>() + tr_.object_twist.row(k).head<3>()).transpose();
    const Eigen::Vector3d w_mean =
        0.5 * (tr_.object_twist.row(k - 1).tail<3>() + tr_.object_twist.row(k).tail<3>()).transpose();
    // Released from a grasp onto a surface, the cube may settle onto it by the placement tolerances.
    const StoredMode* was = modeAt(k - 1);
    const StoredMode* is = modeAt(k);
    const bool released = was != nullptr && is != nullptr && was->held() && !is->held();
    const double position_tolerance = released ? std::max(tol_.object_position_continuity, tol_.release_settle_position)
                                               : tol_.object_position_continuity;
    const double angle_tolerance =
        released ? std::max(tol_.object_angle_continuity, tol_.release_settle_angle) : tol_.object_angle_continuity;

    const Eigen::Vector3d moved = cube_.translation() - before;
    const double off = (moved - dt * v_mean).norm();
    if (!(off <= position_tolerance)) {
      log_.add(ViolationKind::kObjectContinuity, "object position", k, off, [&] {
        return formatText("%s moved %.4f m in one step where its velocity gives %.4f m: off by %.4f m (teleport)",
                          world_.object_name.c_str(), moved.norm(), (dt * v_mean).norm(), off);
      });
    }
    const Eigen::Quaterniond expected = rotationBy(dt * w_mean) * cube_rotation_before_;
    const double turned_off = expected.angularDistance(cube_rotation_);
    if (!(turned_off <= angle_tolerance)) {
      log_.add(ViolationKind::kObjectContinuity, "object orientation", k, turned_off, [&] {
        return formatText("%s turned %.3f deg in one step where its angular velocity gives %.3f deg: off by %.3f deg",
                          world_.object_name.c_str(), cube_rotation_before_.angularDistance(cube_rotation_) * kDeg,
                          (dt * w_mean).norm() * kDeg, turned_off * kDeg);
      });
    }
  }

  void checkMode(long k) {
    const std::int32_t m = tr_.mode[static_cast<std::size_t>(k)];
    if (m < 0 || static_cast<std::size_t>(m) >= modes_.size()) {
      log_.add(ViolationKind::kMode, "mode", k, 1.0,
               [&] { return formatText("mode %d is not one of the %zu modes of /modes", m, modes_.size()); });
      return;
    }
    if (k == 0) return;
    const std::int32_t before = tr_.mode[static_cast<std::size_t>(k - 1)];
    if (before == m || before < 0 || static_cast<std::size_t>(before) >= modes_.size()) return;
    if (file_.modes.adjacency(before, m) == 0) {
      log_.add(ViolationKind::kMode, "mode switch", k, 1.0, [&] {
        return "mode switch " + modes_[static_cast<std::size_t>(before)].name + " -> " +
               modes_[static_cast<std::size_t>(m)].name + " is not an edge of /modes/adjacency";
      });
    }
  }

  void checkStart() {
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      const RobotWorldData& stored = robots_[r].stored();
      for (int j = 0; j < robots_[r].joints(); ++j) {
        const Eigen::Index c = offsets_[r] + j;
        const double off = std::abs(tr_.q(0, c) - stored.start[j]);
        if (!(off <= tol_.start_position)) {
          log_.add(ViolationKind::kStartState, column(c), 0, off, [&] {
            return formatText("%s starts at %.6f rad where the scenario starts it at %.6f", column(c).c_str(),
                              tr_.q(0, c), stored.start[j]);
          });
        }
        if (!(std::abs(tr_.qd(0, c)) <= tol_.start_position)) {
          log_.add(ViolationKind::kStartState, column(c) + " velocity", 0, std::abs(tr_.qd(0, c)), [&] {
            return formatText("%s starts moving at %.6f rad/s; the scenario starts at rest", column(c).c_str(),
                              tr_.qd(0, c));
          });
        }
      }
    }
    const Eigen::Matrix<double, 7, 1>& start = world_.object_start_pose;
    if (start.segment<4>(3).norm() > 0.0) {  // files of other writers may lack it
      const Eigen::Isometry3d pose = poseOf(start);
      const double dp = (cube_.translation() - pose.translation()).norm();
      const double da = Eigen::Quaterniond(pose.linear()).angularDistance(cube_rotation_);
      if (!(dp <= tol_.start_position) || !(da <= tol_.start_angle)) {
        log_.add(ViolationKind::kStartState, "object", 0, dp + da, [&] {
          return formatText("%s starts %.2e m and %.2e deg from the scenario's start pose", world_.object_name.c_str(),
                            dp, da * kDeg);
        });
      }
    }
    const StoredMode* mode = modeAt(0);
    if (mode != nullptr && !world_.object_start_support.empty()) {
      const std::string& support = mode->held() ? world_.robots[static_cast<std::size_t>(mode->robot)].name
                                                : world_.surfaces[static_cast<std::size_t>(mode->surface)].name;
      if (support != world_.object_start_support) {
        log_.add(ViolationKind::kStartState, "mode", 0, 1.0, [&] {
          return "the first mode " + mode->name + " is not on the scenario's start support " +
                 world_.object_start_support;
        });
      }
    }
  }

  void listExcludedPairs() {
    const std::vector<Body>& bodies = bodies_->bodies();
    for (std::size_t a = 0; a < bodies.size(); ++a) {
      for (std::size_t b = a + 1; b < bodies.size(); ++b) {
        const PairRule rule = bodies_->rule(a, b);
        if (rule == PairRule::kRigid || rule == PairRule::kAdjacent || rule == PairRule::kTouching)
          report_.excluded_pairs.push_back({bodies[a].name, bodies[b].name, pairRuleName(rule)});
      }
    }
    report_.checked_pairs = bodies_->checkedPairs();
  }

  void checkTorques(long k) {
    if (!options_.check_torques) return;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      if (!torques_[r]) continue;
      std::optional<Eigen::Isometry3d> grasp;
      const std::int32_t m = tr_.mode[static_cast<std::size_t>(k)];
      const bool holds = m >= 0 && static_cast<std::size_t>(m) < modes_.size() &&
                         modes_[static_cast<std::size_t>(m)].robot == static_cast<int>(r);
      if (holds && robots_[r].toolLink() >= 0)
        grasp = poses_[r][static_cast<std::size_t>(robots_[r].toolLink())].inverse() * cube_;
      const Eigen::VectorXd tau =
          torques_[r]->at(robotColumns(tr_.q, k, r), robotColumns(tr_.qd, k, r), robotColumns(tr_.u, k, r), grasp);
      RobotTorques& peaks = report_.torques[r];
      for (int j = 0; j < tau.size(); ++j) {
        JointTorquePeak& peak = peaks.joints[static_cast<std::size_t>(j)];
        const double ratio = std::abs(tau[j]) / peak.limit;
        if (ratio > peak.ratio || (std::isnan(ratio) && !std::isnan(peak.ratio))) {
          peak.ratio = ratio;
          peak.torque = tau[j];
          peak.t = tr_.t[k];
        }
        if (std::abs(tau[j]) <= peak.limit + slack(peak.limit)) continue;
        const double by = std::abs(tau[j]) - peak.limit;
        log_.add(ViolationKind::kTorqueLimit, peak.joint, k, by, [&] {
          return formatText("%s torque %.2f N m exceeds its effort limit %.2f by %.2f", peak.joint.c_str(), tau[j],
                            peak.limit, by);
        });
      }
    }
  }

  void checkPlacement(long k, const StoredMode& mode) {
    const SurfaceWorldData& s = world_.surfaces[static_cast<std::size_t>(mode.surface)];
    const Eigen::Isometry3d surface = poseOf(s.pose);
    const Eigen::Vector3d up = surface.linear().col(2);
    const Eigen::Vector3d relative = cube_.translation() - surface.translation();
    const char* cube = world_.object_name.c_str();

    const double tilt = angleOf(cube_.linear() * outwardNormal(mode.face), -up);
    if (!(tilt <= tol_.placement_tilt)) {
      log_.add(ViolationKind::kPlacementTilt, s.name, k, tilt - tol_.placement_tilt, [&] {
        return formatText("%s on %s (face %s down) is tilted %.3f deg from the surface (tolerance %.2f)", cube,
                          s.name.c_str(), faceText(mode.face), tilt * kDeg, tol_.placement_tilt * kDeg);
      });
    }
    const double height = relative.dot(up);
    const double resting = 0.5 * world_.object_size[mode.face / 2];
    if (!(std::abs(height - resting) <= tol_.placement_height)) {
      log_.add(ViolationKind::kPlacementHeight, s.name, k, std::abs(height - resting) - tol_.placement_height, [&] {
        return formatText("%s on %s: its centre is %.4f m above the surface where it rests at %.4f m: %s by %.2f mm",
                          cube, s.name.c_str(), height, resting, height < resting ? "sunk in" : "floating",
                          std::abs(height - resting) * 1e3);
      });
    }
    const Eigen::Vector3d local = surface.linear().transpose() * relative;
    const double outside = std::max(std::abs(local.x()) - 0.5 * s.extent.x(), std::abs(local.y()) - 0.5 * s.extent.y());
    if (!(outside <= tol_.placement_extent)) {
      log_.add(ViolationKind::kPlacementExtent, s.name, k, outside, [&] {
        return formatText("%s's centre (%.3f, %.3f) is %.1f mm outside %s", cube, cube_.translation().x(),
                          cube_.translation().y(), outside * 1e3, s.name.c_str());
      });
    }
    const Eigen::Vector3d v = tr_.object_twist.row(k).head<3>().transpose();
    const double slip = (v - s.velocity).norm();
    if (!(slip <= tol_.placement_velocity)) {
      log_.add(ViolationKind::kPlacementVelocity, s.name, k, slip - tol_.placement_velocity, [&] {
        return formatText(
            "%s on %s moves at (%.4f, %.4f, %.4f) m/s, the surface at (%.4f, %.4f, %.4f): it slips at %.1f mm/s", cube,
            s.name.c_str(), v.x(), v.y(), v.z(), s.velocity.x(), s.velocity.y(), s.velocity.z(), slip * 1e3);
      });
    }
    const double spin = tr_.object_twist.row(k).tail<3>().norm();
    if (!(spin <= tol_.placement_spin)) {
      log_.add(ViolationKind::kPlacementSpin, s.name, k, spin - tol_.placement_spin, [&] {
        return formatText("%s on %s turns at %.4f rad/s (tolerance %.4f)", cube, s.name.c_str(), spin,
                          tol_.placement_spin);
      });
    }
  }

  void checkGrasp(long k, const StoredMode& mode) {
    const std::size_t r = static_cast<std::size_t>(mode.robot);
    const StoredRobot& robot = robots_[r];
    const char* cube = world_.object_name.c_str();
    const char* holder = robot.name().c_str();
    if (robot.toolLink() < 0) return;  // reported as a structure problem
    const Eigen::Isometry3d& tool = poses_[r][static_cast<std::size_t>(robot.toolLink())];
    const Eigen::Isometry3d in_tool = tool.inverse() * cube_;
    const bool new_segment =
        k == 0 || tr_.mode[static_cast<std::size_t>(k - 1)] != tr_.mode[static_cast<std::size_t>(k)];
    if (new_segment || !grasp_start_) {
      grasp_start_ = in_tool;
      grasp_start_t_ = tr_.t[k];
    }
    const double dp = (in_tool.translation() - grasp_start_->translation()).norm();
    const double da = Eigen::AngleAxisd(grasp_start_->linear().transpose() * in_tool.linear()).angle();
    if (!(dp <= tol_.grasp_position) || !(da <= tol_.grasp_angle)) {
      const double excess = std::max(dp / tol_.grasp_position, da / tol_.grasp_angle) - 1.0;
      log_.add(ViolationKind::kGraspDrift, robot.name(), k, excess, [&] {
        return formatText(
            "%s held by %s has moved %.2f mm / %.3f deg relative to the tool since the grasp began at t=%.3f s "
            "(tolerance %.1f mm / %.1f deg)",
            cube, holder, dp * 1e3, da * kDeg, grasp_start_t_, tol_.grasp_position * 1e3, tol_.grasp_angle * kDeg);
      });
    }
    // The tool frame at the cube: across the palm's axis within the sides, along it no farther out
    // on the palm's side than the fingers reach, never beyond the far face.
    const Eigen::Vector3d tool_in_cube = cube_.inverse() * tool.translation();
    const Eigen::Vector3d half = 0.5 * world_.object_size;
    Eigen::Vector3d beyond = tool_in_cube.cwiseAbs() - half;
    const int axis = mode.face / 2;
    const double out_of_face = outwardNormal(mode.face).dot(tool_in_cube);  // > 0 on the palm's side
    const double short_by = out_of_face - half[axis] - fingerReach(r);
    beyond[axis] = std::max(-out_of_face - half[axis], short_by);
    const double outside = beyond.maxCoeff() - tol_.grasp_reach_margin;
    if (outside > 0.0) {
      log_.add(ViolationKind::kGraspGeometry, robot.name() + " reach", k, outside, [&] {
        if (beyond.maxCoeff() == short_by)
          return formatText("%s held by %s: the fingers end %.1f mm short of the cube", cube, holder, short_by * 1e3);
        return formatText("%s held by %s: the tool frame is %.1f mm outside the cube", cube, holder,
                          beyond.maxCoeff() * 1e3);
      });
    }
    const double misaligned = angleOf(tool.linear().col(2), -(cube_.linear() * outwardNormal(mode.face)));
    if (!(misaligned <= tol_.grasp_alignment)) {
      log_.add(ViolationKind::kGraspGeometry, robot.name() + " approach", k, misaligned - tol_.grasp_alignment, [&] {
        return formatText("%s held by %s in mode %s: the palm's axis is %.2f deg off face %s (tolerance %.1f)", cube,
                          holder, mode.name.c_str(), misaligned * kDeg, faceText(mode.face),
                          tol_.grasp_alignment * kDeg);
      });
    }
  }

  // How far the gripper of robot r (its bodies rigid to the tool link) reaches beyond the tool
  // frame's origin along its z axis; at least 0.
  double fingerReach(std::size_t r) {
    if (reach_[r]) return *reach_[r];
    const StoredRobot& robot = robots_[r];
    const Eigen::Isometry3d to_tool = poses_[r][static_cast<std::size_t>(robot.toolLink())].inverse();
    double farthest = 0.0;
    for (std::size_t body : bodies_->gripper(static_cast<int>(r))) {
      const Eigen::Isometry3d in_tool = to_tool * bodies_->pose(body);
      for (const BodyShape& shape : bodies_->bodies()[body].shapes)
        farthest = std::max(farthest, shape.reach(in_tool * shape.offset, Eigen::Vector3d::UnitZ()));
    }
    reach_[r] = farthest;
    return farthest;
  }

  void checkCollisions(long k) {
    // The cube's contacts of this sample's mode, and at a mode change those of the mode on the
    // other side too: a hand-over sample has the cube in both grippers.
    unsigned holders = 0, supports = 0;
    for (long j = k - 1; j <= k + 1; ++j) {
      const StoredMode* m = modeAt(j);
      if (m == nullptr) continue;
      if (j != k && tr_.mode[static_cast<std::size_t>(j)] == tr_.mode[static_cast<std::size_t>(k)]) continue;
      if (m->held())
        holders |= 1u << m->robot;
      else
        supports |= 1u << m->surface;
    }
    const std::vector<Body>& bodies = bodies_->bodies();
    const std::size_t cube = bodies_->object();
    auto contact = [&](std::size_t other) {
      const Body& b = bodies[other];
      if (b.robot >= 0 && (holders & (1u << b.robot))) {
        const std::vector<std::size_t>& g = bodies_->gripper(b.robot);
        return std::find(g.begin(), g.end(), other) != g.end();
      }
      for (std::size_t s = 0; s < world_.surfaces.size(); ++s)
        if ((supports & (1u << s)) && bodies_->surface(s) == other) return true;
      return false;
    };
    for (std::size_t a = 0; a < bodies.size(); ++a) {
      for (std::size_t b = a + 1; b < bodies.size(); ++b) {
        if (bodies_->rule(a, b) != PairRule::kChecked) continue;
        if ((a == cube && contact(b)) || (b == cube && contact(a))) continue;
        const std::optional<double> d = bodies_->distance(a, b, tol_.clearance_margin);
        if (d && std::isnan(*d)) {
          log_.add(ViolationKind::kCollision, bodies[a].name + " | " + bodies[b].name, k, 1.0, [&] {
            return formatText("%s and %s: FCL could not measure their distance", bodies[a].name.c_str(),
                              bodies[b].name.c_str());
          });
          continue;
        }
        if (!d || *d > tol_.clearance_margin) continue;
        if (*d < report_.min_distance) {
          report_.min_distance = *d;
          report_.min_distance_pair = bodies[a].name + " | " + bodies[b].name;
          report_.min_distance_t = tr_.t[k];
          closest_ = {a, b, k};
        }
        if (*d < -tol_.penetration) {
          log_.add(ViolationKind::kCollision, bodies[a].name + " | " + bodies[b].name, k, -*d - tol_.penetration, [&] {
            return formatText("%s and %s penetrate by %.1f mm (tolerance %.1f mm)", bodies[a].name.c_str(),
                              bodies[b].name.c_str(), -*d * 1e3, tol_.penetration * 1e3);
          });
        }
      }
    }
  }

  // The closest pair again, at its sample, with the meshes themselves instead of their hulls.
  void closestWithMeshes() {
    report_.distance_evaluations = bodies_->queries();
    if (!closest_ || (!bodies_->hasMesh(closest_->a) && !bodies_->hasMesh(closest_->b))) return;
    const long k = closest_->sample;
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      robots_[r].linkPoses(robotColumns(tr_.q, k, r), poses_[r]);
      bodies_->setRobotPoses(static_cast<int>(r), poses_[r]);
    }
    bodies_->setPose(bodies_->object(), poseOf(tr_.object_pose.row(k).transpose()));
    report_.min_distance_mesh = bodies_->meshDistance(closest_->a, closest_->b);
  }

  void checkGoal() {
    const long k = static_cast<long>(tr_.size()) - 1;
    const StoredMode* mode = modeAt(k);
    if (mode == nullptr) return;  // a mode violation already
    if (mode->held()) {
      log_.add(ViolationKind::kGoal, "goal support", k, 1.0, [&] {
        return formatText("the final mode %s holds the cube in a gripper; the goal has it rest on %s",
                          mode->name.c_str(), world_.goal_support.empty() ? "a surface" : world_.goal_support.c_str());
      });
    } else if (!world_.goal_support.empty() &&
               world_.surfaces[static_cast<std::size_t>(mode->surface)].name != world_.goal_support) {
      log_.add(ViolationKind::kGoal, "goal support", k, 1.0, [&] {
        return "the final mode " + mode->name + " rests on " +
               world_.surfaces[static_cast<std::size_t>(mode->surface)].name + ", the goal's support is " +
               world_.goal_support;
      });
    }
    const Eigen::Vector3d p = cube_.translation();
    const double outside =
        std::max((world_.goal_position_min - p).maxCoeff(), (p - world_.goal_position_max).maxCoeff());
    if (outside > 0.0) {
      log_.add(ViolationKind::kGoal, "goal region", k, outside, [&] {
        return formatText(
            "the cube's final centre (%.3f, %.3f, %.3f) at t=%.3f s is %.1f mm outside the goal box [%.3f %.3f "
            "%.3f]..[%.3f %.3f %.3f]",
            p.x(), p.y(), p.z(), tr_.t[k], outside * 1e3, world_.goal_position_min.x(), world_.goal_position_min.y(),
            world_.goal_position_min.z(), world_.goal_position_max.x(), world_.goal_position_max.y(),
            world_.goal_position_max.z());
      });
    }
    if (!mode->held()) checkGoalOrientation(k, world_.surfaces[static_cast<std::size_t>(mode->surface)]);
  }

  // The goal's up face and yaw, from the final rotation's columns and the surface's axes.
  void checkGoalOrientation(long k, const SurfaceWorldData& surface_data) {
    const Eigen::Matrix3d surface = poseOf(surface_data.pose).linear();
    const Eigen::Matrix3d cube = cube_.linear();
    // Each axis's cosine with the surface's normal: the up face is the signed axis nearest it.
    const Eigen::Vector3d cosines = cube.transpose() * surface.col(2);
    Eigen::Index up_axis = 0;
    cosines.cwiseAbs().maxCoeff(&up_axis);
    const std::string up = std::string(cosines[up_axis] > 0 ? "+" : "-") + "xyz"[up_axis];
    if (!world_.goal_up_face.empty() && up != world_.goal_up_face) {
      log_.add(ViolationKind::kGoal, "goal up face", k, 1.0, [&] {
        return "the cube's " + up + " face is up at the end, the goal's up face is " + world_.goal_up_face;
      });
    }
    if (!world_.goal_yaw_range) return;
    // The yaw: the cube's x axis (y when x is the up axis) in the surface's x-y plane.
    const Eigen::Vector3d reference = surface.transpose() * cube.col(up_axis == 0 ? 1 : 0);
    const double yaw = std::atan2(reference.y(), reference.x());
    const double lo = world_.goal_yaw_range->x(), hi = world_.goal_yaw_range->y();
    const double turns = std::floor((yaw - lo) / (2 * M_PI));  // the copy of the yaw at or above lo
    const double shifted = yaw - turns * 2 * M_PI;
    constexpr double kRoundOff = 1e-9;
    if (shifted <= hi + kRoundOff) return;
    const double outside = std::min(shifted - hi, lo + 2 * M_PI - shifted);
    log_.add(ViolationKind::kGoal, "goal yaw", k, outside, [&] {
      return formatText("the cube's yaw on %s at the end is %.3f rad, %.1f degrees outside the goal's range %.3f..%.3f",
                        surface_data.name.c_str(), yaw, outside * 180 / M_PI, lo, hi);
    });
  }

  struct Closest {
    std::size_t a, b;
    long sample;
  };

  const ResultFile& file_;
  const WorldData& world_;
  const TrajectoryData& tr_;
  const Tolerances& tol_;
  const Options& options_;
  ViolationLog log_;
  Report report_;
  std::vector<StoredRobot> robots_;
  std::vector<int> offsets_;  // each robot's first trajectory column
  std::vector<StoredMode> modes_;
  std::optional<CollisionWorld> bodies_;
  std::vector<std::unique_ptr<JointTorques>> torques_;
  std::vector<std::vector<Eigen::Isometry3d>> poses_;  // per robot, per link, at this sample
  Eigen::Isometry3d cube_ = Eigen::Isometry3d::Identity();
  Eigen::Quaterniond cube_rotation_ = Eigen::Quaterniond::Identity(),
                     cube_rotation_before_ = Eigen::Quaterniond::Identity();
  std::optional<Eigen::Isometry3d> grasp_start_;  // the cube in the tool's frame when the grasp began
  double grasp_start_t_ = 0.0;
  std::vector<std::optional<double>> reach_;
  std::optional<Closest> closest_;
};

}  // namespace

Report crosscheckResult(const ResultFile& file, const Options& options) { return Checker(file, options).run(); }

}  // namespace dcgplan::crosscheck
