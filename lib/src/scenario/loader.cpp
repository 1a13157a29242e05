#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/core/index.hpp"

#include <fmt/core.h>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <set>
#include <string_view>
#include <utility>

#include <yaml-cpp/yaml.h>

#include "dcgplan/geometry/distance.hpp"
#include "schema_validation.hpp"
#include "yaml_document.hpp"

namespace dcgplan {

void applyPreset(PlannerPreset preset, PlannerParameters& planner, ControllerParameters& controller) {
  const bool strict = preset == PlannerPreset::kPaperStrict;
  const bool paper = preset == PlannerPreset::kPaper || strict;
  const PlannerParameters ours;
  planner.preset = preset;
  planner.selection = paper ? NodeSelection::kUniform : ours.selection;
  planner.targets = paper ? TargetSampling::kUniform : ours.targets;
  planner.repeat_transitions = paper || ours.repeat_transitions;
  planner.min_random_duration = paper ? 0.0 : ours.min_random_duration;
  planner.shortcut = !paper && ours.shortcut;                          // the paper reports its first plan as found
  planner.prune = !paper && ours.prune;                                // the paper's loop has no bound
  planner.goal_margin = paper ? 0.0 : ours.goal_margin;                // the paper's goal test is the region
  controller.fail_fast = !strict && ControllerParameters{}.fail_fast;  // on in --paper: see docs/planner.md
  controller.skip_kept_apart_pairs = !strict && ControllerParameters{}.skip_kept_apart_pairs;
  controller.random_motion = paper ? RandomMotion::kPd : ControllerParameters{}.random_motion;
  controller.random_max_error = paper ? 0.0 : ControllerParameters{}.random_max_error;
  controller.handover_reach_check = !paper && ControllerParameters{}.handover_reach_check;
  // The paper's arms are double integrators. The default keeps what the loader chose (on when every
  // robot has inertias).
  if (paper) controller.torque_limits = false;
}

namespace {
// The controller's numbers, each under the key of its own name.
constexpr std::pair<const char*, double ControllerParameters::*> kControllerNumbers[] = {
    {"random_max_error", &ControllerParameters::random_max_error},
    {"torque_margin", &ControllerParameters::torque_margin},
    {"dt", &ControllerParameters::dt},
    {"horizon", &ControllerParameters::horizon},
    {"collision_margin", &ControllerParameters::collision_margin},
    {"gripper_object_margin", &ControllerParameters::gripper_object_margin},
    {"activation_distance", &ControllerParameters::activation_distance},
    {"kp", &ControllerParameters::kp},
    {"kd", &ControllerParameters::kd},
    {"switch_position_tolerance", &ControllerParameters::switch_position_tolerance},
    {"switch_angle_tolerance", &ControllerParameters::switch_angle_tolerance},
    {"switch_velocity_tolerance", &ControllerParameters::switch_velocity_tolerance},
    {"switch_angular_velocity_tolerance", &ControllerParameters::switch_angular_velocity_tolerance},
};
constexpr std::pair<const char*, bool ControllerParameters::*> kControllerFlags[] = {
    {"fail_fast", &ControllerParameters::fail_fast},
    {"handover_reach_check", &ControllerParameters::handover_reach_check},
    {"skip_kept_apart_pairs", &ControllerParameters::skip_kept_apart_pairs},
    {"torque_limits", &ControllerParameters::torque_limits},
};
}  // namespace

std::vector<std::pair<std::string, double>> controllerParameterValues(const ControllerParameters& parameters) {
  std::vector<std::pair<std::string, double>> values;
  for (const auto& [key, member] : kControllerNumbers) values.emplace_back(key, parameters.*member);
  for (const auto& [key, member] : kControllerFlags) values.emplace_back(key, parameters.*member ? 1.0 : 0.0);
  values.emplace_back("random_motion", parameters.random_motion == RandomMotion::kPd ? 1.0 : 0.0);
  return values;
}

bool setControllerParameter(ControllerParameters& parameters, std::string_view key, double value) {
  for (const auto& [name, member] : kControllerNumbers)
    if (key == name) return (parameters.*member = value, true);
  for (const auto& [name, member] : kControllerFlags)
    if (key == name) return (parameters.*member = value != 0.0, true);
  if (key != "random_motion") return false;
  parameters.random_motion = value != 0.0 ? RandomMotion::kPd : RandomMotion::kTimed;
  return true;
}

std::optional<std::string> torqueLimitsUnavailable(const Scenario& scenario) {
  for (const RobotSpec& robot : scenario.robots) {
    if (!robot.model) continue;
    if (!robot.model->hasInertia())
      return "robot '" + robot.name + "' has no mass: its URDF lacks an <inertial> for some moving link";
    for (int j = 0; j < robot.effort_limit.size(); ++j)
      if (!std::isfinite(robot.effort_limit[j]) || robot.effort_limit[j] <= 0)
        return "joint '" + at(robot.model->jointNames(), j) + "' of robot '" + robot.name +
               "' has no effort limit (give one in limits.effort)";
  }
  return std::nullopt;
}

const char* presetName(PlannerPreset preset) {
  switch (preset) {
    case PlannerPreset::kPaper: return "paper";
    case PlannerPreset::kPaperStrict: return "paper-strict";
    case PlannerPreset::kDefault: break;
  }
  return "default";
}

std::optional<PlannerPreset> presetNamed(std::string_view name) {
  for (PlannerPreset preset : {PlannerPreset::kDefault, PlannerPreset::kPaper, PlannerPreset::kPaperStrict})
    if (name == presetName(preset)) return preset;
  return std::nullopt;
}

namespace {
constexpr std::pair<const char*, bool InformedTargets::*> kInformedParts[] = {
    {"goal", &InformedTargets::goal}, {"handover", &InformedTargets::handover}, {"grasp", &InformedTargets::grasp}};
}  // namespace

std::vector<std::string> informedTargetsParts(const InformedTargets& parts) {
  std::vector<std::string> names;
  for (const auto& [name, member] : kInformedParts)
    if (parts.*member) names.emplace_back(name);
  return names;
}

std::optional<InformedTargets> informedTargetsFromParts(const std::vector<std::string>& names) {
  InformedTargets parts{false, false, false};
  for (const std::string& name : names) {
    const auto* part = std::find_if(std::begin(kInformedParts), std::end(kInformedParts),
                                    [&](const auto& p) { return name == p.first; });
    if (part == std::end(kInformedParts) || parts.*part->second) return std::nullopt;  // unknown, or named twice
    parts.*part->second = true;
  }
  return parts;
}

std::string informedTargetsName(const InformedTargets& parts) {
  std::string out;
  for (const std::string& name : informedTargetsParts(parts)) out += (out.empty() ? "" : ",") + name;
  return out.empty() ? "none" : out;
}

std::optional<InformedTargets> informedTargetsNamed(std::string_view list) {
  if (list == "none") return InformedTargets{false, false, false};
  std::vector<std::string> names;
  for (std::size_t begin = 0;;) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    names.emplace_back(list.substr(begin, end - begin));
    if (end == list.size()) return informedTargetsFromParts(names);
    begin = end + 1;
  }
}

namespace {
constexpr std::string_view kFaceNames[] = {"+x", "-x", "+y", "-y", "+z", "-z"};
}  // namespace

std::string_view objectFaceName(int face) {
  if (face < 0 || face >= static_cast<int>(std::size(kFaceNames)))
    throw std::out_of_range("object face index out of range");
  return kFaceNames[face];
}

std::optional<int> objectFaceNamed(std::string_view name) {
  for (std::size_t face = 0; face < std::size(kFaceNames); ++face)
    if (name == kFaceNames[face]) return static_cast<int>(face);
  return std::nullopt;
}

double GoalSpec::yawOn(const Eigen::Matrix3d& object_rotation, const Eigen::Matrix3d& surface_rotation) {
  const Eigen::Matrix3d in_surface = surface_rotation.transpose() * object_rotation;
  int up_axis = 0;
  in_surface.row(2).cwiseAbs().maxCoeff(&up_axis);  // the object axis nearest the surface's normal
  const Eigen::Vector3d reference = in_surface.col(up_axis == 0 ? 1 : 0);
  return std::atan2(reference.y(), reference.x());
}

bool GoalSpec::yawAllowed(double yaw, double inset) const {
  if (!yaw_range) return true;
  const double lo = yaw_range->x(), hi = yaw_range->y();
  inset = std::min(inset, (hi - lo) / 4);
  if (hi - lo - 2 * inset >= 2 * M_PI) return true;
  // How far past lo + inset the yaw lies, in [0, 2 pi).
  const double past = std::fmod(std::fmod(yaw - lo - inset, 2 * M_PI) + 2 * M_PI, 2 * M_PI);
  constexpr double kRoundOff = 1e-9;
  return past <= hi - lo - 2 * inset + kRoundOff || past >= 2 * M_PI - kRoundOff;
}

const SurfaceSpec* Scenario::findSurface(const std::string& surface_name) const {
  for (const SurfaceSpec& surface : surfaces)
    if (surface.name == surface_name) return &surface;
  return nullptr;
}

const RobotSpec* Scenario::findRobot(const std::string& robot_name) const {
  for (const RobotSpec& robot : robots)
    if (robot.name == robot_name) return &robot;
  return nullptr;
}

Scenario Scenario::withOnlyObject(int k) const {
  Scenario one = *this;
  if (k > 0) {
    const FurtherObject& chosen = further_objects.at(static_cast<std::size_t>(k - 1));
    one.object = chosen.object;
    one.goal = chosen.goal;
  }
  one.further_objects.clear();
  return one;
}

Diagnostic Scenario::diagnosticAt(const std::string& pointer, std::string message) const {
  std::pair<int, int> mark{0, 0};
  for (std::string p = pointer;; p = p.substr(0, p.rfind('/'))) {
    if (auto it = source_marks.find(p); it != source_marks.end()) {
      mark = it->second;
      break;
    }
    if (p.empty()) break;
  }
  return {display_name.empty() ? file.string() : display_name, mark.first, mark.second,
          scenario::detail::YamlDocument::dottedPath(pointer), std::move(message)};
}

const std::string& scenarioSchema() { return scenario::detail::scenarioSchemaText(); }

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using scenario::detail::YamlDocument;

// Reads the schema-valid document into a Scenario, checking what the schema cannot express.
// Problems go to `errors`; reading continues so that all of them are reported at once.
class ScenarioReader {
 public:
  ScenarioReader(const YamlDocument& document, const fs::path& file, std::vector<Diagnostic>& errors)
      : doc_(document), root_(document.root()), dir_(file.parent_path()), errors_(errors) {}

  void read(Scenario& scenario) {
    scenario.name = root_["name"].get<std::string>();
    scenario.description = root_.value("description", std::string());
    readPackagePaths(scenario);
    readNames();
    for (std::size_t i = 0; i < root_["robots"].size(); ++i)
      scenario.robots.push_back(readRobot("/robots/" + std::to_string(i), scenario.package_paths));
    for (std::size_t i = 0; i < root_["surfaces"].size(); ++i)
      scenario.surfaces.push_back(readSurface("/surfaces/" + std::to_string(i)));
    if (root_.contains("obstacles"))
      for (std::size_t i = 0; i < root_["obstacles"].size(); ++i)
        scenario.obstacles.push_back(readObstacle("/obstacles/" + std::to_string(i)));
    readObjects(scenario);
    // The preset first, then the keys that override it.
    applyPreset(readPreset(), scenario.planner, scenario.controller);
    readPlanner(scenario.planner);
    readController(scenario.controller);
    checkTorqueLimits(scenario);
  }

 private:
  void error(const std::string& pointer, std::string message, bool at_key = false) {
    errors_.push_back(doc_.at(pointer, std::move(message), at_key));
  }

  const json& at(const std::string& pointer) const { return root_.at(json::json_pointer(pointer)); }

  template <int N>
  Eigen::Matrix<double, N, 1> vector(const std::string& pointer) const {
    Eigen::Matrix<double, N, 1> v;
    for (int i = 0; i < N; ++i) v[i] = dcgplan::at(at(pointer), i).get<double>();
    return v;
  }

  fs::path resolvePath(const std::string& relative) const { return fs::absolute(dir_ / relative).lexically_normal(); }

  Pose readPose(const std::string& pointer) {
    const json& node = at(pointer);
    Pose pose = Pose::Identity();
    pose.translation() = vector<3>(pointer + "/position");
    if (node.contains("rpy") && node.contains("quaternion_wxyz")) {
      error(pointer + "/quaternion_wxyz", "give either rpy or quaternion_wxyz, not both", true);
    } else if (node.contains("rpy")) {
      pose.linear() = rotationFromRpy(vector<3>(pointer + "/rpy"));
    } else if (node.contains("quaternion_wxyz")) {
      const Eigen::Vector4d wxyz = vector<4>(pointer + "/quaternion_wxyz");
      if (std::abs(wxyz.norm() - 1.0) > 1e-6) {
        error(pointer + "/quaternion_wxyz", "quaternion is not normalised (norm " + formatNumber(wxyz.norm()) + ")");
      } else {
        pose.linear() = Eigen::Quaterniond(wxyz[0], wxyz[1], wxyz[2], wxyz[3]).normalized().toRotationMatrix();
      }
    }
    return pose;
  }

  void readPackagePaths(Scenario& scenario) {
    if (!root_.contains("package_paths")) return;
    for (std::size_t i = 0; i < root_["package_paths"].size(); ++i) {
      const std::string pointer = "/package_paths/" + std::to_string(i);
      const fs::path path = resolvePath(at(pointer).get<std::string>());
      if (!fs::is_directory(path))
        error(pointer, "folder '" + at(pointer).get<std::string>() + "' not found (looked for " + path.string() + ")");
      scenario.package_paths.push_back(path);
    }
  }

  // Robots and surfaces are both supports of the cube and name modes: one namespace for both;
  // obstacles have their own.
  void readNames() {
    std::map<std::string, std::string> supports;  // name -> pointer of its first use
    auto check = [&](std::map<std::string, std::string>& seen, const char* list) {
      if (!root_.contains(list)) return;
      for (std::size_t i = 0; i < root_[list].size(); ++i) {
        const std::string pointer = std::string("/") + list + "/" + std::to_string(i) + "/name";
        const std::string name = at(pointer).get<std::string>();
        auto [it, inserted] = seen.emplace(name, pointer);
        if (!inserted) error(pointer, "name '" + name + "' is already used by " + YamlDocument::dottedPath(it->second));
      }
    };
    check(supports, "robots");
    check(supports, "surfaces");
    check(supports, "objects");
    std::map<std::string, std::string> obstacles;
    check(obstacles, "obstacles");
  }

  // One number for all joints, or one per joint.
  Eigen::VectorXd perJoint(const std::string& pointer, int n, const std::string& what,
                           const std::string& each = "actuated joint") {
    const json& node = at(pointer);
    if (node.is_number()) return Eigen::VectorXd::Constant(n, node.get<double>());
    if (static_cast<int>(node.size()) != n) {
      error(pointer, "expected one " + what +
                         (n == 1 ? " (the " + each + "'s)" : " or " + std::to_string(n) + " (one per " + each + ")") +
                         ", got " + std::to_string(node.size()));
      return Eigen::VectorXd::Constant(n, 1.0);
    }
    Eigen::VectorXd values(n);
    for (int i = 0; i < n; ++i) values[i] = dcgplan::at(node, i).get<double>();
    return values;
  }

  RobotSpec readRobot(const std::string& pointer, const std::vector<fs::path>& package_paths) {
    const json& node = at(pointer);
    RobotSpec robot;
    robot.name = node["name"].get<std::string>();
    robot.base_pose = readPose(pointer + "/base_pose");
    robot.tool_link = node["tool_link"].get<std::string>();
    if (node.contains("locked_joints"))
      for (const auto& [joint, value] : node["locked_joints"].items()) robot.locked_joints[joint] = value.get<double>();
    // Limits and the start are checked against the model: without one there is nothing to check.
    if (!locateUrdf(pointer, package_paths, robot) || !loadModel(pointer, package_paths, robot)) return robot;
    if (!robot.model->findLink(robot.tool_link)) {
      // The links, tip first (the tool is usually near the end), so that the right name is at hand.
      std::string links;
      for (auto link = robot.model->links().rbegin(); link != robot.model->links().rend(); ++link)
        links += (links.empty() ? "" : ", ") + link->name;
      error(pointer + "/tool_link", "the URDF has no link '" + robot.tool_link + "'; its links are " + links);
    }
    readLimits(pointer, robot);
    readStart(pointer, robot);
    if (node.contains("gripper")) readGripper(pointer + "/gripper", robot);
    return robot;
  }

  // Moving fingers: independent movable joints off the chain to the tool link, with an opening and
  // a closing inside their limits.
  void readGripper(const std::string& pointer, RobotSpec& robot) {
    const json& node = at(pointer);
    const kinematics::KinematicModel& model = *robot.model;
    GripperSpec gripper;
    const json& joints = node["joints"];
    for (std::size_t i = 0; i < joints.size(); ++i) {
      const std::string name = joints[i].get<std::string>();
      const std::string at_joint = pointer + "/joints/" + std::to_string(i);
      const std::optional<int> joint = model.findJoint(name);
      const auto coordinate = std::find(model.jointNames().begin(), model.jointNames().end(), name);
      if (!joint) {
        error(at_joint, "the URDF has no joint '" + name + "'");
      } else if (robot.locked_joints.contains(name)) {
        error(at_joint, "joint '" + name + "' is also in locked_joints: a finger either moves or is locked");
      } else if (coordinate == model.jointNames().end()) {
        error(at_joint, "joint '" + name +
                            "' has no coordinate of its own (fixed, locked or a mimic): name the joint it follows");
      } else if (const std::optional<int> tool = model.findLink(robot.tool_link);
                 tool && model.isAncestor(model.joint(*joint).child_link, *tool)) {
        error(at_joint, "joint '" + name + "' moves the tool link '" + robot.tool_link +
                            "': fingers hang off the hand, beside the tool frame");
      } else if (std::find(gripper.joints.begin(), gripper.joints.end(), name) != gripper.joints.end()) {
        error(at_joint, "joint '" + name + "' is named twice");
      } else {
        gripper.joints.push_back(name);
        gripper.coordinates.push_back(static_cast<int>(coordinate - model.jointNames().begin()));
      }
    }
    if (gripper.joints.size() != joints.size()) return;
    const int n = static_cast<int>(gripper.joints.size());
    // Values inside the finger joints' limits: one for all of them, or one per joint.
    auto values = [&](const std::string& key) {
      Eigen::VectorXd v = perJoint(pointer + "/" + key, n, key + " value", "finger joint");
      for (int i = 0; i < std::min<int>(n, static_cast<int>(v.size())); ++i) {
        const int c = dcgplan::at(gripper.coordinates, i);
        if (v[i] < robot.position_lower[c] || v[i] > robot.position_upper[c])
          error(pointer + "/" + key,
                formatNumber(v[i]) + " is outside the limits of joint '" + dcgplan::at(gripper.joints, i) + "' [" +
                    formatNumber(robot.position_lower[c]) + ", " + formatNumber(robot.position_upper[c]) + "]");
      }
      return v;
    };
    gripper.open = values("open");
    if (node.contains("closed") && node["closed"].is_string() && node["closed"].get<std::string>() != "contact")
      error(pointer + "/closed", "expected \"contact\", one value or one per finger joint, got the string '" +
                                     node["closed"].get<std::string>() + "'");
    if (node.contains("closed") && !node["closed"].is_string()) {
      gripper.closed = values("closed");
      if (gripper.closed->size() == gripper.open.size() &&
          (*gripper.closed - gripper.open).cwiseAbs().maxCoeff() < 1e-9)
        error(pointer + "/closed", "the fingers would not move: closed equals open");
    }
    robot.gripper = std::move(gripper);
  }

  // Sets robot.urdf_path from a path relative to the scenario file, or package://NAME/... like the
  // URDF's own meshes; false (with the error) when it names no file.
  bool locateUrdf(const std::string& pointer, const std::vector<fs::path>& package_paths, RobotSpec& robot) {
    const std::string urdf = at(pointer)["urdf"].get<std::string>();
    if (urdf.starts_with("package://")) {
      std::string why;
      const std::optional<fs::path> resolved = kinematics::PackageResolver(package_paths).resolve(urdf, dir_, &why);
      if (!resolved) {
        error(pointer + "/urdf", "URDF '" + urdf + "' not found: " + why);
        return false;
      }
      robot.urdf_path = *resolved;
    } else {
      robot.urdf_path = resolvePath(urdf);
    }
    if (!fs::is_regular_file(robot.urdf_path)) {
      error(pointer + "/urdf", "URDF file '" + urdf + "' not found (looked for " + robot.urdf_path.string() + ")");
      return false;
    }
    return true;
  }

  // Reads robot.urdf_path into robot.urdf_text and builds robot.model from it; false (with the
  // loader's errors) when the URDF does not load.
  bool loadModel(const std::string& pointer, const std::vector<fs::path>& package_paths, RobotSpec& robot) {
    {
      std::ifstream in(robot.urdf_path, std::ios::binary);
      robot.urdf_text.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    }
    kinematics::ModelOptions options;
    options.package_paths = package_paths;
    options.locked_joints = robot.locked_joints;
    try {
      robot.model = std::make_shared<const kinematics::KinematicModel>(kinematics::KinematicModel::fromUrdfString(
          robot.urdf_text, robot.urdf_path.parent_path(), options, robot.urdf_path.string()));
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics()) error(pointer + "/urdf", "cannot load the URDF: " + d.format());
      return false;
    }
    return true;
  }

  // The URDF's limits, overridden by the scenario's; every joint needs a positive velocity limit.
  void readLimits(const std::string& pointer, RobotSpec& robot) {
    const json& node = at(pointer);
    const kinematics::KinematicModel& model = *robot.model;
    const int n = model.nq();
    robot.position_lower = model.positionLower();
    robot.position_upper = model.positionUpper();
    robot.velocity_limit = model.velocityLimit();
    robot.acceleration_limit = Eigen::VectorXd::Constant(n, kDefaultAccelerationLimit);
    robot.effort_limit = model.effortLimit();
    if (node.contains("limits")) {
      if (node["limits"].contains("effort"))
        robot.effort_limit = perJoint(pointer + "/limits/effort", n, "effort limit");
      if (node["limits"].contains("acceleration"))
        robot.acceleration_limit = perJoint(pointer + "/limits/acceleration", n, "acceleration limit");
      if (node["limits"].contains("velocity"))
        robot.velocity_limit = perJoint(pointer + "/limits/velocity", n, "velocity limit");
    }
    for (int i = 0; i < n; ++i)
      if (!std::isfinite(robot.velocity_limit[i]) || robot.velocity_limit[i] <= 0)
        error(pointer + "/urdf",
              "joint '" + model.jointNames()[i] + "' has no positive velocity limit; give one in limits.velocity");
  }

  // One start value per actuated joint, each within its joint's position limits.
  void readStart(const std::string& pointer, RobotSpec& robot) {
    const json& start = at(pointer)["start"];
    const kinematics::KinematicModel& model = *robot.model;
    const int n = model.nq();
    if (static_cast<int>(start.size()) != n) {
      std::string names;
      for (const std::string& name : model.jointNames()) names += (names.empty() ? "" : ", ") + name;
      error(pointer + "/start", "expected " + std::to_string(n) + " values (one per actuated joint: " + names +
                                    "), got " + std::to_string(start.size()));
      return;
    }
    robot.start.resize(n);
    for (int i = 0; i < n; ++i) {
      const double value = dcgplan::at(start, i).get<double>();
      robot.start[i] = value;
      if (value < robot.position_lower[i] || value > robot.position_upper[i])
        error(pointer + "/start/" + std::to_string(i),
              formatNumber(value) + " is outside the limits of joint '" + model.jointNames()[i] + "' [" +
                  formatNumber(robot.position_lower[i]) + ", " + formatNumber(robot.position_upper[i]) + "]");
    }
  }

  SurfaceSpec readSurface(const std::string& pointer) {
    SurfaceSpec surface;
    surface.name = at(pointer + "/name").get<std::string>();
    surface.pose = readPose(pointer + "/pose");
    surface.extent = vector<2>(pointer + "/extent");
    if (at(pointer).contains("velocity")) {
      surface.velocity = vector<3>(pointer + "/velocity");
      const double normal_speed = surface.velocity.dot(surface.pose.linear().col(2));
      if (std::abs(normal_speed) > 1e-9)
        error(pointer + "/velocity", "must lie in the surface's plane (its component along the normal is " +
                                         formatNumber(normal_speed) + " m/s)");
    }
    return surface;
  }

  ObstacleSpec readObstacle(const std::string& pointer) {
    const json& node = at(pointer);
    ObstacleSpec obstacle;
    obstacle.name = node["name"].get<std::string>();
    obstacle.pose = readPose(pointer + "/pose");
    const bool box = node.contains("box"), mesh = node.contains("mesh");
    if (box == mesh) {
      error(pointer, "give exactly one of 'box' and 'mesh'");
    } else if (box) {
      obstacle.shape = ObstacleSpec::Shape::kBox;
      obstacle.size = vector<3>(pointer + "/box/size");
    } else {
      obstacle.shape = ObstacleSpec::Shape::kMesh;
      obstacle.mesh_path = resolvePath(node["mesh"]["file"].get<std::string>());
      if (node["mesh"].contains("scale")) obstacle.mesh_scale = vector<3>(pointer + "/mesh/scale");
      if (!fs::is_regular_file(obstacle.mesh_path))
        error(pointer + "/mesh/file", "mesh file '" + node["mesh"]["file"].get<std::string>() +
                                          "' not found (looked for " + obstacle.mesh_path.string() + ")");
    }
    return obstacle;
  }

  // The one-object form (object and goal) or a list (objects, each with its goal).
  void readObjects(Scenario& scenario) {
    const bool one = root_.contains("object") || root_.contains("goal"), list = root_.contains("objects");
    if (one && list) {
      error(root_.contains("object") ? "/object" : "/goal", "give either object and goal, or objects, not both", true);
      return;
    }
    if (!list) {
      if (!one) error("", "the scenario needs object and goal, or objects");
      if (one && !root_.contains("goal")) error("/object", "object needs its goal next to it (a key goal)", true);
      if (one && !root_.contains("object")) error("/goal", "goal needs the object it is for (a key object)", true);
      if (!root_.contains("object") || !root_.contains("goal")) return;
      scenario.object = readObject(scenario, "/object");
      scenario.goal = readGoal(scenario, scenario.object, "/goal");
      return;
    }
    for (std::size_t k = 0; k < root_["objects"].size(); ++k) {
      const std::string pointer = "/objects/" + std::to_string(k);
      ObjectSpec object = readObject(scenario, pointer);
      GoalSpec goal = readGoal(scenario, object, pointer + "/goal");
      if (k == 0) {
        scenario.object = std::move(object);
        scenario.goal = std::move(goal);
      } else {
        scenario.further_objects.push_back({std::move(object), std::move(goal)});
      }
    }
    checkObjectsApart(scenario);
  }

  // No two objects overlap at the start (their boxes, by their signed distance; touching is fine,
  // to a micrometre).
  void checkObjectsApart(const Scenario& scenario) {
    std::vector<const ObjectSpec*> objects{&scenario.object};
    for (const Scenario::FurtherObject& further : scenario.further_objects) objects.push_back(&further.object);
    geometry::DistanceSolver solver;
    for (std::size_t a = 0; a < objects.size(); ++a)
      for (std::size_t b = a + 1; b < objects.size(); ++b) {
        const geometry::ConvexShape box_a(geometry::Box{objects[a]->size}), box_b(geometry::Box{objects[b]->size});
        const double distance = solver.compute(box_a, objects[a]->start_pose, box_b, objects[b]->start_pose).distance;
        if (distance < -1e-6)
          error(objects[b]->pointer + "/start_pose", fmt::format("'{}' overlaps '{}' at the start (by {:.1f} mm)",
                                                                 objects[b]->name, objects[a]->name, -distance * 1e3));
      }
  }

  ObjectSpec readObject(const Scenario& scenario, const std::string& pointer) {
    ObjectSpec object;
    object.pointer = pointer;
    object.name = at(pointer).value("name", std::string("cube"));
    object.size = vector<3>(pointer + "/size");
    object.start_pose = readPose(pointer + "/start_pose");
    object.start_support = at(pointer + "/start_support").get<std::string>();
    object.mass = at(pointer).value("mass", object.mass);
    object.friction = at(pointer).value("friction", object.friction);
    const SurfaceSpec* surface = scenario.findSurface(object.start_support);
    if (!surface) {
      error(pointer + "/start_support", "no surface is named '" + object.start_support + "'");
      return object;
    }
    // Resting: one face's outward normal points against the surface normal (within 0.5 deg), the
    // centre is half the object's height above the surface (within 0.5 mm) and inside its extent.
    const Eigen::Vector3d normal = surface->pose.linear().col(2);
    const Eigen::Matrix3d rotation = object.start_pose.linear();
    int down_axis = 0;
    double best = -2.0;
    for (int axis = 0; axis < 3; ++axis) {
      const double alignment = std::abs(rotation.col(axis).dot(normal));
      if (alignment > best) best = alignment, down_axis = axis;
    }
    const double tilt = std::acos(std::min(1.0, best));
    if (tilt > 0.5 * M_PI / 180.0) {
      error(pointer + "/start_pose", "the object is tilted by " + formatNumber(tilt * 180.0 / M_PI) +
                                         " degrees: no face lies flat on '" + surface->name + "'");
      return object;
    }
    const Eigen::Vector3d offset = surface->pose.inverse() * object.start_pose.translation();
    const double expected_height = object.size[down_axis] / 2.0;
    if (std::abs(offset.z() - expected_height) > 5e-4)
      error(pointer + "/start_pose", "the object does not rest on '" + surface->name + "': its centre is " +
                                         formatNumber(offset.z()) + " m above the surface, expected " +
                                         formatNumber(expected_height));
    if (!surface->isOver(object.start_pose.translation()))
      error(pointer + "/start_pose", "the object's centre is outside the extent of '" + surface->name + "'");
    return object;
  }

  GoalSpec readGoal(const Scenario& scenario, const ObjectSpec& object, const std::string& pointer) {
    GoalSpec goal;
    goal.pointer = pointer;
    goal.position_min = vector<3>(pointer + "/position_min");
    goal.position_max = vector<3>(pointer + "/position_max");
    goal.support = at(pointer).value("support", std::string());
    if (at(pointer).contains("up_face"))
      goal.up_face = objectFaceNamed(at(pointer + "/up_face").get<std::string>()).value_or(-1);
    if (at(pointer).contains("yaw_range")) {
      const Eigen::Vector2d range = vector<2>(pointer + "/yaw_range");
      if (!(range.y() > range.x()))
        error(pointer + "/yaw_range/1",
              "the yaw range is empty: " + formatNumber(range.y()) + " is not greater than " + formatNumber(range.x()));
      else if (range.y() - range.x() > 2 * M_PI + 1e-9)
        error(pointer + "/yaw_range", "the yaw range is wider than a full turn (" +
                                          formatNumber(range.y() - range.x()) +
                                          " rad): leave yaw_range out for any yaw");
      goal.yaw_range = range;
    }
    for (int i = 0; i < 3; ++i)
      if (!(goal.position_max[i] > goal.position_min[i]))
        error(pointer + "/position_max/" + std::to_string(i),
              "the goal region is empty: " + formatNumber(goal.position_max[i]) + " is not greater than position_min[" +
                  std::to_string(i) + "] = " + formatNumber(goal.position_min[i]));
    if (!goal.support.empty() && !scenario.findSurface(goal.support)) {
      error(pointer + "/support", "no surface is named '" + goal.support + "'");
      return goal;
    }
    // The cube can rest in the region: on the support (or some surface), its centre inside the
    // box at the resting height of one of its faces and over the surface's extent. (Checked for
    // horizontal surfaces; a tilted one is taken as it is.)
    // A placement needs the box's half longest edge between the cube's centre and the edges.
    const double room = object.placementRoom();
    bool on_a_surface = false, over_a_surface = false;
    for (const SurfaceSpec& surface : scenario.surfaces) {
      if (!goal.support.empty() && surface.name != goal.support) continue;
      if (surface.pose.linear().col(2).z() < 1.0 - 1e-9) {
        on_a_surface = over_a_surface = true;
        break;
      }
      Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
      for (double x : {goal.position_min.x(), goal.position_max.x()})
        for (double y : {goal.position_min.y(), goal.position_max.y()}) {
          const Eigen::Vector2d local =
              (surface.pose.inverse() * Eigen::Vector3d(x, y, surface.pose.translation().z())).head<2>();
          lo = lo.cwiseMin(local);
          hi = hi.cwiseMax(local);
        }
      const Eigen::Vector2d half = (surface.extent / 2).array() - room;
      if ((lo.array() > half.array()).any() || (hi.array() < -half.array()).any()) continue;
      over_a_surface = true;
      for (int axis = 0; axis < 3; ++axis) {
        if (goal.up_face >= 0 && axis != goal.up_face / 2) continue;  // the up face's axis is the vertical one
        const double rest = surface.pose.translation().z() + object.size[axis] / 2;
        if (rest >= goal.position_min.z() - 1e-9 && rest <= goal.position_max.z() + 1e-9) on_a_surface = true;
      }
    }
    const std::string where = goal.support.empty() ? "any surface" : "'" + goal.support + "'";
    if (!over_a_surface) {
      error(pointer, fmt::format("the goal region lies off {} or too near its edges: a placement needs the cube's "
                                 "centre {:g} m (half the box's longest edge) inside them",
                                 where, room));
    } else if (!on_a_surface && goal.up_face >= 0) {
      const int axis = goal.up_face / 2;
      error(pointer + "/up_face",
            fmt::format("the cube cannot rest in the goal region on {} with {} up: its centre is then {:g} m above "
                        "the surface (half its {} edge), outside the region's heights {:g}..{:g}",
                        where, objectFaceName(goal.up_face), object.size[axis] / 2, "xyz"[axis], goal.position_min.z(),
                        goal.position_max.z()));
    } else if (!on_a_surface) {
      error(pointer,
            "the cube cannot rest in the goal region on " + where + ": no face's resting height lies inside it");
    }
    return goal;
  }

  PlannerPreset readPreset() const {
    if (!root_.contains("planner")) return PlannerPreset::kDefault;
    return presetNamed(root_["planner"].value("preset", std::string("default")))
        .value_or(PlannerPreset::kDefault);  // the schema checked the name
  }

  void readPlanner(PlannerParameters& planner) const {
    if (!root_.contains("planner")) return;
    const json& node = root_["planner"];
    planner.time_limit = node.value("time_limit", planner.time_limit);
    planner.seed = node.value("seed", planner.seed);
    if (node.contains("strategy"))
      planner.selection = node["strategy"] == "uniform" ? NodeSelection::kUniform : NodeSelection::kInformed;
    if (node.contains("targets"))
      planner.targets = node["targets"] == "uniform" ? TargetSampling::kUniform : TargetSampling::kInformed;
    if (node.contains("informed_targets"))  // the schema allows only the parts' names, each once
      planner.informed_targets =
          informedTargetsFromParts(node["informed_targets"].get<std::vector<std::string>>()).value();
    planner.repeat_transitions = node.value("repeat_transitions", planner.repeat_transitions);
    planner.min_random_duration = node.value("min_random_duration", planner.min_random_duration);
    planner.shortcut = node.value("shortcut", planner.shortcut);
    planner.prune = node.value("prune", planner.prune);
    planner.goal_margin = node.value("goal_margin", planner.goal_margin);
  }

  void readController(ControllerParameters& c) {
    if (!root_.contains("controller")) return;
    const json& node = root_["controller"];
    for (const auto& [key, member] : kControllerFlags) c.*member = node.value(key, c.*member);
    if (node.contains("random_motion"))
      c.random_motion = node["random_motion"] == "pd" ? RandomMotion::kPd : RandomMotion::kTimed;
    // The schema has checked the numbers' types.
    for (const auto& [key, member] : kControllerNumbers) c.*member = node.value(key, c.*member);
    if (c.kd * c.kd < 4.0 * c.kp)
      error("/controller/kd", "must be at least 2*sqrt(kp) = " + formatNumber(2.0 * std::sqrt(c.kp)) +
                                  " so that barriers do not overshoot, got " + formatNumber(c.kd));
    if (c.horizon < c.dt) error("/controller/horizon", "must be at least one control period (dt)");
    if (c.activation_distance <= c.collision_margin)
      error("/controller/activation_distance", "must exceed collision_margin");
  }

  // Torque limits need every robot's inertias and an effort limit for every joint. Asked for in the
  // file, they are an error without them; by default they are then off.
  void checkTorqueLimits(Scenario& scenario) {
    if (!scenario.controller.torque_limits) return;
    const std::optional<std::string> why = torqueLimitsUnavailable(scenario);
    if (!why) return;
    if (root_.contains("controller") && root_["controller"].value("torque_limits", false))
      error("/controller/torque_limits", "no torque limits possible: " + *why);
    scenario.controller.torque_limits = false;
  }

  const YamlDocument& doc_;
  const json& root_;
  fs::path dir_;
  std::vector<Diagnostic>& errors_;
};

}  // namespace

nlohmann::json scenarioJson(const std::string& yaml_text, const fs::path& file) {
  std::vector<Diagnostic> errors;
  const YamlDocument document = YamlDocument::parse(yaml_text, file.string(), errors);
  if (!errors.empty()) throw InputError(std::move(errors));
  nlohmann::json json = document.root();
  const auto absolute = [&](nlohmann::json& value) {
    if (!value.is_string()) return;
    const std::string path = value.get<std::string>();
    if (path.starts_with("package://") || fs::path(path).is_absolute()) return;
    value = (file.parent_path() / path).lexically_normal().string();
  };
  if (json.is_object() && json.contains("robots") && json["robots"].is_array())
    for (nlohmann::json& robot : json["robots"])
      if (robot.is_object() && robot.contains("urdf")) absolute(robot["urdf"]);
  if (json.is_object() && json.contains("obstacles") && json["obstacles"].is_array())
    for (nlohmann::json& obstacle : json["obstacles"])
      if (obstacle.is_object() && obstacle.contains("mesh") && obstacle["mesh"].is_object() &&
          obstacle["mesh"].contains("file"))
        absolute(obstacle["mesh"]["file"]);
  return json;
}

namespace {

void emitYaml(YAML::Emitter& out, const nlohmann::json& value) {
  if (value.is_object()) {
    out << YAML::BeginMap;
    for (const auto& [key, member] : value.items()) {
      out << YAML::Key << key << YAML::Value;
      emitYaml(out, member);
    }
    out << YAML::EndMap;
  } else if (value.is_array()) {
    const bool scalars =
        std::all_of(value.begin(), value.end(), [](const nlohmann::json& v) { return v.is_primitive(); });
    out << (scalars && value.size() <= 16 ? YAML::Flow : YAML::Block) << YAML::BeginSeq;
    for (const nlohmann::json& item : value) emitYaml(out, item);
    out << YAML::EndSeq;
  } else if (value.is_string()) {
    out << YAML::DoubleQuoted << value.get<std::string>();  // "true", "1" and "~" stay strings
  } else if (value.is_boolean()) {
    out << (value.get<bool>() ? "true" : "false");
  } else if (value.is_null()) {
    out << YAML::Null;
  } else if (value.is_number_integer()) {
    out << value.dump();
  } else {
    out << value.dump();  // the shortest text that reads back to the same double
  }
}

}  // namespace

std::string yamlText(const nlohmann::json& json) {
  YAML::Emitter out;
  out.SetIndent(2);
  emitYaml(out, json);
  return std::string(out.c_str()) + "\n";
}

Scenario parseScenario(const std::string& yaml_text, const fs::path& file) {
  const std::string file_name = file.string();
  std::vector<Diagnostic> errors;
  if (yaml_text.find('\0') != std::string::npos) {
    throw InputError(Diagnostic{file_name, 1, 1, "", "not a text file (it contains NUL bytes)"});
  }
  // YAML text is UTF-8 here; the schema validator would misread other bytes in strings.
  if (std::optional<Diagnostic> bad = notUtf8(yaml_text, file_name, "scenario files are UTF-8")) throw InputError(*bad);
  const YamlDocument document = YamlDocument::parse(yaml_text, file_name, errors);
  if (!errors.empty()) throw InputError(std::move(errors));
  if (document.root().is_null())
    throw InputError(
        Diagnostic{file_name, 1, 1, "", "the file is empty: expected a scenario (a mapping with name, robots, ...)"});
  if (!document.root().is_object())
    throw InputError(
        Diagnostic{file_name, 1, 1, "", "expected a scenario (a mapping with name, robots, ...) at the top level"});

  scenario::detail::validateAgainstSchema(document, errors);
  if (!errors.empty()) throw InputError(std::move(errors));

  Scenario scenario;
  scenario.file = fs::absolute(file).lexically_normal();
  scenario.display_name = file_name;
  scenario.yaml_text = yaml_text;
  ScenarioReader(document, scenario.file, errors).read(scenario);
  if (!errors.empty()) throw InputError(std::move(errors));
  for (const auto& [pointer, mark] : document.valueMarks()) scenario.source_marks[pointer] = {mark.line, mark.column};
  return scenario;
}

Scenario loadScenario(const fs::path& file) {
  std::error_code ec;
  if (fs::is_directory(file, ec))
    throw InputError(Diagnostic{file.string(), 0, 0, "", "is a folder, not a scenario file"});
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(Diagnostic{file.string(), 0, 0, "", "cannot open the file"});
  // Read at most one byte more than the limit: a huge file (or /dev/zero) is refused, not read.
  std::string text(kMaxScenarioBytes + 1, '\0');
  in.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(in.gcount()));
  if (text.size() > kMaxScenarioBytes)
    throw InputError(
        Diagnostic{file.string(), 1, 1, "",
                   "larger than " + std::to_string(kMaxScenarioBytes / (1024 * 1024)) + " MiB: not a scenario file"});
  return parseScenario(text, file);
}

}  // namespace dcgplan
