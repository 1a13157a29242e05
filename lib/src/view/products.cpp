#include "dcgplan/view/products.hpp"

#include "dcgplan/core/error.hpp"
#include "dcgplan/view/export.hpp"
#include "dcgplan/view/joint_trajectory.hpp"
#include "dcgplan/view/scene.hpp"

namespace dcgplan::view {

std::string resultPage(ResultFile result, const PageOptions& page, double frame_rate) {
  if (result.trajectory.size() == 0) result.trajectory = startTrajectory(result);
  const ThreeJs three = loadThreeJs();
  const AnimatedScene scene = buildScene(result, SceneOptions{frame_rate > 0 ? frame_rate : SceneOptions{}.frame_rate});
  return viewerPage(result, scene, three, page);
}

std::vector<std::pair<std::filesystem::path, std::string>> exportFiles(const ResultFile& result,
                                                                       const ExportTargets& targets,
                                                                       const std::string& generator) {
  std::vector<std::pair<std::filesystem::path, std::string>> files;
  if (!targets.gltf.empty()) {
    SceneOptions options;
    if (targets.frame_rate > 0) options.frame_rate = targets.frame_rate;
    files.emplace_back(targets.gltf, gltfBinary(buildScene(result, options), generator));
  }
  if (!targets.csv.empty()) files.emplace_back(targets.csv, trajectoryCsv(result));
  if (!targets.joint_trajectory.empty())
    for (auto& [name, text] : jointTrajectoryFiles(result, targets.rate))
      files.emplace_back(targets.joint_trajectory / name, std::move(text));
  return files;
}

void writeExportFiles(const std::vector<std::pair<std::filesystem::path, std::string>>& files,
                      const ExportTargets& targets) {
  if (!targets.joint_trajectory.empty()) {
    std::error_code ec;  // the folder only once everything is made
    std::filesystem::create_directories(targets.joint_trajectory, ec);
    if (!std::filesystem::is_directory(targets.joint_trajectory))
      throw InputError(Diagnostic{targets.joint_trajectory.string(), 0, 0, "",
                                  "--joint-trajectory: not a folder, and it cannot be made one"});
  }
  for (const auto& [path, content] : files) writeFileAtomically(path, content);
}

}  // namespace dcgplan::view
