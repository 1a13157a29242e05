#pragma once
// The joint torques a stored trajectory asks of its robots: τ = M(q) u + h(q, q̇) at every sample
// (kinematics/dynamics.hpp), the object's mass on the tool of the robot that holds it in the
// sample's mode. A plan hands the object over from one sample to the next, so each sample has one
// holder and it carries the whole object. For `dcgplan verify` (the torque_limit check) and
// `dcgplan info` (max_torque_ratio).

#include <memory>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"

namespace dcgplan::verify {

struct JointTorquePeak {
  std::string joint;    // "robot/joint"
  double limit = 0.0;   // τ_max (N m; +inf when the file gives none)
  double torque = 0.0;  // the τ of largest |τ| / τ_max
  double ratio = 0.0;   // |τ| / τ_max there
  double t = 0.0;       // when
};

struct RobotTorques {
  std::string robot;
  bool computed = false;  // false: the robot's URDF has no inertials (see `reason`)
  std::string reason;
  std::vector<JointTorquePeak> joints;
  double maxRatio() const;  // largest over the joints (0 when not computed)
};

// Torques sample by sample. Builds the robots' models from the stored URDF text; throws
// InputError when that fails.
class TorqueProfile {
 public:
  explicit TorqueProfile(const ResultFile& file);
  ~TorqueProfile();
  TorqueProfile(TorqueProfile&&) noexcept;

  // The torques of robot `r` at sample k (size nq; empty when its torques are not computed), and
  // the peaks updated with them.
  const Eigen::VectorXd& at(long k, int r);
  const std::vector<RobotTorques>& peaks() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// The peaks over all samples of the file's trajectory.
std::vector<RobotTorques> torquePeaks(const ResultFile& file);
// The same, or none when the file has no trajectory or its robots cannot be rebuilt here (a mesh
// of the stored URDF missing on this machine: `why` then says so).
std::vector<RobotTorques> torquePeaksOrNone(const ResultFile& file, std::string* why = nullptr);
// The largest |τ|/τ_max over the robots whose torques are computed; NaN when there are none.
double maxTorqueRatio(const std::vector<RobotTorques>& peaks);

}  // namespace dcgplan::verify
