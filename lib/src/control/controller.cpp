#include "dcgplan/control/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "controller_model.hpp"
#include "joint_profile.hpp"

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

// Runs one controller: each step evaluates the state, calculates the constraint models, checks
// for failures and the end test, then solves the step's QP and integrates (constraint_model.hpp).
class Simulation {
 public:
  Simulation(const System& system, Worker::Impl& worker, const State& start, const Controller& controller, bool record)
      : system_(system), w_(worker), controller_(controller), record_(record), state_(start),
        params_(system.scenario().controller), J_(system.numJoints()), context_{system, worker, state_, params_} {}

  SimulationResult run() {
    SimulationResult result;
    w_.scene.forgetLastNormals();  // a controller simulates the same wherever it runs (re-simulation)
    w_.fingers_closing = -1;
    const double kinematics_before = w_.kinematics_time_s, distance_before = w_.distance_time_s;
    const double horizon = controller_.duration > 0.0 ? std::min(controller_.duration, params_.horizon) : params_.horizon;
    const int max_steps = static_cast<int>(std::ceil(horizon / params_.dt - 1e-9));
    if (record_) result.samples.reserve(static_cast<std::size_t>(max_steps) + 1);
    model_ = ControllerModel::make(system_, w_, state_, controller_, result.outcome);
    if (!model_) {
      result.final_state = state_;
      return result;
    }
    setupQp();
    if (controller_.kind == Controller::Kind::kRandom && params_.random_motion == RandomMotion::kTimed)
      profile_.emplace(state_.q, controller_.target_q, kProfileVelocityFraction * system_.velocityLimit(),
                       kProfileAccelerationFraction * system_.accelerationLimit());
    profile_start_ = state_.t;

    for (int step = 0;; ++step) {
      const std::optional<Pose> true_object_pose = perceiveObject();
      w_.evaluate(state_);
      ++result.statistics.distance_queries;
      for (ControllerModel::Entry& c : model_->constraints()) c.model->calc(context_, *c.data);
      const std::optional<Outcome> failure = checkFailure();
      if (true_object_pose) state_.object_pose = *true_object_pose;  // what happens, happens to the true cube
      if (failure) {
        result.outcome = *failure;
        break;
      }
      if (auto end = checkEnd()) {
        result.outcome = *end;
        break;
      }
      if (step >= max_steps) {
        result.outcome = Outcome::kTimeout;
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
      if (record_) result.samples.push_back(sampleOf(state_, u));
      integrate(u);
      ++result.statistics.control_steps;
    }
    result.final_state = state_;  // where it ended; a new state to go on from only when producesState
    w_.fingers_closing = -1;
    result.statistics.kinematics_time_s = w_.kinematics_time_s - kinematics_before;
    result.statistics.distance_time_s = w_.distance_time_s - distance_before;
    return result;
  }

 private:
  // With sensing noise (Worker::setObjectSensingNoise), a resting cube is seen where its estimate
  // from the noisy measurements puts it: the step's evaluation and constraint models see it there.
  // Returns the true pose to put back, or nothing without noise (a held cube is known from the arm).
  std::optional<Pose> perceiveObject() {
    if (!w_.sensing.active() || system_.robotOfMode(state_.mode) >= 0) return std::nullopt;
    const Pose true_pose = state_.object_pose;
    state_.object_pose.translation() += w_.sensing.next();
    return true_pose;
  }

  void setupQp() {
    const int n = model_->variables();
    qp::Solver& solver = w_.solvers[n];
    if (solver.variables() != n) solver.resize(n, 64);
    solver.setHessian(model_->hessianDiagonal().asDiagonal().toDenseMatrix());
    solver_ = &solver;
    w_.warm.clear();
    w_.qp.resize(J_, n);
    w_.c.resize(n);
    window_start_t_ = state_.t;
    window_start_residual_ = std::numeric_limits<double>::infinity();
  }

  // The reference input the QP stays closest to: a random controller tracks its timed line (the
  // line's acceleration plus PD on the tracking error) or is pulled by PD towards its target;
  // damping in a transition (the target constraint's rows do the steering).
  void referenceInput() {
    if (profile_) {
      profile_->at(state_.t - profile_start_, reference_);
      w_.u_ref = reference_.qdd + kJointKp * (reference_.q - state_.q) + kJointKd * (reference_.qd - state_.qd);
    } else if (controller_.kind == Controller::Kind::kRandom) {
      const double limit = params_.random_max_error > 0 ? params_.random_max_error : INFINITY;
      for (int i = 0; i < J_; ++i) {
        const double error = std::clamp(controller_.target_q[i] - state_.q[i], -limit, limit);
        w_.u_ref[i] = kPullKp * error - kPullKd * state_.qd[i];
      }
    } else {
      w_.u_ref = -kTransitionDamping * state_.qd;
      if (system_.movingFingers()) pullFingers();
    }
  }

  // Moving fingers in a transition: the PD pull towards where the mode and the target's phase
  // send them (a random controller's target holds them already).
  void pullFingers() {
    system_.holdFingers(state_.mode, state_.grasp, w_.finger_setpoint);
    model_->target()->moveFingers(context_, *model_->targetData(), w_.finger_setpoint);
    for (int i : system_.fingerCoordinates())
      w_.u_ref[i] = kPullKp * (w_.finger_setpoint[i] - state_.q[i]) - kPullKd * state_.qd[i];
  }

  bool solveStep() {
    StepQp& qp = w_.qp;
    qp.begin();
    for (ControllerModel::Entry& c : model_->constraints()) c.model->addToQp(context_, *c.data, qp);
    referenceInput();
    // Moving fingers follow their reference alone, within the joint limits' bounds: no barrier or
    // target row moves them, so the fingers of a hand that holds the cube never close farther on it.
    if (system_.movingFingers())
      for (int i : system_.fingerCoordinates()) qp.lb[i] = qp.ub[i] = std::clamp(w_.u_ref[i], qp.lb[i], qp.ub[i]);
    w_.c.setZero();
    w_.c.head(J_) = -w_.u_ref;
    const int m = qp.rows;
    const int n = qp.variables;
    std::span<const qp::ActiveSide> warm;
    if (static_cast<int>(w_.warm.size()) == n + m) warm = w_.warm;
    const qp::Status status = solver_->solve(w_.c, qp.A.topRows(m), qp.lA.head(m), qp.uA.head(m), qp.lb, qp.ub, w_.result, warm);
    if (status != qp::Status::kOptimal) return false;
    w_.warm = w_.result.activeSet();
    return true;
  }

  void integrate(const Eigen::Ref<const Eigen::VectorXd>& u) {
    const double dt = params_.dt;
    state_.q += state_.qd * dt + 0.5 * u * dt * dt;
    state_.qd += u * dt;
    state_.t += dt;
    for (const ControllerModel::Entry& c : model_->constraints()) c.model->advance(system_, state_, dt);
  }

  // --- ending -------------------------------------------------------------------------------

  std::optional<Outcome> checkFailure() const {
    for (const ControllerModel::Entry& c : model_->constraints())
      if (auto failure = c.model->violation(context_, *c.data)) return failure;
    return std::nullopt;
  }

  std::optional<Outcome> checkEnd() {
    if (controller_.kind == Controller::Kind::kRandom) {
      const double error = (controller_.target_q - state_.q).cwiseAbs().maxCoeff();
      const double converged_error = profile_ ? kConvergedJointError : kPullConvergedJointError;
      const double converged_velocity = profile_ ? kConvergedJointVelocity : kPullConvergedJointVelocity;
      if (error < converged_error && state_.qd.cwiseAbs().maxCoeff() < converged_velocity) return Outcome::kConverged;
      return progress(error, kStallWindow, kStallShrink) ? std::nullopt : std::optional<Outcome>(Outcome::kStalled);
    }
    const TargetAssessment assessment = model_->target()->assess(context_, *model_->targetData());
    switch (assessment.status) {
      case TargetAssessment::Status::kRestarted:
        // The next phase's residual starts a new window at the next step.
        window_start_t_ = state_.t;
        window_start_residual_ = std::numeric_limits<double>::infinity();
        return std::nullopt;
      case TargetAssessment::Status::kReached:
        model_->target()->enter(context_, state_);
        return Outcome::kSwitched;
      case TargetAssessment::Status::kApproaching: break;
    }
    const bool moving = !params_.fail_fast || progress(assessment.residual, kHopelessWindow, kHopelessShrink);
    return moving ? std::nullopt : std::optional<Outcome>(Outcome::kHopeless);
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

  const System& system_;
  Worker::Impl& w_;
  const Controller& controller_;
  bool record_;
  State state_;
  const ControllerParameters& params_;
  int J_;
  StepContext context_;
  std::unique_ptr<ControllerModel> model_;
  qp::Solver* solver_ = nullptr;
  double window_start_t_ = 0.0, window_start_residual_ = 0.0;
  std::optional<JointProfile> profile_;  // a timed random motion's line
  double profile_start_ = 0.0;
  JointProfile::Point reference_;
};

}  // namespace

SimulationResult simulateController(const System& system, Worker& worker, const State& start, const Controller& controller,
                                    bool record) {
  return Simulation(system, worker.impl(), start, controller, record).run();
}

}  // namespace dcgplan::control
