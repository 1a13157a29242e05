// The glTF 2.0 binary container (https://registry.khronos.org/glTF/specs/2.0/glTF-2.0.html):
// a 12-byte header, a JSON chunk and a BIN chunk, both padded to 4 bytes.
#include <nlohmann/json.hpp>

#include <cstring>

#include "dcgplan/core/index.hpp"
#include "dcgplan/view/export.hpp"

namespace dcgplan::view {

using nlohmann::json;

namespace {

constexpr std::uint32_t kGlbMagic = 0x46546C67;   // "glTF"
constexpr std::uint32_t kJsonChunk = 0x4E4F534A;  // "JSON"
constexpr std::uint32_t kBinChunk = 0x004E4942;   // "BIN\0"
constexpr int kFloat = 5126, kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962, kElementArrayBuffer = 34963;
constexpr int kTriangles = 4;

// The buffer and its views and accessors, filled as data is added.
class BufferBuilder {
 public:
  // Adds a tightly packed view of `values` (components per element: 1, 3 or 4) and an accessor
  // of it with exact min and max (glTF requires them for positions and animation inputs).
  template <typename T>
  int add(const std::vector<T>& values, int components, int component_type, int target) {
    while (bytes_.size() % 4 != 0) bytes_.push_back('\0');
    const std::size_t offset = bytes_.size();
    bytes_.resize(offset + values.size() * sizeof(T));
    std::memcpy(bytes_.data() + offset, values.data(), values.size() * sizeof(T));
    json view = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", values.size() * sizeof(T)}};
    if (target != 0) view["target"] = target;
    views_.push_back(view);
    const std::size_t count = values.size() / static_cast<std::size_t>(components);
    json min = json::array(), max = json::array();
    for (int c = 0; c < components; ++c) {
      T lo = at(values, c), hi = lo;
      for (std::size_t k = static_cast<std::size_t>(c); k < values.size(); k += static_cast<std::size_t>(components)) {
        lo = std::min(lo, values[k]);
        hi = std::max(hi, values[k]);
      }
      min.push_back(lo);
      max.push_back(hi);
    }
    static const char* const kTypes[] = {"", "SCALAR", "VEC2", "VEC3", "VEC4"};
    accessors_.push_back({{"bufferView", views_.size() - 1},
                          {"componentType", component_type},
                          {"count", count},
                          {"type", kTypes[components]},
                          {"min", min},
                          {"max", max}});
    return static_cast<int>(accessors_.size()) - 1;
  }

  json views() const { return views_; }
  json accessors() const { return accessors_; }
  std::string& bytes() { return bytes_; }

 private:
  std::string bytes_;
  json views_ = json::array(), accessors_ = json::array();
};

std::vector<float> flat(const std::vector<Eigen::Vector3f>& points) {
  std::vector<float> out;
  out.reserve(3 * points.size());
  for (const Eigen::Vector3f& p : points) out.insert(out.end(), {p.x(), p.y(), p.z()});
  return out;
}

// glTF quaternions are x y z w and must be unit length in single precision.
std::vector<float> rotationXyzw(const Pose& pose) {
  const Eigen::Quaternionf q = Eigen::Quaternionf(Eigen::Quaterniond(pose.linear()).cast<float>()).normalized();
  return {q.x(), q.y(), q.z(), q.w()};
}

std::vector<float> translation(const Pose& pose) {
  const Eigen::Vector3f p = pose.translation().cast<float>();
  return {p.x(), p.y(), p.z()};
}

void appendChunk(std::string& out, std::uint32_t type, std::string data, char padding) {
  while (data.size() % 4 != 0) data.push_back(padding);
  const auto length = static_cast<std::uint32_t>(data.size());
  out.append(reinterpret_cast<const char*>(&length), 4);
  out.append(reinterpret_cast<const char*>(&type), 4);
  out += data;
}

}  // namespace

std::string gltfBinary(const AnimatedScene& scene, const std::string& generator) {
  BufferBuilder buffer;
  json nodes = json::array(), meshes = json::array(), materials = json::array();
  json root = {{"name", "world (z up)"},
               {"rotation", {-0.70710678118654752, 0.0, 0.0, 0.70710678118654752}},
               {"children", json::array()}};
  nodes.push_back(root);
  std::vector<std::pair<int, int>> animated;  // (node, track)
  for (const Body& body : scene.bodies) {
    if (body.mesh.triangles() == 0) continue;
    const int position = buffer.add(flat(body.mesh.positions), 3, kFloat, kArrayBuffer);
    const int normal = buffer.add(flat(vertexNormals(body.mesh)), 3, kFloat, kArrayBuffer);
    const int color = buffer.add(flat(body.mesh.colors), 3, kFloat, kArrayBuffer);
    const int indices = buffer.add(body.mesh.indices, 1, kUnsignedInt, kElementArrayBuffer);
    json material = {
        {"name", body.name},
        {"pbrMetallicRoughness",
         {{"baseColorFactor", {1.0, 1.0, 1.0, body.opacity}}, {"metallicFactor", 0.0}, {"roughnessFactor", 0.8}}},
        {"doubleSided", true}};
    if (body.opacity < 1.0f) material["alphaMode"] = "BLEND";
    materials.push_back(material);
    meshes.push_back({{"name", body.name},
                      {"primitives",
                       {{{"attributes", {{"POSITION", position}, {"NORMAL", normal}, {"COLOR_0", color}}},
                         {"indices", indices},
                         {"material", materials.size() - 1},
                         {"mode", kTriangles}}}}});
    const Pose& pose = body.track >= 0 ? at(scene.tracks, body.track).front() : body.pose;
    nodes.push_back({{"name", body.name},
                     {"mesh", meshes.size() - 1},
                     {"translation", translation(pose)},
                     {"rotation", rotationXyzw(pose)}});
    nodes[0]["children"].push_back(nodes.size() - 1);
    if (body.track >= 0) animated.emplace_back(static_cast<int>(nodes.size()) - 1, body.track);
  }

  json gltf = {{"asset", {{"version", "2.0"}, {"generator", generator}}},
               {"scene", 0},
               {"scenes", {{{"name", "plan"}, {"nodes", {0}}}}},
               {"nodes", nodes}};
  if (!meshes.empty()) {
    gltf["meshes"] = meshes;
    gltf["materials"] = materials;
  }
  if (scene.frame_times.size() > 1 && !animated.empty()) {
    std::vector<float> times;
    for (const double t : scene.frame_times) times.push_back(static_cast<float>(t));
    const int input = buffer.add(times, 1, kFloat, 0);
    json samplers = json::array(), channels = json::array();
    for (const auto& [node, track] : animated) {
      std::vector<float> translations, rotations;
      for (const Pose& pose : at(scene.tracks, track)) {
        for (const float v : translation(pose)) translations.push_back(v);
        for (const float v : rotationXyzw(pose)) rotations.push_back(v);
      }
      samplers.push_back(
          {{"input", input}, {"output", buffer.add(translations, 3, kFloat, 0)}, {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "translation"}}}});
      samplers.push_back(
          {{"input", input}, {"output", buffer.add(rotations, 4, kFloat, 0)}, {"interpolation", "LINEAR"}});
      channels.push_back({{"sampler", samplers.size() - 1}, {"target", {{"node", node}, {"path", "rotation"}}}});
    }
    gltf["animations"] = {{{"name", "plan"}, {"samplers", samplers}, {"channels", channels}}};
  }
  std::string& bin = buffer.bytes();
  while (bin.size() % 4 != 0) bin.push_back('\0');
  if (!bin.empty()) {
    gltf["buffers"] = {{{"byteLength", bin.size()}}};
    gltf["bufferViews"] = buffer.views();
    gltf["accessors"] = buffer.accessors();
  }

  std::string body;
  appendChunk(body, kJsonChunk, gltf.dump(), ' ');
  if (!bin.empty()) appendChunk(body, kBinChunk, bin, '\0');
  std::string out;
  const std::uint32_t header[3] = {kGlbMagic, 2, static_cast<std::uint32_t>(12 + body.size())};
  out.append(reinterpret_cast<const char*>(header), sizeof header);
  out += body;
  return out;
}

}  // namespace dcgplan::view
