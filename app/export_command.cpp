// `dcgplan export RESULT.h5 [--gltf PLAN.glb] [--csv TRAJ.csv]`: the plan as an animated glTF
// binary and the trajectory as CSV (docs/viewer.md).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "command.hpp"
#include "option_checks.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/version.hpp"
#include "dcgplan/view/export.hpp"
#include "dcgplan/view/joint_trajectory.hpp"
#include "dcgplan/view/page.hpp"

namespace dcgplan::app {

namespace {

struct ExportOptions {
  std::string input;
  std::string gltf;
  std::string csv;
  std::string joint_trajectory;  // a folder
  double rate = 0.0;             // of the joint trajectory; 0: the plan's own samples
  double frame_rate = view::SceneOptions{}.frame_rate;
};

int exportResult(const ExportOptions& o) {
  const ResultFile result = readResultFile(o.input);
  // Everything is made before anything is written: bad input leaves no file behind.
  std::vector<std::pair<std::string, std::string>> files;
  if (!o.gltf.empty()) {
    const view::AnimatedScene scene = view::buildScene(result, view::SceneOptions{o.frame_rate});
    files.emplace_back(o.gltf, view::gltfBinary(scene, std::string("dcgplan ") + kVersion));
  }
  if (!o.csv.empty()) files.emplace_back(o.csv, view::trajectoryCsv(result));
  if (!o.joint_trajectory.empty()) {
    for (auto& [name, text] : view::jointTrajectoryFiles(result, o.rate))
      files.emplace_back((std::filesystem::path(o.joint_trajectory) / name).string(), std::move(text));
    std::error_code ec;  // the folder only once everything is made
    std::filesystem::create_directories(o.joint_trajectory, ec);
    if (!std::filesystem::is_directory(o.joint_trajectory))
      throw InputError(Diagnostic{o.joint_trajectory, 0, 0, "", "--joint-trajectory: not a folder, and it cannot be made one"});
  }
  for (const auto& file : files) {
    try {
      view::writeFileAtomically(file.first, file.second);
    } catch (const std::runtime_error& e) {
      spdlog::error("{}", e.what());
      return kExitFailed;
    }
    spdlog::info("{:.2f} MB -> {}", static_cast<double>(file.second.size()) / 1e6, file.first);
  }
  return kExitOk;
}

}  // namespace

void addExportCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("export", "Write a plan as an animated glTF 2.0 binary, its trajectory as CSV, and/or per-robot joint trajectories for a driver");
  auto options = std::make_shared<ExportOptions>();
  cmd->add_option("result", options->input, "Result file (HDF5) written by dcgplan run")->required();
  CLI::Option* gltf = cmd->add_option("--gltf", options->gltf, "Animated glTF binary to write (.glb)");
  CLI::Option* csv = cmd->add_option("--csv", options->csv, "Trajectory table to write: t, joints, cube pose, mode");
  CLI::Option* joints = cmd->add_option("--joint-trajectory", options->joint_trajectory,
                                        "Folder to write, per robot, ROBOT.yaml (trajectory_msgs/JointTrajectory) and ROBOT.csv (t, q, "
                                        "qd, qdd per joint), and gripper_events.yaml/.csv: what a robot driver takes");
  cmd->add_option("--rate", options->rate, "Samples per second of --joint-trajectory (default: the plan's own samples)")
      ->check(numberFromTo(1.0, 10000.0, "a number of samples per second"));
  cmd->add_option("--frame-rate", options->frame_rate, "Animation keyframes per second of trajectory time (glTF)")
      ->check(numberFromTo(1.0, 1000.0, "a number of keyframes per second"))
      ->capture_default_str();
  cmd->callback([&action, options, gltf, csv, joints] {
    if (gltf->count() == 0 && csv->count() == 0 && joints->count() == 0) throw CLI::RequiredError("--gltf, --csv or --joint-trajectory");
    action = [options] { return runReportingInputErrors([&] { return exportResult(*options); }); };
  });
}

}  // namespace dcgplan::app
