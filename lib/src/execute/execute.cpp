// Trials of a plan in true worlds: closed loop (the plan's controllers from the true state, with
// replanning when one fails), open loop (the planned joint accelerations replayed), each judged
// by the verifier on its own result file.
#include "dcgplan/execute/execute.hpp"
#include "dcgplan/core/index.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>
#include <nlohmann/json.hpp>
#include <thread>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/plan_record.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/verify/verify.hpp"
#include "trial.hpp"

namespace dcgplan::execute {

namespace {

constexpr int kMaxDraws = 1000;                  // per trial: draws of an invalid start state before giving up
constexpr double kExecutionHorizonFactor = 2.0;  // a transition runs at most this many planning horizons
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

[[noreturn]] void refuse(const std::string& key, const std::string& message) {
  throw InputError(Diagnostic{"", 0, 0, key, message});
}

// The stream of trial `index`: the same whichever thread runs it (splitmix64 of seed and index).
std::uint64_t trialSeed(std::uint64_t seed, int index) {
  std::uint64_t z = seed * 0x9E3779B97F4A7C15ull + static_cast<std::uint64_t>(index) + 1;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

// The cause a verifier finding is reported as: the kind of violation, with the cube riding off
// its surface and the goal missed named as the executions' causes.
std::string causeOf(verify::ViolationKind kind) {
  if (kind == verify::ViolationKind::kPlacementExtent) return "object_lost";
  if (kind == verify::ViolationKind::kGoal) return "missed_goal";
  return verify::kindName(kind);
}

}  // namespace

const char* modeName(Mode mode) { return mode == Mode::kOpenLoop ? "open-loop" : "closed-loop"; }

struct Execution::Impl {
  Scenario scenario;  // the plan's world, as planned
  std::unique_ptr<control::System> system;
  ControllerParameters planned_controller;       // as the plan was simulated (scenario.controller: as executed)
  std::vector<control::Controller> controllers;  // the plan's, as executed

  // One trial's world: the scenario with the draw applied, its system (the plan's own when the
  // surfaces move as planned: the system depends on the world only through them) and a worker.
  struct World {
    std::unique_ptr<Scenario> scenario;  // on the heap: the system refers to it, the World moves
    std::unique_ptr<control::System> own_system;
    const control::System* system = nullptr;
    std::unique_ptr<control::Worker> worker;
    control::State start;
  };

  // A valid true world for the draw, or nothing when its start state is invalid.
  std::optional<World> worldFor(const Draw& draw) const {
    World w;
    w.scenario = std::make_unique<Scenario>(trueWorld(scenario, draw));
    const Scenario& truth = *w.scenario;
    const SurfaceSpec* support = truth.findSurface(truth.object.start_support);
    if (support && !support->isOver(truth.object.start_pose.translation())) return std::nullopt;  // off its support
    if (draw.belt_factor != 1.0) {
      w.own_system = std::make_unique<control::System>(truth);
      w.system = w.own_system.get();
    } else {
      w.system = system.get();
    }
    w.worker = std::make_unique<control::Worker>(*w.system);
    w.start = control::startState(*w.system);
    w.start.q = Eigen::VectorXd(w.system->numJoints());
    for (std::size_t r = 0; r < truth.robots.size(); ++r)
      w.start.q.segment(w.system->robot(static_cast<int>(r)).offset, truth.robots[r].start.size()) =
          truth.robots[r].start;
    w.start.object_pose = truth.object.start_pose;
    if (!control::checkStartState(*w.system, *w.worker, w.start).empty()) return std::nullopt;
    return w;
  }
};

Execution::Execution(ResultFile plan, Options options)
    : plan_(std::move(plan)), options_(std::move(options)), impl_(std::make_unique<Impl>()) {
  if (options_.trials < 1) refuse("trials", "must be at least 1, got " + std::to_string(options_.trials));
  if (!(options_.replan_time_limit > 0.0)) refuse("replan-time-limit", "must be positive");
  if (options_.max_replans < 0) refuse("max-replans", "must not be negative");
  if (options_.replan && options_.mode == Mode::kOpenLoop)
    refuse("replan", "replanning needs the closed loop (--mode closed-loop)");
  if (plan_.plan.kind.empty() || plan_.trajectory.size() == 0)
    refuse("plan", "the result file has no plan to execute (status '" + plan_.result.status + "')");
  if (plan_.info.scenario_file.empty())
    refuse("plan", "the result file does not say where its scenario was (written by an older dcgplan): plan it again");
  impl_->scenario = parseScenario(plan_.scenario_yaml, plan_.info.scenario_file);
  for (const auto& [key, value] : plan_.plan.controller) setControllerParameter(impl_->scenario.controller, key, value);
  impl_->planned_controller = impl_->scenario.controller;
  // The fail-fast rules are the planner's predictions of transitions that would not work; an
  // executing robot runs its controllers until they end by themselves (docs/execution.md). And a
  // transition may take longer than the planner's horizon let it (a slower belt brings the cube
  // later).
  impl_->scenario.controller.fail_fast = false;
  impl_->scenario.controller.horizon = kExecutionHorizonFactor * impl_->planned_controller.horizon;
  impl_->system = std::make_unique<control::System>(impl_->scenario);
  if (impl_->system->jointNames() != plan_.trajectory.joint_names)
    refuse("plan", "the plan's joints do not match its scenario's robots (was the scenario's URDF changed?)");
  impl_->controllers = detail::executable(planControllers(plan_.plan), impl_->planned_controller.horizon);
}

Execution::~Execution() = default;

const Scenario& Execution::scenario() const { return impl_->scenario; }

Trial Execution::runTrial(int index) const {
  const Impl& impl = *impl_;
  const control::System& planned = *impl.system;
  const int J = planned.numJoints();
  Trial trial;
  trial.index = index;
  std::mt19937_64 rng(trialSeed(options_.seed, index));

  std::optional<Impl::World> world;
  int redraws = 0;
  for (; redraws < kMaxDraws; ++redraws) {
    trial.draw = drawPerturbation(options_.perturbation, J, rng);
    if ((world = impl.worldFor(trial.draw))) break;
  }
  trial.draw.redraws = redraws;
  if (!world) {
    trial.cause = "no_valid_draw";
    trial.detail = "no draw of " + std::to_string(kMaxDraws) + " gave a valid start state";
    return trial;
  }
  trial.draw.start_offset = world->start.q - planned.startConfiguration();  // after clamping into the limits
  const control::System& system = *world->system;
  world->worker->setObjectSensingNoise(options_.perturbation.sensing, trial.draw.sensing_seed,
                                       options_.sensing_filter_gain);
  const detail::PlanContext context{plan_, options_, impl.planned_controller, impl.controllers};
  const detail::TrialWorld true_world{system, *world->worker, world->start, trial.draw.start_offset};
  detail::Motion motion = options_.mode == Mode::kClosedLoop
                              ? detail::runClosedLoop(context, true_world, trialSeed(options_.seed, index))
                              : detail::replayOpenLoop(context, true_world);
  trial.replans = motion.replans;
  trial.replanning_time_s = motion.replanning_time_s;
  trial.cause = motion.cause;
  trial.detail = motion.detail;

  // The trial's own result file, in the true world; the verifier judges it.
  planning::PlanOutcome outcome;
  outcome.status = planning::PlannerStatus::kSolved;
  outcome.statistics.execution_time_s = motion.executed.samples.empty() ? 0.0 : motion.executed.samples.back().t;
  outcome.path = std::move(motion.executed);
  ResultFile file = makeResultSkeleton(*world->scenario, system.graph());
  file.info.seed = options_.seed;
  file.info.threads = 1;
  file.info.planner = plan_.info.planner;
  file.info.command_line = options_.command_line;
  recordOutcome(outcome, system.jointNames(), file);
  file.plan.controller = plan_.plan.controller;
  if (options_.inject_fault) options_.inject_fault(file);
  trial.execution_time_s =
      file.trajectory.size() ? file.trajectory.t[static_cast<Eigen::Index>(file.trajectory.size()) - 1] : 0.0;
  if (trial.cause.empty()) {  // the motion went through: the verifier has the last word
    const verify::Report report = verify::verifyResult(file);
    if (!report.ok()) {
      const verify::Violation* first = verify::firstViolation(report);
      trial.cause = first ? causeOf(first->kind) : "verify_failed";
      trial.detail = first ? first->message : "the verifier refused the trajectory";
    }
  }
  trial.succeeded = trial.cause.empty();
  file.result.status = trial.succeeded ? "solved" : "failed";
  file.result.execution_time_s = trial.succeeded ? trial.execution_time_s : kNaN;
  ExecutionData& e = file.execution.emplace();
  e.plan_file = options_.plan_file;
  e.mode = modeName(options_.mode);
  e.replan = options_.replan;
  e.trial = index;
  e.seed = options_.seed;
  e.outcome = trial.succeeded ? "succeeded" : trial.cause;
  e.detail = trial.detail;
  e.replans = trial.replans;
  e.replanning_time_s = trial.replanning_time_s;
  e.perturbation = perturbationText(options_.perturbation);
  e.cube_offset = trial.draw.cube_offset;
  e.cube_yaw = trial.draw.cube_yaw;
  e.belt_factor = trial.draw.belt_factor;
  e.start_offset = trial.draw.start_offset;
  e.redraws = trial.draw.redraws;
  if (options_.keep_results) trial.result = std::move(file);
  return trial;
}

Report Execution::run(const std::function<void(const Trial&)>& on_trial) const {
  const auto started = std::chrono::steady_clock::now();
  Report report;
  report.trials.resize(static_cast<std::size_t>(options_.trials));
  const int threads = std::clamp(
      options_.threads > 0 ? options_.threads : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())), 1,
      options_.trials);
  std::atomic<int> next{0};
  std::mutex report_mutex;
  std::exception_ptr error;
  const auto work = [&] {
    for (int i = next++; i < options_.trials; i = next++) {
      try {
        Trial trial = runTrial(i);
        std::lock_guard lock(report_mutex);
        if (on_trial) on_trial(trial);
        at(report.trials, i) = std::move(trial);
      } catch (...) {
        std::lock_guard lock(report_mutex);
        if (!error) error = std::current_exception();
        next = options_.trials;
      }
    }
  };
  std::vector<std::thread> workers;
  for (int t = 1; t < threads; ++t) workers.emplace_back(work);
  work();
  for (std::thread& t : workers) t.join();
  if (error) std::rethrow_exception(error);
  report.summary = summarize(report.trials);
  report.summary.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return report;
}

Summary summarize(const std::vector<Trial>& trials) {
  Summary s;
  std::vector<double> times;
  for (const Trial& t : trials) {
    ++s.trials;
    s.redraws += t.draw.redraws;
    s.replans += t.replans;
    s.trials_replanned += t.replans > 0 ? 1 : 0;
    if (t.succeeded) {
      ++s.succeeded;
      times.push_back(t.execution_time_s);
    } else {
      ++s.failures[t.cause];
    }
  }
  s.success_rate = s.trials ? static_cast<double>(s.succeeded) / s.trials : 0.0;
  std::sort(times.begin(), times.end());
  const std::size_t n = times.size();
  s.execution_time_median_s = n == 0 ? kNaN : (n % 2 ? times[n / 2] : 0.5 * (times[n / 2 - 1] + times[n / 2]));
  s.execution_time_max_s = n == 0 ? kNaN : times.back();
  return s;
}

std::string summaryJson(const Summary& s, const Options& options) {
  const auto number = [](double v) {
    return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
  };
  nlohmann::ordered_json out;
  out["trials"] = s.trials;
  out["succeeded"] = s.succeeded;
  out["success_rate"] = s.success_rate;
  out["redraws"] = s.redraws;
  out["replans"] = s.replans;
  out["trials_replanned"] = s.trials_replanned;
  out["failures"] = nlohmann::ordered_json::object();
  for (const auto& [cause, count] : s.failures) out["failures"][cause] = count;
  out["execution_time_s"] = {{"median", number(s.execution_time_median_s)}, {"max", number(s.execution_time_max_s)}};
  out["seconds"] = s.seconds;
  out["mode"] = modeName(options.mode);
  out["perturb"] = perturbationText(options.perturbation);
  out["seed"] = options.seed;
  out["replan"] = options.replan;
  return out.dump();
}

}  // namespace dcgplan::execute
