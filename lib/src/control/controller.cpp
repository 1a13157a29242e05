#include "dcgplan/control/controller.hpp"

#include <chrono>
#include <cmath>

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "worker_impl.hpp"

namespace dcgplan::control {

const char* outcomeName(Outcome outcome) {
  switch (outcome) {
    case Outcome::kConverged: return "converged";
    case Outcome::kStalled: return "stalled";
    case Outcome::kSwitched: return "switched";
    case Outcome::kCollision: return "collision";
    case Outcome::kInfeasibleQp: return "infeasible_qp";
    case Outcome::kObjectLost: return "object_lost";
    case Outcome::kLimit: return "limit";
    case Outcome::kHopeless: return "hopeless";
    case Outcome::kTimeout: return "timeout";
    case Outcome::kNoGrasp: return "no_grasp";
    case Outcome::kUnreachable: return "unreachable";
    case Outcome::kVerifyFailed: return "verify_failed";
  }
  return "unknown";
}

namespace {

Eigen::Vector3d rotationError(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& desired) {
  const Eigen::AngleAxisd aa(actual * desired.transpose());
  return aa.angle() * aa.axis();
}

Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace

namespace {

// Everything a transition needs about its target mode, fixed when it starts.
struct TransitionTarget {
  bool grasp = false;
  int robot = -1;     // grasp: the robot that grasps
  int surface = -1;   // placement: the surface
  int face = 0;
  Eigen::Matrix3d grasp_rotation = Eigen::Matrix3d::Identity();  // tool frame in the object frame
  GraspFit fit;              // grasp: tool origin offset and pre-grasp stand-off along the face normal
  double half_height = 0.0;  // placement: half the object's size along the face normal
};

class Simulation {
 public:
  Simulation(const System& system, Worker::Impl& worker, const State& start, const Controller& controller, bool record)
      : system_(system), w_(worker), controller_(controller), record_(record), state_(start),
        params_(system.scenario().controller), J_(system.numJoints()), jac_a_(3, J_), jac_b_(3, J_), task_rows_(6, J_), row_u_(J_) {}

  SimulationResult run() {
    SimulationResult result;
    const double kinematics_before = w_.kinematics_time_s, distance_before = w_.distance_time_s;
    const int max_steps = static_cast<int>(std::ceil(params_.horizon / params_.dt - 1e-9));
    if (record_) result.samples.reserve(static_cast<std::size_t>(max_steps) + 1);
    if (controller_.kind == Controller::Kind::kTransition && !prepareTransition(result.outcome)) return result;
    setupQp();

    for (int step = 0;; ++step) {
      w_.evaluate(state_);
      ++result.statistics.distance_queries;
      if (auto failure = checkFailure()) {
        result.outcome = *failure;
        break;
      }
      if (auto end = checkEnd()) {
        result.outcome = *end;
        if (producesState(*end)) result.final_state = state_;
        break;
      }
      if (step >= max_steps) {
        result.outcome = Outcome::kTimeout;
        result.final_state = state_;
        break;
      }
      const auto start_time = std::chrono::steady_clock::now();
      const bool solved = solveStep();
      result.statistics.qp_time_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
      ++result.statistics.qp_solves;
      if (!solved) {
        result.outcome = Outcome::kInfeasibleQp;
        break;
      }
      const auto u = w_.result.x().head(J_);
      if (record_) {
        Sample sample;
        sample.t = state_.t;
        sample.mode = state_.mode;
        sample.q = state_.q;
        sample.qd = state_.qd;
        sample.u = u;
        sample.object_pose = toPoseVector(state_.object_pose);
        sample.object_twist = state_.object_twist;
        result.samples.push_back(std::move(sample));
      }
      integrate(u);
      ++result.statistics.control_steps;
    }
    result.statistics.kinematics_time_s = w_.kinematics_time_s - kinematics_before;
    result.statistics.distance_time_s = w_.distance_time_s - distance_before;
    return result;
  }

 private:
  // --- set-up -----------------------------------------------------------------------------------

  bool prepareTransition(Outcome& outcome) {
    const int to = controller_.target_mode;
    const Mode& mode = system_.graph().mode(to);
    target_.face = mode.face;
    const int holder = system_.robotOfMode(state_.mode);
    if (system_.isGrasp(to)) {
      target_.grasp = true;
      target_.robot = system_.robotOfMode(to);
      unsigned busy = 0;
      if (holder >= 0) {
        int palm_face = 0, closing_axis = 0;
        graspFaces(state_.grasp, system_.robot(holder).grasps, palm_face, closing_axis);
        if (axisOfFace(target_.face) == closing_axis) {
          outcome = Outcome::kNoGrasp;  // the palm would land on the other gripper's finger
          return false;
        }
        busy |= heldAxes(state_.grasp, system_.robot(holder).grasps);
      } else {
        busy |= 1u << axisOfFace(system_.graph().mode(state_.mode).face);
      }
      const RobotSystem& robot = system_.robot(target_.robot);
      Worker::Impl& w = w_;
      w.evaluate(state_);
      const Eigen::Matrix3d tool = w.kinematics[static_cast<std::size_t>(target_.robot)]
                                       .link_pose[static_cast<std::size_t>(robot.tool_link)].linear();
      const std::optional<GraspChoice> choice = chooseGrasp(target_.face, busy, state_.object_pose.linear(), tool, robot.grasps);
      if (!choice) {
        outcome = Outcome::kNoGrasp;
        return false;
      }
      target_.grasp_rotation = choice->tool_in_object;
      target_.fit = choice->fit;
      phase_ = 0;
      // Fail fast: a grasp pose out of reach makes the transition hopeless from the start. In a
      // hand-over the holder also moves the cube towards the taker in the same QP, so where the
      // cube is now is only a heuristic there (controller.handover_reach_check).
      if (!params_.fail_fast || (holder >= 0 && !params_.handover_reach_check)) return true;
      IkTarget reach;
      reach.full_orientation = true;
      reach.rotation = state_.object_pose.linear() * target_.grasp_rotation;
      const Eigen::Vector3d tool_from_centre = target_.fit.offset * (state_.object_pose.linear() * faceNormal(target_.face));
      // A cube on a moving surface counts as reachable if it will be within the horizon.
      const bool moving = state_.object_twist.head<3>().squaredNorm() > 0 && holder < 0;
      bool reachable = false;
      for (double ahead : {0.0, 1.0, 2.0, 3.0, 4.0}) {
        if (ahead > 0 && (!moving || ahead > params_.horizon)) break;
        reach.position = state_.object_pose.translation() + tool_from_centre + state_.object_twist.head<3>() * ahead;
        Eigen::VectorXd joints = state_.q.segment(robot.offset, robot.nq);
        if ((reachable = solveIk(robot, w.kinematics[static_cast<std::size_t>(target_.robot)], reach, joints, kReachCheck))) break;
      }
      if (!reachable) {
        outcome = Outcome::kUnreachable;
        return false;
      }
    } else {
      target_.surface = system_.surfaceOfMode(to);
      int palm_face = 0, closing_axis = 0;
      graspFaces(state_.grasp, system_.robot(holder).grasps, palm_face, closing_axis);
      if (axisOfFace(target_.face) == closing_axis) {
        outcome = Outcome::kNoGrasp;  // the fingers would be under the cube
        return false;
      }
      target_.half_height = system_.scenario().object.size[axisOfFace(target_.face)] / 2.0;
      // Fail fast: the placement only corrects small tilts; a face far from pointing down would
      // need a regrasp, not a wrist rotation under constraints.
      const SurfaceSpec& onto = surfaceSpec(target_.surface);
      const Eigen::Vector3d face_normal = state_.object_pose.linear() * faceNormal(target_.face);
      if (params_.fail_fast && face_normal.dot(-onto.pose.linear().col(2)) < std::cos(kMaxPlacementTilt)) {
        outcome = Outcome::kHopeless;
        return false;
      }
      // In-plane motion is damped during a placement: the cube must already be above the surface.
      const SurfaceSpec& surface = surfaceSpec(target_.surface);
      const Eigen::Vector3d cube = state_.object_pose.translation();
      if (!surface.isOver(cube, system_.scenario().object.size.maxCoeff() / 2.0) || surface.heightAbove(cube) < 0.0) {
        outcome = Outcome::kHopeless;
        return false;
      }
    }
    return true;
  }

  const SurfaceSpec& surfaceSpec(int index) const { return system_.scenario().surfaces[static_cast<std::size_t>(index)]; }

  // The barrier slack, plus one per target-mode row (6 for a grasp and for a placement).
  int slackCount() const { return controller_.kind == Controller::Kind::kRandom ? 1 : 7; }

  void setupQp() {
    n_ = J_ + slackCount();
    qp::Solver& solver = w_.solvers[n_];
    if (solver.variables() != n_) solver.resize(n_, 64);
    Eigen::VectorXd diagonal = Eigen::VectorXd::Ones(n_);
    diagonal.tail(slackCount()).setConstant(kSlackWeight);
    diagonal[n_ - 1] = kCollisionSlackWeight;
    solver.setHessian(diagonal.asDiagonal().toDenseMatrix());
    solver_ = &solver;
    w_.warm.clear();
    if (w_.A.cols() != n_) w_.A.resize(64, n_);
    w_.c.resize(n_);
    w_.lb.resize(n_);
    w_.ub.resize(n_);
    window_start_t_ = state_.t;
    window_start_residual_ = std::numeric_limits<double>::infinity();
  }

  // --- one QP per step ------------------------------------------------------------------------

  int addRow() {
    if (w_.rows >= w_.A.rows()) {
      w_.A.conservativeResize(w_.A.rows() * 2, n_);
      w_.lA.conservativeResize(w_.A.rows());
      w_.uA.conservativeResize(w_.A.rows());
    }
    if (w_.lA.size() < w_.A.rows()) {
      w_.lA.resize(w_.A.rows());
      w_.uA.resize(w_.A.rows());
    }
    w_.A.row(w_.rows).setZero();
    return w_.rows++;
  }

  void collisionRows() {
    const double kp = params_.kp, kd = params_.kd;
    Eigen::MatrixXd& A = w_.A;
    for (std::size_t i = 0; i < w_.pair_count; ++i) {
      const geometry::PairDistance& pair = w_.pairs[i];
      const Eigen::Vector3d& n = pair.result.normal;
      w_.pointTerms(state_, pair.a, pair.result.point_a, jac_a_, vel_a_, bias_a_);
      w_.pointTerms(state_, pair.b, pair.result.point_b, jac_b_, vel_b_, bias_b_);
      jac_a_ -= jac_b_;
      row_u_.noalias() = n.transpose() * jac_a_;
      if (row_u_.cwiseAbs().maxCoeff() < 1e-12) continue;  // nothing the robots can do about it
      const double d_min = w_.requiredMargin(pair.a, pair.b, target_.surface);
      const double d_dot = n.dot(vel_a_ - vel_b_);
      const int r = addRow();
      A.row(r).head(J_) = row_u_;
      A(r, n_ - 1) = 1.0;  // the shared barrier slack
      w_.lA[r] = -kp * (pair.result.distance - d_min) - kd * d_dot - n.dot(bias_a_ - bias_b_);
      w_.uA[r] = std::numeric_limits<double>::infinity();
    }
  }

  // Tool pose error rows for a grasp: J_t u_r - J_d u_other - e = -Kp e - Kd ė - J̇_t q̇ + a_d.
  void graspRows() {
    const RobotSystem& robot = system_.robot(target_.robot);
    const auto& data = w_.kinematics[static_cast<std::size_t>(target_.robot)];
    const Pose& tool = data.link_pose[static_cast<std::size_t>(robot.tool_link)];
    const Eigen::Matrix3d R_d = state_.object_pose.linear() * target_.grasp_rotation;
    const Eigen::Vector3d out = -R_d.col(2);  // the face normal in the world
    const double offset = target_.fit.offset + (phase_ == 0 ? target_.fit.pre_grasp : 0.0);
    const Eigen::Vector3d p_d = state_.object_pose.translation() + offset * out;

    kinematics::Matrix6Xd& Jt = w_.jacobian[static_cast<std::size_t>(target_.robot)];
    kinematics::pointJacobian(*robot.model, data, robot.tool_link, Eigen::Vector3d::Zero(), PointFrame::kLink, Jt);
    const Vector6d V_t = Jt * state_.qd.segment(robot.offset, robot.nq);
    const Vector6d bias_t = kinematics::pointBiasAcceleration(*robot.model, data, robot.tool_link, Eigen::Vector3d::Zero(), PointFrame::kLink);
    Eigen::MatrixXd& rows = task_rows_;  // 6 x J
    rows.setZero();
    rows.middleCols(robot.offset, robot.nq) = Jt;

    Vector6d V_d = Vector6d::Zero(), a_d = Vector6d::Zero();
    const int holder = system_.robotOfMode(state_.mode);
    if (holder >= 0) {  // hand-over: the target moves with the other arm
      const RobotSystem& other = system_.robot(holder);
      const auto& other_data = w_.kinematics[static_cast<std::size_t>(holder)];
      kinematics::Matrix6Xd& Jo = w_.jacobian[static_cast<std::size_t>(holder)];
      kinematics::pointJacobian(*other.model, other_data, other.tool_link, p_d, PointFrame::kWorld, Jo);
      V_d = Jo * state_.qd.segment(other.offset, other.nq);
      a_d = kinematics::pointBiasAcceleration(*other.model, other_data, other.tool_link, p_d, PointFrame::kWorld);
      rows.middleCols(other.offset, other.nq) -= Jo;
    } else {
      V_d.head<3>() = state_.object_twist.head<3>();
    }
    Vector6d e;
    e << tool.translation() - p_d, rotationError(tool.linear(), R_d);
    const Vector6d e_dot = V_t - V_d;
    error_ = e;
    error_rate_ = e_dot;
    Vector6d e_pd;
    e_pd << clampNorm(e.head<3>(), kMaxPositionError), clampNorm(e.tail<3>(), kMaxAngleError);
    const Vector6d rhs = -params_.kp * e_pd - params_.kd * e_dot - bias_t + a_d;
    for (int k = 0; k < 6; ++k) {
      const int r = addRow();
      w_.A.row(r).head(J_) = rows.row(k);
      w_.A(r, J_ + k) = -1.0;
      w_.lA[r] = w_.uA[r] = rhs[k];
    }
  }

  // Placement rows: height and tilt with PD, in-plane velocity and yaw rate damped.
  void placementRows() {
    const SurfaceSpec& surface = surfaceSpec(target_.surface);
    const int holder = system_.robotOfMode(state_.mode);
    const RobotSystem& robot = system_.robot(holder);
    const auto& data = w_.kinematics[static_cast<std::size_t>(holder)];
    kinematics::Matrix6Xd& Jo = w_.jacobian[static_cast<std::size_t>(holder)];
    const Eigen::Vector3d p_o = state_.object_pose.translation();
    kinematics::pointJacobian(*robot.model, data, robot.tool_link, p_o, PointFrame::kWorld, Jo);
    const Vector6d bias = kinematics::pointBiasAcceleration(*robot.model, data, robot.tool_link, p_o, PointFrame::kWorld);
    const Eigen::Vector3d v = state_.object_twist.head<3>(), omega = state_.object_twist.tail<3>();
    const Eigen::Matrix3d Rs = surface.pose.linear();
    const Eigen::Vector3d n = Rs.col(2), t1 = Rs.col(0), t2 = Rs.col(1);

    const double h = n.dot(p_o - surface.pose.translation()) - target_.half_height;
    const Eigen::Vector3d m = state_.object_pose.linear() * faceNormal(target_.face);
    const Eigen::Vector3d c = n.cross(m);  // zero when the face lies flat on the surface
    const Eigen::Matrix3d M = n.dot(m) * Eigen::Matrix3d::Identity() - m * n.transpose();
    const Eigen::Vector3d m_dot = omega.cross(m);
    const Eigen::Vector3d c_dot = M * omega;
    const Eigen::Vector3d c_bias = M * bias.tail<3>() + (n.dot(m_dot) * omega - m_dot * n.dot(omega));
    const Eigen::Vector3d v_rel = v - surface.velocity;

    const auto Jlin = Jo.topRows<3>();
    const auto Jang = Jo.bottomRows<3>();
    const double kp = params_.kp, kd = params_.kd;
    int slack = 0;
    auto row = [&](const auto& coefficients, double rhs) {
      const int r = addRow();
      w_.A.row(r).segment(robot.offset, robot.nq).noalias() = coefficients;
      w_.A(r, J_ + slack++) = -1.0;
      w_.lA[r] = w_.uA[r] = rhs;
    };
    const double h_pd = std::clamp(h, -kMaxPositionError, kMaxPositionError);
    row(n.transpose() * Jlin, -kp * h_pd - kd * n.dot(v) - n.dot(bias.head<3>()));
    row(t1.transpose() * M * Jang, -kp * t1.dot(c) - kd * t1.dot(c_dot) - t1.dot(c_bias));
    row(t2.transpose() * M * Jang, -kp * t2.dot(c) - kd * t2.dot(c_dot) - t2.dot(c_bias));
    row(t1.transpose() * Jlin, -kd * t1.dot(v_rel) - t1.dot(bias.head<3>()));
    row(t2.transpose() * Jlin, -kd * t2.dot(v_rel) - t2.dot(bias.head<3>()));
    row(n.transpose() * Jang, -kd * n.dot(omega) - n.dot(bias.tail<3>()));
    error_ << 0, 0, h, t1.dot(c), t2.dot(c), 0;
    error_rate_ << t1.dot(v_rel), t2.dot(v_rel), n.dot(v), t1.dot(c_dot), t2.dot(c_dot), n.dot(omega);
  }

  void inputBounds() {
    const Eigen::VectorXd& lower = system_.positionLower();
    const Eigen::VectorXd& upper = system_.positionUpper();
    const Eigen::VectorXd& vmax = system_.velocityLimit();
    const Eigen::VectorXd& amax = system_.accelerationLimit();
    const double dt = params_.dt;
    for (int i = 0; i < J_; ++i) {
      const double q = state_.q[i], qd = state_.qd[i];
      // Braking: the velocity towards a position limit stays below what can still be stopped
      // within the remaining range at a fraction of the acceleration limit.
      const double brake = kBrakingFraction * amax[i];
      const double room_up = std::max(0.0, upper[i] - kLimitMargin - q);
      const double v_up = std::min(vmax[i], std::sqrt(2.0 * brake * room_up));
      const double v_down = std::min(vmax[i], std::sqrt(2.0 * brake * std::max(0.0, q - (lower[i] + kLimitMargin))));
      double lo = std::max(-amax[i], (-v_down - qd) / dt);
      double hi = std::min(amax[i], (v_up - qd) / dt);
      lo = std::min(lo, amax[i]);   // never ask for more than the actuator can give:
      hi = std::max(hi, -amax[i]);  // the acceleration limit wins over the velocity bound
      if (lo > hi) lo = hi = (lo + hi) / 2.0;
      w_.lb_u[i] = lo;
      w_.ub_u[i] = hi;
    }
  }

  void referenceInput() {
    if (controller_.kind == Controller::Kind::kRandom) {
      const double limit = params_.random_max_error > 0 ? params_.random_max_error : INFINITY;
      for (int i = 0; i < J_; ++i) {
        const double error = std::clamp(controller_.target_q[i] - state_.q[i], -limit, limit);
        w_.u_ref[i] = kJointKp * error - kJointKd * state_.qd[i];
      }
    } else {
      w_.u_ref = -kTransitionDamping * state_.qd;
    }
  }

  bool solveStep() {
    w_.rows = 0;
    collisionRows();
    if (controller_.kind == Controller::Kind::kTransition) {
      if (target_.grasp) graspRows();
      else placementRows();
    }
    inputBounds();
    referenceInput();
    w_.lb.head(J_) = w_.lb_u;
    w_.ub.head(J_) = w_.ub_u;
    w_.lb.tail(n_ - J_).setConstant(-std::numeric_limits<double>::infinity());
    w_.ub.tail(n_ - J_).setConstant(std::numeric_limits<double>::infinity());
    w_.lb[n_ - 1] = 0.0;  // the barrier slack only relaxes
    w_.c.setZero();
    w_.c.head(J_) = -w_.u_ref;
    const int m = w_.rows;
    std::span<const qp::ActiveSide> warm;
    if (static_cast<int>(w_.warm.size()) == n_ + m) warm = w_.warm;
    const qp::Status status = solver_->solve(w_.c, w_.A.topRows(m), w_.lA.head(m), w_.uA.head(m), w_.lb, w_.ub, w_.result, warm);
    if (status != qp::Status::kOptimal) return false;
    w_.warm = w_.result.activeSet();
    return true;
  }

  void integrate(const Eigen::Ref<const Eigen::VectorXd>& u) {
    const double dt = params_.dt;
    state_.q += state_.qd * dt + 0.5 * u * dt * dt;
    state_.qd += u * dt;
    state_.t += dt;
    if (!system_.isGrasp(state_.mode)) state_.object_pose.translation() += state_.object_twist.head<3>() * dt;
  }

  // --- ending -------------------------------------------------------------------------------

  std::optional<Outcome> checkFailure() {
    if (w_.smallestDistance() < kFailDistance) return Outcome::kCollision;
    for (int i = 0; i < J_; ++i)
      if (state_.q[i] < system_.positionLower()[i] - 1e-9 || state_.q[i] > system_.positionUpper()[i] + 1e-9) return Outcome::kLimit;
    const int surface = system_.surfaceOfMode(state_.mode);
    if (surface >= 0 && !surfaceSpec(surface).isOver(state_.object_pose.translation())) return Outcome::kObjectLost;
    return std::nullopt;
  }

  std::optional<Outcome> checkEnd() {
    if (controller_.kind == Controller::Kind::kRandom) {
      const double error = (controller_.target_q - state_.q).cwiseAbs().maxCoeff();
      if (error < kConvergedJointError && state_.qd.cwiseAbs().maxCoeff() < kConvergedJointVelocity) return Outcome::kConverged;
      return progress(error, kStallWindow, 0.99) ? std::nullopt : std::optional<Outcome>(Outcome::kStalled);
    }
    // Transition: evaluate the target residual at the current state (without building rows).
    w_.rows = 0;
    if (target_.grasp) graspRows();
    else placementRows();
    if (target_.grasp) {
      const double position = error_.head<3>().norm(), angle = error_.tail<3>().norm();
      if (phase_ == 0) {
        if (position < kPreGraspTolerance && angle < kPreGraspAngleTolerance) {
          // The final approach starts; its residual (to the grasp pose) starts a new window at the
          // next step, when it is first computed.
          phase_ = 1;
          window_start_t_ = state_.t;
          window_start_residual_ = std::numeric_limits<double>::infinity();
          return std::nullopt;
        }
      } else if (position < params_.switch_position_tolerance && angle < params_.switch_angle_tolerance &&
                 error_rate_.head<3>().norm() < params_.switch_velocity_tolerance &&
                 error_rate_.tail<3>().norm() < params_.switch_angular_velocity_tolerance) {
        switchToGrasp();
        return Outcome::kSwitched;
      }
      return !params_.fail_fast || progress(position + 0.1 * angle, kHopelessWindow, kHopelessShrink) ? std::nullopt
                                                                               : std::optional<Outcome>(Outcome::kHopeless);
    }
    const double height = std::abs(error_[2]), tilt = error_.segment<2>(3).norm();
    if (height < kPlacementHeightTolerance && tilt < kPlacementTiltTolerance &&
        error_rate_.head<3>().norm() < kPlacementVelocityTolerance &&
        error_rate_.tail<3>().norm() < params_.switch_angular_velocity_tolerance) {
      switchToPlacement();
      return Outcome::kSwitched;
    }
    return !params_.fail_fast || progress(height + 0.1 * tilt, kHopelessWindow, kHopelessShrink) ? std::nullopt
                                                                          : std::optional<Outcome>(Outcome::kHopeless);
  }

  // False when `residual` has not fallen below `shrink` times its value one window ago.
  bool progress(double residual, double window, double shrink) {
    if (state_.t - window_start_t_ < window - 1e-9) {
      if (!std::isfinite(window_start_residual_)) window_start_residual_ = residual;
      return true;
    }
    const bool moving = residual < shrink * window_start_residual_ || residual < 1e-4;
    window_start_t_ = state_.t;
    window_start_residual_ = residual;
    return moving;
  }

  void switchToGrasp() {
    const RobotSystem& robot = system_.robot(target_.robot);
    const Pose& tool = w_.kinematics[static_cast<std::size_t>(target_.robot)].link_pose[static_cast<std::size_t>(robot.tool_link)];
    state_.grasp = tool.inverse() * state_.object_pose;  // captured now: no jump at the switch
    state_.mode = controller_.target_mode;
    w_.evaluate(state_);  // the object's twist now follows the gripper
  }

  void switchToPlacement() {
    const SurfaceSpec& surface = surfaceSpec(target_.surface);
    // Put the object exactly at rest on the surface (the residual is below 0.25 mm / 0.25 deg).
    const Eigen::Vector3d n = surface.pose.linear().col(2);
    const Eigen::Vector3d m = state_.object_pose.linear() * faceNormal(target_.face);
    const Eigen::Quaterniond align = Eigen::Quaterniond::FromTwoVectors(m, -n);
    state_.object_pose.linear() = align.toRotationMatrix() * state_.object_pose.linear();
    Eigen::Vector3d p = state_.object_pose.translation();
    p += (target_.half_height - n.dot(p - surface.pose.translation())) * n;
    state_.object_pose.translation() = p;
    state_.object_twist << surface.velocity, Eigen::Vector3d::Zero();
    state_.grasp = Pose::Identity();
    state_.mode = controller_.target_mode;
  }

  const System& system_;
  Worker::Impl& w_;
  const Controller& controller_;
  bool record_;
  State state_;
  const ControllerParameters& params_;
  int J_;
  int n_ = 0;
  qp::Solver* solver_ = nullptr;
  TransitionTarget target_;
  int phase_ = 0;
  Vector6d error_ = Vector6d::Zero(), error_rate_ = Vector6d::Zero();
  double window_start_t_ = 0.0, window_start_residual_ = 0.0;
  Eigen::MatrixXd jac_a_, jac_b_;  // 3 x J: witness-point Jacobians of a pair
  Eigen::MatrixXd task_rows_;      // 6 x J: a grasp's rows before they go into the QP
  Eigen::RowVectorXd row_u_;
  Eigen::Vector3d vel_a_, vel_b_, bias_a_, bias_b_;
};

}  // namespace

SimulationResult simulateController(const System& system, Worker& worker, const State& start, const Controller& controller,
                                    bool record) {
  return Simulation(system, worker.impl(), start, controller, record).run();
}

}  // namespace dcgplan::control
