#pragma once
// Mesh files of the stored URDFs: where a URI points (package://, file://, absolute, relative to
// the URDF's folder) and the triangles of the file, read with assimp.

#include <Eigen/Core>
#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace dcgplan::crosscheck {

struct TriangleSoup {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Finds the file a URDF's mesh URI names. `package://NAME/REL` is REL in the first folder of
// package NAME that has it: a folder DIR of `package_paths`, then of ROS_PACKAGE_PATH, provides
// NAME when DIR/NAME is a folder or DIR is itself called NAME (as ROS tools resolve them).
// `file://` URIs and plain paths resolve against `urdf_folder` when relative. nullopt and `why`
// when there is no such file.
std::optional<std::filesystem::path> resolveMeshUri(std::string_view uri, const std::filesystem::path& urdf_folder,
                                                    const std::vector<std::string>& package_paths, std::string& why);

// Every triangle of every mesh in the file, with the node transforms applied and scaled per axis
// by `scale`; COLLADA files stay in their own z-up frame (as ROS reads them). Throws InputError
// naming the file when it cannot be read or holds no triangles.
TriangleSoup readMeshFile(const std::filesystem::path& file, const Eigen::Vector3d& scale);

}  // namespace dcgplan::crosscheck
