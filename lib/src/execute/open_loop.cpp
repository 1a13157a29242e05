// The open loop: the planned joint accelerations replayed from the true start, the joints keeping
// their start offset; the cube changes support only where the true cube is where the plan had it.
#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "dcgplan/verify/verify.hpp"
#include "motion.hpp"
#include "trial.hpp"

namespace dcgplan::execute::detail {

namespace {

double degrees(double radians) { return radians * 180.0 / std::numbers::pi; }

class OpenLoop {
 public:
  OpenLoop(const PlanContext& context, const TrialWorld& world)
      : plan_(context.plan), controllers_(context.controllers), params_(world.system.scenario().controller),
        system_(world.system), kinematics_(world.system), nominal_(world.system), offset_(world.start_offset),
        state_(world.start), holder_(world.system.robotOfMode(world.start.mode)) {}

  Motion run() {
    const TrajectoryData& planned = plan_.trajectory;
    for (std::size_t i = 0; i < planned.size() && !motion_.failed(); ++i) {
      const auto row = static_cast<Eigen::Index>(i);
      if (i > 0)
        advanceTo(row);
      else
        kinematics_.update(state_.q, state_.qd);
      const int mode = planned.mode[i];
      if (mode != state_.mode) {
        const bool changed = system_.robotOfMode(mode) >= 0 ? take(row, mode) : release(row, mode);
        if (!changed) break;
      }
      motion_.executed.samples.push_back(control::sampleOf(state_, planned.u.row(row).transpose()));
    }
    const PlanData& p = plan_.plan;  // the plan's controllers, as planned: open loop runs no controller of its own
    for (std::size_t k = 0; k < p.kind.size(); ++k)
      motion_.executed.controllers.push_back({controllers_[k], p.from_mode[k], p.to_mode[k],
                                              p.t_start[static_cast<Eigen::Index>(k)],
                                              p.t_end[static_cast<Eigen::Index>(k)]});
    return std::move(motion_);
  }

 private:
  // The arms at the plan's sample `row` plus their start offset; the cube with its holder or surface.
  void advanceTo(Eigen::Index row) {
    const TrajectoryData& planned = plan_.trajectory;
    state_.q = planned.q.row(row).transpose() + offset_;
    state_.qd = planned.qd.row(row).transpose();
    const double dt = planned.t[row] - state_.t;
    state_.t = planned.t[row];
    kinematics_.update(state_.q, state_.qd);
    if (holder_ >= 0)
      kinematics_.held(holder_, state_.grasp, state_);
    else
      rideSurface(system_, dt, state_);
  }

  // A grasp or hand-over into `mode`: the taker's tool must be within the switch tolerances of where
  // the plan's tool held the cube.
  bool take(Eigen::Index row, int mode) {
    const TrajectoryData& planned = plan_.trajectory;
    const int taker = system_.robotOfMode(mode);
    nominal_.update(planned.q.row(row).transpose(), planned.qd.row(row).transpose());
    const Pose planned_grasp =
        nominal_.tool(taker).inverse() * fromPoseVector(planned.object_pose.row(row).transpose());
    const Pose true_grasp = kinematics_.tool(taker).inverse() * state_.object_pose;
    const double dp = (true_grasp.translation() - planned_grasp.translation()).norm();
    const double da = Eigen::AngleAxisd(true_grasp.linear() * planned_grasp.linear().transpose()).angle();
    if (dp > params_.switch_position_tolerance || da > params_.switch_angle_tolerance) {
      motion_.fail("missed_grasp", system_.graph().mode(mode).name + " at t = " + std::to_string(state_.t) +
                                       " s: the gripper is " + std::to_string(dp * 1000) + " mm / " +
                                       std::to_string(degrees(da)) + " deg from where it grasps the cube");
      return false;
    }
    state_.grasp = true_grasp;
    state_.mode = mode;
    holder_ = taker;
    kinematics_.held(holder_, state_.grasp, state_);
    return true;
  }

  // A placement into `mode`: released where it is, the cube must rest on the surface as planned,
  // within the settling the verifier allows; it settles flat onto the surface.
  bool release(Eigen::Index row, int mode) {
    const verify::Options tolerances;
    const Pose planned_object = fromPoseVector(plan_.trajectory.object_pose.row(row).transpose());
    const SurfaceSpec& surface = system_.surface(system_.surfaceOfMode(mode));
    const Eigen::Vector3d normal = surface.pose.linear().col(2);
    const double dh = normal.dot(state_.object_pose.translation() - planned_object.translation());
    const Eigen::Vector3d down =
        planned_object.linear().transpose() * -normal;  // the face down in the plan, in the cube
    const double tilt = std::acos(std::clamp((state_.object_pose.linear() * down).dot(-normal), -1.0, 1.0));
    if (std::abs(dh) > tolerances.release_settle_position_tolerance ||
        tilt > tolerances.release_settle_angle_tolerance) {
      motion_.fail("dropped", "released onto " + surface.name + " at t = " + std::to_string(state_.t) + " s " +
                                  std::to_string(dh * 1000) + " mm above its resting height, tilted " +
                                  std::to_string(degrees(tilt)) + " deg");
      return false;
    }
    state_.object_pose.translation() -= dh * normal;
    state_.object_pose.linear() =
        Eigen::Quaterniond::FromTwoVectors(state_.object_pose.linear() * down, -normal).toRotationMatrix() *
        state_.object_pose.linear();
    state_.object_twist << surface.velocity, Eigen::Vector3d::Zero();
    state_.mode = mode;
    holder_ = -1;
    return true;
  }

  const ResultFile& plan_;
  const std::vector<control::Controller>& controllers_;
  const ControllerParameters& params_;
  const control::System& system_;
  Kinematics kinematics_, nominal_;  // the true arms, the planned ones
  Eigen::VectorXd offset_;
  control::State state_;
  int holder_;
  Motion motion_;
};

}  // namespace

Motion replayOpenLoop(const PlanContext& context, const TrialWorld& world) { return OpenLoop(context, world).run(); }

}  // namespace dcgplan::execute::detail
