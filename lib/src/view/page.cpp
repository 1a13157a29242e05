#include "dcgplan/view/page.hpp"
#include "dcgplan/core/index.hpp"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "view_template.hpp"

namespace dcgplan::view {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string readWholeFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw MissingDependency("cannot read " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

template <typename T>
std::string base64Of(const std::vector<T>& values) {
  return base64(values.data(), values.size() * sizeof(T));
}

json numberOrNull(double value) { return std::isfinite(value) ? json(value) : json(nullptr); }

// x y z qx qy qz qw: the order three.js takes a position and a quaternion in.
void appendPose(std::vector<float>& out, const Pose& pose) {
  const Eigen::Quaterniond q(pose.linear());
  const Eigen::Vector3d p = pose.translation();
  out.insert(out.end(), {static_cast<float>(p.x()), static_cast<float>(p.y()), static_cast<float>(p.z()),
                         static_cast<float>(q.x()), static_cast<float>(q.y()), static_cast<float>(q.z()),
                         static_cast<float>(q.w())});
}

json poseJson(const Pose& pose) {
  std::vector<float> v;
  appendPose(v, pose);
  return v;
}

json bodyJson(const Body& body) {
  std::vector<float> positions;
  std::vector<std::uint8_t> colors;
  for (const Eigen::Vector3f& p : body.mesh.positions) positions.insert(positions.end(), {p.x(), p.y(), p.z()});
  for (const Eigen::Vector3f& c : body.mesh.colors) {
    for (int k = 0; k < 3; ++k)
      colors.push_back(static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0f, 1.0f) * 255.0f)));
  }
  return {{"name", body.name},          {"kind", bodyKindName(body.kind)},       {"opacity", body.opacity},
          {"track", body.track},        {"pose", poseJson(body.pose)},           {"positions", base64Of(positions)},
          {"colors", base64Of(colors)}, {"indices", base64Of(body.mesh.indices)}};
}

// Contiguous runs of one mode in the trajectory, each until the next run starts.
json modeSegments(const TrajectoryData& trajectory) {
  json segments = json::array();
  const std::size_t n = trajectory.size();
  std::size_t start = 0;
  for (std::size_t k = 1; k <= n; ++k) {
    if (k < n && trajectory.mode[k] == trajectory.mode[start]) continue;
    const double t_end = trajectory.t[static_cast<Eigen::Index>(k < n ? k : n - 1)];
    segments.push_back(
        {{"mode", trajectory.mode[start]}, {"t0", trajectory.t[static_cast<Eigen::Index>(start)]}, {"t1", t_end}});
    start = k;
  }
  return segments;
}

// A bounding sphere of everything drawn, for the initial camera.
json sceneBounds(const AnimatedScene& scene) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const Body& body : scene.bodies) {
    if (body.kind == BodyKind::kGoal) continue;
    const std::vector<Pose>* track = body.track >= 0 ? &at(scene.tracks, body.track) : nullptr;
    const Pose pose = track ? track->front() : body.pose;
    for (const Eigen::Vector3f& p : body.mesh.positions) {
      const Eigen::Vector3d w = pose * p.cast<double>();
      lo = lo.cwiseMin(w);
      hi = hi.cwiseMax(w);
    }
  }
  if (!lo.allFinite()) lo = hi = Eigen::Vector3d::Zero();
  const Eigen::Vector3d centre = 0.5 * (lo + hi);
  return {{"center", {centre.x(), centre.y(), centre.z()}}, {"radius", std::max(0.5 * (hi - lo).norm(), 0.1)}};
}

// The goal region: its box, its label, and its orientation. The yaw range is drawn as a wedge in
// the goal support's frame (the world's when any surface will do) around the box's centre on the
// support's plane, a millimetre above it, wide enough to be seen around the cube resting there.
json goalJson(const WorldData& world) {
  const Eigen::Vector3d lo = world.goal_position_min, hi = world.goal_position_max, centre = 0.5 * (lo + hi);
  json goal = {{"label", goalLabel(world)},
               {"min", {lo.x(), lo.y(), lo.z()}},
               {"max", {hi.x(), hi.y(), hi.z()}},
               {"support", world.goal_support},
               {"up_face", world.goal_up_face}};
  goal["yaw_range"] = world.goal_yaw_range ? json{world.goal_yaw_range->x(), world.goal_yaw_range->y()} : json(nullptr);
  Pose frame = Pose::Identity();
  frame.translation() = Eigen::Vector3d(centre.x(), centre.y(), lo.z());
  for (const SurfaceWorldData& s : world.surfaces) {
    if (s.name != world.goal_support) continue;
    const Pose top = fromPoseVector(s.pose);
    const Eigen::Vector3d normal = top.linear().col(2);
    frame.linear() = top.linear();
    frame.translation() = centre - normal * normal.dot(centre - top.translation());
  }
  frame.translation() += 0.001 * frame.linear().col(2);
  const Eigen::Vector3d extent = hi - lo;
  const double radius = std::max(0.5 * std::min(extent.x(), extent.y()), 1.2 * world.object_size.maxCoeff());
  goal["wedge"] = {{"pose", poseJson(frame)}, {"radius", radius}};
  goal["top"] = {centre.x(), centre.y(), hi.z()};  // where the label is
  return goal;
}

// A run without a plan: the nodes nearest the goal, each with its mode, time, cost to go and the
// cube's pose, and every moving body's pose at each (as the frames' poses).
json closestJson(const ResultFile& result, const AnimatedScene& scene) {
  if (!result.closest || scene.node_poses.empty()) return nullptr;
  const TreeData& closest = *result.closest;
  json nodes = json::array();
  for (std::size_t k = 0; k < scene.node_poses.size(); ++k) {
    const auto row = static_cast<Eigen::Index>(k);
    const std::int32_t mode = k < closest.mode.size() ? closest.mode[k] : -1;
    const bool known = mode >= 0 && static_cast<std::size_t>(mode) < result.modes.name.size();
    const double cost = row < closest.cost_to_go.size() ? closest.cost_to_go[row] : std::nan("");
    nodes.push_back(
        {{"mode", mode},
         {"mode_name", known ? at(result.modes.name, mode) : "mode " + std::to_string(mode)},
         {"mode_label", known ? modeLabel(result, static_cast<std::size_t>(mode)) : "mode " + std::to_string(mode)},
         {"t", numberOrNull(closest.t[row])},
         {"cost_to_go", numberOrNull(cost)},
         {"object_pose", poseJson(scene.node_poses[k].back())}});
  }
  std::vector<float> poses;  // [node][track][7]
  for (const std::vector<Pose>& node : scene.node_poses) {
    for (const Pose& pose : node) appendPose(poses, pose);
  }
  return {{"count", nodes.size()}, {"nodes", nodes}, {"poses", base64Of(poses)}};
}

json pageData(const ResultFile& result, const AnimatedScene& scene, const PageOptions& options) {
  json data;
  data["title"] = options.title.empty() ? result.info.scenario_name : options.title;
  data["scenario"] = result.info.scenario_name;
  data["status"] = result.result.status;
  data["planning_time_s"] = numberOrNull(result.result.planning_time_s);
  data["execution_time_s"] = numberOrNull(result.result.execution_time_s);
  data["verdict"] = options.verdict.value_or("not verified");
  data["verdict_ok"] = options.verdict && options.verdict_ok;
  data["verified"] = options.verdict.has_value();

  json modes = json::array();
  for (std::size_t m = 0; m < result.modes.name.size(); ++m)
    modes.push_back({{"name", result.modes.name[m]}, {"label", modeLabel(result, m)}});
  data["modes"] = modes;
  data["segments"] = modeSegments(result.trajectory);

  std::vector<float> frame_times;
  for (const double t : scene.frame_times) frame_times.push_back(static_cast<float>(t));
  data["frames"] = {{"count", frame_times.size()}, {"t", base64Of(frame_times)}};
  std::vector<float> poses;  // [frame][track][7]
  poses.reserve(scene.frame_times.size() * scene.tracks.size() * 7);
  for (std::size_t f = 0; f < scene.frame_times.size(); ++f) {
    for (const std::vector<Pose>& track : scene.tracks) appendPose(poses, track[f]);
  }
  data["tracks"] = {{"count", scene.tracks.size()}, {"poses", base64Of(poses)}};

  // Bodies with the same mesh (the links of two robots of one kind) share its data.
  json bodies = json::array();
  std::map<std::string, std::size_t> first_with_mesh;
  for (const Body& body : scene.bodies) {
    json entry = bodyJson(body);
    std::string mesh_key = entry["positions"].get<std::string>() + "|" + entry["colors"].get<std::string>() + "|" +
                           entry["indices"].get<std::string>();
    const auto [it, added] = first_with_mesh.emplace(std::move(mesh_key), bodies.size());
    if (!added) {
      entry.erase("positions");
      entry.erase("colors");
      entry.erase("indices");
      entry["mesh_of"] = it->second;
    }
    bodies.push_back(std::move(entry));
  }
  data["bodies"] = bodies;
  json belts = json::array();
  for (const MovingSurface& s : scene.moving_surfaces) {
    belts.push_back({{"name", s.name},
                     {"pose", poseJson(s.pose)},
                     {"extent", {s.extent.x(), s.extent.y()}},
                     {"velocity", {s.velocity.x(), s.velocity.y(), s.velocity.z()}}});
  }
  data["moving_surfaces"] = belts;

  // What the page labels: each robot at its base, in its colour (the tint of its white and grey
  // meshes), and each surface at the centre of its top face.
  json robots = json::array();
  for (std::size_t r = 0; r < result.world.robots.size(); ++r) {
    const RobotWorldData& robot = result.world.robots[r];
    const Eigen::Vector3d base = fromPoseVector(robot.base_pose).translation();
    const Eigen::Vector3f color = robotColor(r);
    robots.push_back(
        {{"name", robot.name}, {"base", {base.x(), base.y(), base.z()}}, {"color", {color.x(), color.y(), color.z()}}});
  }
  data["robots"] = robots;
  json surfaces = json::array();
  for (const SurfaceWorldData& s : result.world.surfaces) {
    const Pose top = fromPoseVector(s.pose);
    surfaces.push_back({{"name", s.name}, {"pose", poseJson(top)}, {"extent", {s.extent.x(), s.extent.y()}}});
  }
  data["surfaces"] = surfaces;

  std::vector<float> path;
  const Eigen::MatrixXd& object_pose = result.trajectory.object_pose;
  for (Eigen::Index k = 0; k < object_pose.rows(); ++k) {
    for (int c = 0; c < 3; ++c) path.push_back(static_cast<float>(object_pose(k, c)));
  }
  data["object_path"] = base64Of(path);
  data["object_size"] = {result.world.object_size.x(), result.world.object_size.y(), result.world.object_size.z()};
  if (result.tree) {
    std::vector<float> positions;
    for (Eigen::Index k = 0; k < result.tree->object_pose.rows(); ++k) {
      for (int c = 0; c < 3; ++c) positions.push_back(static_cast<float>(result.tree->object_pose(k, c)));
    }
    data["tree"] = {
        {"count", result.tree->mode.size()}, {"positions", base64Of(positions)}, {"mode", base64Of(result.tree->mode)}};
  } else {
    data["tree"] = nullptr;
  }
  data["goal"] = goalJson(result.world);
  data["diagnosis"] = result.result.diagnosis;
  data["closest"] = closestJson(result, scene);
  data["bounds"] = sceneBounds(scene);
  return data;
}

// Text inlined into a <script> element must not close it early: JSON may escape every "</" as
// "<\/"; in script code only "</script" can close the element, and "<\/script" means the same in a
// string or a regular expression.
std::string replaceAll(std::string text, std::string_view from, std::string_view to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
    text.replace(at, from.size(), to);
  return text;
}
std::string jsonScriptSafe(std::string text) { return replaceAll(std::move(text), "</", "<\\/"); }
std::string codeScriptSafe(std::string text) { return replaceAll(std::move(text), "</script", "<\\/script"); }

std::string htmlEscaped(const std::string& text) {
  std::string out;
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

// Replaces each %%NAME%% of the template (and only of the template, never of what was put in).
std::string fillTemplate(std::string_view page, const std::vector<std::pair<std::string, std::string>>& values) {
  std::string out;
  std::size_t at = 0;
  while (true) {
    const std::size_t open = page.find("%%", at);
    if (open == std::string_view::npos) break;
    const std::size_t close = page.find("%%", open + 2);
    if (close == std::string_view::npos) break;
    const std::string_view name = page.substr(open + 2, close - open - 2);
    const auto it = std::find_if(values.begin(), values.end(), [&](const auto& v) { return v.first == name; });
    out.append(page.substr(at, open - at));
    if (it != values.end()) {
      out += it->second;
      at = close + 2;
    } else {
      out += "%%";
      at = open + 2;
    }
  }
  out.append(page.substr(at));
  return out;
}

}  // namespace

std::string base64(const void* data, std::size_t size) {
  static constexpr char kAlphabet[] = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  const auto* bytes = static_cast<const unsigned char*>(data);
  std::string out;
  out.reserve((size + 2) / 3 * 4);
  for (std::size_t i = 0; i < size; i += 3) {
    const unsigned b0 = bytes[i], b1 = i + 1 < size ? bytes[i + 1] : 0u, b2 = i + 2 < size ? bytes[i + 2] : 0u;
    const unsigned triple = (b0 << 16) | (b1 << 8) | b2;
    out += kAlphabet[(triple >> 18) & 63];
    out += kAlphabet[(triple >> 12) & 63];
    out += i + 1 < size ? kAlphabet[(triple >> 6) & 63] : '=';
    out += i + 2 < size ? kAlphabet[triple & 63] : '=';
  }
  return out;
}

fs::path threeJsFolder() {
  if (const char* dir = std::getenv("DCGPLAN_THREE_DIR"); dir != nullptr && *dir != '\0') return dir;
  return DCGPLAN_THREE_JS_DIR;
}

ThreeJs loadThreeJs(const fs::path& folder) {
  const fs::path library = folder / "three.min.js";
  const fs::path controls = folder / "examples/js/controls/OrbitControls.js";
  for (const fs::path& file : {library, controls}) {
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw MissingDependency(file.string() +
                              " not found: the viewer page embeds three.js from Debian's package libjs-three "
                              "(apt-get install libjs-three), or set DCGPLAN_THREE_DIR to a folder with three.min.js "
                              "and examples/js/controls/OrbitControls.js");
  }
  return ThreeJs{readWholeFile(library), readWholeFile(controls)};
}

std::string viewerPage(const ResultFile& result, const AnimatedScene& scene, const ThreeJs& three,
                       const PageOptions& options) {
  const json data = pageData(result, scene, options);
  return fillTemplate(kViewerTemplate, {{"TITLE", htmlEscaped(data["title"].get<std::string>())},
                                        {"THREE_JS", codeScriptSafe(three.library)},
                                        {"ORBIT_CONTROLS", codeScriptSafe(three.orbit_controls)},
                                        {"PLAN_DATA", jsonScriptSafe(data.dump())}});
}

}  // namespace dcgplan::view
