#pragma once
// What `dcgplan view` and `dcgplan export` write, made the same way for the command line and for
// Python: everything is made before anything is written, so bad input leaves no file behind.

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/view/page.hpp"

namespace dcgplan::view {

// The viewer page of a result (docs/viewer.md); a result without a trajectory (a run that found no
// plan) shows the world at its start. `page` may carry the verifier's verdict.
std::string resultPage(ResultFile result, const PageOptions& page, double frame_rate);

struct ExportTargets {
  std::filesystem::path gltf;              // an animated glTF binary, or empty
  std::filesystem::path csv;               // the trajectory as CSV, or empty
  std::filesystem::path joint_trajectory;  // a folder for the driver's files, or empty
  double rate = 0.0;                       // Hz of the joint trajectory; 0: the plan's samples
  double frame_rate = 0.0;                 // poses per second of the glTF animation; 0: the scene's default
};

// The files of an export, as (path, content). Throws InputError for a result without a
// trajectory.
std::vector<std::pair<std::filesystem::path, std::string>> exportFiles(const ResultFile& result,
                                                                       const ExportTargets& targets,
                                                                       const std::string& generator);

// Writes the files atomically, making the joint trajectory's folder first (InputError when it
// cannot be one); a write that fails throws std::runtime_error.
void writeExportFiles(const std::vector<std::pair<std::filesystem::path, std::string>>& files,
                      const ExportTargets& targets);

}  // namespace dcgplan::view
