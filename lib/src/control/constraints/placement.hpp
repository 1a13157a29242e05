#pragma once
// The placement constraint of a transition from a grasp onto a surface (docs/planner.md): through
// six slacks, PD rows bring the target face's height above the surface and its tilt to zero while
// the in-plane velocity (relative to a belt's) and the yaw rate are damped. The cube must already
// be over the surface and face roughly down when it starts. Moving fingers open, the cube held at
// rest on the surface, before the mode switches (a second phase).

#include "constraint_model.hpp"

namespace dcgplan::control {

struct PlacementData : ConstraintData {
  PlacementData(int joints, int holder_joints)
      : holder_jacobian(6, holder_joints), fingers(Eigen::VectorXd::Zero(joints)) {}
  int phase = 0;  // 0: the cube put down, 1: moving fingers open
  // Residual and rates (m, rad, m/s, rad/s).
  double height = 0.0;                                 // of the target face above the surface
  Eigen::Vector2d tilt = Eigen::Vector2d::Zero();      // face normal × surface normal, in-plane
  Eigen::Vector3d velocity = Eigen::Vector3d::Zero();  // in-plane relative to the surface, then normal
  Eigen::Vector3d angular = Eigen::Vector3d::Zero();   // tilt rate (2), then yaw rate
  // What the rows are made of.
  kinematics::Matrix6Xd holder_jacobian;  // of the cube's centre on the holder's tool link
  Vector6d bias;
  Eigen::Vector3d n, t1, t2;  // surface normal and in-plane axes
  Eigen::Matrix3d M;          // d(n × m)/dω
  Eigen::Vector3d c, c_dot, c_bias, v, omega, v_rel;
  Eigen::VectorXd fingers;  // moving fingers open (their entries only)
};

class Placement final : public ModelWithData<PlacementData, TargetConstraint> {
 public:
  // The placement from `state` (a grasp mode) into surface mode `to_mode`, or why there is none:
  // kNoGrasp (the fingers would be under the cube), kHopeless (the cube is not over the surface,
  // or with fail-fast, its face is tilted more than kMaxPlacementTilt from facing down or the hand
  // would end inside the surface).
  static std::unique_ptr<Placement> make(const System& system, const State& state, int to_mode,
                                         const ControllerParameters& params, Outcome& failure);

  int surfaceTouched() const override { return surface_; }
  int slackCount() const override { return 6; }
  std::unique_ptr<ConstraintData> createData(const System& system) const override;
  void calc(const StepContext& context, ConstraintData& data) const override;
  void addToQp(const StepContext& context, ConstraintData& data, StepQp& qp) const override;
  // kObjectLost when the cube is down at the surface's plane with its centre beyond the surface's
  // extent: the in-plane rows only damp the cube's drift, and a cube put down there would not rest.
  std::optional<Outcome> violation(const StepContext& context, const ConstraintData& data) const override;
  TargetAssessment assess(const StepContext& context, ConstraintData& data) const override;
  void enter(const StepContext& context, State& state) const override;
  void moveFingers(const StepContext& context, const ConstraintData& data, Eigen::VectorXd& setpoint) const override;
  // The rows' residuals in their order: height, tilt (2), then the damped in-plane velocity (2)
  // and yaw rate, which have no value.
  ResidualTerms residualTerms(const StepContext& context, const ConstraintData& data) const override;

 private:
  Placement(int to_mode, int holder, int surface, int face, const Eigen::Vector3d& face_normal, double half_height)
      : to_mode_(to_mode), holder_(holder), surface_(surface), face_(face), face_normal_(face_normal),
        half_height_(half_height) {}

  int to_mode_;
  int holder_;
  int surface_;
  int face_;
  Eigen::Vector3d face_normal_;  // the face's outward normal in the object's frame
  double half_height_;           // half the object's size along the face normal
};

}  // namespace dcgplan::control
