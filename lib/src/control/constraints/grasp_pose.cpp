#include "grasp_pose.hpp"

#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/core/index.hpp"

namespace dcgplan::control {

using namespace tuning;

namespace {

// The axes another support uses: the face the object rests on, or the holder's palm and fingers.
AxisSet busyAxes(const System& system, const State& state, int holder) {
  if (holder >= 0) return heldAxes(state.grasp, system.robot(holder).grasps);
  return AxisSet::of(system.object().axisOfFace(system.graph().mode(state.mode).face));
}

// Fail fast: whether the taker's tool reaches the grasp pose by inverse kinematics where the cube
// is now (on a moving surface: where it will be within the horizon).
bool graspReachable(const System& system, Worker::Impl& w, const State& state, int taker, int holder,
                    const GraspChoice& choice, const ControllerParameters& params) {
  const RobotSystem& robot = system.robot(taker);
  const Pose tool = state.object_pose * toolInObject(choice);
  IkTarget reach;
  reach.full_orientation = true;
  reach.rotation = tool.linear();
  const bool moving = state.object_twist.head<3>().squaredNorm() > 0 && holder < 0;
  for (double ahead : {0.0, 1.0, 2.0, 3.0, 4.0}) {
    if (ahead > 0 && (!moving || ahead > params.horizon)) break;
    reach.position = tool.translation() + state.object_twist.head<3>() * ahead;
    Eigen::VectorXd joints = state.q.segment(robot.offset, robot.nq);
    if (solveIk(robot, at(w.kinematics, taker), reach, joints, kReachCheck)) return true;
  }
  return false;
}

}  // namespace

std::unique_ptr<GraspPose> GraspPose::make(const System& system, Worker::Impl& w, const State& start, int to_mode,
                                           const ControllerParameters& params, Outcome& failure) {
  const int face = system.graph().mode(to_mode).face;
  const int holder = system.robotOfMode(start.mode);
  const int taker = system.robotOfMode(to_mode);
  if (holder >= 0) {
    int palm_face = 0, closing_axis = 0;
    graspFaces(start.grasp, system.robot(holder).grasps, palm_face, closing_axis);
    if (system.object().axisOfFace(face) == closing_axis) {
      failure = Outcome::kNoGrasp;  // the palm would land on the other gripper's finger
      return nullptr;
    }
  }
  const RobotSystem& robot = system.robot(taker);
  State state = start;
  w.evaluate(state);
  const Eigen::Matrix3d tool = at(w.kinematics, taker).linkPose(robot.tool_link).linear();
  const std::optional<GraspChoice> choice =
      chooseGrasp(face, busyAxes(system, state, holder), state.object_pose.linear(), tool, robot.grasps);
  if (!choice) {
    failure = Outcome::kNoGrasp;
    return nullptr;
  }
  // Fail fast: the hand is rigid with the tool, so where it would lie around the resting cube does
  // not depend on the arm; a hand that reaches into the surface under the cube can never take it.
  if (params.fail_fast && holder < 0) {
    const int surface = system.surfaceOfMode(state.mode);
    const int resting_face = system.graph().mode(state.mode).face;
    if (surface >= 0 &&
        handReachesIntoSurface(robot.hand, system.object(), toolInObject(*choice).inverse(), resting_face,
                               system.surface(surface), state.object_pose.translation())) {
      failure = Outcome::kNoGrasp;
      return nullptr;
    }
  }
  // In a hand-over the holder also moves the cube towards the taker in the same QP, so where the
  // cube is now is only a heuristic there (controller.handover_reach_check).
  const bool check_reach = params.fail_fast && (holder < 0 || params.handover_reach_check);
  if (check_reach && !graspReachable(system, w, state, taker, holder, *choice, params)) {
    failure = Outcome::kUnreachable;
    return nullptr;
  }
  return std::unique_ptr<GraspPose>(new GraspPose(to_mode, face, taker, holder, *choice));
}

std::unique_ptr<ConstraintData> GraspPose::createData(const System& system) const {
  return std::make_unique<GraspPoseData>(system.numJoints(), system.robot(taker_).nq,
                                         holder_ >= 0 ? system.robot(holder_).nq : 0);
}

void GraspPose::calc(const StepContext& context, ConstraintData& model_data) const {
  GraspPoseData& d = data(model_data);
  const State& state = context.state;
  const Worker::Impl& w = context.evaluation;
  const RobotSystem& robot = context.system.robot(taker_);
  const auto& kinematics = at(w.kinematics, taker_);
  const Pose& tool = kinematics.linkPose(robot.tool_link);
  const Eigen::Matrix3d R_d = state.object_pose.linear() * choice_.tool_in_object;
  const Eigen::Vector3d out = -R_d.col(2);  // the face normal in the world
  const double offset = choice_.fit.offset + (d.phase == 0 ? choice_.fit.pre_grasp : 0.0);
  const Eigen::Vector3d p_d = state.object_pose.translation() + offset * out;

  kinematics::Matrix6Xd& Jt = d.taker_jacobian;
  kinematics::pointJacobian(*robot.model, kinematics, robot.tool_link, Eigen::Vector3d::Zero(), PointFrame::kLink, Jt);
  const Vector6d V_t = Jt * state.qd.segment(robot.offset, robot.nq);
  const Vector6d bias_t = kinematics::pointBiasAcceleration(*robot.model, kinematics, robot.tool_link,
                                                            Eigen::Vector3d::Zero(), PointFrame::kLink);
  d.rows.setZero();
  d.rows.middleCols(robot.offset, robot.nq) = Jt;

  Vector6d V_d = Vector6d::Zero(), a_d = Vector6d::Zero();
  if (holder_ >= 0) {  // hand-over: the target moves with the other arm
    const RobotSystem& other = context.system.robot(holder_);
    const auto& other_kinematics = at(w.kinematics, holder_);
    kinematics::Matrix6Xd& Jo = d.holder_jacobian;
    kinematics::pointJacobian(*other.model, other_kinematics, other.tool_link, p_d, PointFrame::kWorld, Jo);
    V_d = Jo * state.qd.segment(other.offset, other.nq);
    a_d = kinematics::pointBiasAcceleration(*other.model, other_kinematics, other.tool_link, p_d, PointFrame::kWorld);
    d.rows.middleCols(other.offset, other.nq) -= Jo;
  } else {
    V_d.head<3>() = state.object_twist.head<3>();
  }
  d.error << tool.translation() - p_d, rotationError(tool.linear(), R_d);
  d.error_rate = V_t - V_d;
  Vector6d e_pd;
  e_pd << clampNorm(d.error.head<3>(), kMaxPositionError), clampNorm(d.error.tail<3>(), kMaxAngleError);
  d.drift = bias_t - a_d;
  d.rhs = -context.params.kp * e_pd - context.params.kd * d.error_rate - bias_t + a_d;
}

void GraspPose::addToQp(const StepContext&, ConstraintData& model_data, StepQp& qp) const {
  const GraspPoseData& d = data(model_data);
  for (int k = 0; k < 6; ++k) {
    const int r = qp.addRow();
    qp.A.row(r).head(qp.joints) = d.rows.row(k);
    qp.A(r, firstSlack() + k) = -1.0;
    qp.lA[r] = qp.uA[r] = d.rhs[k];
  }
}

TargetAssessment GraspPose::assess(const StepContext& context, ConstraintData& model_data) const {
  GraspPoseData& d = data(model_data);
  const ControllerParameters& params = context.params;
  const double position = d.error.head<3>().norm(), angle = d.error.tail<3>().norm();
  const System::FingerOffset fingers = d.phase == 2 ? fingerOffset(context, d) : System::FingerOffset{};
  if (d.phase == 0) {
    if (position < kPreGraspTolerance && angle < kPreGraspAngleTolerance) {
      d.phase = 1;  // the final approach starts, towards the grasp pose itself
      calc(context, model_data);
      return {TargetAssessment::Status::kRestarted, 0.0};
    }
  } else if (position < params.switch_position_tolerance && angle < params.switch_angle_tolerance &&
             d.error_rate.head<3>().norm() < params.switch_velocity_tolerance &&
             d.error_rate.tail<3>().norm() < params.switch_angular_velocity_tolerance) {
    if (d.phase == 1 && context.system.robot(taker_).movingFingers()) {
      d.phase = 2;  // at the grasp pose: the fingers close, and may touch the cube
      context.letFingersTouch(taker_);
      return {TargetAssessment::Status::kRestarted, 0.0};
    }
    if (fingers.settled()) return {TargetAssessment::Status::kReached, 0.0};
  }
  return {TargetAssessment::Status::kApproaching, position + 0.1 * angle + fingers.error};
}

System::FingerOffset GraspPose::fingerOffset(const StepContext& context, GraspPoseData& d) const {
  Eigen::VectorXd& closed = d.fingers;
  context.system.closeFingers(taker_, context.system.object().axisOfFace(face_), choice_.closing_axis, closed);
  return context.system.fingerOffset(taker_, closed, context.state.q, context.state.qd);
}

void GraspPose::moveFingers(const StepContext& context, const ConstraintData& model_data,
                            Eigen::VectorXd& setpoint) const {
  if (data(model_data).phase == 2)
    context.system.closeFingers(taker_, context.system.object().axisOfFace(face_), choice_.closing_axis, setpoint);
}

ResidualTerms GraspPose::residualTerms(const StepContext&, const ConstraintData& model_data) const {
  const GraspPoseData& d = data(model_data);
  ResidualTerms terms;
  terms.labels = {"x", "y", "z", "rotation x", "rotation y", "rotation z"};
  terms.value = d.error;
  if (holder_ >= 0)
    terms.value.tail<3>().setConstant(std::numeric_limits<double>::quiet_NaN());
  else
    terms.rotations = {3};
  terms.rate = d.error_rate;
  terms.jacobian = d.rows;
  terms.drift = d.drift;
  return terms;
}

void GraspPose::enter(const StepContext& context, State& state) const {
  const RobotSystem& robot = context.system.robot(taker_);
  const Pose& tool = at(context.evaluation.kinematics, taker_).linkPose(robot.tool_link);
  state.grasp = tool.inverse() * state.object_pose;  // captured now: no jump at the switch
  state.mode = to_mode_;
  context.reevaluate(state);  // the object's twist now follows the gripper
}

}  // namespace dcgplan::control
