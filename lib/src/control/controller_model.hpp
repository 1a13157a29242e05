#pragma once
// A controller as the simulation runs it: a reference input, the constraint models (with their
// data) of the current mode and, for a transition, the target mode's constraint, whose assessment
// is the end test. controller_model.cpp is where each constraint kind is registered.

#include <memory>
#include <vector>

#include "constraints/constraint_model.hpp"

namespace dcgplan::control {

class ControllerModel {
 public:
  // The model of `controller` started from `state`, or nothing with the reason in `failure` when
  // a transition cannot start (no grasp, out of reach, a hopeless placement).
  static std::unique_ptr<ControllerModel> make(const System& system, Worker::Impl& worker, const State& state,
                                               const Controller& controller, Outcome& failure);

  int variables() const { return variables_; }  // J inputs and the slacks
  // The QP's Hessian diagonal: 1 for the inputs, each model's slack weight for its slacks.
  Eigen::VectorXd hessianDiagonal() const;

  struct Entry {
    std::unique_ptr<ConstraintModel> model;
    std::unique_ptr<ConstraintData> data;
  };
  std::vector<Entry>& constraints() { return constraints_; }
  // The target mode's constraint and its data (a transition), else null.
  const TargetConstraint* target() const { return target_; }
  ConstraintData* targetData() const { return target_data_; }

 private:
  void add(const System& system, std::unique_ptr<ConstraintModel> model);
  void assignSlackColumns(int joints);

  std::vector<Entry> constraints_;
  const TargetConstraint* target_ = nullptr;
  ConstraintData* target_data_ = nullptr;
  int variables_ = 0;
};

}  // namespace dcgplan::control
