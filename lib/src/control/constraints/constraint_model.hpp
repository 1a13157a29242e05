#pragma once
// Constraint models, in the manner of Pinocchio's Model/Data and Crocoddyl's constraint models:
// a model is fixed when a controller starts (which robot, which face, which surface); its data,
// created by the model with every buffer allocated, holds what a control step computes (residual,
// rate, Jacobians, drift). Each step the controller
//
//   1. evaluates the state (Worker::Impl::evaluate: kinematics, object pose, distances),
//   2. calc()s every model into its data,
//   3. asks each model whether the state violates it beyond repair (violation()),
//   4. runs its end test (a target constraint's assess() for a transition),
//   5. lets every model add its rows and bounds to the QP (addToQp()), solves and integrates.
//
// A constraint kind is one file in this folder; controller_model.cpp lists which kinds a
// controller uses.

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "../worker_impl.hpp"

namespace dcgplan::control {

// What every model may read during one control step, after the state was evaluated, and the two
// changes a target model may make to the evaluation.
class StepContext {
 public:
  StepContext(const System& for_system, Worker::Impl& worker, const State& at, const ControllerParameters& with)
      : system(for_system), state(at), params(with), evaluation(worker), worker_(worker) {}

  const System& system;
  const State& state;
  const ControllerParameters& params;
  const Worker::Impl& evaluation;  // this step's kinematics, distances and point terms

  // Moving fingers that close on the object may touch it from the next evaluation on.
  void letFingersTouch(int robot) const { worker_.fingers_closing = robot; }
  // Evaluates `state` again, after a target model switched it into its mode.
  void reevaluate(State& switched) const { worker_.evaluate(switched); }

 private:
  Worker::Impl& worker_;
};

class ConstraintData {
 public:
  virtual ~ConstraintData() = default;
};

// The residual a model's rows act on, as the check of every model against finite differences
// sees it (tests/control/test_constraint_models.cpp): row k that addToQp adds has the input
// coefficients jacobian.row(k) = ∂ṙ_k/∂q̇, and r̈_k = jacobian.row(k) u + drift_k.
struct ResidualTerms {
  std::vector<std::string> labels;      // one per component, the same from state to state
  Eigen::VectorXd value;                // r; NaN where a row acts on a rate alone (a damped velocity)
  Eigen::VectorXd rate;                 // ṙ
  Eigen::MatrixXd jacobian;             // components x J
  Eigen::VectorXd drift;                // r̈ at u = 0; NaN where the model leaves terms out by design
  std::vector<Eigen::Index> rotations;  // the first component of each rotation vector log(R R_dᵀ) in `value`
  bool kinks = false;                   // `value` is only piecewise smooth: the rate is the derivative of one side
};

class ConstraintModel {
 public:
  virtual ~ConstraintModel() = default;

  // Slack variables of this model's rows, and their weight in the QP's cost (the inputs weigh 1).
  virtual int slackCount() const { return 0; }
  virtual double slackWeight() const { return 0.0; }
  // Set by the controller: the first of this model's slack columns.
  void setFirstSlack(int column) { first_slack_ = column; }
  int firstSlack() const { return first_slack_; }

  // The data of one simulation, every buffer sized (the steps allocate nothing).
  virtual std::unique_ptr<ConstraintData> createData(const System& system) const = 0;
  // Residual, rate, Jacobians and drift at the evaluated state.
  virtual void calc(const StepContext&, ConstraintData&) const {}
  // The outcome that ends the controller when the state breaks this constraint beyond repair.
  virtual std::optional<Outcome> violation(const StepContext&, const ConstraintData&) const { return std::nullopt; }
  // Rows and bounds of this constraint in the step's QP.
  virtual void addToQp(const StepContext&, ConstraintData&, StepQp&) const {}
  // What the constraint moves by itself during dt (a belt carries the cube resting on it).
  virtual void advance(const System&, State&, double /*dt*/) const {}
  // The residual behind the rows, for the checks (empty for a model without residual rows).
  virtual ResidualTerms residualTerms(const StepContext&, const ConstraintData&) const { return {}; }

 private:
  int first_slack_ = -1;
};

// What a target-mode constraint (the goal of a transition) says of the state each step.
struct TargetAssessment {
  enum class Status : std::uint8_t {
    kApproaching,  // not there yet; `residual` measures how far
    kRestarted,    // an approach phase ended and the next began: its residual is new
    kReached,      // within the switching tolerances: the mode switches
  };
  Status status = Status::kApproaching;
  double residual = 0.0;  // for the progress test (m, plus 0.1 m per rad)
};

class TargetConstraint : public ConstraintModel {
 public:
  // The target mode's rows are steered through slacks, all of one weight.
  double slackWeight() const override { return tuning::kSlackWeight; }
  // May advance an approach phase (and then recalculate `data` for the new phase).
  virtual TargetAssessment assess(const StepContext&, ConstraintData&) const = 0;
  // Switches `state` into the target mode, without a jump.
  virtual void enter(const StepContext&, State& state) const = 0;
  // Moving fingers: where this phase sends them, over the mode's (System::holdFingers) in
  // `setpoint`; a grasp closes them before it holds, a placement opens them before it lets go.
  virtual void moveFingers(const StepContext&, const ConstraintData&, Eigen::VectorXd& /*setpoint*/) const {}
  // The surface the cube may touch on its way to the target (a placement's), or -1.
  virtual int surfaceTouched() const { return -1; }
};

// The typed side of a model: its data class, cast here once.
template <class Data, class Base = ConstraintModel>
class ModelWithData : public Base {
 protected:
  static Data& data(ConstraintData& d) { return static_cast<Data&>(d); }
  static const Data& data(const ConstraintData& d) { return static_cast<const Data&>(d); }
};

// Rotation vector taking `desired` to `actual` (both world orientations).
inline Eigen::Vector3d rotationError(const Eigen::Matrix3d& actual, const Eigen::Matrix3d& desired) {
  const Eigen::AngleAxisd aa(actual * desired.transpose());
  return aa.angle() * aa.axis();
}

inline Eigen::Vector3d clampNorm(const Eigen::Vector3d& v, double max_norm) {
  const double n = v.norm();
  return n > max_norm ? Eigen::Vector3d(v * (max_norm / n)) : v;
}

}  // namespace dcgplan::control
