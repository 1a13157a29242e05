// dcgplan.Scenario and dcgplan.Robot: a loaded scenario, read-only.
#include <pybind11/eigen.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <optional>
#include <vector>

#include "arguments.hpp"
#include "bindings.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

namespace dcgplan::python {

namespace {

using ScenarioPtr = std::shared_ptr<Scenario>;  // held by Python, never changed

template <typename Read>
ScenarioPtr readScenario(Read&& read) {
  try {
    py::gil_scoped_release release;  // URDFs and meshes are read without holding up other threads
    return std::make_shared<Scenario>(read());
  } catch (const InputError& e) {
    raiseInputError(ErrorClass::kScenario, e);
  }
}

// A scenario as plain Python data: dicts, lists, str, numbers, bool, None (from the loader's JSON).
py::object scenarioDict(const Scenario& s) {
  const nlohmann::json json = scenarioJson(s.yaml_text, s.file);
  return py::module_::import("json").attr("loads")(json.dump());
}

// Plain data from anything a user may put into a scenario dict: numpy arrays and scalars (their
// tolist()), paths (os.fspath); TypeError for anything else.
py::object plainValue(py::handle value) {
  if (py::hasattr(value, "tolist")) return value.attr("tolist")();
  if (py::hasattr(value, "__fspath__")) return py::module_::import("os").attr("fspath")(value);
  throw py::type_error("a scenario holds dicts, lists, str, numbers, bool and None, not " + describe(value));
}

// The scenario a dict describes, checked as a file is. Relative paths resolve against
// `base_dir`; diagnostics name key paths ("robots[0].start: ...") instead of lines of a file.
ScenarioPtr scenarioFromDict(const py::handle& description, const std::filesystem::path& base_dir) {
  if (!PyDict_Check(description.ptr()))
    throw py::type_error("a scenario description must be a dict, not " + describe(description));
  const std::string text = py::str(
      py::module_::import("json").attr("dumps")(description, py::arg("default") = py::cpp_function(&plainValue)));
  const std::filesystem::path name = base_dir / "<dict>";
  try {
    py::gil_scoped_release release;
    return std::make_shared<Scenario>(parseScenario(text, name));
  } catch (const InputError& e) {
    std::vector<Diagnostic> by_key;
    for (Diagnostic d : e.diagnostics()) {
      if (d.file == name.string())
        d.file.clear(), d.line = 0, d.column = 0;  // lines of the JSON text mean nothing to the user
      by_key.push_back(std::move(d));
    }
    raiseInputError(ErrorClass::kScenario, InputError(std::move(by_key)));
  }
}

// Sets the value at a key path ("goal.position_min", "robots[0].start") of plain data, making
// the mappings on the way that do not exist yet.
void setAtPath(py::object root, const std::string& path, const py::object& value) {
  std::vector<std::pair<std::string, long>> steps;  // a key, or an index (key empty)
  std::size_t i = 0;
  while (i < path.size()) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos) throw py::value_error("key path '" + path + "': '[' without ']'");
      steps.emplace_back("", std::stol(path.substr(i + 1, close - i - 1)));
      i = close + 1;
      if (i < path.size() && path[i] == '.') ++i;
    } else {
      const std::size_t end = path.find_first_of(".[", i);
      steps.emplace_back(path.substr(i, end - i), 0);
      i = end == std::string::npos ? path.size() : end + (path[end] == '.' ? 1 : 0);
    }
  }
  if (steps.empty()) throw py::value_error("an empty key path");
  py::object at = std::move(root);
  for (std::size_t s = 0; s < steps.size(); ++s) {
    const auto& [key, index] = steps[s];
    const bool last = s + 1 == steps.size();
    if (key.empty()) {
      if (!PyList_Check(at.ptr()))
        throw py::value_error("key path '" + path + "': [" + std::to_string(index) +
                              "] of something that is not a list");
      const long size = static_cast<long>(py::len(at));
      if (index < 0 || index >= size)
        throw py::index_error("key path '" + path + "': index " + std::to_string(index) + " of a list of " +
                              std::to_string(size));
      if (last)
        at[py::int_(index)] = value;
      else
        at = at[py::int_(index)];
    } else {
      if (!PyDict_Check(at.ptr()))
        throw py::value_error("key path '" + path + "': '" + key + "' of something that is not a mapping");
      py::dict mapping = py::reinterpret_borrow<py::dict>(at);
      if (last)
        mapping[py::str(key)] = value;
      else {
        if (!mapping.contains(key)) mapping[py::str(key)] = py::dict();
        at = mapping[py::str(key)];
      }
    }
  }
}

// The link a kinematics call is for: `link`, or the robot's tool link; ValueError listing the
// links for a name the robot lacks.
int linkOf(const RobotSpec& r, const std::optional<std::string>& link) {
  const std::string name = link.value_or(r.tool_link);
  if (const std::optional<int> index = r.model->findLink(name)) return *index;
  std::string links;
  for (const auto& l : r.model->links()) links += (links.empty() ? "" : ", ") + l.name;
  throw py::value_error("robot " + r.name + " has no link '" + name + "'; its links are " + links);
}

// Forward kinematics of a robot at `q` (one value per actuated joint), from its base pose.
kinematics::KinematicData kinematicsAt(const RobotSpec& r, const Eigen::VectorXd& q) {
  if (q.size() != r.model->nq())
    throw py::value_error("q must have " + std::to_string(r.model->nq()) + " values (robot " + r.name +
                          "'s actuated joints), not " + std::to_string(q.size()));
  kinematics::KinematicData data(*r.model);
  kinematics::forwardKinematics(*r.model, data, q, r.base_pose);
  return data;
}

py::dict objectDict(const ObjectSpec& o) {
  py::dict d;
  d["name"] = o.name;
  d["size"] = Eigen::Vector3d(o.size);
  d["start_pose"] = PoseVector(toPoseVector(o.start_pose));
  d["start_support"] = o.start_support;
  d["mass"] = o.mass;
  d["friction"] = o.friction;
  return d;
}

py::dict goalDict(const GoalSpec& g) {
  py::dict d;
  d["position_min"] = Eigen::Vector3d(g.position_min);
  d["position_max"] = Eigen::Vector3d(g.position_max);
  d["support"] = g.support;
  if (g.up_face >= 0) d["up_face"] = std::string(objectFaceName(g.up_face));
  if (g.yaw_range) d["yaw_range"] = Eigen::Vector2d(*g.yaw_range);
  return d;
}

py::dict plannerDict(const PlannerParameters& p) {
  py::dict d;
  d["time_limit"] = p.time_limit;
  d["seed"] = p.seed;
  d["preset"] = presetName(p.preset);
  d["strategy"] = strategyName(p.selection);
  d["targets"] = strategyName(p.targets);
  d["informed_targets"] = informedTargetsParts(p.informed_targets);
  d["repeat_transitions"] = p.repeat_transitions;
  d["min_random_duration"] = p.min_random_duration;
  d["shortcut"] = p.shortcut;
  d["prune"] = p.prune;
  return d;
}

py::dict controllerDict(const ControllerParameters& c) {
  py::dict d;
  d["dt"] = c.dt;
  d["horizon"] = c.horizon;
  d["collision_margin"] = c.collision_margin;
  d["gripper_object_margin"] = c.gripper_object_margin;
  d["activation_distance"] = c.activation_distance;
  d["kp"] = c.kp;
  d["kd"] = c.kd;
  d["switch_position_tolerance"] = c.switch_position_tolerance;
  d["switch_angle_tolerance"] = c.switch_angle_tolerance;
  d["switch_velocity_tolerance"] = c.switch_velocity_tolerance;
  d["switch_angular_velocity_tolerance"] = c.switch_angular_velocity_tolerance;
  d["fail_fast"] = c.fail_fast;
  d["handover_reach_check"] = c.handover_reach_check;
  d["skip_kept_apart_pairs"] = c.skip_kept_apart_pairs;
  d["torque_limits"] = c.torque_limits;
  d["torque_margin"] = c.torque_margin;
  d["random_motion"] = c.random_motion == RandomMotion::kPd ? "pd" : "timed";
  d["random_max_error"] = c.random_max_error;
  return d;
}

std::vector<std::string> jointNamesOf(const RobotSpec& robot) { return robot.model->jointNames(); }

}  // namespace

void bindScenario(py::module_& m) {
  py::class_<RobotSpec>(m, "Robot", "One robot of a scenario, as the planner uses it (see Scenario.robots).")
      .def_readonly("name", &RobotSpec::name, "The robot's name (the prefix of its joints: 'A/joint_1').")
      .def_property_readonly(
          "urdf_path", [](const RobotSpec& r) { return r.urdf_path.string(); }, "Absolute path of its URDF.")
      .def_readonly("tool_link", &RobotSpec::tool_link, "The tool frame's link.")
      .def_property_readonly("joint_names", &jointNamesOf,
                             "Actuated joints, root to tip (locked and mimic joints left out).")
      .def_property_readonly(
          "base_pose", [](const RobotSpec& r) { return PoseVector(toPoseVector(r.base_pose)); },
          "World pose of the URDF root: x y z qw qx qy qz.")
      .def_readonly("start", &RobotSpec::start, "Start configuration, one value per actuated joint.")
      .def_readonly("locked_joints", &RobotSpec::locked_joints, "Locked joints and their values.")
      .def_property_readonly(
          "gripper",
          [](const RobotSpec& r) -> py::object {
            if (!r.gripper) return py::none();
            py::dict d;
            d["joints"] = r.gripper->joints;
            d["open"] = r.gripper->open;
            if (r.gripper->closed)
              d["closed"] = *r.gripper->closed;
            else
              d["closed"] = "contact";
            return d;
          },
          "Moving fingers (robots[i].gripper): a dict of 'joints', 'open' (one value per joint) and 'closed' "
          "('contact' or one value per joint); None when the fingers, if any, are locked.")
      .def_readonly("position_lower", &RobotSpec::position_lower, "Lower position limit per actuated joint.")
      .def_readonly("position_upper", &RobotSpec::position_upper, "Upper position limit per actuated joint.")
      .def_readonly("velocity_limit", &RobotSpec::velocity_limit, "Velocity limit per actuated joint.")
      .def_readonly("acceleration_limit", &RobotSpec::acceleration_limit, "Acceleration limit per actuated joint.")
      .def_readonly("effort_limit", &RobotSpec::effort_limit,
                    "Torque (effort) limit per actuated joint, N m (inf where none).")
      .def_property_readonly(
          "link_names",
          [](const RobotSpec& r) {
            std::vector<std::string> names;
            for (const auto& l : r.model->links()) names.push_back(l.name);
            return names;
          },
          "Every link of the robot's URDF, root first.")
      .def(
          "forward_kinematics",
          [](const RobotSpec& r, const Eigen::VectorXd& q, const std::optional<std::string>& link) {
            const int index = linkOf(r, link);
            const kinematics::KinematicData data = kinematicsAt(r, q);
            Eigen::Matrix4d pose = Eigen::Matrix4d::Identity();
            pose.topLeftCorner<3, 3>() = data.linkPose(index).linear();
            pose.topRightCorner<3, 1>() = data.linkPose(index).translation();
            return pose;
          },
          py::arg("q"), py::arg("link") = py::none(),
          "The world pose (4 x 4, the robot's base pose applied) of `link` (default: the tool link) at the joint "
          "values `q`, one per actuated joint (joint_names), as `dcgplan robot URDF --tip LINK --q ...` computes it "
          "in the URDF's root frame.")
      .def(
          "jacobian",
          [](const RobotSpec& r, const Eigen::VectorXd& q, const std::optional<std::string>& link) {
            const int index = linkOf(r, link);
            const kinematics::KinematicData data = kinematicsAt(r, q);
            kinematics::Matrix6Xd jacobian(6, r.model->nq());
            kinematics::pointJacobian(*r.model, data, index, Eigen::Vector3d::Zero(), kinematics::PointFrame::kLink,
                                      jacobian);
            return Eigen::MatrixXd(jacobian);
          },
          py::arg("q"), py::arg("link") = py::none(),
          "The 6 x n geometric Jacobian of `link`'s origin (default: the tool link) at `q`: rows linear x y z, then "
          "angular x y z, in the world frame; one column per actuated joint.")
      .def("__repr__", [](const RobotSpec& r) {
        return "<dcgplan.Robot '" + r.name + "': " + std::to_string(r.model->nq()) + " joints, tool " + r.tool_link +
               ">";
      });

  py::class_<Scenario, std::shared_ptr<Scenario>>(
      m, "Scenario", R"(A planning problem read from a scenario file (docs/scenario-format.md), checked and resolved:
every default filled in, every path absolute, every robot's model loaded. Read-only.
Made by load_scenario(path) or Scenario.from_yaml(text).)")
      .def_static(
          "from_yaml",
          [](const std::string& text, const std::filesystem::path& name) {
            return readScenario([&] { return parseScenario(text, name); });
          },
          py::arg("text"), py::arg("name") = "<string>",
          R"(The scenario in the YAML text `text`.

`name` names it in diagnostics (default "<string>"); relative paths in it (URDFs, meshes)
resolve against the folder of `name`, i.e. the current folder by default.
Raises ScenarioError with every FILE:LINE:COLUMN diagnostic when the text is not a valid scenario.)")
      .def_static(
          "from_dict",
          [](const py::object& description, const std::optional<std::filesystem::path>& base_dir) {
            return scenarioFromDict(description,
                                    base_dir ? std::filesystem::absolute(*base_dir) : std::filesystem::current_path());
          },
          py::arg("description"), py::arg("base_dir") = py::none(),
          R"(The scenario a dict describes, with the keys of a scenario file (docs/scenario-format.md).

Lists may be numpy arrays. Relative paths in it (URDFs, meshes) resolve against `base_dir`
(default: the current folder). Checked as load_scenario checks a file; a ScenarioError's
diagnostics name key paths instead of lines ("robots[0].start: expected 7 values, got 6").
Scenario.from_dict(s.to_dict()) == s for every scenario s.)")
      .def("to_dict", &scenarioDict,
           "The scenario as the dict of its file (keys as written, no defaults filled in), every relative path made "
           "absolute: a description that loads the same from anywhere (Scenario.from_dict).")
      .def(
          "to_yaml", [](const Scenario& s) { return yamlText(scenarioJson(s.yaml_text, s.file)); },
          "to_dict() as YAML text, a scenario file that loads the same from any folder.")
      .def(
          "replace",
          [](const Scenario& s, const std::optional<py::dict>& changes, const py::kwargs& top_level) {
            py::object description = scenarioDict(s);
            if (changes)
              for (const auto& [path, value] : *changes) {
                if (!PyUnicode_Check(path.ptr()))
                  throw py::type_error("replace(): key paths are str, not " + describe(path));
                setAtPath(description, path.cast<std::string>(), py::reinterpret_borrow<py::object>(value));
              }
            for (const auto& [key, value] : top_level) description[key] = value;
            return scenarioFromDict(description, s.file.parent_path());
          },
          py::arg("changes") = py::none(),
          R"(A new scenario with some values changed, checked as a file is.

`changes` maps key paths to values ({"goal.position_min": [0.1, 0.4, 0.0], "robots[1].start": q,
"planner.time_limit": 5}); keyword arguments set top-level keys (name="variant", object={...}).
Relative paths still resolve against this scenario's folder.)")
      .def(
          "__eq__",
          [](const Scenario& a, const Scenario& b) {
            return scenarioJson(a.yaml_text, a.file) == scenarioJson(b.yaml_text, b.file);
          },
          "Two scenarios are equal when they describe the same (to_dict() equal).")
      .def_readonly("name", &Scenario::name, "The scenario's name (also the default result file name: NAME.h5).")
      .def_readonly("description", &Scenario::description, "Free text.")
      .def_property_readonly(
          "file", [](const Scenario& s) { return s.file.string(); }, "Absolute path of the scenario file.")
      .def_readonly("yaml", &Scenario::yaml_text, "The scenario text exactly as read.")
      .def_readonly("robots", &Scenario::robots,
                    "The robots (dcgplan.Robot) in scenario order, the order of the joints in results.")
      .def_property_readonly(
          "robot_names",
          [](const Scenario& s) {
            std::vector<std::string> names;
            for (const RobotSpec& r : s.robots) names.push_back(r.name);
            return names;
          },
          "The robots' names in scenario order.")
      .def_property_readonly(
          "joint_names",
          [](const Scenario& s) {
            std::vector<std::string> names;
            for (const RobotSpec& r : s.robots)
              for (const std::string& j : jointNamesOf(r)) names.push_back(r.name + "/" + j);
            return names;
          },
          "Every actuated joint as 'robot/joint', robots in order: the columns of Result.trajectory.q.")
      .def_property_readonly(
          "object", [](const Scenario& s) { return objectDict(s.object); },
          "The manipulated box: dict of name, size (3), start_pose (x y z qw qx qy qz), start_support, mass (kg), "
          "friction.")
      .def_property_readonly(
          "goal", [](const Scenario& s) { return goalDict(s.goal); },
          "The goal region: dict of position_min (3), position_max (3) of the box centre, and support "
          "(a surface name, '' for any surface).")
      .def_property_readonly(
          "surfaces",
          [](const Scenario& s) {
            std::vector<std::string> names;
            for (const SurfaceSpec& x : s.surfaces) names.push_back(x.name);
            return names;
          },
          "The surfaces' names in scenario order.")
      .def_property_readonly(
          "obstacles",
          [](const Scenario& s) {
            std::vector<std::string> names;
            for (const ObstacleSpec& x : s.obstacles) names.push_back(x.name);
            return names;
          },
          "The obstacles' names in scenario order.")
      .def_property_readonly(
          "modes",
          [](const Scenario& s) {
            const ModeGraph graph = buildModeGraph(s);
            std::vector<std::string> names;
            for (int i = 0; i < graph.numModes(); ++i) names.push_back(graph.mode(i).name);
            return names;
          },
          "The modes of contact, e.g. 'table:-z' (resting on a face) or 'A:+x' (held by A), in the result file's "
          "order.")
      .def_property_readonly(
          "mode_count", [](const Scenario& s) { return buildModeGraph(s).numModes(); },
          "How many modes the mode graph has.")
      .def_property_readonly(
          "planner", [](const Scenario& s) { return plannerDict(s.planner); },
          "The scenario's planner settings (plan()'s defaults): dict of time_limit, seed, preset, strategy, "
          "targets, informed_targets, repeat_transitions, min_random_duration, shortcut, prune.")
      .def_property_readonly(
          "controller", [](const Scenario& s) { return controllerDict(s.controller); },
          "The controllers' parameters (dt, horizon, gains, margins, tolerances, fail_fast, ...) as a dict.")
      .def("__repr__", [](const Scenario& s) {
        return "<dcgplan.Scenario '" + s.name + "': " + std::to_string(s.robots.size()) + " robots, " +
               std::to_string(buildModeGraph(s).numModes()) + " modes>";
      });

  m.def(
      "load_scenario",
      [](const std::filesystem::path& path) { return readScenario([&] { return loadScenario(path); }); },
      py::arg("path"),
      R"(The scenario in the YAML file `path` (str or os.PathLike), checked as `dcgplan validate` checks it.

Raises ScenarioError (a ValueError) with every FILE:LINE:COLUMN diagnostic when the file cannot be
read or is not a valid scenario; str(error) lists them, error.diagnostics holds them.)");
}

}  // namespace dcgplan::python
