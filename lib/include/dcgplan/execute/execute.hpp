#pragma once
// Executing a plan in a world that differs from its scenario (docs/execution.md): the cube a little
// away from where the scenario says, the belt faster or slower, the arms starting a little off,
// noisy sensing of the cube. Each trial draws its differences at random, runs the plan there
// (its feedback controllers one after the other from the true state, or its joint trajectory
// replayed open loop), optionally plans again when the plan fails, and is judged by the verifier
// on the trial's own result file, whose /world is the true world.
//
//   const execute::Execution execution(readResultFile("benchmark1.h5"), options);  // InputError if unusable
//   const execute::Report report = execution.run();
//   std::cout << report.summary.succeeded << " of " << report.summary.trials << "\n";

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::execute {

// The sizes of the differences (--perturb NAME=SIZE); 0 leaves that part of the world as planned.
struct Perturbation {
  double cube_position =
      0.0;  // m: the cube's start moved by a uniform point of a disc of this radius in its support's plane
  double cube_yaw = 0.0;    // rad: the cube turned about its support's normal by a uniform angle in [-A, A]
  double belt_speed = 0.0;  // every moving surface's velocity scaled by one uniform factor in [1-F, 1+F]
  double start_q = 0.0;     // rad: each joint's start moved by a uniform value in [-A, A] (kept inside its limits)
  double sensing = 0.0;  // m: the controllers measure a resting cube with Gaussian noise of this per axis, every step
  bool operator==(const Perturbation&) const = default;
};

// The names --perturb takes, in the order of Perturbation's fields.
const std::vector<std::string>& perturbationNames();
// Sets one size from "NAME=SIZE". Throws InputError (key "perturb") for an unknown name (saying
// which are offered), a size that is not a number, or a negative one.
void setPerturbation(std::string_view assignment, Perturbation& perturbation);
// "cube_position=0.02 cube_yaw=0.17" (the nonzero sizes), or "none".
std::string perturbationText(const Perturbation& perturbation);

// One trial's differences, as drawn.
struct Draw {
  Eigen::Vector2d cube_offset = Eigen::Vector2d::Zero();  // m, along the support's x and y axes
  double cube_yaw = 0.0;                                  // rad
  double belt_factor = 1.0;
  Eigen::VectorXd start_offset;  // rad, one per actuated joint (after clamping into the limits)
  std::uint64_t sensing_seed = 0;
  int redraws = 0;  // draws refused before this one (an invalid start state)
};

// Draws from the distributions of `perturbation` for a system of `joints` joints (the differences
// are independent; sizes of 0 draw nothing, so the world stays exact).
Draw drawPerturbation(const Perturbation& perturbation, int joints, std::mt19937_64& rng);

// The true world of a trial: `planned` with the draw applied (cube start, moving surfaces'
// velocities, robots' start configurations clamped into their limits).
Scenario trueWorld(const Scenario& planned, const Draw& draw);

enum class Mode {
  kClosedLoop,  // the plan's controllers, rebuilt from /plan, run one after the other from the true state
  kOpenLoop,    // the planned joint accelerations replayed from the true start; no feedback
};
const char* modeName(Mode mode);  // "closed-loop" | "open-loop"

struct Options {
  int trials = 100;
  std::uint64_t seed = 1;
  Perturbation perturbation;
  Mode mode = Mode::kClosedLoop;
  bool replan = false;             // closed loop: plan again when a controller fails
  double replan_time_limit = 2.0;  // s, each replan's time limit (and the time the world moves on meanwhile)
  int max_replans = 5;             // per trial
  int threads = 0;                 // trials run in parallel; 0: one per core
  // With sensing noise: each step the controllers' estimate of the cube moves this share of the
  // way to the new measurement (a first-order filter; 1: they see the raw measurements).
  double sensing_filter_gain = 0.05;
  bool keep_results = false;  // keep each trial's result file in Trial::result (for --out-dir)
  std::string plan_file;      // the executed result file's name, recorded in each trial's /result
  std::string command_line;   // recorded in each trial's file
  // For tests: the trial's trajectory is corrupted before it is judged (a fault the verifier must
  // catch: a trial that this makes fail must not count as a success).
  std::function<void(ResultFile&)> inject_fault;
};

// One trial: what was drawn, how it ended, and its result file (with Options::keep_results).
struct Trial {
  int index = 0;
  bool succeeded = false;
  std::string cause;   // "" when it succeeded; else e.g. "hopeless", "missed_grasp", "collision"
  std::string detail;  // what went wrong, in words
  Draw draw;
  int replans = 0;
  double execution_time_s = 0.0;   // of the executed trajectory (also for a failed trial: until it failed)
  double replanning_time_s = 0.0;  // wall time of its replans
  std::optional<ResultFile> result;
};

struct Summary {
  int trials = 0;
  int succeeded = 0;
  double success_rate = 0.0;
  int redraws = 0;
  int replans = 0;
  int trials_replanned = 0;
  std::map<std::string, int> failures;                               // cause -> trials
  double execution_time_median_s = 0.0, execution_time_max_s = 0.0;  // of the succeeded trials (NaN without)
  double seconds = 0.0;                                              // wall time of the whole execution
};

struct Report {
  Summary summary;
  std::vector<Trial> trials;  // in index order
};

Summary summarize(const std::vector<Trial>& trials);
// The summary as one JSON object: trials, succeeded, success_rate, redraws, replans,
// trials_replanned, failures {cause: count}, execution_time_s {median, max}, seconds, and the
// execution's settings (mode, perturb, seed, replan).
std::string summaryJson(const Summary& summary, const Options& options);

// A plan ready to execute: its scenario rebuilt from the result file (the stored YAML, its paths
// resolved from the scenario's folder, the controller parameters the plan was simulated with).
class Execution {
 public:
  // Throws InputError for a file without a plan, a scenario that cannot be rebuilt (its URDFs
  // moved), joints that do not match the plan's, or options out of range.
  Execution(ResultFile plan, Options options);
  ~Execution();
  Execution(const Execution&) = delete;
  Execution& operator=(const Execution&) = delete;

  const Scenario& scenario() const;
  const ResultFile& plan() const { return plan_; }
  const Options& options() const { return options_; }

  // All trials (in parallel, Options::threads); `on_trial` is called once per trial as it ends
  // (from the worker threads, one at a time).
  Report run(const std::function<void(const Trial&)>& on_trial = {}) const;
  // Trial `index` alone: the same as in run(), whatever the threads.
  Trial runTrial(int index) const;

 private:
  struct Impl;
  ResultFile plan_;
  Options options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dcgplan::execute
