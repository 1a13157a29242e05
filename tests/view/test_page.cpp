// The HTML page: placeholders filled, the plan's data as JSON inside it, scripts that cannot be
// closed early, base64, atomic writes, a missing three.js.
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>

#include "dcgplan/view/page.hpp"
#include "synthetic_result.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;
using nlohmann::json;

namespace {

std::vector<unsigned char> unbase64(const std::string& text) {
  static const std::string kAlphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<unsigned char> out;
  unsigned buffer = 0;
  int bits = 0;
  for (const char c : text) {
    if (c == '=') break;
    buffer = (buffer << 6) | static_cast<unsigned>(kAlphabet.find(c));
    bits += 6;
    if (bits >= 8) {
      bits -= 8;
      out.push_back(static_cast<unsigned char>((buffer >> bits) & 0xFF));
    }
  }
  return out;
}

json embeddedData(const std::string& html) {
  const std::string open = "<script id=\"plan-data\" type=\"application/json\">";
  const std::size_t begin = html.find(open);
  REQUIRE(begin != std::string::npos);
  const std::size_t end = html.find("</script>", begin);
  REQUIRE(end != std::string::npos);
  return json::parse(html.substr(begin + open.size(), end - begin - open.size()));
}

}  // namespace

TEST_CASE("base64 as RFC 4648 says") {
  CHECK(view::base64("", 0).empty());
  CHECK(view::base64("f", 1) == "Zg==");
  CHECK(view::base64("fo", 2) == "Zm8=");
  CHECK(view::base64("foo", 3) == "Zm9v");
  CHECK(view::base64("foobar", 6) == "Zm9vYmFy");
}

TEST_CASE("the page embeds three.js, the controls and the plan's data") {
  testing::Synthetic s = testing::pickAndPlace();
  s.result.world.object_name = "cube</script><b>";  // must not end the data's script element
  const view::AnimatedScene scene = view::buildScene(s.result, view::SceneOptions{10.0});
  const view::ThreeJs three{"var THREE = {}; /* library */ var s = '</script>';", "/* orbit controls */"};
  const std::string html =
      view::viewerPage(s.result, scene, three, {"My plan", std::string("OK: no violations"), true});
  CHECK(html.find("%%") == std::string::npos);
  CHECK(html.find("/* library */") != std::string::npos);
  CHECK(html.find("/* orbit controls */") != std::string::npos);
  CHECK(html.find("'</script>'") == std::string::npos);  // escaped inside the inlined script
  CHECK(html.find("<title>My plan") != std::string::npos);

  const json data = embeddedData(html);
  CHECK(data["verdict"] == "OK: no violations");
  CHECK(data["verdict_ok"] == true);
  CHECK(data["status"] == s.result.result.status);
  CHECK(data["frames"]["count"] == scene.frame_times.size());
  CHECK(data["bodies"].size() == scene.bodies.size());
  // Poses: frames x tracks x 7 floats.
  CHECK(unbase64(data["tracks"]["poses"]).size() == scene.frame_times.size() * scene.tracks.size() * 7 * 4);
  // Each body's mesh: positions and colours per vertex, indices.
  for (std::size_t b = 0; b < scene.bodies.size(); ++b) {
    const view::Mesh& mesh = scene.bodies[b].mesh;
    std::size_t with_data = b;  // a body whose mesh equals an earlier one's points to it
    if (data["bodies"][b].contains("mesh_of")) {
      with_data = data["bodies"][b]["mesh_of"];
      REQUIRE(with_data < b);
      CHECK(scene.bodies[with_data].mesh.positions == mesh.positions);
      CHECK(scene.bodies[with_data].mesh.indices == mesh.indices);
    }
    const json& entry = data["bodies"][with_data];
    CHECK(unbase64(entry["positions"]).size() == mesh.positions.size() * 12);
    CHECK(unbase64(entry["colors"]).size() == mesh.positions.size() * 3);
    CHECK(unbase64(entry["indices"]).size() == mesh.indices.size() * 4);
  }
  // Mode segments in time order covering the trajectory, with labels.
  const json& segments = data["segments"];
  REQUIRE(segments.size() >= 3);
  CHECK(segments.front()["t0"] == s.result.trajectory.t[0]);
  CHECK(segments.back()["t1"] == s.result.trajectory.t[s.result.trajectory.t.size() - 1]);
  CHECK(data["modes"][segments[1]["mode"].get<std::size_t>()]["label"] == "A holds, +z face");
  CHECK(data["tree"].is_null());
}

TEST_CASE("bodies with the same mesh share its data") {
  const testing::Synthetic s = testing::benchmark1Clean();
  view::AnimatedScene scene = view::buildScene(s.result);
  view::Body copy = scene.bodies.back();
  copy.name = "copy";
  scene.bodies.push_back(copy);
  const json data = embeddedData(view::viewerPage(s.result, scene, view::ThreeJs{"", ""}, {}));
  const json& last = data["bodies"].back();
  CHECK(last["name"] == "copy");
  CHECK(last["mesh_of"] == scene.bodies.size() - 2);
  CHECK(!last.contains("positions"));
}

TEST_CASE("without a verdict the page says 'not verified'") {
  const testing::Synthetic s = testing::benchmark1Clean();
  const std::string html = view::viewerPage(s.result, view::buildScene(s.result), view::ThreeJs{"", ""}, {});
  const json data = embeddedData(html);
  CHECK(data["verdict"] == "not verified");
  CHECK(data["verified"] == false);
}

TEST_CASE("a missing three.js is reported with the package to install") {
  TempDir dir;
  CHECK_THROWS_WITH(view::loadThreeJs(dir.path()), Catch::Contains("libjs-three") && Catch::Contains("three.min.js"));
}

TEST_CASE("files are written atomically and an unwritable target leaves nothing behind") {
  TempDir dir;
  const auto target = dir.path() / "page.html";
  view::writeFileAtomically(target, "first");
  view::writeFileAtomically(target, "second");
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  CHECK(text == "second");
  CHECK(dir.entries() == std::vector<std::string>{"page.html"});
  CHECK_THROWS_WITH(view::writeFileAtomically(dir.path() / "missing" / "x.html", "x"), Catch::Contains("cannot write"));
  std::filesystem::create_directory(dir.path() / "folder");
  CHECK_THROWS(view::writeFileAtomically(dir.path() / "folder", "x"));
  CHECK(dir.entries().size() == 2);
}

TEST_CASE("the goal's label names its orientation: the up face and the yaw range in degrees") {
  WorldData world;
  CHECK(view::goalLabel(world) == "goal");
  world.goal_up_face = "-z";
  CHECK(view::goalLabel(world) == "goal: -z up");
  world.goal_yaw_range = Eigen::Vector2d(1.047, 1.396);
  CHECK(view::goalLabel(world) == "goal: -z up, yaw 60\u00b0\u201380\u00b0");
  world.goal_up_face.clear();
  world.goal_yaw_range = Eigen::Vector2d(-0.2, 0.2);
  CHECK(view::goalLabel(world) == "goal: yaw -11.5\u00b0\u201311.5\u00b0");
  world.goal_yaw_range = Eigen::Vector2d(-1e-4, 3.0);
  CHECK(view::goalLabel(world) == "goal: yaw 0\u00b0\u2013171.9\u00b0");
}

TEST_CASE("the page carries the goal's orientation: its label, the yaw range and the wedge's frame") {
  testing::Synthetic s = testing::benchmark1Clean();
  s.result.world.goal_up_face = "+x";
  s.result.world.goal_yaw_range = Eigen::Vector2d(-0.5, 0.25);
  const json goal =
      embeddedData(view::viewerPage(s.result, view::buildScene(s.result), view::ThreeJs{"", ""}, {}))["goal"];
  CHECK(goal["label"] == view::goalLabel(s.result.world));
  CHECK(goal["up_face"] == "+x");
  CHECK(goal["yaw_range"] == json{-0.5, 0.25});
  const Eigen::Vector3d centre = 0.5 * (s.result.world.goal_position_min + s.result.world.goal_position_max);
  const json& pose = goal["wedge"]["pose"];  // x y z qx qy qz qw, on the support's plane
  CHECK(pose[0].get<double>() == Approx(centre.x()).margin(1e-6));
  CHECK(pose[1].get<double>() == Approx(centre.y()).margin(1e-6));
  CHECK(goal["wedge"]["radius"].get<double>() >= 1.2 * s.result.world.object_size.maxCoeff() - 1e-9);

  s.result.world.goal_up_face.clear();
  s.result.world.goal_yaw_range.reset();
  const json plain =
      embeddedData(view::viewerPage(s.result, view::buildScene(s.result), view::ThreeJs{"", ""}, {}))["goal"];
  CHECK(plain["label"] == "goal");
  CHECK(plain["yaw_range"].is_null());
}

TEST_CASE("a run without a plan: every moving body posed at each of /closest's nodes, listed on the page") {
  testing::Synthetic s = testing::benchmark1Clean();
  const TrajectoryData& tr = s.result.trajectory;
  const Eigen::Index last = tr.t.size() - 1;
  TreeData closest;
  closest.parent = {-1, 0};
  closest.mode = {tr.mode[static_cast<std::size_t>(last)], tr.mode[0]};
  closest.t = Eigen::Vector2d(tr.t[last], tr.t[0]);
  closest.q.resize(2, tr.q.cols());
  closest.q << tr.q.row(last), tr.q.row(0);
  closest.object_pose.resize(2, 7);
  closest.object_pose << tr.object_pose.row(last), tr.object_pose.row(0);
  closest.cost_to_go = Eigen::Vector2d(0.5, 1.25);
  s.result.closest = closest;
  s.result.result.diagnosis = "the cube was never put down inside the goal region";
  const view::AnimatedScene scene = view::buildScene(s.result);
  REQUIRE(scene.node_poses.size() == 2);
  for (std::size_t k = 0; k < 2; ++k) {
    REQUIRE(scene.node_poses[k].size() == scene.tracks.size());
    const std::size_t frame = k == 0 ? scene.frame_times.size() - 1 : 0;  // the nodes are the last and the first sample
    for (std::size_t track = 0; track < scene.tracks.size(); ++track)
      CHECK(scene.node_poses[k][track].isApprox(scene.tracks[track][frame], 1e-12));
  }
  const json data = embeddedData(view::viewerPage(s.result, scene, view::ThreeJs{"", ""}, {}));
  CHECK(data["diagnosis"] == s.result.result.diagnosis);
  const json& nodes = data["closest"]["nodes"];
  REQUIRE(nodes.size() == 2);
  CHECK(nodes[0]["mode_name"] == s.result.modes.name[static_cast<std::size_t>(closest.mode[0])]);
  CHECK(nodes[1]["t"] == tr.t[0]);
  CHECK(nodes[1]["cost_to_go"] == 1.25);
  CHECK(unbase64(data["closest"]["poses"]).size() == 2 * scene.tracks.size() * 7 * 4);

  s.result.closest->q.conservativeResize(2, tr.q.cols() - 1);
  CHECK_THROWS_WITH(view::buildScene(s.result), Catch::Contains("/closest/q"));
  s.result.closest.reset();
  CHECK(embeddedData(view::viewerPage(s.result, view::buildScene(s.result), view::ThreeJs{"", ""}, {}))["closest"]
            .is_null());
}
