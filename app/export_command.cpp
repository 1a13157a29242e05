// `dcgplan export RESULT.h5 [--gltf PLAN.glb] [--csv TRAJ.csv]`: the plan as an animated glTF
// binary and the trajectory as CSV (docs/viewer.md).
#include <spdlog/spdlog.h>

#include <filesystem>
#include <memory>

#include "command.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/core/version.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/view/page.hpp"
#include "dcgplan/view/products.hpp"
#include "option_checks.hpp"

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
  view::ExportTargets targets;
  targets.gltf = o.gltf;
  targets.csv = o.csv;
  targets.joint_trajectory = o.joint_trajectory;
  targets.rate = o.rate;
  targets.frame_rate = o.frame_rate;
  const auto files = view::exportFiles(result, targets, std::string("dcgplan ") + kVersion);
  try {
    view::writeExportFiles(files, targets);
  } catch (const std::runtime_error& e) {
    spdlog::error("{}", e.what());
    return kExitFailed;
  }
  for (const auto& [path, content] : files)
    spdlog::info("{:.2f} MB -> {}", static_cast<double>(content.size()) / 1e6, path.string());
  return kExitOk;
}

}  // namespace

void addExportCommand(CLI::App& app, CommandAction& action) {
  CLI::App* cmd = app.add_subcommand("export",
                                     "Write a plan as an animated glTF 2.0 binary, its trajectory as CSV, and/or "
                                     "per-robot joint trajectories for a driver");
  auto options = std::make_shared<ExportOptions>();
  cmd->add_option("result", options->input, "Result file (HDF5) written by dcgplan run")->required();
  CLI::Option* gltf = cmd->add_option("--gltf", options->gltf, "Animated glTF binary to write (.glb)");
  CLI::Option* csv = cmd->add_option("--csv", options->csv, "Trajectory table to write: t, joints, cube pose, mode");
  CLI::Option* joints =
      cmd->add_option("--joint-trajectory", options->joint_trajectory,
                      "Folder to write, per robot, ROBOT.yaml (trajectory_msgs/JointTrajectory) and ROBOT.csv (t, q, "
                      "qd, qdd per joint), and gripper_events.yaml/.csv: what a robot driver takes");
  cmd->add_option("--rate", options->rate, "Samples per second of --joint-trajectory (default: the plan's own samples)")
      ->check(numberFromTo(1.0, 10000.0, "a number of samples per second"));
  cmd->add_option("--frame-rate", options->frame_rate, "Animation keyframes per second of trajectory time (glTF)")
      ->check(numberFromTo(1.0, 1000.0, "a number of keyframes per second"))
      ->capture_default_str();
  cmd->callback([&action, options, gltf, csv, joints] {
    if (gltf->count() == 0 && csv->count() == 0 && joints->count() == 0)
      throw CLI::RequiredError("--gltf, --csv or --joint-trajectory");
    action = [options] { return runReportingInputErrors([&] { return exportResult(*options); }); };
  });
}

}  // namespace dcgplan::app
