#pragma once
// The grasp constraint of a transition into a grasp mode: the tool frame at the grasp pose on the
// target face, through slacks (six rows, one per pose coordinate),
//   J_t u_taker - J_d u_holder - s = -Kp e - Kd ė - J̇_t q̇ + a_d,
// in two approach phases (docs/planner.md, "Grasps"): first to the pre-grasp pose, farther out
// along the face normal, then straight in; moving fingers then close on the cube, the tool held
// at the grasp pose, in a third. In a hand-over the target moves with the holder's
// gripper (J_d, a_d); on a belt with the cube.

#include "constraint_model.hpp"
#include "dcgplan/control/grasp.hpp"

namespace dcgplan::control {

struct GraspPoseData : ConstraintData {
  GraspPoseData(int joints, int taker_joints, int holder_joints)
      : taker_jacobian(6, taker_joints), holder_jacobian(6, holder_joints), rows(6, joints),
        fingers(Eigen::VectorXd::Zero(joints)) {}
  int phase = 0;               // 0: towards the pre-grasp pose, 1: the final approach, 2: closing
  Vector6d error, error_rate;  // tool pose minus target pose (position, rotation vector) and rate
  Vector6d rhs;                // the rows' right-hand sides
  kinematics::Matrix6Xd taker_jacobian, holder_jacobian;
  Eigen::MatrixXd rows;     // 6 x J: the rows' input coefficients
  Vector6d drift;           // the error's second derivative at u = 0
  Eigen::VectorXd fingers;  // moving fingers closed on the cube (their entries only)
};

class GraspPose final : public ModelWithData<GraspPoseData, TargetConstraint> {
 public:
  // The grasp for the transition from `state` into grasp mode `to_mode`, or why there is none:
  // kNoGrasp (no free face pair fits), kUnreachable (fail-fast: the pose is out of reach).
  static std::unique_ptr<GraspPose> make(const System& system, Worker::Impl& worker, const State& state, int to_mode,
                                         const ControllerParameters& params, Outcome& failure);

  int slackCount() const override { return 6; }
  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  void calc(const StepContext& context, ConstraintData& data) const override;
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override;
  TargetAssessment assess(const StepContext& context, ConstraintData& data) const override;
  void enter(const StepContext& context, State& state) const override;
  void moveFingers(const StepContext& context, const ConstraintData& data, Eigen::VectorXd& setpoint) const override;
  // The tool's position error and rotation vector. In a hand-over the rate's rotation is
  // ω_t - ω_d, the derivative of log(R_t R_dᵀ) only where the two frames agree: no rotation value.
  ResidualTerms residualTerms(const StepContext& context, const ConstraintData& data) const override;

 private:
  GraspPose(int to_mode, int face, int taker, int holder, const GraspChoice& choice)
      : to_mode_(to_mode), face_(face), taker_(taker), holder_(holder), choice_(choice) {}

  // Moving fingers: how far the taker's are from closed on the cube, and how fast they move.
  System::FingerOffset fingerOffset(const StepContext& context, GraspPoseData& data) const;

  int to_mode_;
  int face_;            // the palm's face
  int taker_;           // the robot that grasps
  int holder_;          // the robot that holds the cube now (a hand-over), -1 when it rests on a surface
  GraspChoice choice_;  // the tool frame in the object frame and where the tool sits
};

}  // namespace dcgplan::control
