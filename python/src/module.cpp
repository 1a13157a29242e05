// The Python module `dcgplan`: scenarios, planning, result files and the verifier of the library,
// with numpy arrays for the trajectories (docs/python.md).
#include "bindings.hpp"
#include "dcgplan/core/version.hpp"

namespace dcgplan::python {
void bindSimulate(py::module_& m);  // simulate.cpp
void bindView(py::module_& m);      // view.cpp
}  // namespace dcgplan::python

PYBIND11_MODULE(dcgplan, m) {
  m.doc() = R"(Planning manipulation in dynamic environments with constraint-based controllers.

The library behind the `dcgplan` program, for Python:

    import dcgplan
    scenario = dcgplan.load_scenario("scenarios/benchmark1.yaml")
    result = dcgplan.plan(scenario, seed=1, threads=1, output="benchmark1.h5")
    print(result.status, result.planning_time_s, result.trajectory.q.shape)
    print(dcgplan.verify("benchmark1.h5")["ok"])

load_scenario / Scenario.from_yaml read a scenario (ScenarioError with FILE:LINE:COLUMN
diagnostics for a bad one); plan searches as `dcgplan run` does, checks every plan with the
verifier and returns a Result (numpy arrays); read_result reads a result file written by either;
verify re-checks one as `dcgplan verify` does; view and export write its page and its exports as
`dcgplan view` and `dcgplan export` do. Ctrl-C stops plan(): the result so far is written
(status "interrupted"), then KeyboardInterrupt is raised with the result as its `result`.)";
  m.attr("__version__") = dcgplan::kVersion;
  dcgplan::python::bindErrors(m);
  dcgplan::python::bindScenario(m);
  dcgplan::python::bindResult(m);
  dcgplan::python::bindPlan(m);
  dcgplan::python::bindExecute(m);
  dcgplan::python::bindSimulate(m);
  dcgplan::python::bindView(m);
}
