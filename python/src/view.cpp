// dcgplan.view and dcgplan.export: the viewer page and the exports of `dcgplan view` and
// `dcgplan export`, from a Result or a result file's path.
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include "bindings.hpp"
#include "dcgplan/core/version.hpp"
#include "dcgplan/verify/verify.hpp"
#include "dcgplan/view/products.hpp"
#include "dcgplan/view/scene.hpp"

namespace dcgplan::python {

namespace {

// An error of the file system as Python's OSError.
template <class Write>
void writingAsOSError(Write&& write) {
  try {
    write();
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    PyErr_SetString(PyExc_OSError, e.what());
    throw py::error_already_set();
  }
}

std::filesystem::path viewResult(const py::object& result_or_path, const std::filesystem::path& output,
                                 bool verify_first, double frame_rate, const std::string& title) {
  const ResultFile result = resultArgument(result_or_path, nullptr);
  view::PageOptions page;
  page.title = title;
  if (verify_first && result.trajectory.size() > 0) {
    const verify::Report report = verify::verifyResult(result);
    page.verdict = verify::verdictLine(report);
    page.verdict_ok = report.ok();
  }
  const std::string html = view::resultPage(result, page, frame_rate);
  writingAsOSError([&] { view::writeFileAtomically(output, html); });
  return output;
}

std::vector<std::filesystem::path> exportResult(const py::object& result_or_path,
                                                const std::optional<std::filesystem::path>& gltf,
                                                const std::optional<std::filesystem::path>& csv,
                                                const std::optional<std::filesystem::path>& joint_trajectory,
                                                double rate, double frame_rate) {
  if (!gltf && !csv && !joint_trajectory)
    throw py::value_error("export(): give gltf=, csv= or joint_trajectory= (where to write)");
  if (rate < 0)
    throw py::value_error("export(): rate must be a positive number of samples per second, or 0 for the plan's own");
  const ResultFile result = resultArgument(result_or_path, nullptr);
  view::ExportTargets targets;
  targets.gltf = gltf.value_or("");
  targets.csv = csv.value_or("");
  targets.joint_trajectory = joint_trajectory.value_or("");
  targets.rate = rate;
  targets.frame_rate = frame_rate;
  const auto files = view::exportFiles(result, targets, std::string("dcgplan ") + kVersion);
  writingAsOSError([&] { view::writeExportFiles(files, targets); });
  std::vector<std::filesystem::path> written;
  for (const auto& file : files) written.push_back(file.first);
  return written;
}

}  // namespace

void bindView(py::module_& m) {
  m.def("view", &viewResult, py::arg("result"), py::arg("output"), py::kw_only(), py::arg("verify") = false,
        py::arg("frame_rate") = view::SceneOptions{}.frame_rate, py::arg("title") = "",
        R"(Writes the viewer page of a result (a Result or a result file's path) to `output`, as
`dcgplan view` does (docs/viewer.md): one self-contained HTML file with the 3-D animation. A result
without a plan shows its start and the nodes nearest the goal. verify=True runs the checks of
dcgplan verify first and shows their verdict on the page. Returns `output`.

Raises ResultFileError for a file that is not a dcgplan result, RuntimeError when three.js
(Debian's libjs-three) is missing, OSError when the page cannot be written.)");
  m.def("export", &exportResult, py::arg("result"), py::kw_only(), py::arg("gltf") = py::none(),
        py::arg("csv") = py::none(), py::arg("joint_trajectory") = py::none(), py::arg("rate") = 0.0,
        py::arg("frame_rate") = view::SceneOptions{}.frame_rate,
        R"(Writes a result's plan in other tools' formats, as `dcgplan export` does (docs/viewer.md):
gltf= an animated glTF binary, csv= the trajectory table, joint_trajectory= a folder with each
robot's joint trajectory (trajectory_msgs/JointTrajectory as YAML and CSV) and the gripper events,
resampled at `rate` Hz (0: the plan's own samples). Everything is made before anything is written.
Returns the paths written.

Raises InputError for a result without a trajectory (nothing to export), ValueError when no target
is given, OSError when a file cannot be written.)");
}

}  // namespace dcgplan::python
