#pragma once
// A controller as the simulation runs it: its law (the reference input and the end test, laws/)
// and the constraint models (with their data) of the current mode and, for a transition, of the
// target mode, whose constraint the law assesses. controller_model.cpp is where each controller
// kind's law and each constraint kind are registered.

#include <memory>
#include <vector>

#include "constraints/constraint_model.hpp"
#include "laws/control_law.hpp"

namespace dcgplan::control {

class ControllerModel {
 public:
  // The model of `controller` started from `state`, or nothing with the reason in `failure` when
  // a transition cannot start (no grasp, out of reach, a hopeless placement). `controller` must
  // outlive the model.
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
  ControlLaw& law() { return *law_; }

 private:
  ConstraintData& add(const System& system, std::unique_ptr<ConstraintModel> model);
  void assignSlackColumns(int joints);

  std::vector<Entry> constraints_;
  std::unique_ptr<ControlLaw> law_;
  int variables_ = 0;
};

}  // namespace dcgplan::control
