#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/core/overloaded.hpp"

#include <LinearMath/btConvexHullComputer.h>

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/core.h>
#include <Eigen/SVD>
#include <assimp/Importer.hpp>
#include <cmath>
#include <filesystem>
#include <stdexcept>

#include "dcgplan/core/error.hpp"

namespace dcgplan::geometry {

namespace {

Aabb symmetric(const Eigen::Vector3d& half) { return {-half, half}; }

[[noreturn]] void throwMeshError(const std::string& path, const std::string& message) {
  Diagnostic d;
  d.file = path;
  d.message = message;
  throw InputError(std::move(d));
}

void collectTriangles(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent, TriangleMesh& out) {
  const aiMatrix4x4 transform = parent * node.mTransformation;
  for (unsigned i = 0; i < node.mNumMeshes; ++i) {
    const aiMesh& mesh = *scene.mMeshes[node.mMeshes[i]];
    const int base = static_cast<int>(out.vertices.size());
    for (unsigned v = 0; v < mesh.mNumVertices; ++v) {
      const aiVector3D p = transform * mesh.mVertices[v];
      out.vertices.emplace_back(p.x, p.y, p.z);
    }
    aiColor4D diffuse(1.0f, 1.0f, 1.0f, 1.0f);
    if (mesh.mMaterialIndex < scene.mNumMaterials)
      scene.mMaterials[mesh.mMaterialIndex]->Get(AI_MATKEY_COLOR_DIFFUSE, diffuse);
    out.vertex_colors.resize(out.vertices.size(), Eigen::Vector4f(diffuse.r, diffuse.g, diffuse.b, diffuse.a));
    for (unsigned k = 0; k < mesh.mNumFaces; ++k) {
      const aiFace& face = mesh.mFaces[k];
      if (face.mNumIndices != 3) continue;  // points and lines carry no surface
      out.triangles.emplace_back(base + static_cast<int>(face.mIndices[0]), base + static_cast<int>(face.mIndices[1]),
                                 base + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) collectTriangles(scene, *node.mChildren[c], transform, out);
}

}  // namespace

TriangleMesh readTriangleMesh(const std::string& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throwMeshError(path, "mesh file not found");
  Assimp::Importer importer;
  // ROS convention: meshes are z-up in their own frame; do not rotate COLLADA files to y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(path, aiProcess_JoinIdenticalVertices | aiProcess_Triangulate);
  if (scene == nullptr || scene->mRootNode == nullptr) {
    throwMeshError(path, std::string("cannot read mesh: ") + importer.GetErrorString());
  }
  TriangleMesh mesh;
  collectTriangles(*scene, *scene->mRootNode, aiMatrix4x4(), mesh);
  if (mesh.vertices.empty()) throwMeshError(path, "mesh has no vertices");
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throwMeshError(path, "mesh has non-finite vertex coordinates");
  }
  return mesh;
}

Aabb localBounds(const Shape& shape) {
  return std::visit(
      Overloaded{
          [](const Box& b) { return symmetric(0.5 * b.size); },
          [](const Sphere& s) { return symmetric(Eigen::Vector3d::Constant(s.radius)); },
          [](const Cylinder& c) { return symmetric(Eigen::Vector3d(c.radius, c.radius, 0.5 * c.length)); },
          [](const Capsule& c) { return symmetric(Eigen::Vector3d(c.radius, c.radius, 0.5 * c.length + c.radius)); },
          [](const ConvexHull& h) {
            Aabb box{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
            if (h.vertices) {
              for (const Eigen::Vector3d& v : *h.vertices) {
                box.min = box.min.cwiseMin(v);
                box.max = box.max.cwiseMax(v);
              }
            }
            return box;
          },
      },
      shape);
}

double supportAlong(const Shape& shape, const Pose& pose, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d local = pose.linear().transpose() * direction;  // direction in the shape frame
  const double centre = direction.dot(pose.translation());
  return std::visit(Overloaded{
                        [&](const Box& b) { return centre + 0.5 * b.size.dot(local.cwiseAbs()); },
                        [&](const Sphere& s) { return centre + s.radius; },
                        [&](const Cylinder& c) {
                          return centre + 0.5 * c.length * std::abs(local.z()) + c.radius * local.head<2>().norm();
                        },
                        [&](const Capsule& c) { return centre + 0.5 * c.length * std::abs(local.z()) + c.radius; },
                        [&](const ConvexHull& h) {
                          double best = -INFINITY;
                          for (const Eigen::Vector3d& v : *h.vertices) best = std::max(best, local.dot(v));
                          return centre + best;
                        },
                    },
                    shape);
}

PlacedShape surfaceSlab(double extent_x, double extent_y, double thickness) {
  PlacedShape slab;
  slab.shape = Box{Eigen::Vector3d(extent_x, extent_y, thickness)};
  slab.offset = Pose::Identity();
  slab.offset.translation() = Eigen::Vector3d(0.0, 0.0, -0.5 * thickness);
  return slab;
}

ConvexHull convexHullOf(const std::vector<Eigen::Vector3d>& points, std::string source) {
  const std::string what = source.empty() ? std::string("point set") : source;
  if (points.size() < 4) throw std::invalid_argument(what + ": fewer than 4 points, no solid hull");
  // Flat sets have no volume: reject them (a convex shape of zero thickness is not a solid).
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : points) mean += p;
  mean /= static_cast<double>(points.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto& p : points) scatter += (p - mean) * (p - mean).transpose();
  const Eigen::Vector3d sv = Eigen::JacobiSVD<Eigen::Matrix3d>(scatter).singularValues();
  if (!(sv(0) > 0.0) || sv(2) <= 1e-12 * sv(0)) throw std::invalid_argument(what + ": points are flat, no solid hull");

  btConvexHullComputer computer;
  computer.compute(points.front().data(), static_cast<int>(sizeof(Eigen::Vector3d)), static_cast<int>(points.size()),
                   0.0, 0.0);
  auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>();
  vertices->reserve(static_cast<std::size_t>(computer.vertices.size()));
  for (int i = 0; i < computer.vertices.size(); ++i) {
    const btVector3& v = computer.vertices[i];
    vertices->emplace_back(v.x(), v.y(), v.z());
  }
  if (vertices->size() < 4) throw std::invalid_argument(what + ": degenerate hull");
  auto neighbours = std::make_shared<std::vector<std::vector<int>>>(vertices->size());
  for (int e = 0; e < computer.edges.size(); ++e) {
    const btConvexHullComputer::Edge& edge = computer.edges[e];
    (*neighbours)[static_cast<std::size_t>(edge.getSourceVertex())].push_back(edge.getTargetVertex());
  }
  return ConvexHull{std::move(vertices), std::move(source), std::move(neighbours)};
}

ConvexHull MeshLoader::load(const std::string& path, const Eigen::Vector3d& scale) {
  std::error_code ec;
  const std::filesystem::path canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key = ec ? path : canonical.string();
  if (!std::filesystem::is_regular_file(key, ec)) throwMeshError(path, "mesh file not found");
  if (!(scale.array() != 0.0).all() || !scale.allFinite())
    throwMeshError(path, "mesh scale must be finite and non-zero");

  auto it = unscaled_.find(key);
  if (it == unscaled_.end()) {
    const std::vector<Eigen::Vector3d> vertices = readTriangleMesh(key).vertices;
    try {
      it = unscaled_.emplace(key, convexHullOf(vertices, key)).first;
    } catch (const std::invalid_argument&) {
      throwMeshError(path,
                     std::string("mesh has no solid convex hull (") + std::to_string(vertices.size()) + " vertices)");
    }
  }
  if (scale == Eigen::Vector3d::Ones()) return it->second;

  const std::string scaled_key = fmt::format("{}|{:.17g},{:.17g},{:.17g}", key, scale.x(), scale.y(), scale.z());
  auto sit = scaled_.find(scaled_key);
  if (sit == scaled_.end()) {
    auto vertices = std::make_shared<std::vector<Eigen::Vector3d>>(*it->second.vertices);
    for (auto& v : *vertices) v = v.cwiseProduct(scale);  // a linear map keeps hull vertices
    sit = scaled_.emplace(scaled_key, ConvexHull{std::move(vertices), key, it->second.neighbours}).first;
  }
  return sit->second;
}

}  // namespace dcgplan::geometry
