// dcgplan.plan: one run as `dcgplan run` makes it (run::Run), without the GIL, stopped by Ctrl-C.
#include <fmt/core.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <algorithm>
#include <chrono>
#include <exception>
#include <future>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "arguments.hpp"
#include "bindings.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/planning/planner.hpp"
#include "dcgplan/run/run.hpp"

namespace dcgplan::python {

namespace {

// How often the calling thread looks for a signal (Ctrl-C) while the planner runs.
constexpr std::chrono::milliseconds kSignalPollPeriod{50};

template <class Choice>
Choice strategyArgument(const std::string& value, const char* name) {
  if (const std::optional<Choice> s = strategyNamed<Choice>(value)) return *s;
  throw py::value_error(std::string(name) + " must be 'informed' or 'uniform', not '" + value + "'");
}

// The call as it would be typed, for the result's command_line.
std::string callText(const Scenario& scenario, const run::RunChoices& c, const std::optional<std::string>& strategy,
                     const std::optional<std::string>& targets, const std::optional<std::filesystem::path>& output) {
  std::string out = "dcgplan.plan(" + scenario.name;
  if (c.seed) out += fmt::format(", seed={}", *c.seed);
  if (c.threads > 0) out += fmt::format(", threads={}", c.threads);
  if (c.time_limit) out += fmt::format(", time_limit={:g}", *c.time_limit);
  if (strategy) out += fmt::format(", strategy='{}'", *strategy);
  if (targets) out += fmt::format(", targets='{}'", *targets);
  if (c.optimize_seconds > 0) out += fmt::format(", optimize={:g}", c.optimize_seconds);
  if (c.planner != "dcg") out += fmt::format(", planner='{}'", c.planner);
  if (c.preset) out += fmt::format(", preset='{}'", presetName(*c.preset));
  if (output) out += fmt::format(", output='{}'", output->string());
  return out + ")";
}

// The planner's progress samples, handed from its threads to the calling thread.
class ProgressMailbox {
 public:
  void post(const planning::ProgressSample& sample) {
    const std::lock_guard<std::mutex> lock(mutex_);
    samples_.push_back(sample);
  }
  std::vector<planning::ProgressSample> take() {
    const std::lock_guard<std::mutex> lock(mutex_);
    return std::exchange(samples_, {});
  }

 private:
  std::mutex mutex_;
  std::vector<planning::ProgressSample> samples_;
};

py::dict progressDict(const planning::ProgressSample& p) {
  py::dict d;
  d["t_wall"] = p.t_wall;
  d["tree_nodes"] = p.tree_nodes;
  d["modes_reached"] = p.modes_reached;
  d["nodes_per_second"] = p.nodes_per_second;
  d["best_execution_time"] = p.best_execution_time;
  return d;
}

// Runs the planner in a thread of its own while the calling thread, without the GIL, waits for it
// and every kSignalPollPeriod takes the GIL to let Python handle pending signals and to hand the
// progress samples to `progress`. An exception from a signal handler (Ctrl-C: KeyboardInterrupt)
// or from `progress` sets the stop flag; the planner then ends with what it has (status
// "interrupted") and the exception is kept in `pending`, to be raised after the result was
// written. Python runs signal handlers in the main thread only; called from another thread, the
// planner is stopped by its time limit or by `progress`.
run::RunOutcome solveWatchingPython(const run::Run& prepared, const std::string& command_line,
                                    const py::object& progress, std::optional<py::error_already_set>& pending) {
  std::atomic<bool> stop{false};
  ProgressMailbox mailbox;
  std::optional<run::RunOutcome> outcome;
  std::exception_ptr failure;
  std::promise<void> finished;
  std::future<void> done = finished.get_future();
  const auto stopWith = [&](py::error_already_set error) {
    if (!pending) pending.emplace(std::move(error));
    stop.store(true);
  };
  {
    py::gil_scoped_release release;
    std::thread planner([&] {
      try {
        run::RunHooks hooks;
        hooks.stop = &stop;
        hooks.on_progress = [&mailbox](const planning::ProgressSample& sample) { mailbox.post(sample); };
        outcome = prepared.solve(hooks, command_line);
      } catch (...) {
        failure = std::current_exception();
      }
      finished.set_value();
    });
    while (done.wait_for(kSignalPollPeriod) != std::future_status::ready) {
      py::gil_scoped_acquire acquire;
      if (PyErr_CheckSignals() != 0) stopWith(py::error_already_set());
      for (const planning::ProgressSample& sample : mailbox.take()) {
        if (progress.is_none() || pending) break;
        try {
          progress(progressDict(sample));
        } catch (py::error_already_set& error) {
          stopWith(std::move(error));
        }
      }
    }
    planner.join();
  }
  if (failure) std::rethrow_exception(failure);
  return std::move(*outcome);
}

ResultHandle plan(const Scenario& scenario, std::optional<std::uint64_t> seed, std::optional<int> threads,
                  std::optional<double> time_limit, std::optional<std::string> strategy,
                  std::optional<std::string> targets, double optimize, const std::string& planner,
                  std::optional<std::filesystem::path> output, bool paper, std::optional<bool> repeat_transitions,
                  std::optional<double> min_random_duration, std::optional<bool> fail_fast,
                  std::optional<double> time_weight, bool save_tree, const py::object& progress,
                  const std::map<std::string, std::string>& planner_parameters, std::optional<bool> shortcut,
                  std::optional<bool> prune, std::optional<std::vector<std::string>> informed_targets,
                  std::optional<double> goal_margin, std::optional<bool> torque_limits,
                  std::optional<std::string> preset, const std::map<std::string, double>& controller) {
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress must be callable or None");
  run::RunChoices choices;
  if (!planning::findPlanner(planner))
    throw py::value_error("unknown planner '" + planner + "' (offered: " + planning::plannerList() + ")");
  choices.planner = planner;
  choices.seed = seed;
  if (threads) {
    if (*threads < 1) throw py::value_error("threads must be at least 1, not " + std::to_string(*threads));
    choices.threads = *threads;
  }
  if (time_limit && !(*time_limit > 0)) throw py::value_error("time_limit must be positive");
  choices.time_limit = time_limit;
  if (strategy) choices.selection = strategyArgument<NodeSelection>(*strategy, "strategy");
  if (targets) choices.targets = strategyArgument<TargetSampling>(*targets, "targets");
  if (informed_targets) {
    choices.informed_targets = informedTargetsFromParts(*informed_targets);
    if (!choices.informed_targets)
      throw py::value_error("informed_targets: expected a list of 'goal', 'handover', 'grasp', each at most once");
  }
  if (!(optimize >= 0)) throw py::value_error("optimize must be 0 or more (seconds)");
  choices.optimize_seconds = optimize;
  if (paper && preset && *preset != "paper")
    throw py::value_error("paper=True and preset='" + *preset + "' together: give one of them");
  if (paper) choices.preset = PlannerPreset::kPaper;
  choices.controller_parameters.assign(controller.begin(), controller.end());
  if (preset) {
    choices.preset = presetNamed(*preset);
    if (!choices.preset)
      throw py::value_error("preset must be 'default', 'paper' or 'paper-strict', not '" + *preset + "'");
  }
  choices.repeat_transitions = repeat_transitions;
  if (min_random_duration && !(*min_random_duration >= 0))
    throw py::value_error("min_random_duration must be 0 or more");
  choices.min_random_duration = min_random_duration;
  choices.fail_fast = fail_fast;
  choices.torque_limits = torque_limits;
  if (time_weight) {
    if (!(*time_weight >= 0)) throw py::value_error("time_weight must be 0 or more");
    choices.time_weight = *time_weight;
  }
  choices.save_tree = save_tree;
  choices.planner_parameters = planner_parameters;
  choices.shortcut = shortcut;
  choices.prune = prune;
  if (goal_margin && !(*goal_margin >= 0)) throw py::value_error("goal_margin must be 0 or more (m)");
  choices.goal_margin = goal_margin;

  std::optional<run::Run> prepared;
  try {
    py::gil_scoped_release release;
    prepared.emplace(scenario, choices);
  } catch (const InputError& e) {
    if (e.diagnostics().size() == 1 && e.diagnostics().front().key == "planner-param")
      throw py::value_error(e.diagnostics().front().message);  // an argument, not the scenario
    raiseInputError(ErrorClass::kScenario, e);
  }
  if (output) checkResultFileWritable(*output);  // fail before planning, not after (InputError)

  std::optional<py::error_already_set> pending;
  run::RunOutcome outcome =
      solveWatchingPython(*prepared, callText(scenario, choices, strategy, targets, output), progress, pending);
  ResultHandle result{std::make_shared<const ResultFile>(std::move(outcome.result)), std::nullopt};
  if (output) {
    try {
      py::gil_scoped_release release;
      writeResultFile(*output, *result.data);  // atomic
    } catch (const ResultWriteError& e) {
      // An OSError that keeps the plan: its `result` (save it elsewhere with result.save(path)).
      py::object error = py::module_::import("builtins")
                             .attr("OSError")(std::string(e.what()) + " (the plan is kept: the exception's result)");
      error.attr("result") = py::cast(result);
      PyErr_SetObject(PyExc_OSError, error.ptr());
      throw py::error_already_set();
    }
    result.file = output->string();
  }
  if (pending) {
    // The interrupted run's result goes with the exception (KeyboardInterrupt.result).
    pending->value().attr("result") = py::cast(result);
    throw std::move(*pending);
  }
  return result;
}

// plan()'s arguments read by name, each checked with a message that names it.
ResultHandle planFromArguments(const py::args& args, const py::kwargs& kwargs) {
  const Arguments a("plan",
                    {"scenario",
                     "seed",
                     "threads",
                     "time_limit",
                     "strategy",
                     "targets",
                     "optimize",
                     "planner",
                     "output",
                     "paper",
                     "repeat_transitions",
                     "min_random_duration",
                     "fail_fast",
                     "time_weight",
                     "save_tree",
                     "progress",
                     "planner_parameters",
                     "shortcut",
                     "prune",
                     "informed_targets",
                     "goal_margin",
                     "torque_limits",
                     "preset",
                     "controller"},
                    9, args, kwargs);
  const py::object given = a.get("scenario");
  if (given.is_none())
    throw py::type_error("plan() missing its argument 'scenario' (a dcgplan.Scenario or a scenario file's path)");
  const py::object scenario = py::isinstance<Scenario>(given) ? given : [&] {
    if (!PyUnicode_Check(given.ptr()) && !py::hasattr(given, "__fspath__"))
      throw py::type_error("scenario must be a dcgplan.Scenario or a scenario file's path (str or os.PathLike), not " +
                           describe(given));
    return py::module_::import("dcgplan").attr("load_scenario")(given);  // ScenarioError for a bad file
  }();
  const std::optional<std::int64_t> seed = a.integer("seed", 0), threads = a.integer("threads", 1);
  if (threads && *threads > 65536)
    throw py::value_error("threads must be at most 65536, not " + std::to_string(*threads));
  const py::object progress = a.get("progress");
  if (!progress.is_none() && !PyCallable_Check(progress.ptr()))
    throw py::type_error("progress must be callable or None, not " + describe(progress));
  return plan(scenario.cast<const Scenario&>(),
              seed ? std::optional<std::uint64_t>(static_cast<std::uint64_t>(*seed)) : std::nullopt,
              threads ? std::optional<int>(static_cast<int>(*threads)) : std::nullopt, a.positive("time_limit"),
              a.text("strategy"), a.text("targets"), a.numberAtLeast("optimize", 0).value_or(0.0),
              a.text("planner").value_or("dcg"), a.path("output"), a.flag("paper").value_or(false),
              a.flag("repeat_transitions"), a.numberAtLeast("min_random_duration", 0), a.flag("fail_fast"),
              a.numberAtLeast("time_weight", 0), a.flag("save_tree").value_or(false), progress,
              a.textMap("planner_parameters"), a.flag("shortcut"), a.flag("prune"), a.texts("informed_targets"),
              a.numberAtLeast("goal_margin", 0), a.flag("torque_limits"), a.text("preset"), a.numberMap("controller"));
}

}  // namespace

void bindPlan(py::module_& m) {
  py::options options;
  options.disable_function_signatures();  // the signature below: pybind11's would read (*args, **kwargs)
  m.def(
      "plan", &planFromArguments,
      R"(plan(scenario, seed=None, threads=None, time_limit=None, strategy=None, targets=None, optimize=0.0, planner='dcg', output=None, *, paper=False, repeat_transitions=None, min_random_duration=None, fail_fast=None, time_weight=None, save_tree=False, progress=None, planner_parameters={}, shortcut=None, prune=None, informed_targets=None, goal_margin=None, torque_limits=None, preset=None, controller={}) -> dcgplan.Result

Plans `scenario` (a dcgplan.Scenario, or a scenario file's path) as `dcgplan run` does and returns a dcgplan.Result.

Every candidate plan is checked by the verifier before it counts (the checks of verify()), so a
"solved" result holds a trajectory that verify() accepts. The arguments are those of
`dcgplan run`; None keeps the scenario's value (Scenario.planner):
  seed          the random generators' seed (int >= 0)
  threads       planner threads (default: one per core; 1 with a seed is deterministic)
  time_limit    wall-clock limit in seconds
  strategy      node selection: 'informed' or 'uniform' (the paper's)
  targets       random controllers' targets: 'informed' or 'uniform' (the paper's)
  informed_targets (keyword) with informed targets, the parts used: a list of 'goal',
                'handover', 'grasp' (`--informed-targets`; None: the scenario's, all three)
  optimize      after the first solution keep searching this many seconds for a faster one
  planner       the planner by name: 'dcg', or OMPL's 'ompl-rrt', 'ompl-kpiece', 'ompl-sst',
                'ompl-est', 'ompl-pdst' (single-threaded; docs/planner.md)
  planner_parameters (keyword) an OMPL planner's parameters, {name: value as str}, as
                `dcgplan run --planner-param NAME=VALUE`
  shortcut      (keyword) shorten the first plan, with optimize each new best (`--[no-]shortcut`;
                None: the scenario's, on except in the paper preset)
  prune         (keyword) branch and bound once a plan is found (`--[no-]prune`; None: the
                scenario's, on except in the paper preset)
  goal_margin   (keyword) metres the goal test keeps the cube inside the goal region
                (`--goal-margin`; None: the scenario's, 0.02 except in the paper preset)
  torque_limits (keyword) keep every joint torque within its effort limit (`--[no-]torque-limits`;
                None: the scenario's, on when every robot has inertials, off in the paper preset)
  preset        (keyword) 'default', 'paper' or 'paper-strict' (`--paper`, `--paper-strict`;
                None: the scenario's); paper=True is preset='paper'
  controller    (keyword) controller keys of the scenario file set by name, {key: number}
                (`--controller KEY=VALUE`; flags as True/False, random_motion 0 timed, 1 pd)
  output        a result file to write (str or os.PathLike), the file `dcgplan run -o` writes, atomically
  paper, repeat_transitions, min_random_duration, fail_fast, time_weight, save_tree (keywords):
                as the options of `dcgplan run` with those names (docs/planner.md)
  progress      (keyword) a callable, called in the calling thread about once a second with a dict
                of t_wall, tree_nodes, modes_reached, nodes_per_second, best_execution_time (NaN
                until a solution exists): the progress lines of `dcgplan run`

The GIL is released while planning: other Python threads run. Ctrl-C (SIGINT, or any signal
handler that raises), or an exception raised by `progress`, stops the search: the result found so far is written to `output` (status
"interrupted"), then that exception (KeyboardInterrupt for Ctrl-C) is raised with that Result as
its `result` attribute. Signals are handled when plan() runs in the main thread.
Raises ScenarioError for a start state that violates the scenario's constraints or a goal out of
reach, InputError for an output that cannot be created, OSError when writing it fails (its `result` is the Result, which result.save(path) writes elsewhere), and
TypeError (an argument of the wrong type, an unknown keyword) or ValueError (a value out of its
range) for a bad argument, one line naming it.)");
}

}  // namespace dcgplan::python
