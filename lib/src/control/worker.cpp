#include <sstream>

#include "worker_impl.hpp"

namespace dcgplan::control {

Worker::Worker(const System& system) : impl_(std::make_unique<Impl>(system)) {}
Worker::~Worker() = default;

State startState(const System& system) {
  State state;
  state.mode = system.startMode();
  state.q = system.startConfiguration();
  state.qd = Eigen::VectorXd::Zero(system.numJoints());
  state.t = 0.0;
  state.object_pose = system.scenario().object.start_pose;
  return state;
}

std::string checkStartState(const System& system, Worker& worker, const State& state) {
  Worker::Impl& w = worker.impl();
  const Eigen::VectorXd& lower = system.positionLower();
  const Eigen::VectorXd& upper = system.positionUpper();
  for (int i = 0; i < system.numJoints(); ++i) {
    if (state.q[i] < lower[i] || state.q[i] > upper[i]) {
      std::ostringstream out;
      out << system.jointNames()[static_cast<std::size_t>(i)] << " = " << state.q[i] << " is outside its limits ["
          << lower[i] << ", " << upper[i] << "]";
      return out.str();
    }
  }
  State evaluated = state;
  w.evaluate(evaluated);
  for (std::size_t i = 0; i < w.pair_count; ++i) {
    const auto& pair = w.pairs[i];
    const double margin = std::min(w.requiredMargin(pair.a, pair.b, -1), system.scenario().controller.gripper_object_margin);
    if (pair.result.distance < margin) {
      std::ostringstream out;
      out << system.sceneDescription()->body(pair.a).name << " and " << system.sceneDescription()->body(pair.b).name;
      if (pair.result.distance < 0) out << " are in collision (penetration " << -pair.result.distance << " m)";
      else out << " are " << pair.result.distance << " m apart (at least " << margin << " m needed)";
      return out.str();
    }
  }
  return "";
}

}  // namespace dcgplan::control
