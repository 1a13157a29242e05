// The plan of a result file replayed in MuJoCo: computed-torque control of the arms on the
// planned joint trajectory, welds switched at the plan's mode switches, and the checks of the
// report (docs/simulate.md).
#include "dcgplan/simulate/simulate.hpp"
#include "dcgplan/core/index.hpp"

#include <fmt/core.h>
#include <mujoco/mujoco.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/dynamics.hpp"
#include "mjcf.hpp"

namespace dcgplan::simulate {

namespace detail {
// The plan's modes as the simulation needs them.
struct ModeInfo {
  int surface = -1;  // placement
  int robot = -1;    // grasp
};
}  // namespace detail
using detail::ModeInfo;

namespace {

constexpr std::size_t kMaxContactRuns = 1000;
constexpr int kWeldData = 11;      // MuJoCo 2.2.2's weld: anchor[3], relpose pos[3] quat[4], torquescale
constexpr double kGravity = 9.81;  // m/s^2, along -z (the MJCF's <option gravity>)

[[noreturn]] void refuse(const std::string& key, const std::string& message) {
  throw InputError(Diagnostic{"", 0, 0, key, message});
}

// MuJoCo 2.2.2's box-box collider now and then returns, next to the true contacts of two boxes
// resting face to face, a phantom one as deep as a box is wide (google-deepmind/mujoco#3476 reports
// it in 3.x): a cube at rest on the table is flung off at metres per second. The collider is
// wrapped once per process: contacts deeper than the smaller box's thinnest extent (no real
// contact of ours comes near it) are dropped, and counted.
mjfCollision g_box_box = nullptr;
thread_local bool t_drop_phantoms = true;
thread_local long t_phantoms = 0;

int boxBoxWithoutPhantoms(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  const int n = g_box_box(m, d, con, g1, g2, margin);
  if (!t_drop_phantoms) return n;
  const mjtNum* a = m->geom_size + 3 * g1;
  const mjtNum* b = m->geom_size + 3 * g2;
  const double deepest = 2.0 * std::min({a[0], a[1], a[2], b[0], b[1], b[2]});
  int kept = 0;
  for (int i = 0; i < n; ++i) {
    if (con[i].dist < -deepest) {
      ++t_phantoms;
      continue;
    }
    if (kept != i) con[kept] = con[i];
    ++kept;
  }
  return kept;
}

void wrapBoxBoxCollider() {
  static std::once_flag once;
  std::call_once(once, [] {
    g_box_box = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX];
    mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_BOX] = boxBoxWithoutPhantoms;
  });
}

Pose poseOf(const mjtNum* pos, const mjtNum* mat) {
  Pose p = Pose::Identity();
  p.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  p.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return p;
}

Pose bodyPose(const mjData* d, int body) { return poseOf(d->xpos + 3 * body, d->xmat + 9 * body); }
Pose sitePose(const mjData* d, int site) { return poseOf(d->site_xpos + 3 * site, d->site_xmat + 9 * site); }

double angleOf(const Eigen::Matrix3d& r) { return Eigen::AngleAxisd(r).angle(); }

// Whether the surface's plane holds a point's projection inside its extent.
bool over(const SurfaceWorldData& s, const Eigen::Vector3d& p) {
  const Eigen::Vector3d local = fromPoseVector(s.pose).inverse() * p;
  return std::abs(local.x()) <= s.extent.x() / 2 && std::abs(local.y()) <= s.extent.y() / 2;
}

// The held cube's load, which the arm's own mass matrix does not know: the joint torques of the
// force and torque that give the cube the acceleration the commanded joint accelerations `a` give
// the tool (through MuJoCo's Jacobian of the cube's centre on the tool body), against gravity.
// J̇ q̇ comes from the change of the Jacobian over the last step (zero at a grasp's first step).
struct HeldLoadState {
  explicit HeldLoadState(int nv) : jac_p(3, nv), jac_r(3, nv) {}
  Eigen::Matrix<double, 3, Eigen::Dynamic, Eigen::RowMajor> jac_p, jac_r;
  Eigen::Matrix<double, 3, Eigen::Dynamic> previous_jp, previous_jr;
  bool jacobians_valid = false;
};

Eigen::VectorXd heldLoad(const mjModel* m, const mjData* d, const std::vector<int>& dofs, int object_body,
                         int tool_body, const Eigen::VectorXd& a, double mass, const Eigen::Matrix3d& inertia_in_body,
                         double h, HeldLoadState& state) {
  const auto n = static_cast<Eigen::Index>(dofs.size());
  mj_jac(m, d, state.jac_p.data(), state.jac_r.data(), d->xpos + 3 * object_body, tool_body);
  Eigen::Matrix<double, 3, Eigen::Dynamic> jp(3, n), jr(3, n);
  Eigen::VectorXd qd(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const int dof = at(dofs, j);
    jp.col(j) = state.jac_p.col(dof);
    jr.col(j) = state.jac_r.col(dof);
    qd[j] = d->qvel[dof];
  }
  Eigen::Vector3d jdqd_p = Eigen::Vector3d::Zero(), jdqd_r = Eigen::Vector3d::Zero();
  if (state.jacobians_valid) {
    jdqd_p = (jp - state.previous_jp) * qd / h;
    jdqd_r = (jr - state.previous_jr) * qd / h;
  }
  state.previous_jp = jp;
  state.previous_jr = jr;
  state.jacobians_valid = true;
  const Eigen::Matrix3d rot = bodyPose(d, object_body).linear();
  const Eigen::Matrix3d inertia = rot * inertia_in_body * rot.transpose();
  const Eigen::Vector3d w = jr * qd;
  const Eigen::Vector3d force = mass * (jp * a + jdqd_p + Eigen::Vector3d(0.0, 0.0, kGravity));
  const Eigen::Vector3d torque = inertia * (jr * a + jdqd_r) + w.cross(inertia * w);
  return jp.transpose() * force + jr.transpose() * torque;
}

// Contact runs per body pair: (index in Report::contacts, the last step it was seen).
using ContactRuns = std::map<std::pair<geometry::BodyId, geometry::BodyId>, std::pair<std::size_t, long>>;

// This step's contacts between bodies the plan keeps apart (not the pairs the planner never checks,
// not the cube with its holder's gripper or the surface it rests on in the plan's `mode`): the
// deepest of all, and runs of those deeper than the tolerance.
void scanContacts(const mjData* d, const std::vector<geometry::BodyId>& geom_body, const geometry::World& bodies,
                  const ModeInfo& mode, double tolerance, long step, double t, ContactRuns& open_runs, Report& report) {
  const geometry::AllowedCollisionMatrix& acm = bodies.description->acm();
  const auto& names = bodies.description->bodies();
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (!(con.dist < 0.0)) continue;
    geometry::BodyId a = at(geom_body, con.geom1), b = at(geom_body, con.geom2);
    if (a > b) std::swap(a, b);
    if (a == b || acm.excluded(a, b)) continue;
    const geometry::BodyId object = bodies.object;
    if (a == object || b == object) {
      const geometry::BodyId other = a == object ? b : a;
      if (mode.robot >= 0) {
        const auto& gripper = at(bodies.grippers, mode.robot);
        if (std::find(gripper.begin(), gripper.end(), other) != gripper.end()) continue;
      } else if (other == at(bodies.surfaces, mode.surface)) {
        continue;
      }
    }
    const double depth = -con.dist;
    if (depth > report.max_penetration_m) {
      report.max_penetration_m = depth;
      report.max_penetration_bodies = names[a].name + " | " + names[b].name;
      report.max_penetration_time = t;
    }
    if (!(depth > tolerance)) continue;
    auto it = open_runs.find({a, b});
    if (it != open_runs.end() && (it->second.second == step || it->second.second + 1 == step)) {
      Contact& run = report.contacts[it->second.first];
      it->second.second = step;
      run.t_last = t;
      if (depth > run.depth) run.depth = depth, run.time = t;
      continue;
    }
    if (report.contacts.size() >= kMaxContactRuns) {
      ++report.contacts_left_off;
      continue;
    }
    report.contacts.push_back({names[a].name, names[b].name, t, depth, t, t});
    open_runs[{a, b}] = {report.contacts.size() - 1, step};
  }
}

// The end: where the cube is and whether it rests in the goal (`holder`: who still holds it, "").
void judgeEnd(const mjData* d, int object_body, int object_qpos, int object_dof, const TrajectoryData& tr,
              const WorldData& world, const Options& options, const std::string& holder, Report& report) {
  const auto N = static_cast<Eigen::Index>(tr.size());
  const Pose cube = bodyPose(d, object_body);
  for (int i = 0; i < 7; ++i) report.final_object_pose[i] = d->qpos[object_qpos + i];
  report.planned_final_object_pose = tr.object_pose.row(N - 1).transpose();
  const Eigen::Vector3d p = cube.translation();
  report.final_object_error_m = (p - report.planned_final_object_pose.head<3>()).norm();
  const Eigen::Vector3d v(d->qvel[object_dof], d->qvel[object_dof + 1], d->qvel[object_dof + 2]);
  report.final_held = !holder.empty();
  double tilt = M_PI;
  int down_axis = 2;
  for (int a = 0; a < 3; ++a) {
    const double angle = std::acos(std::min(1.0, std::abs(cube.linear().col(a).z())));
    if (angle < tilt) tilt = angle, down_axis = a;
  }
  report.final_tilt_rad = tilt;
  report.final_speed_mps = v.norm();
  const bool in_box =
      (p.array() >= world.goal_position_min.array()).all() && (p.array() <= world.goal_position_max.array()).all();
  std::string rests_on;
  for (const SurfaceWorldData& s : world.surfaces) {
    const double height = (fromPoseVector(s.pose).inverse() * p).z();
    if (over(s, p) && std::abs(height - world.object_size[down_axis] / 2) <= options.rest_height_tolerance &&
        (v - s.velocity).norm() <= options.rest_speed_tolerance && tilt <= options.rest_tilt_tolerance)
      rests_on = s.name;
  }
  const std::string where = fmt::format("({:.3f}, {:.3f}, {:.3f})", p.x(), p.y(), p.z());
  if (report.final_held)
    report.goal_detail = "the cube is still held by " + holder;
  else if (rests_on.empty()) {
    report.goal_detail =
        fmt::format("the cube does not rest on a surface at the end: at {}, tilted {:.1f} deg, moving {:.3f} m/s",
                    where, tilt * 180.0 / M_PI, v.norm());
  } else if (!world.goal_support.empty() && rests_on != world.goal_support)
    report.goal_detail = "the cube rests on " + rests_on + ", the goal support is " + world.goal_support;
  else if (!in_box)
    report.goal_detail = std::string("the cube rests on ") + rests_on + " at " + where + ", outside the goal box";
  else {
    report.goal_reached = true;
    report.goal_detail = std::string("the cube rests on ") + rests_on + " at " + where + ", in the goal box";
  }
}

// The robots' and the run's largest ratios and errors, and the checks that failed.
void summarise(const Options& options, Report& report) {
  for (RobotReport& rr : report.robots) {
    double ratio = 0.0;
    for (const JointTorque& jt : rr.joints) {
      ratio = std::max(ratio, jt.max_ratio);
      rr.max_feedforward_torque_ratio = std::max(rr.max_feedforward_torque_ratio, jt.max_feedforward_ratio);
    }
    rr.max_torque_ratio = ratio;
    report.max_feedforward_torque_ratio =
        std::max(report.max_feedforward_torque_ratio, rr.max_feedforward_torque_ratio);
    report.max_torque_ratio = std::max(report.max_torque_ratio, ratio);
    report.max_tracking_error_m = std::max(report.max_tracking_error_m, rr.max_tracking_error_m);
  }
  if (!report.goal_reached) report.failures.push_back("goal");
  if (report.max_torque_ratio > 1.0) report.failures.push_back("torque");
  if (report.max_tracking_error_m > options.tracking_tolerance) report.failures.push_back("tracking");
  if (!report.contacts.empty()) report.failures.push_back("contacts");
  if (std::any_of(report.grasps.begin(), report.grasps.end(), [](const GraspEvent& e) { return !e.engaged; }))
    report.failures.push_back("grasp");
  if (report.max_slip_speed_mps > options.slip_tolerance) report.failures.push_back("slip");
}

}  // namespace

namespace detail {
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

}  // namespace detail
using detail::DataPtr;
using detail::ModelPtr;

struct Simulation::Impl {
  detail::WorldModel world;
  std::string xml;
  ModelPtr model;
  std::vector<ModeInfo> modes;
  // Indices into the MuJoCo model.
  struct RobotIndex {
    std::vector<int> qpos, dof, actuator;    // per actuated joint
    std::vector<int> mimic_qpos, mimic_dof;  // per mimic joint (RobotModel::mimics)
    int site = -1, weld = -1;
    std::vector<int> gripper_geoms;
  };
  std::vector<RobotIndex> robots;
  int object_body = -1, object_qpos = -1, object_dof = -1, object_geom = -1;
  std::vector<geometry::BodyId> geom_body;  // per MuJoCo geom
  std::vector<int> belt_dof;                // per surface, -1 when it stands still
  double plan_dt = 0.01;

  ~Impl() = default;
};

Simulation::Simulation(ResultFile plan, Options options)
    : plan_(std::move(plan)), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (!(options_.settle >= 0.0) || !std::isfinite(options_.settle))
    refuse("settle", "must be a number of seconds >= 0");
  if (!(options_.timestep > 0.0 && options_.timestep <= 0.01)) refuse("timestep", "must be in (0, 0.01] s");
  if (!(options_.kp > 0.0 && options_.kd > 0.0)) refuse("gains", "kp and kd must be positive");
  // MuJoCo's pyramidal friction cones misbehave without friction (a frictionless cube on a moving
  // surface is flung off at several times its speed).
  if (!(plan_.world.object_friction >= 1e-3))
    refuse("world", "the object's friction must be at least 0.001 for simulate (MuJoCo), got " +
                        formatNumber(plan_.world.object_friction));
  if (!(plan_.world.object_mass > 0.0))
    refuse("world", "the object's mass must be positive, got " + formatNumber(plan_.world.object_mass));
  const TrajectoryData& tr = plan_.trajectory;
  if (tr.size() < 2)
    refuse("plan", "the result file has no trajectory to simulate (status '" + plan_.result.status + "')");
  Impl& impl = *impl_;
  impl.world = detail::buildWorldModel(plan_);
  std::vector<std::string> joints;
  for (const detail::RobotModel& r : impl.world.robots)
    joints.insert(joints.end(), r.joint_names.begin(), r.joint_names.end());
  const auto N = static_cast<Eigen::Index>(tr.size());
  const auto J = static_cast<Eigen::Index>(joints.size());
  if (tr.joint_names != joints || tr.q.rows() != N || tr.q.cols() != J || tr.qd.rows() != N || tr.qd.cols() != J ||
      tr.u.rows() != N || tr.u.cols() != J || tr.object_pose.rows() != N || tr.object_twist.rows() != N ||
      tr.mode.size() != tr.size())
    refuse("plan", "the trajectory does not fit the world's robots (joint names or sizes differ)");
  for (Eigen::Index k = 1; k < N; ++k)
    if (!(tr.t[k] > tr.t[k - 1])) refuse("plan", "the trajectory's times do not increase");
  impl.plan_dt = tr.t[1] - tr.t[0];
  for (std::size_t i = 0; i < plan_.modes.name.size(); ++i) {
    ModeInfo info;
    const std::string& support = i < plan_.modes.support.size() ? plan_.modes.support[i] : std::string();
    for (std::size_t s = 0; s < plan_.world.surfaces.size(); ++s)
      if (plan_.world.surfaces[s].name == support) info.surface = static_cast<int>(s);
    for (std::size_t r = 0; r < plan_.world.robots.size(); ++r)
      if (plan_.world.robots[r].name == support) info.robot = static_cast<int>(r);
    if ((info.surface >= 0) == (info.robot >= 0))
      refuse("plan",
             "mode " + plan_.modes.name[i] + ": its support '" + support + "' is neither a surface nor a robot");
    impl.modes.push_back(info);
  }
  for (std::int32_t m : tr.mode)
    if (m < 0 || static_cast<std::size_t>(m) >= impl.modes.size())
      refuse("plan", "the trajectory names a mode that /modes lacks");

  // The pairs touching at the start are never checked (as the planner and the verifier do).
  std::vector<std::unique_ptr<kinematics::KinematicData>> start_data;
  impl.world.bodies.excludeTouchingAtStart(
      [&](geometry::CollisionScene& scene) {
        for (std::size_t r = 0; r < impl.world.robots.size(); ++r) {
          const detail::RobotModel& rm = impl.world.robots[r];
          kinematics::KinematicData data(*rm.model);
          kinematics::forwardKinematics(*rm.model, data, tr.q.row(0).segment(rm.offset, rm.nq).transpose(),
                                        fromPoseVector(rm.world->base_pose));
          geometry::setRobotPoses(scene, impl.world.bodies.robots[r], data);
        }
        scene.setPose(impl.world.bodies.object, fromPoseVector(tr.object_pose.row(0).transpose()));
      },
      1e-3);

  detail::MjcfOptions mo;
  mo.timestep = options_.timestep;
  mo.duration = tr.t[N - 1] - tr.t[0] + options_.settle + 1.0;
  impl.xml = detail::writeMjcf(plan_, impl.world, mo);

  wrapBoxBoxCollider();
  // Loaded from memory (a file of MuJoCo's virtual file system).
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  const char* name = "dcgplan.xml";
  if (mj_makeEmptyFileVFS(vfs.get(), name, static_cast<int>(impl.xml.size())) != 0)
    refuse("simulate", "MuJoCo's file system refused the model");
  std::memcpy(vfs->filedata[vfs->nfile - 1], impl.xml.data(), impl.xml.size());
  char error[1000] = "";
  impl.model.reset(mj_loadXML(name, vfs.get(), error, sizeof error));
  mj_deleteVFS(vfs.get());
  if (!impl.model) refuse("simulate", std::string("MuJoCo refused the world's model: ") + error);
  const mjModel* m = impl.model.get();

  const auto id = [&](mjtObj type, const std::string& n) {
    const int i = mj_name2id(m, type, n.c_str());
    if (i < 0) throw std::logic_error("simulate: the generated model lacks " + n);
    return i;
  };
  for (const detail::RobotModel& r : impl.world.robots) {
    Impl::RobotIndex ri;
    for (const std::string& j : r.joint_names) {
      const int joint = id(mjOBJ_JOINT, j);
      ri.qpos.push_back(m->jnt_qposadr[joint]);
      ri.dof.push_back(m->jnt_dofadr[joint]);
      ri.actuator.push_back(id(mjOBJ_ACTUATOR, j));
    }
    for (const detail::RobotModel::Mimic& mimic : r.mimics) {
      const int joint = id(mjOBJ_JOINT, mimic.joint);
      ri.mimic_qpos.push_back(m->jnt_qposadr[joint]);
      ri.mimic_dof.push_back(m->jnt_dofadr[joint]);
    }
    ri.site = id(mjOBJ_SITE, r.tool_site);
    ri.weld = id(mjOBJ_EQUALITY, "grasp/" + r.world->name);
    impl.robots.push_back(std::move(ri));
  }
  const std::string object_name = plan_.world.object_name.empty() ? "object" : plan_.world.object_name;
  impl.object_body = id(mjOBJ_BODY, object_name);
  const int free_joint = id(mjOBJ_JOINT, object_name);
  impl.object_qpos = m->jnt_qposadr[free_joint];
  impl.object_dof = m->jnt_dofadr[free_joint];
  impl.geom_body.resize(static_cast<std::size_t>(m->ngeom));
  for (int g = 0; g < m->ngeom; ++g) {
    const char* gname = mj_id2name(m, mjOBJ_GEOM, g);
    at(impl.geom_body, g) = static_cast<geometry::BodyId>(std::strtoul(gname + 1, nullptr, 10));
    if (at(impl.geom_body, g) == impl.world.bodies.object) impl.object_geom = g;
    for (std::size_t r = 0; r < impl.robots.size(); ++r) {
      const auto& gripper = impl.world.bodies.grippers[r];
      if (std::find(gripper.begin(), gripper.end(), at(impl.geom_body, g)) != gripper.end())
        impl.robots[r].gripper_geoms.push_back(g);
    }
  }
  for (const SurfaceWorldData& s : plan_.world.surfaces) {
    const int joint = s.velocity.norm() > 0.0 ? mj_name2id(m, mjOBJ_JOINT, ("belt/" + s.name).c_str()) : -1;
    impl.belt_dof.push_back(joint >= 0 ? m->jnt_dofadr[joint] : -1);
  }
}

Simulation::~Simulation() = default;

const std::string& Simulation::mjcf() const { return impl_->xml; }

Report Simulation::run() const {
  const auto wall_start = std::chrono::steady_clock::now();
  const Impl& impl = *impl_;
  const TrajectoryData& tr = plan_.trajectory;
  const WorldData& world = plan_.world;
  const auto N = static_cast<Eigen::Index>(tr.size());
  // A model of its own: the welds' activity and the holder's contact bits are model fields.
  ModelPtr model_copy(mj_copyModel(nullptr, impl.model.get()));
  mjModel* m = model_copy.get();
  DataPtr data(mj_makeData(m)), reference(mj_makeData(m));
  mjData* d = data.get();
  mjData* ref = reference.get();
  const int nv = m->nv;

  Report report;
  report.plan_duration_s = tr.t[N - 1] - tr.t[0];
  t_drop_phantoms = options_.drop_phantom_contacts;
  report.penetration_tolerance = options_.penetration_tolerance;
  t_phantoms = 0;
  for (const detail::RobotModel& r : impl.world.robots) {
    RobotReport rr;
    rr.name = r.world->name;
    for (int j = 0; j < r.nq; ++j) rr.joints.push_back({at(r.joint_names, j), r.effort[j], 0.0, 0.0, 0.0});
    report.robots.push_back(std::move(rr));
  }

  // The start: the plan's first sample.
  const auto setArms = [&](mjData* target, const Eigen::VectorXd& q, const Eigen::VectorXd* qd) {
    for (std::size_t r = 0; r < impl.robots.size(); ++r) {
      const detail::RobotModel& rm = impl.world.robots[r];
      for (int j = 0; j < rm.nq; ++j) {
        target->qpos[at(impl.robots[r].qpos, j)] = q[rm.offset + j];
        if (qd) target->qvel[at(impl.robots[r].dof, j)] = (*qd)[rm.offset + j];
      }
      for (std::size_t i = 0; i < rm.mimics.size(); ++i) {
        const detail::RobotModel::Mimic& mimic = rm.mimics[i];
        target->qpos[impl.robots[r].mimic_qpos[i]] = mimic.multiplier * q[rm.offset + mimic.coordinate] + mimic.offset;
        if (qd) target->qvel[impl.robots[r].mimic_dof[i]] = mimic.multiplier * (*qd)[rm.offset + mimic.coordinate];
      }
    }
  };
  {
    const Eigen::VectorXd qd0 = tr.qd.row(0).transpose();
    setArms(d, tr.q.row(0).transpose(), &qd0);
  }
  for (int i = 0; i < 7; ++i) d->qpos[impl.object_qpos + i] = tr.object_pose(0, i);
  const Eigen::Matrix3d r0 = fromPoseVector(tr.object_pose.row(0).transpose()).linear();
  const Eigen::Vector3d w0 = r0.transpose() * tr.object_twist.row(0).tail<3>().transpose();  // MuJoCo: body frame
  for (int i = 0; i < 3; ++i) {
    d->qvel[impl.object_dof + i] = tr.object_twist(0, i);
    d->qvel[impl.object_dof + 3 + i] = w0[i];
  }
  const auto driveBelts = [&] {
    for (std::size_t s = 0; s < impl.belt_dof.size(); ++s)
      if (impl.belt_dof[s] >= 0) d->qvel[impl.belt_dof[s]] = world.surfaces[s].velocity.norm();
  };
  driveBelts();
  mj_forward(m, d);

  // Holding: the weld and the contact bits of the holder's gripper (it does not collide with the
  // cube it holds; everything else still collides with both).
  HeldLoadState held(nv);
  const Eigen::Matrix3d cube_inertia = kinematics::boxInertia(world.object_mass, world.object_size);
  int holder = -1;
  const double h = options_.timestep;
  const auto setHolder = [&](int robot) {
    if (holder >= 0) {
      m->eq_active[at(impl.robots, holder).weld] = 0;
      for (int g : at(impl.robots, holder).gripper_geoms) m->geom_contype[g] = m->geom_conaffinity[g] = 1;
      m->geom_contype[impl.object_geom] = m->geom_conaffinity[impl.object_geom] = 1;
    }
    holder = robot;
    held.jacobians_valid = false;
    if (robot < 0) return;
    const Impl::RobotIndex& ri = at(impl.robots, robot);
    const int body1 = m->eq_obj1id[ri.weld];
    const Pose relative = bodyPose(d, body1).inverse() * bodyPose(d, impl.object_body);
    mjtNum* eq = m->eq_data + kWeldData * ri.weld;
    static_assert(mjNEQDATA == kWeldData, "the weld's eq_data layout is MuJoCo 2.2.2's");
    eq[0] = eq[1] = eq[2] = 0.0;  // anchor at the cube's centre
    const Eigen::Quaterniond q(relative.linear());
    eq[3] = relative.translation().x(), eq[4] = relative.translation().y(), eq[5] = relative.translation().z();
    eq[6] = q.w(), eq[7] = q.x(), eq[8] = q.y(), eq[9] = q.z();
    m->eq_active[ri.weld] = 1;
    for (int g : ri.gripper_geoms) m->geom_contype[g] = 2, m->geom_conaffinity[g] = 3;
    m->geom_contype[impl.object_geom] = 4, m->geom_conaffinity[impl.object_geom] = 5;
  };

  // The switch of holder at sample k: a release, then a grasp if the gripper is where the plan
  // has it on the cube.
  const auto switchAt = [&](Eigen::Index k, int robot, double t) {
    if (holder >= 0) {
      report.grasps.push_back({at(world.robots, holder).name, "release", t, 0.0, 0.0, true});
      setHolder(-1);
    }
    if (robot < 0) return;
    const Impl::RobotIndex& ri = at(impl.robots, robot);
    const Pose planned = sitePose(ref, ri.site).inverse() * fromPoseVector(tr.object_pose.row(k).transpose());
    const Pose actual = sitePose(d, ri.site).inverse() * bodyPose(d, impl.object_body);
    GraspEvent e{at(world.robots, robot).name,
                 "grasp",
                 t,
                 (actual.translation() - planned.translation()).norm(),
                 angleOf(planned.linear().transpose() * actual.linear()),
                 false};
    e.engaged = e.offset_m <= options_.grasp_position_tolerance && e.angle_rad <= options_.grasp_angle_tolerance;
    report.grasps.push_back(e);
    if (e.engaged) setHolder(robot);
  };

  // Contact runs per body pair.
  ContactRuns open_runs;

  // The simulated trajectory (at the plan's sample times, then every plan period while settling).
  std::vector<double> rec_t;
  std::vector<Eigen::VectorXd> rec_q, rec_qd;
  std::vector<Eigen::Matrix<double, 7, 1>> rec_pose;
  std::vector<Eigen::Matrix<double, 6, 1>> rec_twist;
  std::vector<std::int32_t> rec_mode;
  const Eigen::Index J = tr.q.cols();
  const auto objectTwist = [&] {
    Eigen::Matrix<double, 6, 1> twist;
    const Eigen::Matrix3d r = bodyPose(d, impl.object_body).linear();
    const Eigen::Vector3d w(d->qvel[impl.object_dof + 3], d->qvel[impl.object_dof + 4], d->qvel[impl.object_dof + 5]);
    twist << d->qvel[impl.object_dof], d->qvel[impl.object_dof + 1], d->qvel[impl.object_dof + 2], r * w;
    return twist;
  };

  const double t0 = tr.t[0];
  const double t_end = tr.t[N - 1] + options_.settle;
  const long steps = static_cast<long>(std::ceil((t_end - t0) / h - 1e-9)) + 1;
  d->time = t0;
  Eigen::MatrixXd full_m(nv, nv);
  Eigen::Index k = -1;  // the plan's sample whose period holds the time
  int planned_holder = -1;
  double next_settle_record = tr.t[N - 1] + impl.plan_dt;
  for (long step = 0; step < steps; ++step) {
    const double t = t0 + static_cast<double>(step) * h;
    d->time = t;
    driveBelts();
    mj_step1(m, d);  // positions, velocities, mass matrix, bias forces and contacts at time t

    // The plan's sample of this time; its mode's holder.
    bool record = false;
    while (k + 1 < N && tr.t[k + 1] <= t + 0.5 * h) {
      ++k;
      record = true;
      const int robot = at(impl.modes, at(tr.mode, k)).robot;
      if (robot != planned_holder) {  // the plan switches holder here (a missed grasp stays missed)
        planned_holder = robot;
        // The reference kinematics at the switch (the planned tool pose).
        setArms(ref, tr.q.row(k).transpose(), nullptr);
        mj_kinematics(m, ref);
        switchAt(k, robot, t);
        mj_step1(m, d);  // the contacts with the new contact bits
      }
    }
    if (record) {  // at one of the plan's samples: the cube against the plan's
      const double error = (Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * impl.object_body) -
                            tr.object_pose.row(k).head<3>().transpose())
                               .norm();
      if (error > report.max_object_error_m) report.max_object_error_m = error, report.object_error_time = t;
    }
    if (k == N - 1 && t >= next_settle_record - 0.5 * h) {
      record = true;
      next_settle_record += impl.plan_dt;
    }

    // The reference: the planned motion (q, qd at the sample, u until the next), held after the end.
    Eigen::VectorXd q_ref(J), qd_ref(J), qdd_ref(J);
    if (k < N - 1) {
      const double s = t - tr.t[k];
      q_ref = tr.q.row(k).transpose() + s * tr.qd.row(k).transpose() + 0.5 * s * s * tr.u.row(k).transpose();
      qd_ref = tr.qd.row(k).transpose() + s * tr.u.row(k).transpose();
      qdd_ref = tr.u.row(k).transpose();
    } else {
      q_ref = tr.q.row(N - 1).transpose();
      qd_ref.setZero();
      qdd_ref.setZero();
    }
    setArms(ref, q_ref, nullptr);
    mj_kinematics(m, ref);

    // Computed torque with MuJoCo's mass matrix and bias forces, PD on the error, saturated.
    mj_fullM(m, full_m.data(), d->qM);  // symmetric: its row-major fill reads the same column-major
    for (std::size_t r = 0; r < impl.robots.size(); ++r) {
      const detail::RobotModel& rm = impl.world.robots[r];
      const Impl::RobotIndex& ri = impl.robots[r];
      RobotReport& rr = report.robots[r];
      Eigen::VectorXd a(rm.nq);
      for (int j = 0; j < rm.nq; ++j) {
        const int dof = at(ri.dof, j);
        const double e = q_ref[rm.offset + j] - d->qpos[at(ri.qpos, j)];
        const double ed = qd_ref[rm.offset + j] - d->qvel[dof];
        a[j] = qdd_ref[rm.offset + j] + options_.kp * e + options_.kd * ed;
      }
      const Eigen::VectorXd payload = static_cast<int>(r) == holder
                                          ? heldLoad(m, d, ri.dof, impl.object_body, m->eq_obj1id[ri.weld], a,
                                                     world.object_mass, cube_inertia, h, held)
                                          : Eigen::VectorXd::Zero(rm.nq);
      for (int i = 0; i < rm.nq; ++i) {
        const int di = at(ri.dof, i);
        double tau = d->qfrc_bias[di] + payload[i];
        double feedforward = tau;  // the plan's own torque: no feedback on the error
        for (int j = 0; j < rm.nq; ++j) {
          const double mij = full_m(di, at(ri.dof, j));
          tau += mij * a[j];
          feedforward += mij * qdd_ref[rm.offset + j];
        }
        // Mimic joints have no motor: their joint's accelerates them (times the multiplier) and
        // carries their load through the equality, so its torque gathers their rows as well.
        const auto mimicRow = [&](int dof, const Eigen::VectorXd& acceleration, int offset) {
          double sum = 0.0;
          for (std::size_t mimic = 0; mimic < rm.mimics.size(); ++mimic)
            sum += full_m(dof, ri.mimic_dof[mimic]) * rm.mimics[mimic].multiplier *
                   acceleration[offset + rm.mimics[mimic].coordinate];
          return sum;
        };
        if (!rm.mimics.empty()) {
          tau += mimicRow(di, a, 0);
          feedforward += mimicRow(di, qdd_ref, rm.offset);
          for (std::size_t mk = 0; mk < rm.mimics.size(); ++mk) {
            if (rm.mimics[mk].coordinate != i) continue;
            const int dm = ri.mimic_dof[mk];
            double row = d->qfrc_bias[dm] + mimicRow(dm, a, 0),
                   row_feedforward = d->qfrc_bias[dm] + mimicRow(dm, qdd_ref, rm.offset);
            for (int j = 0; j < rm.nq; ++j) {
              const double mmj = full_m(dm, at(ri.dof, j));
              row += mmj * a[j];
              row_feedforward += mmj * qdd_ref[rm.offset + j];
            }
            tau += rm.mimics[mk].multiplier * row;
            feedforward += rm.mimics[mk].multiplier * row_feedforward;
          }
        }
        JointTorque& jt = at(rr.joints, i);
        if (std::isfinite(jt.limit) && jt.limit > 0.0)
          jt.max_feedforward_ratio = std::max(jt.max_feedforward_ratio, std::abs(feedforward) / jt.limit);
        if (std::abs(tau) > jt.max_abs) {
          jt.max_abs = std::abs(tau);
          jt.max_ratio = std::isfinite(jt.limit) && jt.limit > 0.0 ? jt.max_abs / jt.limit : 0.0;
          jt.time = t;
        }
        const double limit = rm.effort[i];
        d->ctrl[at(ri.actuator, i)] = std::isfinite(limit) ? std::clamp(tau, -limit, limit) : tau;
      }
      const double error = (Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * ri.site) -
                            Eigen::Map<const Eigen::Vector3d>(ref->site_xpos + 3 * ri.site))
                               .norm();
      if (error > rr.max_tracking_error_m) {
        rr.max_tracking_error_m = error;
        rr.tracking_error_time = t;
      }
    }

    // Contacts between bodies the plan keeps apart.
    const ModeInfo& mode = at(impl.modes, at(tr.mode, k));
    scanContacts(d, impl.geom_body, impl.world.bodies, mode, options_.penetration_tolerance, step, t, open_runs,
                 report);

    // Slip on a moving surface the plan has the cube resting on.
    if (mode.surface >= 0 && holder < 0 && at(impl.belt_dof, mode.surface) >= 0) {
      const Eigen::Vector3d v(d->qvel[impl.object_dof], d->qvel[impl.object_dof + 1], d->qvel[impl.object_dof + 2]);
      // Along the surface: the cube's settling onto it (a step of gravity at the start) is no slip.
      const SurfaceWorldData& surface = at(world.surfaces, mode.surface);
      const Eigen::Vector3d normal = fromPoseVector(surface.pose).linear().col(2);
      const Eigen::Vector3d relative = v - surface.velocity;
      const double slip = (relative - relative.dot(normal) * normal).norm();
      if (slip > report.max_slip_speed_mps) report.max_slip_speed_mps = slip, report.slip_time = t;
    }

    if (record && options_.record) {
      rec_t.push_back(t);
      Eigen::VectorXd q(J), qd(J);
      for (std::size_t r = 0; r < impl.robots.size(); ++r) {
        const detail::RobotModel& rm = impl.world.robots[r];
        for (int j = 0; j < rm.nq; ++j) {
          q[rm.offset + j] = d->qpos[at(impl.robots[r].qpos, j)];
          qd[rm.offset + j] = d->qvel[at(impl.robots[r].dof, j)];
        }
      }
      rec_q.push_back(q);
      rec_qd.push_back(qd);
      Eigen::Matrix<double, 7, 1> pose;
      for (int i = 0; i < 7; ++i) pose[i] = d->qpos[impl.object_qpos + i];
      rec_pose.push_back(pose);
      rec_twist.push_back(objectTwist());
      rec_mode.push_back(at(tr.mode, k));
    }
    if (step + 1 < steps) mj_step2(m, d);
    ++report.steps;
  }
  report.simulated_s = t_end - t0;
  report.phantom_contacts_dropped = t_phantoms;

  judgeEnd(d, impl.object_body, impl.object_qpos, impl.object_dof, tr, world, options_,
           holder >= 0 ? at(world.robots, holder).name : std::string(), report);

  summarise(options_, report);

  if (options_.record) {
    ResultFile out = plan_;
    out.tree.reset();
    out.execution.reset();
    out.info.command_line = options_.command_line;
    out.info.created_utc = plan_.info.created_utc;
    TrajectoryData& st = out.trajectory;
    const auto n = static_cast<Eigen::Index>(rec_t.size());
    st.resize(n, J);
    for (Eigen::Index i = 0; i < n; ++i) {
      const auto si = static_cast<std::size_t>(i);
      st.t[i] = rec_t[si];
      st.q.row(i) = rec_q[si].transpose();
      st.qd.row(i) = rec_qd[si].transpose();
      if (i + 1 < n)
        st.u.row(i) = ((rec_qd[si + 1] - rec_qd[si]) / (rec_t[si + 1] - rec_t[si])).transpose();
      else
        st.u.row(i).setZero();
      st.object_pose.row(i) = rec_pose[si].transpose();
      st.object_twist.row(i) = rec_twist[si].transpose();
      st.mode[si] = rec_mode[si];
    }
    out.result.status = report.ok() ? "solved" : "failed";
    out.result.execution_time_s = report.ok() ? report.simulated_s : std::numeric_limits<double>::quiet_NaN();
    report.trajectory = std::move(out);
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  return report;
}

std::string reportJson(const Report& r) {
  using json = nlohmann::ordered_json;
  const auto pose = [](const Eigen::Matrix<double, 7, 1>& p) { return std::vector<double>(p.data(), p.data() + 7); };
  json out;
  out["goal_reached"] = r.goal_reached;
  out["goal_detail"] = r.goal_detail;
  out["ok"] = r.ok();
  out["failures"] = r.failures;
  out["max_torque_ratio"] = r.max_torque_ratio;
  out["max_feedforward_torque_ratio"] = r.max_feedforward_torque_ratio;
  out["max_tracking_error_m"] = r.max_tracking_error_m;
  out["robots"] = json::array();
  for (const RobotReport& rr : r.robots) {
    json robot{{"name", rr.name},
               {"max_torque_ratio", rr.max_torque_ratio},
               {"max_feedforward_torque_ratio", rr.max_feedforward_torque_ratio},
               {"max_tracking_error_m", rr.max_tracking_error_m},
               {"tracking_error_time", rr.tracking_error_time},
               {"joints", json::array()}};
    for (const JointTorque& jt : rr.joints)
      robot["joints"].push_back({{"joint", jt.joint},
                                 {"limit", std::isfinite(jt.limit) ? json(jt.limit) : json(nullptr)},
                                 {"max_abs", jt.max_abs},
                                 {"max_ratio", jt.max_ratio},
                                 {"max_feedforward_ratio", jt.max_feedforward_ratio},
                                 {"time", jt.time}});
    out["robots"].push_back(robot);
  }
  out["contacts"] = json::array();
  for (const Contact& c : r.contacts)
    out["contacts"].push_back({{"bodies", {c.body_a, c.body_b}},
                               {"time", c.time},
                               {"depth", c.depth},
                               {"t_first", c.t_first},
                               {"t_last", c.t_last}});
  out["contacts_left_off"] = r.contacts_left_off;
  out["max_penetration_m"] = r.max_penetration_m;
  out["max_penetration_bodies"] = r.max_penetration_bodies;
  out["max_penetration_time"] = r.max_penetration_time;
  out["grasps"] = json::array();
  for (const GraspEvent& g : r.grasps)
    out["grasps"].push_back({{"robot", g.robot},
                             {"kind", g.kind},
                             {"time", g.time},
                             {"offset_m", g.offset_m},
                             {"angle_rad", g.angle_rad},
                             {"engaged", g.engaged}});
  out["max_object_error_m"] = r.max_object_error_m;
  out["object_error_time"] = r.object_error_time;
  out["max_slip_speed_mps"] = r.max_slip_speed_mps;
  out["slip_time"] = r.slip_time;
  out["final_object_pose"] = pose(r.final_object_pose);
  out["planned_final_object_pose"] = pose(r.planned_final_object_pose);
  out["final_object_error_m"] = r.final_object_error_m;
  out["final_tilt_deg"] = r.final_tilt_rad * 180.0 / M_PI;
  out["final_speed_mps"] = r.final_speed_mps;
  out["final_held"] = r.final_held;
  out["phantom_contacts_dropped"] = r.phantom_contacts_dropped;
  out["plan_duration_s"] = r.plan_duration_s;
  out["simulated_s"] = r.simulated_s;
  out["steps"] = r.steps;
  out["seconds"] = r.seconds;
  return out.dump();
}

std::string reportText(const Report& r, const std::string& file) {
  std::string out;
  out += fmt::format("{}: {} (MuJoCo {}, {:.2f} s simulated in {:.2f} s)\n", file.c_str(),
                     r.ok() ? "physics agrees with the plan" : "physics disagrees with the plan", mj_versionString(),
                     r.simulated_s, r.seconds);
  out += fmt::format("  goal        {}: {}\n", r.goal_reached ? "reached" : "NOT reached", r.goal_detail.c_str());
  for (const RobotReport& rr : r.robots) {
    const JointTorque* worst = nullptr;
    for (const JointTorque& jt : rr.joints)
      if (!worst || jt.max_ratio > worst->max_ratio) worst = &jt;
    out += fmt::format(
        "  robot {:<5} max |tau|/tau_max {:.2f} ({}, {:.1f} N m at {:.2f} s; the plan's alone {:.2f}), tool tracking "
        "error {:.1f} mm\n",
        rr.name.c_str(), rr.max_torque_ratio, worst ? worst->joint.c_str() : "-", worst ? worst->max_abs : 0.0,
        worst ? worst->time : 0.0, rr.max_feedforward_torque_ratio, rr.max_tracking_error_m * 1e3);
  }
  out += fmt::format(
      "  contacts    {} deeper than {:.1f} mm between bodies the plan keeps apart (deepest of any: {:.2f} mm{}{})\n",
      r.contacts.size() + r.contacts_left_off, r.penetration_tolerance * 1e3, r.max_penetration_m * 1e3,
      r.max_penetration_bodies.empty() ? "" : ", ", r.max_penetration_bodies.c_str());
  for (std::size_t i = 0; i < r.contacts.size() && i < 5; ++i) {
    const Contact& c = r.contacts[i];
    out += fmt::format("    {} | {}: {:.1f} mm at {:.2f} s ({:.2f}..{:.2f} s)\n", c.body_a.c_str(), c.body_b.c_str(),
                       c.depth * 1e3, c.time, c.t_first, c.t_last);
  }
  for (const GraspEvent& g : r.grasps) {
    if (g.kind != "grasp") continue;
    out +=
        fmt::format("  grasp       {} at {:.2f} s: cube {:.1f} mm / {:.1f} deg from the plan's grasp{}\n",
                    g.robot.c_str(), g.time, g.offset_m * 1e3, g.angle_rad * 180.0 / M_PI, g.engaged ? "" : ", MISSED");
  }
  if (r.max_slip_speed_mps > 0.0) {
    out += fmt::format("  slip        {:.1f} mm/s along the moving surface (at {:.2f} s)\n", r.max_slip_speed_mps * 1e3,
                       r.slip_time);
  }
  const auto& p = r.final_object_pose;
  out += fmt::format(
      "  cube        at most {:.1f} mm from the plan (at {:.2f} s); ends at ({:.3f}, {:.3f}, {:.3f}), {:.1f} mm from "
      "the "
      "plan's end, tilted {:.1f} deg\n",
      r.max_object_error_m * 1e3, r.object_error_time, p[0], p[1], p[2], r.final_object_error_m * 1e3,
      r.final_tilt_rad * 180.0 / M_PI);
  if (r.phantom_contacts_dropped > 0) {
    out += fmt::format("  MuJoCo      {} phantom box-box contacts dropped (docs/simulate.md)\n",
                       r.phantom_contacts_dropped);
  }
  std::string failures;
  for (const std::string& f : r.failures) failures += (failures.empty() ? "" : ", ") + f;
  out += "  failed      " + (failures.empty() ? std::string("none") : failures) + "\n";
  return out;
}

}  // namespace dcgplan::simulate
