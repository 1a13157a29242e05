#include "dcgplan/control/controller.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "controller_model.hpp"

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
// for failures and the law's end test, then solves the step's QP around the law's reference input
// and integrates (constraint_model.hpp). It knows no controller kind: the law tells them apart.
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
    const double horizon =
        controller_.duration > 0.0 ? std::min(controller_.duration, params_.horizon) : params_.horizon;
    const int max_steps = static_cast<int>(std::ceil(horizon / params_.dt - 1e-9));
    if (record_) result.samples.reserve(static_cast<std::size_t>(max_steps) + 1);
    model_ = ControllerModel::make(system_, w_, state_, controller_, result.outcome);
    if (!model_) {
      result.final_state = state_;
      return result;
    }
    setupQp();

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
      if (auto end = model_->law().end(context_, state_)) {
        result.outcome = *end;
        break;
      }
      if (step >= max_steps) {
        result.outcome = Outcome::kTimeout;
        break;
      }
      const auto start_time = std::chrono::steady_clock::now();
      const bool solved = solveStep();
      result.statistics.qp_time_s +=
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start_time).count();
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
  }

  bool solveStep() {
    StepQp& qp = w_.qp;
    qp.begin();
    for (ControllerModel::Entry& c : model_->constraints()) c.model->addToQp(context_, *c.data, qp);
    model_->law().reference(context_, w_.u_ref);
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
    const qp::Status status =
        solver_->solve(w_.c, qp.A.topRows(m), qp.lA.head(m), qp.uA.head(m), qp.lb, qp.ub, w_.result, warm);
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

  std::optional<Outcome> checkFailure() const {
    for (const ControllerModel::Entry& c : model_->constraints())
      if (auto failure = c.model->violation(context_, *c.data)) return failure;
    return std::nullopt;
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
};

}  // namespace

SimulationResult simulateController(const System& system, Worker& worker, const State& start,
                                    const Controller& controller, bool record) {
  return Simulation(system, worker.impl(), start, controller, record).run();
}

}  // namespace dcgplan::control
