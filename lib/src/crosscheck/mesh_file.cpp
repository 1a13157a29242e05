#include "mesh_file.hpp"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Importer.hpp>
#include <cstdlib>
#include <sstream>

#include "dcgplan/core/error.hpp"

namespace dcgplan::crosscheck {

namespace fs = std::filesystem;

namespace {

std::optional<fs::path> existingFile(const fs::path& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec).lexically_normal();
  if (!ec && fs::is_regular_file(absolute, ec)) return absolute;
  return std::nullopt;
}

// The package search path: the stored folders, then ROS_PACKAGE_PATH's entries.
std::vector<fs::path> searchFolders(const std::vector<std::string>& package_paths) {
  std::vector<fs::path> folders(package_paths.begin(), package_paths.end());
  if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
    std::stringstream entries{std::string(env)};
    for (std::string entry; std::getline(entries, entry, ':');)
      if (!entry.empty()) folders.emplace_back(entry);
  }
  return folders;
}

void appendNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriangleSoup& soup) {
  const aiMatrix4x4 to_file = parent * node.mTransformation;
  for (unsigned m = 0; m < node.mNumMeshes; ++m) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[m]];
    const int first = static_cast<int>(soup.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = to_file * mesh.mVertices[v];
      soup.vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh.mNumFaces; ++f) {
      const aiFace& face = mesh.mFaces[f];
      if (face.mNumIndices == 3)
        soup.triangles.push_back({first + static_cast<int>(face.mIndices[0]),
                                  first + static_cast<int>(face.mIndices[1]),
                                  first + static_cast<int>(face.mIndices[2])});
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) appendNode(scene, *node.mChildren[c], to_file, soup);
}

[[noreturn]] void refuse(const fs::path& file, const std::string& message) {
  Diagnostic d;
  d.file = file.string();
  d.message = message;
  throw InputError(std::move(d));
}

}  // namespace

std::optional<fs::path> resolveMeshUri(std::string_view uri, const fs::path& urdf_folder,
                                       const std::vector<std::string>& package_paths, std::string& why) {
  constexpr std::string_view kPackage = "package://", kFile = "file://";
  if (uri.starts_with(kPackage)) {
    const std::string_view rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    if (slash == std::string_view::npos || slash == 0 || slash + 1 == rest.size()) {
      why = "malformed package URI '" + std::string(uri) + "'";
      return std::nullopt;
    }
    const std::string name(rest.substr(0, slash));
    const fs::path relative(rest.substr(slash + 1));
    bool package_found = false;
    for (fs::path folder : searchFolders(package_paths)) {
      folder = folder.lexically_normal();
      if (folder.filename().empty()) folder = folder.parent_path();  // a trailing slash
      std::error_code ec;
      for (const fs::path& package : {folder / name, folder}) {
        if (package == folder && folder.filename() != name) continue;
        if (!fs::is_directory(package, ec)) continue;
        package_found = true;
        if (auto file = existingFile(package / relative)) return file;
      }
    }
    why = package_found ? "package '" + name + "' has no file '" + relative.string() + "'"
                        : "package '" + name + "' is on no package path (the stored ones and ROS_PACKAGE_PATH)";
    return std::nullopt;
  }
  fs::path path;
  if (uri.starts_with(kFile)) {
    path = fs::path(uri.substr(kFile.size()));
  } else if (uri.find("://") != std::string_view::npos) {
    why = "unsupported URI scheme in '" + std::string(uri) + "'";
    return std::nullopt;
  } else {
    path = fs::path(uri);
  }
  if (path.is_relative()) path = urdf_folder / path;
  if (auto file = existingFile(path)) return file;
  why = "no such file: " + path.lexically_normal().string();
  return std::nullopt;
}

TriangleSoup readMeshFile(const fs::path& file, const Eigen::Vector3d& scale) {
  Assimp::Importer importer;
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(file.string(), aiProcess_Triangulate | aiProcess_JoinIdenticalVertices);
  if (scene == nullptr || scene->mRootNode == nullptr)
    refuse(file, std::string("cannot read the mesh: ") + importer.GetErrorString());
  TriangleSoup soup;
  appendNode(*scene, *scene->mRootNode, aiMatrix4x4(), soup);
  if (soup.triangles.empty()) refuse(file, "the mesh has no triangles");
  for (Eigen::Vector3d& v : soup.vertices) {
    if (!v.allFinite()) refuse(file, "the mesh has a vertex that is not finite");
    v = v.cwiseProduct(scale);
  }
  return soup;
}

}  // namespace dcgplan::crosscheck
