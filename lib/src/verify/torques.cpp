#include "dcgplan/verify/torques.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <cmath>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/kinematics/dynamics.hpp"
#include "stored_model.hpp"

namespace dcgplan::verify {

double RobotTorques::maxRatio() const {
  double ratio = 0.0;
  for (const JointTorquePeak& j : joints) ratio = std::max(ratio, j.ratio);
  return ratio;
}

namespace detail {

struct RobotDynamics {
  std::unique_ptr<kinematics::KinematicModel> model;
  std::unique_ptr<kinematics::KinematicData> kinematics;
  std::unique_ptr<kinematics::DynamicsData> dynamics;
  Pose base = Pose::Identity();
  int offset = 0, tool_link = -1;
  Eigen::VectorXd limit, none;
};

}  // namespace detail

using detail::RobotDynamics;

struct TorqueProfile::Impl {
  const ResultFile& file;
  std::vector<RobotDynamics> robots;
  std::vector<RobotTorques> peaks;
  std::vector<int> holder;  // per mode: robot index, -1 when resting
  Eigen::Matrix3d object_inertia = Eigen::Matrix3d::Zero();
};

TorqueProfile::TorqueProfile(const ResultFile& file) : impl_(std::make_unique<Impl>(Impl{file, {}, {}, {}, {}})) {
  const WorldData& world = file.world;
  int offset = 0;
  for (const RobotWorldData& rw : world.robots) {
    RobotDynamics r;
    r.model = std::make_unique<kinematics::KinematicModel>(storedModel(rw));
    r.kinematics = std::make_unique<kinematics::KinematicData>(*r.model);
    r.base = fromPoseVector(rw.base_pose);
    r.offset = offset;
    offset += r.model->nq();
    r.tool_link = r.model->findLink(rw.tool_link).value_or(-1);
    r.limit =
        rw.effort_limit.size() == r.model->nq() ? rw.effort_limit : Eigen::VectorXd::Constant(r.model->nq(), INFINITY);
    RobotTorques peak;
    peak.robot = rw.name;
    peak.computed = r.model->hasInertia();
    if (peak.computed) {
      r.dynamics = std::make_unique<kinematics::DynamicsData>(*r.model);
      for (int j = 0; j < r.model->nq(); ++j)
        peak.joints.push_back({rw.name + "/" + dcgplan::at(r.model->jointNames(), j), r.limit[j]});
    } else {
      peak.reason = "its URDF has no <inertial> for every moving link";
    }
    impl_->peaks.push_back(std::move(peak));
    impl_->robots.push_back(std::move(r));
  }
  for (const std::string& support : file.modes.support) {
    int holder = -1;
    for (std::size_t r = 0; r < world.robots.size(); ++r)
      if (world.robots[r].name == support) holder = static_cast<int>(r);
    impl_->holder.push_back(holder);
  }
  impl_->object_inertia = kinematics::boxInertia(world.object_mass, world.object_size);
}

TorqueProfile::~TorqueProfile() = default;
TorqueProfile::TorqueProfile(TorqueProfile&&) noexcept = default;

const std::vector<RobotTorques>& TorqueProfile::peaks() const { return impl_->peaks; }

const Eigen::VectorXd& TorqueProfile::at(long k, int index) {
  RobotDynamics& r = impl_->robots.at(static_cast<std::size_t>(index));
  if (!r.dynamics) return r.none;
  const TrajectoryData& tr = impl_->file.trajectory;
  const int n = r.model->nq();
  kinematics::forwardKinematics(*r.model, *r.kinematics, tr.q.row(k).segment(r.offset, n).transpose(),
                                tr.qd.row(k).segment(r.offset, n).transpose(), r.base);
  kinematics::Payload payload;
  const std::int32_t mode = dcgplan::at(tr.mode, k);
  if (mode >= 0 && static_cast<std::size_t>(mode) < impl_->holder.size() && dcgplan::at(impl_->holder, mode) == index &&
      r.tool_link >= 0) {
    const Eigen::Matrix<double, 7, 1> v = tr.object_pose.row(k).transpose();
    const Pose grasp = dcgplan::at(r.kinematics->link_pose, r.tool_link).inverse() * fromPoseVector(v);
    payload = kinematics::heldPayload(r.tool_link, impl_->file.world.object_mass, impl_->object_inertia, grasp);
  }
  kinematics::inverseDynamics(*r.model, *r.kinematics, *r.dynamics, tr.u.row(k).segment(r.offset, n).transpose(),
                              kinematics::kStandardGravity, &payload);
  RobotTorques& peak = dcgplan::at(impl_->peaks, index);
  for (int j = 0; j < n; ++j) {
    JointTorquePeak& p = dcgplan::at(peak.joints, j);
    const double tau = r.dynamics->tau[j];
    const double ratio = std::abs(tau) / p.limit;
    if (ratio > p.ratio || (std::isnan(ratio) && !std::isnan(p.ratio))) {
      p.ratio = ratio;
      p.torque = tau;
      p.t = tr.t[k];
    }
  }
  return r.dynamics->tau;
}

std::vector<RobotTorques> torquePeaks(const ResultFile& file) {
  TorqueProfile profile(file);
  const long n = static_cast<long>(file.trajectory.size());
  const bool sized = file.trajectory.q.rows() == n && file.trajectory.qd.rows() == n && file.trajectory.u.rows() == n &&
                     file.trajectory.object_pose.rows() == n && static_cast<long>(file.trajectory.mode.size()) == n;
  for (long k = 0; sized && k < n; ++k)
    for (int r = 0; r < static_cast<int>(file.world.robots.size()); ++r) profile.at(k, r);
  return profile.peaks();
}

std::vector<RobotTorques> torquePeaksOrNone(const ResultFile& file, std::string* why) {
  if (file.trajectory.size() == 0) return {};
  try {
    return torquePeaks(file);
  } catch (const InputError& e) {
    if (why) *why = e.what();
    return {};
  }
}

double maxTorqueRatio(const std::vector<RobotTorques>& peaks) {
  double ratio = NAN;
  for (const RobotTorques& robot : peaks)
    if (robot.computed) ratio = std::isnan(ratio) ? robot.maxRatio() : std::max(ratio, robot.maxRatio());
  return ratio;
}

}  // namespace dcgplan::verify
