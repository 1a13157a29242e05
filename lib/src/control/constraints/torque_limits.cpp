#include "torque_limits.hpp"

#include <cmath>
#include "dcgplan/core/index.hpp"

namespace dcgplan::control {

std::unique_ptr<ConstraintData> TorqueLimits::createData(const System& system) const {
  auto data = std::make_unique<TorqueLimitsData>();
  for (const RobotSystem& robot : system.robots()) data->dynamics.emplace_back(*robot.model);
  return data;
}

void TorqueLimits::calc(const StepContext& context, ConstraintData& d) const {
  TorqueLimitsData& data = this->data(d);
  const System& system = context.system;
  const int holder = system.robotOfMode(context.state.mode);
  const ObjectSpec& object = system.scenario().object;
  for (int r = 0; r < static_cast<int>(system.robots().size()); ++r) {
    const RobotSystem& robot = system.robot(r);
    const kinematics::KinematicData& kinematics = at(context.evaluation.kinematics, r);
    kinematics::DynamicsData& dynamics = at(data.dynamics, r);
    const kinematics::Payload payload =
        r == holder ? kinematics::heldPayload(robot.tool_link, object.mass, system.objectInertia(), context.state.grasp)
                    : kinematics::Payload{};
    kinematics::massMatrix(*robot.model, kinematics, dynamics, &payload);
    kinematics::biasTorques(*robot.model, kinematics, dynamics, kinematics::kStandardGravity, &payload);
  }
}

void TorqueLimits::addToQp(const StepContext& context, ConstraintData& d, StepQp& qp) const {
  const TorqueLimitsData& data = this->data(d);
  const System& system = context.system;
  for (std::size_t r = 0; r < system.robots().size(); ++r) {
    const RobotSystem& robot = system.robots()[r];
    const kinematics::DynamicsData& dynamics = data.dynamics[r];
    const Eigen::VectorXd& effort = robot.spec->effort_limit;
    const double kept = 1.0 - context.params.torque_margin;
    const auto amax = system.accelerationLimit().segment(robot.offset, robot.nq);
    for (int i = 0; i < robot.nq; ++i) {
      const double limit = kept * effort[i];
      // The bounds keep every |u_j| within its acceleration limit, so a joint whose torque stays
      // within its limit for every such u needs no row: |h_i| + Σ_j |M_ij| a_j ≤ τ_i.
      if (std::abs(dynamics.tau[i]) + dynamics.mass_matrix.row(i).cwiseAbs().dot(amax) <= limit) continue;
      const int row = qp.addRow();
      qp.A.row(row).segment(robot.offset, robot.nq) = dynamics.mass_matrix.row(i);
      qp.lA[row] = -limit - dynamics.tau[i];
      qp.uA[row] = limit - dynamics.tau[i];
    }
  }
}

}  // namespace dcgplan::control
