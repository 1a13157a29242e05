// dcgplan.simulate: a plan replayed in MuJoCo, as `dcgplan simulate` replays it.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/simulate/simulate.hpp"

namespace dcgplan::python {

namespace {

py::dict simulatePlan(const py::object& result_or_path, double settle, double timestep, bool trajectory) {
  if (!(settle >= 0.0)) throw py::value_error("settle must be a number of seconds >= 0");
  if (!(timestep > 0.0 && timestep <= 0.01)) throw py::value_error("timestep must be in (0, 0.01] s");
  simulate::Options o;
  o.settle = settle;
  o.timestep = timestep;
  o.record = trajectory;
  o.command_line = "dcgplan.simulate(...)";
  ResultFile plan = resultArgument(result_or_path);
  std::optional<simulate::Report> report;
  try {
    py::gil_scoped_release release;
    const simulate::Simulation simulation(std::move(plan), o);
    report = simulation.run();
  } catch (const InputError& e) {
    raiseInputError(ErrorClass::kResultFile, e);
  }
  // The keys and values of `dcgplan simulate --json` (one list of them: reportJson).
  py::dict out = py::module_::import("json").attr("loads")(simulate::reportJson(*report));
  if (trajectory)
    out["result"] =
        py::cast(ResultHandle{std::make_shared<const ResultFile>(std::move(*report->trajectory)), std::nullopt});
  return out;
}

}  // namespace

void bindSimulate(py::module_& m) {
  m.def("simulate", &simulatePlan, py::arg("result"), py::kw_only(), py::arg("settle") = 1.0,
        py::arg("timestep") = 0.001, py::arg("trajectory") = false,
        R"(Replays the plan of `result` (a dcgplan.Result, or the path of a result file) in MuJoCo, as
`dcgplan simulate` does (docs/simulate.md), and returns its report as a dict with the keys of
`dcgplan simulate --json`: goal_reached, goal_detail, ok, failures (the checks that failed:
goal, torque, tracking, contacts, grasp, slip), max_torque_ratio, max_tracking_error_m, robots
(per robot and joint: torque limit, largest |tau|, ratio, when), contacts ({bodies, time, depth,
t_first, t_last}: deeper than 1 mm between bodies the plan keeps apart), grasps,
max_object_error_m, max_slip_speed_mps, final_object_pose (x y z qw qx qy qz),
planned_final_object_pose, final_object_error_m, final_tilt_deg, final_speed_mps, final_held,
plan_duration_s, simulated_s, steps, seconds.
  settle      seconds the world runs on after the plan's end
  timestep    MuJoCo's step, s (the torque controller runs every step)
  trajectory  also return the simulated trajectory as a dcgplan.Result under "result"
Raises ResultFileError for a file without a trajectory, a robot whose URDF lacks <inertial> or
a world MuJoCo refuses; ValueError for a bad argument. The GIL is released while it runs.)");
}

}  // namespace dcgplan::python
