// How a gripper holds boxes of any size (control/grasp.hpp), against the analytic geometry of our
// arm's gripper (scripts/gen_arm_urdf.py): a palm 0.02 m thick, two fingers 0.06 m long whose
// inner faces are 0.07 m apart, and the tool frame 0.035 m out from the palm face.
#include <algorithm>
#include <catch2/catch.hpp>
#include <fstream>
#include <iterator>

#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/grasp.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/core/error.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;
using namespace dcgplan::control;

namespace {

// In the tool frame: the palm face at z = -0.035, the fingertips at z = +0.025, the fingers'
// inner faces at x = +-0.035.
constexpr double kPalmFace = -0.035, kTip = 0.025, kInnerFace = 0.035;

std::vector<geometry::PlacedShape> ourGripper() {
  auto box = [](Eigen::Vector3d size, Eigen::Vector3d centre) {
    Pose pose = Pose::Identity();
    pose.translation() = centre;
    return geometry::PlacedShape{geometry::Box{size}, pose};
  };
  return {box({0.11, 0.04, 0.02}, {0, 0, kPalmFace - 0.01}),
          box({0.02, 0.03, 0.06}, {kInnerFace + 0.01, 0, kTip - 0.03}),
          box({0.02, 0.03, 0.06}, {-kInnerFace - 0.01, 0, kTip - 0.03})};
}

// The deepest grasp by the rules, written out for this gripper: fingertips kGraspTipClearance
// above the far face, the near face at least kGraspSideClearance from the palm.
double expectedOffset(double depth_along_approach) {
  const double half = depth_along_approach / 2;
  return std::max(kTip - half + kGraspTipClearance, kPalmFace + kGraspSideClearance + half);
}

// The generality scenario cube_50mm with each (from, to) replaced everywhere, our arm's URDF path
// made absolute so that the text loads from any folder.
std::string cube50mmWith(const std::vector<std::pair<std::string, std::string>>& replacements) {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  std::ifstream in(source / "tests" / "data" / "generality" / "cube_50mm.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  auto all = replacements;
  all.emplace_back("../../../scenarios/robots/", (source / "scenarios" / "robots").string() + "/");
  for (const auto& [from, to] : all)
    for (auto at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size()))
      text.replace(at, from.size(), to);
  return text;
}

// Our arm's URDF as text, to be edited by a test.
std::string ourArmUrdf() {
  std::ifstream in(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / "robots" / "iiwa14_gripper.urdf");
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// Our arm with its fingers on prismatic joints along x (the right one mimics the left, as grippers'
// URDFs usually have them), from `lower` to `upper`: at value v the inner faces are at
// x = +-(kInnerFace + v).
std::string prismaticFingersUrdf(double lower, double upper) {
  std::string urdf = ourArmUrdf();
  const std::string limit = "<axis xyz=\"1 0 0\"/><limit lower=\"" + std::to_string(lower) + "\" upper=\"" +
                            std::to_string(upper) + "\" velocity=\"0.1\" effort=\"10\"/>";
  for (const std::string name : {"finger_left_mount", "finger_right_mount"}) {
    const std::string fixed = "<joint name=\"" + name + "\" type=\"fixed\">";
    const std::size_t at = urdf.find(fixed);
    REQUIRE(at != std::string::npos);
    const std::string mimic =
        name == "finger_right_mount" ? R"(<mimic joint="finger_left_mount" multiplier="-1"/>)" : "";
    urdf.replace(at, fixed.size(), "<joint name=\"" + name + "\" type=\"prismatic\">" + limit + mimic);
  }
  return urdf;
}

// The message with which building the system refuses `scenario` (fails the test if it does not).
std::string refusalOf(const Scenario& scenario) {
  try {
    const System system(scenario);
  } catch (const InputError& e) {
    return e.what();
  }
  FAIL("the scenario was accepted");
  return {};
}

}  // namespace

TEST_CASE("cubes that fit between the fingers are held deeper the smaller they are") {
  for (double edge : {0.04, 0.05, 0.06}) {
    const GripperGrasps grasps(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(edge)));
    INFO("edge " << edge);
    CHECK(grasps.canGraspAny());
    for (int palm = 0; palm < 3; ++palm)
      for (int closing = 0; closing < 3; ++closing) {
        if (palm == closing) continue;
        const GraspFit& fit = grasps.fit(palm, closing);
        REQUIRE(fit.fits);
        // Found on a 0.5 mm grid from the fingertip bound.
        CHECK(fit.offset == Approx(expectedOffset(edge)).margin(5e-4));
        CHECK(fit.offset >= expectedOffset(edge) - 1e-9);
        // Pre-grasp: the fingertips 25 mm out from the face, and at least the default 8 cm.
        CHECK(fit.pre_grasp == Approx(std::max(0.08, kTip - (fit.offset - edge / 2) + 0.025)));
      }
  }
  // The benchmarks' 6 cm cube sits exactly at the tool frame, as the arm was designed.
  CHECK(GripperGrasps(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(0.06))).fit(2, 0).offset ==
        0.0);
}

TEST_CASE("a box wider than the opening minus the clearance is not grasped across that width") {
  const GripperGrasps seven(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(0.07)));
  CHECK_FALSE(seven.canGraspAny());
  // 2 * (0.035 - 0.003) = 0.064 m is the widest that fits.
  CHECK(GripperGrasps(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(0.0635))).canGraspAny());
  CHECK_FALSE(GripperGrasps(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(0.0645))).canGraspAny());

  const GripperGrasps box(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d(0.04, 0.06, 0.10)));
  for (int palm = 0; palm < 3; ++palm) {
    CHECK_FALSE(box.fit(palm, 2).fits);  // never across the 0.10 m edge
    for (int closing = 0; closing < 2; ++closing)
      if (closing != palm) CHECK(box.fit(palm, closing).fits);
  }
  // The palm on an end face: the 0.10 m edge along the approach; the palm clearance decides.
  CHECK(box.fit(2, 0).offset == Approx(expectedOffset(0.10)).margin(5e-4));
  CHECK(box.fit(2, 0).offset > 0.0);
  CHECK(box.unfitClosingAxes(4) == AxisSet());       // palm on +z: closing along x and y both fit
  CHECK(box.unfitClosingAxes(0) == AxisSet::of(2));  // palm on +x: not across the 0.10 m edge (z)
}

TEST_CASE("the system derives the grasps from the URDF's collision geometry") {
  const auto source = std::filesystem::path(DCGPLAN_SOURCE_DIR);
  for (const char* name : {"cube_40mm", "cube_50mm"}) {
    const Scenario scenario = loadScenario(source / "tests" / "data" / "generality" / (std::string(name) + ".yaml"));
    const System system(scenario);
    const GripperGrasps reference(ourGripper(), makeObjectShape(scenario.object));
    for (const RobotSystem& robot : system.robots())
      for (int palm = 0; palm < 3; ++palm)
        for (int closing = 0; closing < 3; ++closing) {
          if (palm == closing) continue;
          CHECK(robot.grasps.fit(palm, closing).fits == reference.fit(palm, closing).fits);
          CHECK(robot.grasps.fit(palm, closing).offset == Approx(reference.fit(palm, closing).offset).margin(1e-6));
        }
  }
}

TEST_CASE("a box no robot can grasp is refused before planning") {
  const std::string text =
      cube50mmWith({{"size: [0.05, 0.05, 0.05]", "size: [0.07, 0.07, 0.07]"}, {"0.55, 0.025]", "0.55, 0.035]"}});
  TempDir dir;
  const Scenario scenario = loadScenario(dir.write("wide.yaml", text));
  try {
    const System system(scenario);
    FAIL("a 7 cm cube was accepted");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(),
               Catch::Contains("object.size") && Catch::Contains("no robot can grasp") && Catch::Contains("A, B"));
    // Too wide, not turned: no hint about the tool frame or moving fingers.
    CHECK_THAT(e.what(), !Catch::Contains("tool frame's z") && !Catch::Contains("joints of their own"));
    // FILE:LINE:COLUMN of the size's value, as every input error says where it is.
    const std::size_t size_at = text.find("size: [0.07");
    const long line = 1 + std::count(text.begin(), text.begin() + static_cast<long>(size_at), '\n');
    const std::size_t line_start = text.rfind('\n', size_at) + 1;
    const std::size_t column = text.find('[', size_at) - line_start + 1;
    CHECK_THAT(e.what(),
               Catch::Contains("wide.yaml:" + std::to_string(line) + ":" + std::to_string(column) + ": object.size"));
  }
}

TEST_CASE("robots without a gripper are refused with a message that names the case") {
  // Joint 7 turns the gripper: nothing with fingers is rigid to link 6.
  const std::string text = cube50mmWith({{"tool_link: tool", "tool_link: link_6"}});
  TempDir dir;
  const Scenario scenario = loadScenario(dir.write("no_gripper.yaml", text));
  const std::string message = refusalOf(scenario);
  CHECK_THAT(message, Catch::Contains("no_gripper.yaml:") && Catch::Contains("object.size") &&
                          Catch::Contains("tool link of A, B") && Catch::Contains("without a gripper"));
  // Joint 7 beyond link 6 is a wrist, not a pair of fingers.
  CHECK_THAT(message, !Catch::Contains("joints of their own"));
}

TEST_CASE("a tool frame turned the wrong way is named, with the axis the palm faces along") {
  // The tool frame turned by 90 degrees about y: its z now points along the fingers' closing
  // direction, and the palm faces along the new -x.
  std::string urdf = ourArmUrdf();
  const std::string tool = R"(<origin xyz="0 0 0.055" rpy="0 0 0"/>)";
  const std::size_t at = urdf.find(tool, urdf.find("tool_mount"));
  REQUIRE(at != std::string::npos);
  urdf.replace(at, tool.size(), R"(<origin xyz="0 0 0.055" rpy="0 1.5707963267948966 0"/>)");
  TempDir dir;
  const std::string urdf_path = dir.write("turned_tool.urdf", urdf).string();
  const Scenario scenario = loadScenario(dir.write(
      "turned.yaml", cube50mmWith({{"urdf: ../../../scenarios/robots/iiwa14_gripper.urdf", "urdf: " + urdf_path}})));
  CHECK_THAT(refusalOf(scenario),
             Catch::Contains("no robot can grasp") &&
                 Catch::Contains("the fingers of A (along its -x axis), B (along its -x axis) would hold it") &&
                 Catch::Contains("z must point out of the palm"));
}

TEST_CASE("fingers on joints of their own are named, with how to move or lock them") {
  const std::string urdf = prismaticFingersUrdf(-0.01, 0.01);
  TempDir dir;
  const std::string urdf_path = dir.write("moving_fingers.urdf", urdf).string();
  const std::string arm = "urdf: ../../../scenarios/robots/iiwa14_gripper.urdf";
  const std::string start = "start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]";

  // Unlocked, the fingers are not rigid to the tool link: no grasp, and the message says why.
  const Scenario moving = loadScenario(dir.write(
      "moving.yaml",
      cube50mmWith({{arm, "urdf: " + urdf_path}, {start, "start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0, 0.0]"}})));
  CHECK_THAT(
      refusalOf(moving),
      Catch::Contains("no robot can grasp") &&
          Catch::Contains("the fingers of A (finger_left_mount), B (finger_left_mount) move on joints of their own") &&
          Catch::Contains("robots[i].gripper, e.g. {joints: [finger_left_mount], open: VALUE}") &&
          Catch::Contains("{finger_left_mount: VALUE}"));
  // Locked where the fixed fingers are, the same arm grasps.
  const Scenario locked = loadScenario(dir.write(
      "locked.yaml", cube50mmWith({{arm, "urdf: " + urdf_path + "\n    locked_joints: {finger_left_mount: 0.0}"}})));
  const System system(locked);
  for (const RobotSystem& robot : system.robots()) CHECK(robot.grasps.canGraspAny());
}

TEST_CASE("the closing direction is found from where the fingertips are: x for our arm, y or a diagonal when turned") {
  CHECK(GripperGrasps(ourGripper(), std::make_shared<BoxShape>(Eigen::Vector3d::Constant(0.05))).closingDirection() ==
        Eigen::Vector3d::UnitX());
  const Eigen::Vector3d box(0.04, 0.06, 0.10);
  const GripperGrasps straight(ourGripper(), std::make_shared<BoxShape>(box));
  // The same gripper turned about the approach axis: by 90 degrees it closes along the tool's y,
  // by 45 or -30 degrees along the line through its fingertips, with the same fits.
  for (const double angle : {M_PI / 2, M_PI / 4, -M_PI / 6}) {
    INFO("turned by " << angle << " rad");
    std::vector<geometry::PlacedShape> turned = ourGripper();
    Pose turn = Pose::Identity();
    turn.linear() = Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    for (geometry::PlacedShape& s : turned) s.offset = turn * s.offset;
    const GripperGrasps rotated(turned, std::make_shared<BoxShape>(box));
    if (angle == M_PI / 2) CHECK(rotated.closingDirection() == Eigen::Vector3d::UnitY());
    CHECK(std::abs(rotated.closingDirection().dot(turn.linear() * Eigen::Vector3d::UnitX())) ==
          Approx(1.0).margin(1e-9));
    for (int palm = 0; palm < 3; ++palm)
      for (int closing = 0; closing < 3; ++closing) {
        if (palm == closing) continue;
        CHECK(rotated.fit(palm, closing).fits == straight.fit(palm, closing).fits);
        CHECK(rotated.fit(palm, closing).offset == Approx(straight.fit(palm, closing).offset).margin(1e-9));
      }
    // The chosen grasp puts the tool's closing direction along the cube's closing axis.
    const std::optional<GraspChoice> choice =
        chooseGrasp(4, AxisSet(), Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(), rotated);
    REQUIRE(choice);
    const Eigen::Vector3d closing_in_object = choice->tool_in_object * rotated.closingDirection();
    CHECK(std::abs(closing_in_object[choice->closing_axis]) == Approx(1.0));
    CHECK(choice->tool_in_object.col(2).isApprox(-Eigen::Vector3d::UnitZ()));  // palm on +z: approach along -z
  }
}

namespace {

// cube_50mm with that arm, the finger joint in `start` and `gripper` as given (YAML flow text).
std::string movingFingersScenario(TempDir& dir, const std::string& gripper, const std::string& extra = "") {
  // Fingers that open by 1 cm and close by 2 cm.
  const std::string urdf_path = dir.write("moving_fingers.urdf", prismaticFingersUrdf(-0.02, 0.01)).string();
  return cube50mmWith(
      {{"urdf: ../../../scenarios/robots/iiwa14_gripper.urdf", "urdf: " + urdf_path},
       {"start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]", "start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0, 0.01]"},
       {"tool_link: tool", "tool_link: tool\n    gripper: " + gripper + extra}});
}

}  // namespace

TEST_CASE("moving fingers are measured open and close until they touch the box, where the geometry says") {
  TempDir dir;
  const Scenario scenario =
      loadScenario(dir.write("moving.yaml", movingFingersScenario(dir, "{joints: [finger_left_mount], open: 0.01}")));
  REQUIRE(scenario.robots[0].gripper);
  const System system(scenario);
  const int finger = 7;  // the robot's eighth coordinate
  for (int r = 0; r < 2; ++r) {
    const RobotSystem& robot = system.robot(r);
    REQUIRE(robot.movingFingers());
    CHECK(robot.finger_q == std::vector<int>{robot.offset + finger});
    CHECK(robot.finger_bodies.size() == 2);  // the left finger and its mimic
    REQUIRE(robot.grasps.canGraspAny());
    // The 5 cm cube's sides at x = +-0.025 touch the inner faces at v = 0.025 - kInnerFace =
    // -0.01: two thirds of the way from open (0.01) to the closed end (the lower limit, -0.02),
    // for every fit alike (a cube).
    int fits = 0;
    for (int palm = 0; palm < 3; ++palm)
      for (int closing = 0; closing < 3; ++closing) {
        const GraspFit& fit = robot.grasps.fit(palm, closing);
        if (!fit.fits) continue;
        ++fits;
        CHECK(fit.closing == Approx(2.0 / 3.0).margin(1e-4));
      }
    CHECK(fits == 6);
  }
  // Closed on the cube: only the finger coordinate moves, to where it touches; open: 0.01 kept
  // 0.5 mm inside the limit.
  Eigen::VectorXd q = system.startConfiguration(), closed = q;
  system.closeFingers(0, 2, 0, closed);
  CHECK(closed[finger] == Approx(0.025 - kInnerFace).margin(1e-5));
  CHECK(closed[finger] >= 0.025 - kInnerFace - 1e-9);  // never into the cube
  closed[finger] = q[finger];
  CHECK(closed == q);
  system.openFingers(0, q);
  CHECK(q[finger] == Approx(0.01 - 0.0005));
  CHECK(system.limitMargin()[finger] == 0.0005);
  CHECK(system.limitMargin()[0] == 0.01);
}

TEST_CASE("moving fingers that would stop short of the box cannot grasp it, and the message says so") {
  TempDir dir;
  // Closed at 0: the inner faces stay at +-0.035, a centimetre from the 5 cm cube.
  const Scenario scenario = loadScenario(
      dir.write("short.yaml", movingFingersScenario(dir, "{joints: [finger_left_mount], open: 0.01, closed: 0.0}")));
  CHECK_THAT(refusalOf(scenario),
             Catch::Contains("no robot can grasp") &&
                 Catch::Contains("the moving fingers of A, B must leave that clearance open") &&
                 Catch::Contains("touch the box before they reach their closed end (gripper.closed)"));
}

TEST_CASE(
    "a gripper entry is refused where it names no finger, a locked one, the tool's chain or values outside the "
    "limits") {
  TempDir dir;
  // The diagnostic about robots[0].gripper, which must be on its line.
  const auto first = [&](const std::string& gripper, const std::string& extra = "") {
    const std::string text = movingFingersScenario(dir, gripper, extra);
    const std::size_t at = text.find("gripper: ");
    const int line =
        1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    try {
      loadScenario(dir.write("bad.yaml", text));
    } catch (const InputError& e) {
      for (const Diagnostic& d : e.diagnostics()) {
        if (d.key.rfind("robots[0].gripper", 0) != 0) continue;
        CHECK(d.line == line);
        CHECK(d.column > 0);
        return d.key + ": " + d.message;
      }
      FAIL("no diagnostic about robots[0].gripper: " << e.what());
    }
    FAIL("accepted: " << gripper);
    return std::string();
  };
  CHECK(first("{joints: [finger_left_mount], open: 0.01}", "\n    locked_joints: {finger_left_mount: 0.0}") ==
        "robots[0].gripper.joints[0]: joint 'finger_left_mount' is also in locked_joints: a finger either moves or is "
        "locked");
  CHECK(first("{joints: [nope], open: 0.01}") == "robots[0].gripper.joints[0]: the URDF has no joint 'nope'");
  CHECK(first("{joints: [finger_right_mount], open: 0.01}") ==
        "robots[0].gripper.joints[0]: joint 'finger_right_mount' has no coordinate of its own (fixed, locked or a "
        "mimic): name the joint it follows");
  CHECK_THAT(first("{joints: [joint_7], open: 0.01}"), Catch::Contains("joint 'joint_7' moves the tool link 'tool'"));
  CHECK(first("{joints: [finger_left_mount, finger_left_mount], open: 0.01}") ==
        "robots[0].gripper.joints[1]: joint 'finger_left_mount' is named twice");
  CHECK(first("{joints: [finger_left_mount], open: 0.05}") ==
        "robots[0].gripper.open: 0.05 is outside the limits of joint 'finger_left_mount' [-0.02, 0.01]");
  CHECK(first("{joints: [finger_left_mount], open: 0.01, closed: [-0.02, 0.0]}") ==
        "robots[0].gripper.closed: expected one closed value (the finger joint's), got 2");
  CHECK(first("{joints: [finger_left_mount], open: 0.01, closed: wide}") ==
        "robots[0].gripper.closed: expected \"contact\", one value or one per finger joint, got the string 'wide'");
  CHECK(first("{joints: [finger_left_mount], open: 0.01, closed: 0.01}") ==
        "robots[0].gripper.closed: the fingers would not move: closed equals open");
}

TEST_CASE(
    "a finger moving fast towards its limit stops inside the limit, though the margin is less than a step's travel") {
  TempDir dir;
  const Scenario scenario =
      loadScenario(dir.write("moving.yaml", movingFingersScenario(dir, "{joints: [finger_left_mount], open: 0.01}")));
  const System system(scenario);
  Worker worker(system);
  const int finger = 7;
  const double upper = system.positionUpper()[finger], margin = system.limitMargin()[finger];
  REQUIRE(margin == 0.0005);  // 10 ms at the finger's 0.1 m/s velocity limit cover 1 mm
  State start = startState(system);
  start.q[finger] = upper - margin - 0.002;
  start.qd[finger] = system.velocityLimit()[finger];
  Eigen::VectorXd target = start.q;
  target[finger] = upper - margin;
  const SimulationResult run = simulateController(system, worker, start, Controller::random(target));
  INFO("outcome " << outcomeName(run.outcome));
  CHECK(run.outcome != Outcome::kLimit);
  double highest = -INFINITY;
  for (const Sample& sample : run.samples) highest = std::max(highest, sample.q[finger]);
  highest = std::max(highest, run.final_state.q[finger]);
  CHECK(highest <= upper - margin + 1e-6);
}
