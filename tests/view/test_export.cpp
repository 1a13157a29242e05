// The glTF binary (container, accessors against the data they describe, nodes, animation) and
// the trajectory CSV (columns, numbers that read back exactly).
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstring>
#include <set>
#include <sstream>

#include "dcgplan/view/export.hpp"
#include "dcgplan/view/joint_trajectory.hpp"
#include "synthetic_result.hpp"

using namespace dcgplan;
using nlohmann::json;

namespace {

struct Glb {
  json gltf;
  std::string bin;
};

std::uint32_t word(const std::string& bytes, std::size_t at) {
  std::uint32_t value = 0;
  std::memcpy(&value, bytes.data() + at, 4);
  return value;
}

Glb parseGlb(const std::string& bytes) {
  REQUIRE(bytes.size() >= 28);
  REQUIRE(word(bytes, 0) == 0x46546C67);  // "glTF"
  REQUIRE(word(bytes, 4) == 2);
  REQUIRE(word(bytes, 8) == bytes.size());
  const std::uint32_t json_length = word(bytes, 12);
  REQUIRE(word(bytes, 16) == 0x4E4F534A);  // "JSON"
  REQUIRE(json_length % 4 == 0);
  Glb glb{json::parse(bytes.substr(20, json_length)), {}};
  const std::size_t bin_at = 20 + json_length;
  REQUIRE(bin_at + 8 <= bytes.size());
  const std::uint32_t bin_length = word(bytes, bin_at);
  REQUIRE(word(bytes, bin_at + 4) == 0x004E4942);  // "BIN"
  REQUIRE(bin_length % 4 == 0);
  REQUIRE(bin_at + 8 + bin_length == bytes.size());
  glb.bin = bytes.substr(bin_at + 8, bin_length);
  return glb;
}

std::vector<float> floatsOf(const Glb& glb, int accessor_index) {
  const json& accessor = glb.gltf["accessors"][static_cast<std::size_t>(accessor_index)];
  const json& view = glb.gltf["bufferViews"][accessor["bufferView"].get<std::size_t>()];
  REQUIRE(accessor["componentType"] == 5126);
  std::vector<float> values(view["byteLength"].get<std::size_t>() / 4);
  std::memcpy(values.data(), glb.bin.data() + view["byteOffset"].get<std::size_t>(), values.size() * 4);
  return values;
}

int components(const std::string& type) { return type == "SCALAR" ? 1 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : -1; }

std::vector<std::string> splitLine(const std::string& line) {
  std::vector<std::string> fields;
  std::stringstream in(line);
  for (std::string field; std::getline(in, field, ',');) fields.push_back(field);
  return fields;
}

}  // namespace

TEST_CASE("the glb holds one node per body, accessors whose bounds match their data, and the animation") {
  const testing::Synthetic s = testing::pickAndPlace();
  const view::AnimatedScene scene = view::buildScene(s.result, view::SceneOptions{10.0});
  const Glb glb = parseGlb(view::gltfBinary(scene, "dcgplan test"));
  const json& gltf = glb.gltf;
  CHECK(gltf["asset"]["version"] == "2.0");
  CHECK(gltf["buffers"][0]["byteLength"] == glb.bin.size());

  // Root node (z up -> y up) and one child node per body.
  REQUIRE(gltf["nodes"].size() == scene.bodies.size() + 1);
  CHECK(gltf["nodes"][0]["children"].size() == scene.bodies.size());
  CHECK(gltf["meshes"].size() == scene.bodies.size());

  // Every accessor: view inside the buffer, count fits the view, min/max are the data's.
  for (const json& accessor : gltf["accessors"]) {
    const json& view = gltf["bufferViews"][accessor["bufferView"].get<std::size_t>()];
    const std::size_t offset = view["byteOffset"], length = view["byteLength"];
    REQUIRE(offset % 4 == 0);
    REQUIRE(offset + length <= glb.bin.size());
    const int n = components(accessor["type"]);
    REQUIRE(n > 0);
    REQUIRE(accessor["count"].get<std::size_t>() * static_cast<std::size_t>(n) * 4 == length);
    for (int c = 0; c < n; ++c) {
      double lo = 1e300, hi = -1e300;
      for (std::size_t k = 0; k < accessor["count"].get<std::size_t>(); ++k) {
        const std::size_t at = offset + (k * static_cast<std::size_t>(n) + static_cast<std::size_t>(c)) * 4;
        double value;
        if (accessor["componentType"] == 5126) {
          float f;
          std::memcpy(&f, glb.bin.data() + at, 4);
          value = f;
        } else {
          std::uint32_t u;
          std::memcpy(&u, glb.bin.data() + at, 4);
          value = u;
        }
        lo = std::min(lo, value);
        hi = std::max(hi, value);
      }
      CHECK(accessor["min"][static_cast<std::size_t>(c)].get<double>() == lo);
      CHECK(accessor["max"][static_cast<std::size_t>(c)].get<double>() == hi);
    }
  }
  // Indices stay inside their primitive's vertices.
  for (const json& mesh : gltf["meshes"]) {
    const json& primitive = mesh["primitives"][0];
    const json& positions = gltf["accessors"][primitive["attributes"]["POSITION"].get<std::size_t>()];
    const json& indices = gltf["accessors"][primitive["indices"].get<std::size_t>()];
    CHECK(indices["max"][0].get<double>() < positions["count"].get<double>());
    CHECK(indices["count"].get<std::size_t>() % 3 == 0);
  }

  // The animation: a translation and a rotation channel per moving body, at the frame times.
  REQUIRE(gltf["animations"].size() == 1);
  const json& animation = gltf["animations"][0];
  CHECK(animation["channels"].size() == 2 * scene.tracks.size());
  const std::vector<float> times = floatsOf(glb, animation["samplers"][0]["input"]);
  REQUIRE(times.size() == scene.frame_times.size());
  CHECK(times.back() == Approx(scene.frame_times.back()));
  for (const json& channel : animation["channels"]) {
    const json& sampler = animation["samplers"][channel["sampler"].get<std::size_t>()];
    const std::vector<float> values = floatsOf(glb, sampler["output"]);
    const std::size_t width = channel["target"]["path"] == "rotation" ? 4 : 3;
    REQUIRE(values.size() == width * times.size());
    if (width == 4) {
      for (std::size_t k = 0; k < times.size(); ++k) {
        const Eigen::Map<const Eigen::Vector4f> q(values.data() + 4 * k);
        CHECK(std::abs(q.norm() - 1.0f) < 1e-6f);
      }
    }
  }
  // The cube's node moves as /trajectory/object_pose says (at the last frame: its final pose).
  int cube_node = -1;
  for (std::size_t n = 0; n < gltf["nodes"].size(); ++n)
    if (gltf["nodes"][n]["name"] == s.result.world.object_name) cube_node = static_cast<int>(n);
  REQUIRE(cube_node > 0);
  for (const json& channel : animation["channels"]) {
    if (channel["target"]["node"] != cube_node || channel["target"]["path"] != "translation") continue;
    const std::vector<float> values =
        floatsOf(glb, animation["samplers"][channel["sampler"].get<std::size_t>()]["output"]);
    const Eigen::Vector3d last = s.result.trajectory.object_pose.bottomRows(1).leftCols(3).transpose();
    CHECK((Eigen::Map<const Eigen::Vector3f>(values.data() + values.size() - 3).cast<double>() - last).norm() < 1e-6);
  }
}

TEST_CASE("a scene of one frame makes a glb without animation") {
  const ResultFile r = view::startStateResult(loadScenario(testing::scenarioPath("benchmark1")));
  const Glb glb = parseGlb(view::gltfBinary(view::buildScene(r)));
  CHECK(!glb.gltf.contains("animations"));
}

TEST_CASE("the CSV has t, the joints by name, the cube pose and the mode, and reads back exactly") {
  const testing::Synthetic s = testing::pickAndPlace();
  const ResultFile& r = s.result;
  std::stringstream csv(view::trajectoryCsv(r));
  std::string line;
  REQUIRE(std::getline(csv, line));
  const std::vector<std::string> header = splitLine(line);
  REQUIRE(header.size() == 1 + 14 + 7 + 1);
  CHECK(header[0] == "t");
  CHECK(header[1] == "A/joint_1");
  CHECK(header[14] == "B/joint_7");
  CHECK(header[15] == "cube_x");
  CHECK(header[21] == "cube_qz");
  CHECK(header[22] == "mode");
  Eigen::Index row = 0;
  std::set<std::string> modes;
  while (std::getline(csv, line)) {
    const std::vector<std::string> fields = splitLine(line);
    REQUIRE(fields.size() == header.size());
    CHECK(std::stod(fields[0]) == r.trajectory.t[row]);
    for (Eigen::Index j = 0; j < 14; ++j)
      CHECK(std::stod(fields[static_cast<std::size_t>(1 + j)]) == r.trajectory.q(row, j));
    for (Eigen::Index c = 0; c < 7; ++c)
      CHECK(std::stod(fields[static_cast<std::size_t>(15 + c)]) == r.trajectory.object_pose(row, c));
    CHECK(fields[22] == r.modes.name[static_cast<std::size_t>(r.trajectory.mode[static_cast<std::size_t>(row)])]);
    modes.insert(fields[22]);
    ++row;
  }
  CHECK(row == r.trajectory.t.size());
  CHECK(modes.size() >= 2);  // the pick and place passes through a grasp
}

TEST_CASE("the CSV names the object's pose after the object, and a result without a trajectory is refused") {
  testing::Synthetic s = testing::pickAndPlace();
  s.result.world.object_name = "parcel";
  std::stringstream csv(view::trajectoryCsv(s.result));
  std::string line;
  REQUIRE(std::getline(csv, line));
  const std::vector<std::string> header = splitLine(line);
  CHECK(header[15] == "parcel_x");
  CHECK(header[21] == "parcel_qz");
  s.result.trajectory = TrajectoryData{};
  s.result.result.status = "time_limit";
  CHECK_THROWS_WITH(view::trajectoryCsv(s.result), Catch::Contains("no trajectory to export (status time_limit)"));
}

TEST_CASE(
    "joint trajectories for a driver: resampled on the planned motion, within the limits, with the gripper events") {
  const testing::Synthetic s = testing::pickAndPlace();
  const ResultFile& r = s.result;
  const TrajectoryData& tr = r.trajectory;
  // At the plan's own rate: the plan's samples.
  const view::ResampledJoints same = view::resampleJoints(tr, 0.0);
  REQUIRE(same.t.size() == tr.t.size());
  CHECK((same.q - tr.q).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((same.qd - tr.qd).cwiseAbs().maxCoeff() < 1e-12);
  for (const double rate : {37.0, 250.0, 1000.0}) {
    const view::ResampledJoints x = view::resampleJoints(tr, rate);
    REQUIRE(x.t.size() >= 2);
    CHECK(x.t[0] == tr.t[0]);
    CHECK(x.t[x.t.size() - 1] == tr.t[tr.t.size() - 1]);
    for (Eigen::Index i = 1; i + 1 < x.t.size(); ++i) CHECK(x.t[i] - x.t[i - 1] == Approx(1.0 / rate));
    // Within the limits the verifier checks (its relative tolerance), joint by joint.
    Eigen::Index column = 0;
    for (const RobotWorldData& robot : r.world.robots)
      for (Eigen::Index j = 0; j < robot.position_lower.size(); ++j, ++column) {
        const auto tol = [](double limit) { return 1e-6 * std::max(std::abs(limit), 1.0); };
        CHECK(x.q.col(column).minCoeff() >= robot.position_lower[j] - tol(robot.position_lower[j]) - 1e-4);
        CHECK(x.q.col(column).maxCoeff() <= robot.position_upper[j] + tol(robot.position_upper[j]) + 1e-4);
        CHECK(x.qd.col(column).cwiseAbs().maxCoeff() <= robot.velocity_limit[j] + tol(robot.velocity_limit[j]));
        CHECK(x.qdd.col(column).cwiseAbs().maxCoeff() <=
              robot.acceleration_limit[j] + tol(robot.acceleration_limit[j]));
      }
    // On the planned motion: two resampled points within one step of the plan are joined by that
    // step's constant acceleration (the trapezoid rule is then exact).
    int within_a_step = 0;
    for (Eigen::Index i = 1; i < x.t.size(); ++i) {
      const double* step = std::upper_bound(tr.t.data(), tr.t.data() + tr.t.size(), x.t[i - 1]);
      if (step == tr.t.data() + tr.t.size() || x.t[i] >= *step) continue;
      ++within_a_step;
      const double h = x.t[i] - x.t[i - 1];
      CHECK((x.q.row(i) - x.q.row(i - 1) - 0.5 * h * (x.qd.row(i) + x.qd.row(i - 1))).cwiseAbs().maxCoeff() < 1e-9);
      CHECK((x.qdd.row(i) - x.qdd.row(i - 1)).cwiseAbs().maxCoeff() < 1e-9);
    }
    if (rate > 100) CHECK(within_a_step > 0);  // faster than the plan's 100 Hz: several points per step
  }
  // The pick and place: one grasp, then one release, in that order.
  const std::vector<view::GripperEvent> events = view::gripperEvents(r);
  REQUIRE(events.size() == 2);
  CHECK(events[0].event == "grasp");
  CHECK(events[1].event == "release");
  CHECK(events[0].t < events[1].t);
  // The files: per robot a YAML and a CSV, and the events.
  const auto files = view::jointTrajectoryFiles(r, 100.0);
  std::set<std::string> names;
  for (const auto& [name, text] : files) names.insert(name);
  CHECK(names ==
        std::set<std::string>{"A.yaml", "A.csv", "B.yaml", "B.csv", "gripper_events.yaml", "gripper_events.csv"});
  CHECK_THAT(files[0].second, Catch::Contains("joint_names: [joint_1, joint_2"));
  CHECK_THAT(files[0].second, Catch::Contains("time_from_start: {sec: 0, nanosec: 10000000}"));
  CHECK_THAT(files[1].second, Catch::StartsWith("t,q/joint_1,"));
}
