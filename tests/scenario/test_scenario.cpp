// Loading the benchmark scenarios: every value the planner relies on, read back and checked.
#include <catch2/catch.hpp>
#include <cmath>
#include <fstream>
#include <functional>
#include <iterator>
#include <nlohmann/json.hpp>
#include <sstream>

#include "dcgplan/core/error.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;

namespace {

std::filesystem::path benchmark(int k) {
  return std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / ("benchmark" + std::to_string(k) + ".yaml");
}

const ObstacleSpec& obstacle(const Scenario& s, const std::string& name) {
  for (const ObstacleSpec& o : s.obstacles)
    if (o.name == name) return o;
  FAIL("no obstacle " << name);
  throw;
}

// z range of a box obstacle.
std::pair<double, double> heightRange(const ObstacleSpec& o) {
  return {o.pose.translation().z() - o.size.z() / 2, o.pose.translation().z() + o.size.z() / 2};
}

}  // namespace

TEST_CASE("every benchmark scenario loads with two 7-DOF arms, a table and a belt") {
  for (int k = 1; k <= 5; ++k) {
    CAPTURE(k);
    const Scenario s = loadScenario(benchmark(k));
    CHECK(s.name == "benchmark" + std::to_string(k));
    REQUIRE(s.robots.size() == 2);
    for (const RobotSpec& robot : s.robots) {
      REQUIRE(robot.model);
      CHECK(robot.model->nq() == 7);
      CHECK(robot.start.size() == 7);
      CHECK((robot.start.array() >= robot.position_lower.array()).all());
      CHECK((robot.start.array() <= robot.position_upper.array()).all());
      CHECK(robot.acceleration_limit.isApprox(Eigen::VectorXd::Constant(7, kDefaultAccelerationLimit)));
      CHECK(robot.urdf_path.is_absolute());
      CHECK(!robot.urdf_text.empty());
    }
    CHECK(s.robots[0].base_pose.translation().isApprox(Eigen::Vector3d(-0.55, 0, 0)));
    CHECK(s.robots[1].base_pose.translation().isApprox(Eigen::Vector3d(0.55, 0, 0)));
    // Velocity limits of the iiwa 14 (deg/s), as in the URDF.
    const Eigen::VectorXd expected_velocity =
        (Eigen::VectorXd(7) << 85, 85, 100, 75, 130, 135, 135).finished() * M_PI / 180.0;
    CHECK(s.robots[0].velocity_limit.isApprox(expected_velocity, 1e-6));

    const SurfaceSpec* table = s.findSurface("table");
    const SurfaceSpec* belt = s.findSurface("belt");
    REQUIRE(table);
    REQUIRE(belt);
    // Table x in [-0.8, 0.8], y in [-0.6, 1.2]; belt x in [-1.1, -0.8], flush with the table.
    CHECK(table->pose.translation().x() - table->extent.x() / 2 == Approx(-0.8));
    CHECK(table->pose.translation().x() + table->extent.x() / 2 == Approx(0.8));
    CHECK(table->pose.translation().y() - table->extent.y() / 2 == Approx(-0.6));
    CHECK(table->pose.translation().y() + table->extent.y() / 2 == Approx(1.2));
    CHECK(belt->pose.translation().x() - belt->extent.x() / 2 == Approx(-1.1));
    CHECK(belt->pose.translation().x() + belt->extent.x() / 2 == Approx(-0.8));
    CHECK(belt->pose.translation().z() == table->pose.translation().z());
    CHECK(belt->velocity.isApprox(Eigen::Vector3d(0, k == 5 ? -0.05 : 0.0, 0)));

    CHECK(s.object.size.isApprox(Eigen::Vector3d::Constant(0.06)));
    CHECK(s.goal.support == "table");
    CHECK(((s.goal.position_min + s.goal.position_max) / 2).head<2>().isApprox(Eigen::Vector2d(0.55, 0.55)));
    CHECK((s.goal.position_max - s.goal.position_min).head<2>().isApprox(Eigen::Vector2d(0.1, 0.1)));
    if (k == 5) {
      CHECK(s.object.start_support == "belt");
      CHECK(s.object.start_pose.translation().isApprox(Eigen::Vector3d(-0.95, 1.0, 0.03)));
    } else {
      CHECK(s.object.start_support == "table");
      CHECK(s.object.start_pose.translation().isApprox(Eigen::Vector3d(-0.55, 0.55, 0.03)));
    }

    // Walls in the plane x = 0, 0.04 m thick, y in [-1.0, 1.5].
    const std::size_t walls = k == 1 ? 0 : k == 2 ? 1 : 2;
    REQUIRE(s.obstacles.size() == walls);
    for (const ObstacleSpec& o : s.obstacles) {
      CHECK(o.shape == ObstacleSpec::Shape::kBox);
      CHECK(o.pose.translation().x() == 0.0);
      CHECK(o.size.x() == Approx(0.04));
      CHECK(o.pose.translation().y() - o.size.y() / 2 == Approx(-1.0));
      CHECK(o.pose.translation().y() + o.size.y() / 2 == Approx(1.5));
    }
    if (k >= 2) {
      const auto [low0, low1] = heightRange(obstacle(s, "lower_wall"));
      CHECK(low0 == Approx(0.0).margin(1e-12));
      CHECK(low1 == Approx(k == 4 ? 0.30 : 0.25));
    }
    if (k >= 3) {
      const auto [high0, high1] = heightRange(obstacle(s, "upper_wall"));
      CHECK(high0 == Approx(k == 4 ? 0.52 : 0.60));
      CHECK(high1 == Approx(1.5));
    }
  }
}

TEST_CASE("the compiled-in schema is the one in schemas/ and its defaults are the code's") {
  std::ifstream in(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "schemas" / "scenario.schema.json");
  const std::string file_text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  CHECK(file_text == scenarioSchema());

  const auto schema = nlohmann::json::parse(scenarioSchema());
  const auto& controller = schema["definitions"]["controller"]["properties"];
  const ControllerParameters c;
  CHECK(controller["dt"]["default"].get<double>() == c.dt);
  CHECK(controller["horizon"]["default"].get<double>() == c.horizon);
  CHECK(controller["collision_margin"]["default"].get<double>() == c.collision_margin);
  CHECK(controller["gripper_object_margin"]["default"].get<double>() == c.gripper_object_margin);
  CHECK(controller["activation_distance"]["default"].get<double>() == c.activation_distance);
  CHECK(controller["kp"]["default"].get<double>() == c.kp);
  CHECK(controller["kd"]["default"].get<double>() == c.kd);
  CHECK(controller["switch_position_tolerance"]["default"].get<double>() == c.switch_position_tolerance);
  CHECK(controller["switch_angle_tolerance"]["default"].get<double>() == c.switch_angle_tolerance);
  CHECK(controller["switch_velocity_tolerance"]["default"].get<double>() == c.switch_velocity_tolerance);
  CHECK(controller["switch_angular_velocity_tolerance"]["default"].get<double>() ==
        c.switch_angular_velocity_tolerance);
  const auto& planner = schema["definitions"]["planner"]["properties"];
  const PlannerParameters p;
  CHECK(planner["time_limit"]["default"].get<double>() == p.time_limit);
  CHECK(planner["seed"]["default"].get<unsigned long long>() == p.seed);
  CHECK(planner["strategy"]["default"] == "informed");
  CHECK(planner["preset"]["default"] == "default");
  CHECK(planner["repeat_transitions"]["default"].get<bool>() == p.repeat_transitions);
  CHECK(planner["min_random_duration"]["default"].get<double>() == p.min_random_duration);
  CHECK(planner["shortcut"]["default"].get<bool>() == p.shortcut);
  CHECK(planner["prune"]["default"].get<bool>() == p.prune);
  CHECK(planner["informed_targets"]["default"].dump() == "[\"goal\",\"handover\",\"grasp\"]");
  CHECK(informedTargetsName(p.informed_targets) == "goal,handover,grasp");
  CHECK(controller["fail_fast"]["default"].get<bool>() == c.fail_fast);
  CHECK(controller["random_max_error"]["default"].get<double>() == c.random_max_error);
  CHECK(controller["random_motion"]["default"] == "timed");
  CHECK(c.random_motion == RandomMotion::kTimed);
  CHECK(controller["handover_reach_check"]["default"].get<bool>() == c.handover_reach_check);
  CHECK(controller["skip_kept_apart_pairs"]["default"].get<bool>() == c.skip_kept_apart_pairs);
  CHECK(schema["definitions"]["limits"]["properties"]["acceleration"]["default"].get<double>() ==
        kDefaultAccelerationLimit);
  // Every property of every object in the schema is documented.
  std::function<void(const nlohmann::json&, const std::string&)> documented = [&](const nlohmann::json& node,
                                                                                  const std::string& path) {
    if (!node.is_object()) return;
    if (node.contains("properties"))
      for (const auto& [name, child] : node["properties"].items()) {
        INFO(path + "." + name);
        CHECK((child.contains("description") || child.contains("$ref")));
      }
    for (const auto& [name, child] : node.items()) documented(child, path + "/" + name);
  };
  documented(schema, "");
}

TEST_CASE("parameters given in the file replace the defaults, poses accept rpy or a quaternion") {
  std::ifstream in(benchmark(1));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // A quarter turn about z, once as rpy and once as a quaternion.
  const std::string rpy = "base_pose: {position: [-0.55, 0.0, 0.0], rpy: [0.0, 0.0, 1.5707963267948966]}";
  const std::string quaternion =
      "base_pose: {position: [0.55, 0.0, 0.0], quaternion_wxyz: [0.7071067811865476, 0.0, 0.0, 0.7071067811865476]}";
  const std::string pose_a = "base_pose: {position: [-0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}";
  const std::string pose_b = "base_pose: {position: [0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}";
  text.replace(text.find(pose_a), pose_a.size(), rpy);
  text.replace(text.find(pose_b), pose_b.size(), quaternion);
  text += "planner: {time_limit: 12.5, seed: 7, strategy: uniform}\ncontroller: {dt: 0.005, kp: 64, kd: 16}\n";
  const Scenario s = parseScenario(text, benchmark(1));
  CHECK(s.robots[0].base_pose.linear().isApprox(s.robots[1].base_pose.linear(), 1e-12));
  CHECK(s.robots[0].base_pose.linear().col(0).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  CHECK(s.planner.time_limit == 12.5);
  CHECK(s.planner.seed == 7);
  CHECK(s.planner.selection == NodeSelection::kUniform);
  CHECK(s.controller.dt == 0.005);
  CHECK(s.controller.kp == 64);
  CHECK(s.controller.kd == 16);
  CHECK(s.controller.horizon == ControllerParameters{}.horizon);
  CHECK(s.yaml_text == text);
}

TEST_CASE("per-joint limit overrides must have one value per actuated joint") {
  std::ifstream in(benchmark(1));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string anchor = "    tool_link: tool\n";
  text.insert(text.find(anchor) + anchor.size(), "    limits: {acceleration: [1, 2, 3, 4, 5, 6, 7], velocity: 0.5}\n");
  const Scenario s = parseScenario(text, benchmark(1));
  CHECK(s.robots[0].acceleration_limit.isApprox((Eigen::VectorXd(7) << 1, 2, 3, 4, 5, 6, 7).finished()));
  CHECK(s.robots[0].velocity_limit.isApprox(Eigen::VectorXd::Constant(7, 0.5)));
  CHECK(s.robots[1].acceleration_limit.isApprox(Eigen::VectorXd::Constant(7, kDefaultAccelerationLimit)));

  text.replace(text.find("[1, 2, 3, 4, 5, 6, 7]"), 21, "[1, 2, 3]");
  try {
    parseScenario(text, benchmark(1));
    FAIL("a 3-value acceleration list for a 7-joint arm was accepted");
  } catch (const InputError& e) {
    INFO(e.what());
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].key == "robots[0].limits.acceleration");
    CHECK(e.diagnostics()[0].message == "expected one acceleration limit or 7 (one per actuated joint), got 3");
  }
}

TEST_CASE("a file larger than the limit is refused unread, one at the limit is parsed") {
  TempDir dir;
  // A comment line padded to exactly the limit, then one byte more.
  std::string text = "# " + std::string(kMaxScenarioBytes - 3, 'x') + "\n";
  REQUIRE(text.size() == kMaxScenarioBytes);
  auto message = [](const std::filesystem::path& file) {
    try {
      loadScenario(file);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  // At the limit the YAML is read: an empty document is refused as empty, not as too large.
  CHECK_THAT(message(dir.write("at_limit.yaml", text)), Catch::Contains("the file is empty"));
  CHECK_THAT(message(dir.write("over_limit.yaml", text + "#")), Catch::Contains("1:1: larger than 1 MiB"));
}

TEST_CASE("planner.targets chooses the random controllers' targets (default informed)") {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  CHECK(loadScenario(source / "scenarios" / "benchmark1.yaml").planner.targets == TargetSampling::kInformed);
  std::ifstream in(source / "tests" / "data" / "scenarios" / "one_arm.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string urdf = "../../../scenarios/robots/";
  text.replace(text.find(urdf), urdf.size(), (source / "scenarios" / "robots").string() + "/");
  TempDir dir;
  CHECK(loadScenario(dir.write("uniform.yaml", text + "planner:\n  targets: uniform\n")).planner.targets ==
        TargetSampling::kUniform);
  try {
    loadScenario(dir.write("bad.yaml", text + "planner:\n  targets: random\n"));
    FAIL("planner.targets: random was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("planner.targets"));
  }
}

TEST_CASE("planner.preset: paper sets every choice to the paper's, keys next to it override the preset") {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  std::ifstream in(source / "tests" / "data" / "scenarios" / "one_arm.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::string urdf = "../../../scenarios/robots/";
  text.replace(text.find(urdf), urdf.size(), (source / "scenarios" / "robots").string() + "/");
  TempDir dir;
  const Scenario ours = loadScenario(dir.write("ours.yaml", text));
  CHECK(ours.planner.preset == PlannerPreset::kDefault);
  const Scenario paper = loadScenario(dir.write("paper.yaml", text + "planner:\n  preset: paper\n"));
  CHECK(paper.planner.preset == PlannerPreset::kPaper);
  CHECK(paper.planner.selection == NodeSelection::kUniform);
  CHECK(paper.planner.targets == TargetSampling::kUniform);
  CHECK(paper.planner.repeat_transitions);
  CHECK(paper.planner.min_random_duration == 0.0);
  CHECK_FALSE(paper.planner.shortcut);
  CHECK(ours.planner.shortcut);
  CHECK_FALSE(paper.planner.prune);
  CHECK(ours.planner.prune);
  CHECK(paper.controller.random_max_error == 0.0);
  CHECK(paper.controller.random_motion == RandomMotion::kPd);
  CHECK_FALSE(paper.controller.handover_reach_check);
  CHECK(ours.controller.handover_reach_check);
  CHECK(paper.controller.fail_fast == ours.controller.fail_fast);
  CHECK(paper.controller.skip_kept_apart_pairs);  // on in both: an implementation choice
  CHECK(ours.controller.skip_kept_apart_pairs);
  CHECK(paper.planner.time_limit == ours.planner.time_limit);  // not a choice of the method
  CHECK(paper.controller.kp == ours.controller.kp);
  // paper-strict: the paper preset with the departures that have a switch turned off as well.
  const Scenario strict = loadScenario(dir.write("strict.yaml", text + "planner:\n  preset: paper-strict\n"));
  CHECK(strict.planner.preset == PlannerPreset::kPaperStrict);
  CHECK(strict.planner.selection == NodeSelection::kUniform);
  CHECK(strict.planner.targets == TargetSampling::kUniform);
  CHECK(strict.planner.repeat_transitions);
  CHECK_FALSE(strict.planner.shortcut);
  CHECK(strict.planner.goal_margin == 0.0);
  CHECK(strict.controller.random_motion == RandomMotion::kPd);
  CHECK_FALSE(strict.controller.handover_reach_check);
  CHECK_FALSE(strict.controller.fail_fast);
  CHECK_FALSE(strict.controller.skip_kept_apart_pairs);
  CHECK_FALSE(strict.controller.torque_limits);
  const Scenario mixed = loadScenario(dir.write(
      "mixed.yaml", text + "planner:\n  preset: paper\n  strategy: informed\n  repeat_transitions: false\n  shortcut: "
                           "true\n  prune: true\ncontroller:\n  fail_fast: false\n  skip_kept_apart_pairs: false\n"));
  CHECK(mixed.planner.selection == NodeSelection::kInformed);
  CHECK(mixed.planner.targets == TargetSampling::kUniform);
  CHECK_FALSE(mixed.planner.repeat_transitions);
  CHECK(mixed.planner.shortcut);
  CHECK(mixed.planner.prune);
  CHECK_FALSE(mixed.controller.fail_fast);
  CHECK_FALSE(mixed.controller.skip_kept_apart_pairs);
  CHECK(ours.planner.informed_targets == InformedTargets{});  // all three parts
  const Scenario parts = loadScenario(dir.write("parts.yaml", text + "planner:\n  informed_targets: [grasp, goal]\n"));
  CHECK(parts.planner.informed_targets == InformedTargets{true, false, true});
  CHECK(loadScenario(dir.write("none.yaml", text + "planner:\n  informed_targets: []\n")).planner.informed_targets ==
        InformedTargets{false, false, false});
  for (const char* bad : {"[goal, goal]", "[relay]", "goal"}) {
    INFO(bad);
    try {
      loadScenario(dir.write("bad_parts.yaml", text + "planner:\n  informed_targets: " + bad + "\n"));
      FAIL("planner.informed_targets: " << bad << " was accepted");
    } catch (const InputError& e) {
      CHECK_THAT(e.what(), Catch::Contains("planner.informed_targets"));
    }
  }
  try {
    loadScenario(dir.write("bad.yaml", text + "planner:\n  preset: faithful\n"));
    FAIL("planner.preset: faithful was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("planner.preset"));
  }
}

TEST_CASE("scenario text must be UTF-8: the first bad byte is named at its line and column") {
  std::ifstream in(benchmark(1));
  const std::string valid{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  // Well-formed multi-byte characters anywhere (here in a comment) are text like any other.
  CHECK_NOTHROW(
      parseScenario("# caf\xC3\xA9, \xE2\x82\xAC, \xF0\x9F\x98\x80, \xF4\x8F\xBF\xBF\n" + valid, benchmark(1)));
  // Each broken sequence is refused, the column at its first wrong byte (1-based, in bytes).
  const std::vector<std::pair<std::string, int>> broken = {
      {"\x8A", 3},              // a continuation byte without a lead
      {"\xC0\xAF", 3},          // an overlong '/'
      {"\xC3(", 4},             // a lead followed by ASCII
      {"\xE0\x80\xAF", 4},      // an overlong three-byte form
      {"\xED\xA0\x80", 4},      // a UTF-16 surrogate
      {"\xF4\x90\x80\x80", 4},  // above U+10FFFF
      {"\xF5\x80\x80\x80", 3},  // a lead byte that never occurs
      {"\xE2\x82", 3},          // cut short by the end of the file
  };
  for (const auto& [bytes, column] : broken) {
    const std::string text = valid + "# " + bytes;
    const int last_line = static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1;
    try {
      parseScenario(text, benchmark(1));
      FAIL("accepted a scenario with the bytes of case at column " << column);
    } catch (const InputError& e) {
      INFO(e.what());
      REQUIRE(e.diagnostics().size() == 1);
      CHECK(e.diagnostics()[0].line == last_line);
      CHECK(e.diagnostics()[0].column == column);
      CHECK_THAT(e.diagnostics()[0].message, Catch::StartsWith("not UTF-8 text (byte 0x"));
    }
  }
}

TEST_CASE("a document that expands too far is refused where the expanding text is written") {
  // Five levels of nine aliases to the level below (lines 1-5, about 75,000 values in all); the
  // sixth line expands one of them again past the limit. The limit is reached inside the anchors
  // of earlier lines and reported on line 6: at the sequence of aliases, or at the key whose value
  // is an alias (the anchor is written before the key).
  std::ostringstream levels;
  levels << "l0: &l0 [x, x, x, x, x, x, x, x, x]\n";
  for (int k = 1; k <= 4; ++k) {
    levels << 'l' << k << ": &l" << k << " [*l" << k - 1;
    for (int i = 1; i < 9; ++i) levels << ", *l" << k - 1;
    levels << "]\n";
  }
  for (const auto& [tail, column] :
       {std::pair{std::string("big: [*l3, *l3, *l3, *l3]\n"), 6}, std::pair{std::string("alias: *l4\n"), 1}}) {
    try {
      parseScenario(levels.str() + tail, "expanding.yaml");
      FAIL("accepted " << tail);
    } catch (const InputError& e) {
      INFO(e.what());
      REQUIRE(e.diagnostics().size() == 1);
      CHECK_THAT(e.diagnostics()[0].message, Catch::Contains("values (with aliases expanded)"));
      CHECK(e.diagnostics()[0].line == 6);
      CHECK(e.diagnostics()[0].column == column);
    }
  }
}

TEST_CASE(
    "torque limits: on for robots with inertials, the URDF's efforts or limits.effort, the object's mass and "
    "friction") {
  std::ifstream in(benchmark(1));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const Scenario plain = parseScenario(text, benchmark(1));
  CHECK(plain.controller.torque_limits);
  CHECK(plain.robots[0].effort_limit.isApprox((Eigen::VectorXd(7) << 320, 320, 176, 176, 110, 40, 40).finished()));
  CHECK(plain.object.mass == 0.2);
  CHECK(plain.object.friction == 0.5);
  CHECK(plain.object.inertia().isApprox(Eigen::Matrix3d::Identity() * 0.2 * 2 * 0.06 * 0.06 / 12));

  const std::string anchor = "    tool_link: tool\n";
  text.insert(text.find(anchor) + anchor.size(), "    limits: {effort: 50}\n");
  text.replace(text.find("  start_support:"), 0, "  mass: 1.5\n  friction: 0.8\n");
  const Scenario changed = parseScenario(text, benchmark(1));
  CHECK(changed.robots[0].effort_limit.isApprox(Eigen::VectorXd::Constant(7, 50)));
  CHECK(changed.robots[1].effort_limit.isApprox(plain.robots[1].effort_limit));
  CHECK(changed.object.mass == 1.5);
  CHECK(changed.object.friction == 0.8);
  CHECK_FALSE(parseScenario(text + "planner: {preset: paper}\n", benchmark(1)).controller.torque_limits);
}

TEST_CASE("a robot without inertials: torque limits off by default, an error where the file asks for them") {
  TempDir dir;
  std::ifstream urdf_in(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios/robots/iiwa14_gripper.urdf");
  std::string urdf{std::istreambuf_iterator<char>(urdf_in), std::istreambuf_iterator<char>()};
  for (std::size_t at; (at = urdf.find("<inertial>")) != std::string::npos;)
    urdf.erase(at, urdf.find("</inertial>", at) + 11 - at);
  const std::filesystem::path massless = dir.write("massless.urdf", urdf);
  std::ifstream in(benchmark(1));
  std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const std::string robot_b_urdf =
      text.substr(text.rfind("urdf: "), text.find('\n', text.rfind("urdf: ")) - text.rfind("urdf: "));
  text.replace(text.rfind("urdf: "), robot_b_urdf.size(), "urdf: " + massless.string());
  text.replace(
      text.find("urdf: "), robot_b_urdf.size(),
      "urdf: " + (std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios/robots/iiwa14_gripper.urdf").string());
  const std::filesystem::path file = dir.write("scenario.yaml", text);
  CHECK_FALSE(loadScenario(file).controller.torque_limits);
  dir.write("scenario.yaml", text + "controller: {torque_limits: true}\n");
  try {
    loadScenario(file);
    FAIL("torque limits were accepted for a robot without inertials");
  } catch (const InputError& e) {
    INFO(e.what());
    REQUIRE(e.diagnostics().size() == 1);
    CHECK(e.diagnostics()[0].key == "controller.torque_limits");
    CHECK_THAT(e.diagnostics()[0].message, Catch::Contains("robot 'B' has no mass"));
    CHECK(e.diagnostics()[0].line > 0);
  }
}

TEST_CASE("objects: a list of two, touching is not overlapping, each with its own pointer and goal") {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  std::ifstream in(source / "tests" / "data" / "scenarios" / "two_cubes.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (std::size_t at; (at = text.find("../../../scenarios/robots/")) != std::string::npos;)
    text.replace(at, std::string("../../../scenarios/robots/").size(),
                 (source / "scenarios" / "robots").string() + "/");
  TempDir dir;
  const Scenario two = loadScenario(dir.write("two.yaml", text));
  REQUIRE(two.numObjects() == 2);
  CHECK(two.object.name == "red");
  CHECK(two.object.pointer == "/objects/0");
  CHECK(two.goal.pointer == "/objects/0/goal");
  CHECK(two.further_objects[0].object.name == "blue");
  CHECK(two.further_objects[0].goal.position_min.x() == -0.60);
  const Scenario blue = two.withOnlyObject(1);
  CHECK(blue.numObjects() == 1);
  CHECK(blue.object.name == "blue");
  CHECK(blue.goal.position_max.x() == -0.50);
  // Blue moved against red's +x face: touching, accepted; a millimetre further in, refused.
  const std::string blue_at = "position: [0.55, 0.55, 0.03]";
  REQUIRE(text.find(blue_at) != std::string::npos);
  std::string touching = text, overlapping = text;
  touching.replace(touching.find(blue_at), blue_at.size(), "position: [-0.49, 0.55, 0.03]");
  overlapping.replace(overlapping.find(blue_at), blue_at.size(), "position: [-0.491, 0.55, 0.03]");
  CHECK(loadScenario(dir.write("touching.yaml", touching)).numObjects() == 2);
  try {
    loadScenario(dir.write("overlapping.yaml", overlapping));
    FAIL("two cubes overlapping by 1 mm were accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("objects[1].start_pose: 'blue' overlaps 'red' at the start (by 1.0 mm)"));
  }
}
