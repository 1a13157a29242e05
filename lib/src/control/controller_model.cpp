#include "controller_model.hpp"

#include "constraints/collision_barrier.hpp"
#include "constraints/grasp_pose.hpp"
#include "constraints/joint_limits.hpp"
#include "constraints/placement.hpp"
#include "constraints/surface_contact.hpp"
#include "constraints/torque_limits.hpp"
#include "laws/random.hpp"
#include "laws/transition.hpp"

namespace dcgplan::control {

namespace {

// The target mode's constraint of a transition from `state`, or nothing with the reason.
std::unique_ptr<TargetConstraint> targetConstraint(const System& system, Worker::Impl& worker, const State& state,
                                                   int to_mode, Outcome& failure) {
  const ControllerParameters& params = system.scenario().controller;
  if (system.isGrasp(to_mode)) return GraspPose::make(system, worker, state, to_mode, params, failure);
  return Placement::make(system, state, to_mode, params, failure);
}

}  // namespace

std::unique_ptr<ControllerModel> ControllerModel::make(const System& system, Worker::Impl& worker, const State& state,
                                                       const Controller& controller, Outcome& failure) {
  std::unique_ptr<TargetConstraint> target;
  if (!controller.isRandom()) {
    target = targetConstraint(system, worker, state, controller.targetMode(), failure);
    if (!target) return nullptr;
  }
  const int target_surface = target ? target->surfaceTouched() : -1;

  auto model = std::make_unique<ControllerModel>();
  // The current mode's constraints, then the target mode's (rows and failures in this order).
  model->add(system, std::make_unique<CollisionBarrier>(target_surface, worker.pairs.size()));
  model->add(system, std::make_unique<JointLimits>());
  if (system.scenario().controller.torque_limits) model->add(system, std::make_unique<TorqueLimits>());
  if (!system.isGrasp(state.mode))
    model->add(system, std::make_unique<SurfaceContact>(system.surfaceOfMode(state.mode)));
  if (target) {
    const TargetConstraint& constraint = *target;
    ConstraintData& data = model->add(system, std::move(target));
    model->law_ = std::make_unique<TransitionLaw>(system, state, constraint, data);
  } else {
    model->law_ = std::make_unique<RandomLaw>(system, state, controller.targetConfiguration());
  }
  model->assignSlackColumns(system.numJoints());
  return model;
}

ConstraintData& ControllerModel::add(const System& system, std::unique_ptr<ConstraintModel> model) {
  std::unique_ptr<ConstraintData> data = model->createData(system);
  constraints_.push_back({std::move(model), std::move(data)});
  return *constraints_.back().data;
}

// Slack columns are handed out from the last variable backwards, so the barriers' shared slack,
// the first model's, is always the last variable.
void ControllerModel::assignSlackColumns(int joints) {
  variables_ = joints;
  for (const Entry& entry : constraints_) variables_ += entry.model->slackCount();
  int next = variables_;
  for (Entry& entry : constraints_) {
    next -= entry.model->slackCount();
    entry.model->setFirstSlack(next);
  }
}

Eigen::VectorXd ControllerModel::hessianDiagonal() const {
  Eigen::VectorXd diagonal = Eigen::VectorXd::Ones(variables_);
  for (const Entry& entry : constraints_)
    diagonal.segment(entry.model->firstSlack(), entry.model->slackCount()).setConstant(entry.model->slackWeight());
  return diagonal;
}

}  // namespace dcgplan::control
