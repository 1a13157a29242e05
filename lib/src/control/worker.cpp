#include <optional>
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

namespace {

struct StartProblem {
  std::string message;
  std::string pointer;  // the scenario value responsible (JSON pointer)
};

std::optional<StartProblem> findStartProblem(const System& system, Worker& worker, const State& state) {
  Worker::Impl& w = worker.impl();
  const Eigen::VectorXd& lower = system.positionLower();
  const Eigen::VectorXd& upper = system.positionUpper();
  for (int i = 0; i < system.numJoints(); ++i) {
    if (state.q[i] < lower[i] || state.q[i] > upper[i]) {
      std::ostringstream out;
      out << system.jointNames()[static_cast<std::size_t>(i)] << " = " << state.q[i] << " is outside its limits ["
          << lower[i] << ", " << upper[i] << "]";
      int robot = 0;
      while (robot + 1 < static_cast<int>(system.robots().size()) && system.robot(robot + 1).offset <= i) ++robot;
      return StartProblem{out.str(), "/robots/" + std::to_string(robot) + "/start/" + std::to_string(i - system.robot(robot).offset)};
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
      // Said at the value that places the moving body: the cube's start pose, else the start of
      // the (first) robot involved.
      std::string pointer = "/object/start_pose";
      if (pair.a != system.objectBody() && pair.b != system.objectBody()) {
        const int robot = system.robotOfBody(pair.a) >= 0 ? system.robotOfBody(pair.a) : system.robotOfBody(pair.b);
        pointer = "/robots/" + std::to_string(std::max(robot, 0)) + "/start";
      }
      return StartProblem{out.str(), pointer};
    }
  }
  return std::nullopt;
}

}  // namespace

std::string checkStartState(const System& system, Worker& worker, const State& state) {
  const std::optional<StartProblem> problem = findStartProblem(system, worker, state);
  return problem ? problem->message : std::string();
}

std::optional<Diagnostic> startStateDiagnostic(const System& system) {
  Worker worker(system);
  const std::optional<StartProblem> problem = findStartProblem(system, worker, startState(system));
  if (!problem) return std::nullopt;
  return system.scenario().diagnosticAt(problem->pointer, "invalid start state: " + problem->message);
}

}  // namespace dcgplan::control
