// dcgplan.Result and dcgplan.Trajectory (a result's data, numpy views on it), read_result, verify.
#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>

#include "bindings.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/verify/route_bound.hpp"
#include "dcgplan/verify/torques.hpp"
#include "dcgplan/verify/verify.hpp"

namespace dcgplan::python {

ResultFile resultArgument(const py::object& result_or_path, std::string* file) {
  if (py::isinstance<ResultHandle>(result_or_path)) {
    const ResultHandle& handle = result_or_path.cast<const ResultHandle&>();
    if (file) *file = handle.file.value_or("");
    return *handle.data;
  }
  const auto path = result_or_path.cast<std::filesystem::path>();  // str or os.PathLike, else TypeError
  if (file) *file = std::filesystem::absolute(path).string();
  try {
    return readResultFile(path);
  } catch (const InputError& e) {
    raiseInputError(ErrorClass::kResultFile, e);
  }
}

using namespace pybind11::literals;

namespace {

// The trajectory of a result; keeps the result's data alive for the numpy views on it.
struct TrajectoryHandle {
  std::shared_ptr<const ResultFile> data;
  const TrajectoryData& trajectory() const { return data->trajectory; }
};

template <typename T>
py::array_t<T> arrayOf(const std::vector<T>& values) {
  return py::array_t<T>(static_cast<py::ssize_t>(values.size()), values.data());
}

py::array stringArray(const std::vector<std::string>& values) {
  return py::module_::import("numpy").attr("array")(py::cast(values), "dtype"_a = "str");
}

std::string modeName(const ResultFile& r, std::int32_t mode) {
  return mode >= 0 && static_cast<std::size_t>(mode) < r.modes.name.size() ? at(r.modes.name, mode) : "?";
}

// The times and counts of a run, in the order of `dcgplan info --csv`.
void addRunCounts(py::dict& d, const RunStatistics& s) {
  d["planning_time_s"] = s.planning_time_s;
  d["execution_time_s"] = s.execution_time_s;
  d["first_solution_time_s"] = s.first_solution_time_s;
  d["iterations"] = s.iterations;
  d["tree_nodes"] = s.tree_nodes;
  d["controllers_simulated"] = s.controllers_simulated;
  d["control_steps"] = s.control_steps;
  d["qp_solves"] = s.qp_solves;
  d["qp_time_s"] = s.qp_time_s;
  d["distance_queries"] = s.distance_queries;
}

py::dict statisticsDict(const RunStatistics& s) {
  py::dict d;
  addRunCounts(d, s);
  d["random_targets_sampled"] = s.random_targets_sampled;
  d["random_targets_rejected"] = s.random_targets_rejected;
  return d;
}

// The fields of `dcgplan info --csv`, in its order.
py::dict summaryDict(const ResultHandle& r) {
  const ResultFile& f = *r.data;
  const RunStatistics& s = f.result;
  py::dict d;
  d["scenario"] = f.info.scenario_name;
  d["seed"] = f.info.seed;
  d["threads"] = f.info.threads;
  d["status"] = s.status;
  addRunCounts(d, s);
  d["plan_controllers"] = f.plan.kind.size();
  d["dcgplan_version"] = f.info.dcgplan_version;
  d["file"] = r.file ? py::object(py::str(*r.file)) : py::object(py::none());
  d["first_execution_time_s"] = s.first_execution_time_s;
  d["route_bound_s"] = verify::routeBoundOrNone(f).seconds;
  d["max_torque_ratio"] = verify::maxTorqueRatio(verify::torquePeaksOrNone(f));
  d["dcgplan_commit"] = f.info.dcgplan_commit;
  d["preset"] = f.info.preset;
  d["settings"] = f.info.settings;
  return d;
}

py::list planList(const ResultFile& f) {
  py::list controllers;
  const PlanData& p = f.plan;
  for (std::size_t k = 0; k < p.kind.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    py::dict c;
    c["kind"] = p.kind[k];
    c["from_mode"] = modeName(f, p.from_mode[k]);
    c["to_mode"] = modeName(f, p.to_mode[k]);
    c["t_start"] = p.t_start(row);
    c["t_end"] = p.t_end(row);
    const Eigen::VectorXd target = p.target_q.row(row).transpose();
    c["target_q"] = p.kind[k] == "random" ? py::object(py::cast(target)) : py::object(py::none());
    controllers.append(c);
  }
  return controllers;
}

// A violation of either verifier (the same fields; kindName found by its kind's namespace).
template <class Violation>
py::dict violationDict(const Violation& v) {
  py::dict d;
  d["kind"] = kindName(v.kind);
  d["subject"] = v.subject;
  d["first_sample"] = v.first_sample;
  d["last_sample"] = v.last_sample;
  d["t_first"] = v.t_first;
  d["t_last"] = v.t_last;
  d["samples"] = v.samples;
  d["worst_t"] = v.worst_t;
  d["worst_excess"] = v.worst_excess;
  d["message"] = v.message;
  return d;
}

// The report of either verifier (verify::Report, crosscheck::Report: the same fields).
template <class Report>
py::dict reportDict(const Report& report, const ResultFile& file, std::size_t max_per_kind) {
  using Kind = decltype(report.violations.front().kind);
  py::dict d;
  d["ok"] = report.ok();
  d["scenario"] = file.info.scenario_name;
  d["status"] = file.result.status;
  d["samples"] = report.samples;
  d["joints"] = report.joints;
  d["bodies"] = report.bodies;
  d["checked_pairs"] = report.checked_pairs;
  d["distance_evaluations"] = report.distance_evaluations;
  d["min_distance"] = report.min_distance;
  d["min_distance_pair"] = report.min_distance_pair;
  d["min_distance_t"] = report.min_distance_t;
  d["violation_count"] = report.totalViolations();
  py::dict counts;
  for (std::size_t k = 0; k < std::size(report.counts); ++k)
    if (report.counts[k] > 0) counts[kindName(static_cast<Kind>(k))] = report.counts[k];
  d["counts"] = counts;
  py::list violations;
  for (const auto& v : report.violations) violations.append(violationDict(v));
  d["violations"] = violations;
  py::list excluded;
  for (const auto& p : report.excluded_pairs) {
    py::dict e;
    e["a"] = p.a;
    e["b"] = p.b;
    e["reason"] = p.reason;
    excluded.append(e);
  }
  d["excluded_pairs"] = excluded;
  d["seconds"] = report.seconds;
  d["text"] = formatReport(report, max_per_kind);
  return d;
}

ResultHandle readResult(const std::filesystem::path& path) {
  try {
    py::gil_scoped_release release;
    return ResultHandle{std::make_shared<const ResultFile>(readResultFile(path)), path.string()};
  } catch (const InputError& e) {
    raiseInputError(ErrorClass::kResultFile, e);
  }
}

py::dict verifyData(const ResultFile& file, std::size_t max_per_kind, bool independent) {
  try {
    if (independent) {
      crosscheck::Report report;
      {
        py::gil_scoped_release release;
        report = crosscheck::crosscheckResult(file);
      }
      py::dict d = reportDict(report, file, max_per_kind);
      d["verifier"] = "independent";
      d["min_distance_mesh"] = report.min_distance_mesh;
      return d;
    }
    verify::Report report;
    {
      py::gil_scoped_release release;
      report = verify::verifyResult(file);
    }
    py::dict d = reportDict(report, file, max_per_kind);
    d["verifier"] = "fast";
    return d;
  } catch (const InputError& e) {
    raiseInputError(ErrorClass::kResultFile, e);
  }
}

constexpr const char* kVerifyDoc = R"(The verifier's report on a result, as `dcgplan verify` checks it
(docs/result-format.md): limits, continuity, collisions, contacts, grasps, the goal.

`result` is a result file's path (str or os.PathLike) or a dcgplan.Result. Returns a dict:
ok (bool: no violation), scenario, status, samples, joints, bodies, checked_pairs,
distance_evaluations, min_distance, min_distance_pair, min_distance_t, violation_count,
counts ({kind: violating samples}), violations (list of dicts: kind, subject, first_sample,
last_sample, t_first, t_last, samples, worst_t, worst_excess, message; one per run of
consecutive samples), excluded_pairs (list of dicts: a, b, reason), seconds, text (the report
as `dcgplan verify` prints it, `max_per_kind` runs per kind) and verifier ("fast" or
"independent"). A result without a trajectory is not ok (kind "no_trajectory"). Raises
ResultFileError for a file that is not a readable result.

independent=True checks with the second verifier, as `dcgplan verify --independent` does: the
same checks and tolerances with no planner code (KDL kinematics and dynamics, FCL distances, meshes
as convex hulls); its report also has min_distance_mesh, the closest pair's distance with the
meshes themselves (NaN when neither body is a mesh).)";

}  // namespace

void bindResult(py::module_& m) {
  py::class_<TrajectoryHandle>(m, "Trajectory",
                               R"(The planned trajectory, one row per control step (/trajectory in the result file).
The arrays are read-only numpy views: N samples, J joints (Result.joint_names).)")
      .def_property_readonly(
          "t", [](const TrajectoryHandle& h) -> const Eigen::VectorXd& { return h.trajectory().t; },
          "Time (s) of each sample, from 0, strictly increasing: shape (N,).")
      .def_property_readonly(
          "q", [](const TrajectoryHandle& h) -> const Eigen::MatrixXd& { return h.trajectory().q; },
          "Joint positions: shape (N, J), columns joint_names.")
      .def_property_readonly(
          "qd", [](const TrajectoryHandle& h) -> const Eigen::MatrixXd& { return h.trajectory().qd; },
          "Joint velocities: shape (N, J).")
      .def_property_readonly(
          "u", [](const TrajectoryHandle& h) -> const Eigen::MatrixXd& { return h.trajectory().u; },
          "Joint accelerations (u[k] acts from t[k] to t[k+1]): shape (N, J).")
      .def_property_readonly(
          "object_pose", [](const TrajectoryHandle& h) -> const Eigen::MatrixXd& { return h.trajectory().object_pose; },
          "The box centre's pose, x y z qw qx qy qz: shape (N, 7).")
      .def_property_readonly(
          "object_twist",
          [](const TrajectoryHandle& h) -> const Eigen::MatrixXd& { return h.trajectory().object_twist; },
          "The box's twist, vx vy vz wx wy wz (world frame, at the centre): shape (N, 6).")
      .def_property_readonly(
          "mode", [](const TrajectoryHandle& h) { return arrayOf(h.trajectory().mode); },
          "Mode of each sample as an index into Result.modes: int32, shape (N,).")
      .def_property_readonly(
          "mode_names",
          [](const TrajectoryHandle& h) {
            std::vector<std::string> names;
            for (std::int32_t mode : h.trajectory().mode) names.push_back(modeName(*h.data, mode));
            return stringArray(names);
          },
          "Mode of each sample by name, e.g. 'table:-z': numpy str array, shape (N,).")
      .def_property_readonly(
          "joint_names", [](const TrajectoryHandle& h) { return h.trajectory().joint_names; },
          "The columns of q, qd and u: 'robot/joint'.")
      .def(
          "__len__", [](const TrajectoryHandle& h) { return h.trajectory().size(); }, "The number of samples N.")
      .def("__repr__", [](const TrajectoryHandle& h) {
        return "<dcgplan.Trajectory: " + std::to_string(h.trajectory().size()) + " samples, " +
               std::to_string(h.trajectory().joint_names.size()) + " joints>";
      });

  py::class_<ResultHandle>(m, "Result", R"(The outcome of a run: what a result file holds (docs/result-format.md).
Returned by plan() and read_result(); read-only. Times are in seconds; the statistics carry the
names of the file's /result attributes (and of `dcgplan info --csv`).)")
      .def_property_readonly(
          "status", [](const ResultHandle& r) { return r.data->result.status; },
          "'solved', 'time_limit', 'interrupted' or 'failed'.")
      .def_property_readonly(
          "solved", [](const ResultHandle& r) { return r.data->result.status == "solved"; },
          "Whether a verified plan was found.")
      .def_property_readonly(
          "file", [](const ResultHandle& r) { return r.file; },
          "The result file written by plan(output=...) or read by read_result(), or last saved to, else None.")
      .def(
          "save",
          [](ResultHandle& r, const std::filesystem::path& path) {
            {
              py::gil_scoped_release release;
              writeResultFile(path, *r.data);  // atomic, as dcgplan run writes it; ResultWriteError becomes OSError
            }
            r.file = path.string();
          },
          py::arg("path"),
          "Writes the result file (str or os.PathLike) as `dcgplan run -o` does, atomically, e.g. for a result planned "
          "without output=; `file` then names it.")
      .def_property_readonly(
          "scenario_name", [](const ResultHandle& r) { return r.data->info.scenario_name; }, "The scenario's name.")
      .def_property_readonly(
          "scenario_yaml", [](const ResultHandle& r) { return r.data->scenario_yaml; },
          "The scenario text exactly as read.")
      .def_property_readonly(
          "seed", [](const ResultHandle& r) { return r.data->info.seed; }, "The planner's seed.")
      .def_property_readonly(
          "threads", [](const ResultHandle& r) { return r.data->info.threads; }, "The planner's threads.")
      .def_property_readonly(
          "command_line", [](const ResultHandle& r) { return r.data->info.command_line; },
          "How the run was made: the dcgplan command line, or the plan() call.")
      .def_property_readonly(
          "created_utc", [](const ResultHandle& r) { return r.data->info.created_utc; },
          "When the result was made (ISO 8601, UTC).")
      .def_property_readonly(
          "dcgplan_version", [](const ResultHandle& r) { return r.data->info.dcgplan_version; },
          "The version of dcgplan that planned it.")
      .def_property_readonly(
          "planning_time_s", [](const ResultHandle& r) { return r.data->result.planning_time_s; },
          "Wall time of the search until it stopped (without an optimisation window: until the first solution).")
      .def_property_readonly(
          "execution_time_s", [](const ResultHandle& r) { return r.data->result.execution_time_s; },
          "Duration of the planned motion; NaN without a solution.")
      .def_property_readonly(
          "first_solution_time_s", [](const ResultHandle& r) { return r.data->result.first_solution_time_s; },
          "Wall time when the first solution was found; NaN without one.")
      .def_property_readonly(
          "iterations", [](const ResultHandle& r) { return r.data->result.iterations; }, "Nodes expanded.")
      .def_property_readonly(
          "tree_nodes", [](const ResultHandle& r) { return r.data->result.tree_nodes; }, "Nodes of the search tree.")
      .def_property_readonly(
          "controllers_simulated", [](const ResultHandle& r) { return r.data->result.controllers_simulated; },
          "Controllers simulated by the search.")
      .def_property_readonly(
          "control_steps", [](const ResultHandle& r) { return r.data->result.control_steps; },
          "Control steps simulated.")
      .def_property_readonly(
          "statistics", [](const ResultHandle& r) { return statisticsDict(r.data->result); },
          "Every count and time of /result as a dict: planning_time_s, execution_time_s, first_solution_time_s, "
          "iterations, tree_nodes, controllers_simulated, control_steps, qp_solves, qp_time_s, distance_queries, "
          "random_targets_sampled, random_targets_rejected.")
      .def_property_readonly(
          "outcomes",
          [](const ResultHandle& r) {
            py::dict d;
            const RunStatistics& s = r.data->result;
            for (std::size_t i = 0; i < s.outcome_names.size() && i < s.outcome_counts.size(); ++i)
              d[py::str(s.outcome_names[i])] = s.outcome_counts[i];
            return d;
          },
          "How every simulated controller ended: {cause: count}, e.g. {'converged': 120, 'collision': 31, ...}.")
      .def_property_readonly(
          "diagnosis", [](const ResultHandle& r) { return r.data->result.diagnosis; },
          "Why the run found no plan, in words (as dcgplan run prints it and dcgplan info repeats it): the modes "
          "reached and the first step of the shortest route to the goal that never succeeded, with how its "
          "attempts ended; '' for a run with a plan and for older files.")
      .def_property_readonly(
          "modes", [](const ResultHandle& r) { return r.data->modes.name; },
          "The mode graph's modes by name (/modes/name); Trajectory.mode indexes it.")
      .def_property_readonly(
          "joint_names", [](const ResultHandle& r) { return r.data->trajectory.joint_names; },
          "Every actuated joint as 'robot/joint': the columns of the trajectory's q, qd, u.")
      .def_property_readonly(
          "trajectory", [](const ResultHandle& r) { return TrajectoryHandle{r.data}; },
          "The planned trajectory (dcgplan.Trajectory; no samples without a solution).")
      .def_property_readonly(
          "plan", [](const ResultHandle& r) { return planList(*r.data); },
          "The controllers on the solution path, in order: a list of dicts with kind ('random' or "
          "'transition'), from_mode, to_mode (names), t_start, t_end, and target_q (a random controller's "
          "target configuration, None for transitions). pandas.DataFrame(result.plan) is a table of it.")
      .def_property_readonly(
          "progress",
          [](const ResultHandle& r) {
            py::dict d;
            d["t_wall"] = arrayOf(r.data->progress.t_wall);
            d["tree_nodes"] = arrayOf(r.data->progress.tree_nodes);
            d["best_execution_time"] = arrayOf(r.data->progress.best_execution_time);
            return d;
          },
          "The search's progress, every 50 ms for the first 2 s and then once a second: dict of numpy arrays t_wall (s "
          "since the start), tree_nodes, "
          "best_execution_time (NaN until a solution exists).")
      .def("summary", &summaryDict,
           "The fields of `dcgplan info --csv` as a dict (scenario, seed, threads, status, planning_time_s, ..., "
           "plan_controllers, dcgplan_version, file, first_execution_time_s, route_bound_s, max_torque_ratio, "
           "dcgplan_commit, "
           "preset, settings): one row of a sweep's table, e.g. pandas.DataFrame([r.summary() ...]).")
      .def("__repr__", [](const ResultHandle& r) {
        const RunStatistics& s = r.data->result;
        std::string text = "<dcgplan.Result '" + r.data->info.scenario_name + "' " + s.status + ": planning " +
                           formatNumber(s.planning_time_s) + " s";
        if (!std::isnan(s.execution_time_s)) text += ", execution " + formatNumber(s.execution_time_s) + " s";
        return text + ", " + std::to_string(s.tree_nodes) + " tree nodes>";
      });

  m.def("read_result", &readResult, py::arg("path"),
        R"(The result file `path` (written by `dcgplan run` or plan()) as a dcgplan.Result.

Raises ResultFileError (a ValueError) for a missing file, one that is not HDF5, not a dcgplan
result, of a newer format, or with a missing or malformed part.)");
  m.def(
      "verify",
      [](const std::filesystem::path& path, std::size_t max_per_kind, bool independent) {
        return verifyData(*readResult(path).data, max_per_kind, independent);
      },
      py::arg("result"), py::arg("max_per_kind") = 5, py::kw_only(), py::arg("independent") = false, kVerifyDoc);
  m.def(
      "verify",
      [](const ResultHandle& result, std::size_t max_per_kind, bool independent) {
        return verifyData(*result.data, max_per_kind, independent);
      },
      py::arg("result"), py::arg("max_per_kind") = 5, py::kw_only(), py::arg("independent") = false);
}

}  // namespace dcgplan::python
