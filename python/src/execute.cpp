// dcgplan.execute: a plan run in worlds that differ from its scenario, as `dcgplan execute` runs it.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <charconv>
#include <cmath>

#include "bindings.hpp"
#include "dcgplan/execute/execute.hpp"
#include "dcgplan/io/result_file.hpp"

namespace dcgplan::python {

namespace {

// The summary with the keys and values of `dcgplan execute --json` (one list of them: summaryJson).
py::dict summaryDict(const execute::Summary& s, const execute::Options& o) {
  return py::module_::import("json").attr("loads")(execute::summaryJson(s, o));
}

py::dict trialDict(execute::Trial& t) {
  py::dict d;
  d["index"] = t.index;
  d["succeeded"] = t.succeeded;
  d["cause"] = t.cause;
  d["detail"] = t.detail;
  d["replans"] = t.replans;
  d["execution_time_s"] = t.execution_time_s;
  d["replanning_time_s"] = t.replanning_time_s;
  d["redraws"] = t.draw.redraws;
  d["cube_offset"] = std::vector<double>{t.draw.cube_offset.x(), t.draw.cube_offset.y()};
  d["cube_yaw"] = t.draw.cube_yaw;
  d["belt_factor"] = t.draw.belt_factor;
  d["start_offset"] =
      std::vector<double>(t.draw.start_offset.data(), t.draw.start_offset.data() + t.draw.start_offset.size());
  d["result"] = t.result
                    ? py::cast(ResultHandle{std::make_shared<const ResultFile>(std::move(*t.result)), std::nullopt})
                    : py::none();
  return d;
}

py::dict executePlan(const py::object& result_or_path, int trials, std::uint64_t seed,
                     const std::map<std::string, double>& perturb, const std::string& mode, bool replan,
                     double replan_time_limit, std::optional<int> threads) {
  execute::Options o;
  if (trials < 1) throw py::value_error("trials must be at least 1, not " + std::to_string(trials));
  o.trials = trials;
  o.seed = seed;
  if (mode != "closed-loop" && mode != "open-loop")
    throw py::value_error("mode must be 'closed-loop' or 'open-loop', not '" + mode + "'");
  o.mode = mode == "open-loop" ? execute::Mode::kOpenLoop : execute::Mode::kClosedLoop;
  o.replan = replan;
  if (!(replan_time_limit > 0)) throw py::value_error("replan_time_limit must be positive");
  o.replan_time_limit = replan_time_limit;
  if (threads) {
    if (*threads < 1) throw py::value_error("threads must be at least 1, not " + std::to_string(*threads));
    o.threads = *threads;
  }
  o.keep_results = true;
  o.command_line = "dcgplan.execute(...)";
  for (const auto& [name, size] : perturb) {
    char text[32];
    const auto end = std::to_chars(text, text + sizeof text, size).ptr;
    try {
      execute::setPerturbation(name + "=" + std::string(text, end), o.perturbation);
    } catch (const InputError& e) {
      throw py::value_error("perturb: " + e.diagnostics().front().message);
    }
  }
  ResultFile plan = resultArgument(result_or_path, &o.plan_file);
  std::optional<execute::Report> report;
  try {
    py::gil_scoped_release release;
    const execute::Execution execution(std::move(plan), o);
    report = execution.run();
  } catch (const InputError& e) {
    if (e.diagnostics().front().key == "plan") raiseInputError(ErrorClass::kResultFile, e);
    throw py::value_error(e.diagnostics().front().message);
  }
  py::dict out = summaryDict(report->summary, o);
  py::list list;
  for (execute::Trial& t : report->trials) list.append(trialDict(t));
  out["results"] = list;
  return out;
}

}  // namespace

void bindExecute(py::module_& m) {
  m.def("execute", &executePlan, py::arg("result"), py::kw_only(), py::arg("trials") = 100, py::arg("seed") = 1,
        py::arg("perturb") = std::map<std::string, double>{}, py::arg("mode") = "closed-loop",
        py::arg("replan") = false, py::arg("replan_time_limit") = 2.0, py::arg("threads") = py::none(),
        R"(Runs the plan of `result` (a dcgplan.Result, or the path of a result file) in worlds that differ
from its scenario, as `dcgplan execute` does (docs/execution.md), and returns its summary as a dict:
trials, succeeded, success_rate, redraws, replans, trials_replanned, failures {cause: count},
execution_time_s {median, max} (None without a success), seconds, mode, perturb, seed, replan;
and results, one dict per trial: index, succeeded, cause ('' on success), detail,
replans, execution_time_s, replanning_time_s, redraws, cube_offset, cube_yaw, belt_factor,
start_offset and result (the trial's dcgplan.Result: its world is the true world, so verify()
and save work on it).
  trials     how many (each draws its own differences from `seed`; reproducible, any threads)
  perturb    {name: size}: cube_position (m), cube_yaw (rad), belt_speed (fraction), start_q
             (rad), sensing (m); missing names stay exact
  mode       'closed-loop' (the plan's controllers from the true state) or 'open-loop' (the
             planned joint trajectory replayed)
  replan     closed loop: plan again from the true state when a controller fails (at most 5
             times, each within replan_time_limit seconds while the world moves on)
  threads    trials in parallel (default: one per core)
Raises ResultFileError for a file without a plan (or unreadable), ValueError for a bad argument.
The GIL is released while the trials run.)");
}

}  // namespace dcgplan::python
