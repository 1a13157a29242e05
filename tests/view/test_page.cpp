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
  const std::string html = view::viewerPage(s.result, scene, three, {"My plan", std::string("OK: no violations"), true});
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
