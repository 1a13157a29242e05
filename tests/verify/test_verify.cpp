// dcgplan verify (docs/result-format.md): a physically consistent synthetic trajectory passes with no
// violation; deliberately corrupted copies are caught with the right kind of violation.
#include <catch2/catch.hpp>
#include <chrono>
#include <cmath>
#include <iostream>

#include "../io/synthetic_result.hpp"
#include "dcgplan/verify/verify.hpp"

using namespace dcgplan;
using verify::ViolationKind;

namespace {

std::string describe(const verify::Report& report) { return verify::formatReport(report, 3); }

// Counts of every kind but the given ones are zero.
bool onlyKinds(const verify::Report& report, std::initializer_list<ViolationKind> allowed) {
  for (int k = 0; k < verify::kNumViolationKinds; ++k) {
    const auto kind = static_cast<ViolationKind>(k);
    if (report.count(kind) == 0) continue;
    if (std::find(allowed.begin(), allowed.end(), kind) == allowed.end()) return false;
  }
  return true;
}

const verify::Violation* firstOf(const verify::Report& report, ViolationKind kind) {
  for (const verify::Violation& v : report.violations)
    if (v.kind == kind) return &v;
  return nullptr;
}

// Arm A with the cube in its gripper (+z face at the palm) turns joint_1 and bends joint_4.
testing::Synthetic heldCube() {
  testing::Synthetic s = testing::skeleton("benchmark1");
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  delta[testing::column(s.result, "A/joint_1")] = -0.6;
  delta[testing::column(s.result, "A/joint_4")] = -0.3;
  delta[testing::column(s.result, "A/joint_6")] = 0.2;
  testing::setJointMotion(s.result, delta, 60, 20);
  testing::setCubeHeld(s.result, 0);
  return s;
}

}  // namespace

TEST_CASE("a consistent trajectory of benchmark 1 passes with no violation", "[verify]") {
  const testing::Synthetic s = testing::benchmark1Clean();
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.ok());
  CHECK(report.samples == 151);
  CHECK(report.joints == 14);
  // 2 x 11 links with geometry (base_link, link_1..7, gripper, two fingers), the cube, 2 surfaces.
  CHECK(report.bodies == 2 * 11 + 1 + 2);
  CHECK(report.checked_pairs > 100);
  // The bases stand on the table: excluded as touching at the start.
  bool base_table = false;
  for (const verify::ExcludedPair& p : report.excluded_pairs)
    if (p.a == "A/base_link" && p.b == "surface/table" && p.reason == "touching at start") base_table = true;
  CHECK(base_table);
}

TEST_CASE("a joint beyond its position limit is reported", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  const int c = testing::column(s.result, "A/joint_2");
  const double upper = s.result.world.robots[0].position_upper[1];
  for (int k = 60; k < 70; ++k) s.result.trajectory.q(k, c) = upper + 0.05;
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  REQUIRE(report.count(ViolationKind::kPositionLimit) == 10);
  const verify::Violation* v = firstOf(report, ViolationKind::kPositionLimit);
  REQUIRE(v != nullptr);
  CHECK(v->subject == "A/joint_2");
  CHECK(v->samples == 10);
  CHECK(v->t_first == Approx(0.60));
  CHECK(v->t_last == Approx(0.69));
  CHECK(v->worst_excess == Approx(0.05));
  CHECK_THAT(v->message, Catch::Contains("A/joint_2 position"));
}

TEST_CASE("a velocity beyond its limit is reported with the amount", "[verify]") {
  // A consistent motion that is too fast: joint_1 turns 2.4 rad in 1.2 s at 6.7 rad/s^2 (within
  // the acceleration limit 8), peaking at 4 rad/s (limit 85 deg/s = 1.48 rad/s).
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  delta[0] = -2.4;  // A/joint_1
  const testing::Synthetic s = testing::restingCubeMotion("benchmark1", delta, 60, 10);
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.count(ViolationKind::kVelocityLimit) > 0);
  CHECK(onlyKinds(report, {ViolationKind::kVelocityLimit}));
  const verify::Violation* v = firstOf(report, ViolationKind::kVelocityLimit);
  REQUIRE(v != nullptr);
  CHECK(v->subject == "A/joint_1");
  const double limit = s.result.world.robots[0].velocity_limit[0];
  CHECK(v->worst_excess == Approx(4.0 - limit).margin(1e-9));
  CHECK_THAT(v->message, Catch::Contains("exceeds limit"));

  // Velocities scaled after the fact: over the limit and inconsistent with the positions.
  testing::Synthetic t = testing::benchmark1Clean();
  const int c = testing::column(t.result, "A/joint_1");
  for (int k = 40; k < 45; ++k) t.result.trajectory.qd(k, c) *= 3.0;
  const verify::Report scaled = verify::verifyResult(t.result);
  CHECK(scaled.count(ViolationKind::kVelocityLimit) > 0);
  CHECK(scaled.count(ViolationKind::kJointContinuity) > 0);
}

TEST_CASE("accelerations beyond the limit: u and the finite differences of qd", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  const int c = testing::column(s.result, "B/joint_3");
  s.result.trajectory.u(20, c) = 9.0;  // limit 8
  verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.count(ViolationKind::kAccelerationLimit) == 1);
  CHECK(report.count(ViolationKind::kAccelerationFromVelocity) == 0);

  // A velocity jump of 0.2 rad/s in 10 ms is 20 rad/s^2 (positions follow: only the jump is wrong).
  testing::Synthetic t = testing::benchmark1Clean();
  TrajectoryData& tr = t.result.trajectory;
  const int d = testing::column(t.result, "B/joint_3");
  for (Eigen::Index k = 120; k < tr.q.rows(); ++k) {
    tr.qd(k, d) = 0.2;
    tr.q(k, d) = tr.q(119, d) + 0.2 * (tr.t[k] - tr.t[119]) - 0.2 * 0.005;
  }
  report = verify::verifyResult(t.result);
  CHECK(report.count(ViolationKind::kAccelerationFromVelocity) == 1);
}

TEST_CASE("a cube that teleports is reported", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  for (Eigen::Index k = 80; k < s.result.trajectory.object_pose.rows(); ++k)
    s.result.trajectory.object_pose(k, 0) += 0.05;
  testing::goalAroundFinalCube(s.result);
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  REQUIRE(report.count(ViolationKind::kObjectContinuity) == 1);
  CHECK(onlyKinds(report, {ViolationKind::kObjectContinuity}));
  const verify::Violation* v = firstOf(report, ViolationKind::kObjectContinuity);
  CHECK(v->t_first == Approx(0.80));
  CHECK(v->worst_excess == Approx(0.05).margin(1e-9));

  // A turn without angular velocity.
  testing::Synthetic t = testing::benchmark1Clean();
  const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
  for (Eigen::Index k = 80; k < t.result.trajectory.object_pose.rows(); ++k)
    t.result.trajectory.object_pose.row(k).segment<4>(3) << turned.w(), turned.x(), turned.y(), turned.z();
  const verify::Report turn = verify::verifyResult(t.result);
  CHECK(turn.count(ViolationKind::kObjectContinuity) == 1);
  CHECK(firstOf(turn, ViolationKind::kObjectContinuity)->subject == "object orientation");
}

TEST_CASE("an arm driven through the lower wall of benchmark 2 is reported", "[verify]") {
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  delta[0] = -1.5708;  // A/joint_1: from facing +y to facing +x, the wall
  delta[1] = 0.7;      // A/joint_2: and down
  const testing::Synthetic s = testing::restingCubeMotion("benchmark2", delta, 120, 20);
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  REQUIRE(report.count(ViolationKind::kCollision) > 0);
  CHECK(onlyKinds(report, {ViolationKind::kCollision}));
  bool wall = false;
  for (const verify::Violation& v : report.violations)
    if (v.kind == ViolationKind::kCollision && v.subject.find("lower_wall") != std::string::npos &&
        v.subject.rfind("A/", 0) == 0)
      wall = true;
  CHECK(wall);
  CHECK(report.min_distance < -0.01);

  // The same motion in benchmark 1 (no wall) is clean.
  const testing::Synthetic free = testing::restingCubeMotion("benchmark1", delta, 120, 20);
  const verify::Report clean = verify::verifyResult(free.result);
  INFO(describe(clean));
  CHECK(clean.ok());
}

TEST_CASE("a cube sinking into the table in a placement mode is reported", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  TrajectoryData& tr = s.result.trajectory;
  // From t = 0.5 s it sinks at 10 mm/s, its twist saying so (continuity holds).
  const double sink = 0.01;
  for (Eigen::Index k = 50; k < tr.object_pose.rows(); ++k) {
    tr.object_pose(k, 2) -= sink * (tr.t[k] - tr.t[50]);
    if (k > 50) tr.object_twist(k, 2) = -sink;
  }
  testing::goalAroundFinalCube(s.result);
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.count(ViolationKind::kPlacementHeight) > 0);
  CHECK(report.count(ViolationKind::kPlacementVelocity) > 0);  // it moves, the table does not
  CHECK(report.count(ViolationKind::kCollision) == 0);  // the resting pair is excluded: the height check catches it
  CHECK(onlyKinds(report, {ViolationKind::kPlacementHeight, ViolationKind::kPlacementVelocity}));
  const verify::Violation* v = firstOf(report, ViolationKind::kPlacementHeight);
  REQUIRE(v != nullptr);
  CHECK(v->t_first == Approx(0.555).margin(0.006));  // 0.5 mm deep after 50 ms is the tolerance
  CHECK_THAT(v->message, Catch::Contains("sunk in"));
}

TEST_CASE("a cube placed tilted, outside the surface or sliding is reported", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  const Eigen::Quaterniond tilted(Eigen::AngleAxisd(0.02, Eigen::Vector3d::UnitX()));
  for (Eigen::Index k = 0; k < s.result.trajectory.object_pose.rows(); ++k)
    s.result.trajectory.object_pose.row(k).segment<4>(3) << tilted.w(), tilted.x(), tilted.y(), tilted.z();
  s.result.world.object_start_pose = s.result.trajectory.object_pose.row(0).transpose();
  verify::Report report = verify::verifyResult(s.result);
  CHECK(report.count(ViolationKind::kPlacementTilt) == 151);

  testing::Synthetic t = testing::benchmark1Clean();
  s.result.world.surfaces[0].extent.y() = 0.5;   // table y in [0.05, 0.55]: the cube at y = 0.55 is on the edge
  t.result.world.surfaces[0].extent.y() = 0.49;  // now it is 5 mm beyond it
  report = verify::verifyResult(t.result);
  CHECK(report.count(ViolationKind::kPlacementExtent) == 151);

  testing::Synthetic u = testing::benchmark1Clean();
  u.result.world.surfaces[0].velocity = Eigen::Vector3d(0.0, -0.05, 0.0);  // the table moves, the cube does not
  report = verify::verifyResult(u.result);
  CHECK(report.count(ViolationKind::kPlacementVelocity) == 151);
}

TEST_CASE("a cube carried rigidly by a gripper passes, a slipping one is reported", "[verify]") {
  testing::Synthetic s = heldCube();
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  // Only the goal fails: the cube ends in the gripper, not on the table.
  CHECK(onlyKinds(report, {ViolationKind::kGoal}));
  CHECK(report.count(ViolationKind::kGoal) >= 1);

  // It slips along the fingers at 10 mm/s from t = 0.4 s (twist consistent with it).
  testing::Synthetic slip = heldCube();
  TrajectoryData& tr = slip.result.trajectory;
  for (Eigen::Index k = 40; k < tr.object_pose.rows(); ++k) {
    const testing::ToolState tool = testing::toolState(slip.result, 0, k);
    const Eigen::Vector3d along = tool.pose.linear().col(1);  // the fingers' y axis (open side)
    tr.object_pose.row(k).head<3>() += (0.01 * (tr.t[k] - tr.t[40]) * along).transpose();
    if (k > 40) tr.object_twist.row(k).head<3>() += (0.01 * along).transpose();
  }
  const verify::Report slipped = verify::verifyResult(slip.result);
  INFO(describe(slipped));
  REQUIRE(slipped.count(ViolationKind::kGraspDrift) > 0);
  const verify::Violation* v = firstOf(slipped, ViolationKind::kGraspDrift);
  CHECK(v->subject == "A");
  CHECK(v->t_first == Approx(0.455).margin(0.006));  // 0.5 mm after 50 ms is the tolerance
  CHECK(slipped.count(ViolationKind::kObjectContinuity) == 0);
  CHECK_THAT(v->message, Catch::Contains("held by A"));
}

TEST_CASE("a grasp far from the tool or at the wrong face is reported", "[verify]") {
  testing::Synthetic s = heldCube();
  // The same rigid motion, but the mode claims the palm is at face +x.
  const int wrong = testing::modeIndex(s.result, "A:+x");
  std::fill(s.result.trajectory.mode.begin(), s.result.trajectory.mode.end(), wrong);
  verify::Report report = verify::verifyResult(s.result);
  CHECK(report.count(ViolationKind::kGraspGeometry) == s.result.trajectory.size());
  CHECK(report.count(ViolationKind::kGraspDrift) == 0);

  // Carried rigidly but 10 cm below the tool: not a grasp.
  testing::Synthetic far = heldCube();
  for (Eigen::Index k = 0; k < far.result.trajectory.object_pose.rows(); ++k) {
    const testing::ToolState tool = testing::toolState(far.result, 0, k);
    const Eigen::Vector3d offset = tool.pose.linear().col(2) * 0.1;
    far.result.trajectory.object_pose.row(k).head<3>() += offset.transpose();
    far.result.trajectory.object_twist.row(k).head<3>() += tool.w.cross(offset).transpose();
  }
  far.result.world.object_start_pose = far.result.trajectory.object_pose.row(0).transpose();
  report = verify::verifyResult(far.result);
  INFO(describe(report));
  CHECK(report.count(ViolationKind::kGraspGeometry) == far.result.trajectory.size());
  CHECK(report.count(ViolationKind::kObjectContinuity) == 0);
}

TEST_CASE("a grasp may hold the cube anywhere the fingers reach, not only around the tool frame", "[verify]") {
  // The held cube moved along the tool's z axis (out of the palm) by `depth`, rigidly.
  auto heldAt = [](double depth) {
    testing::Synthetic s = heldCube();
    for (Eigen::Index k = 0; k < s.result.trajectory.object_pose.rows(); ++k) {
      const testing::ToolState tool = testing::toolState(s.result, 0, k);
      const Eigen::Vector3d offset = tool.pose.linear().col(2) * depth;
      s.result.trajectory.object_pose.row(k).head<3>() += offset.transpose();
      s.result.trajectory.object_twist.row(k).head<3>() += tool.w.cross(offset).transpose();
    }
    s.result.world.object_start_pose = s.result.trajectory.object_pose.row(0).transpose();
    return verify::verifyResult(s.result);
  };
  // Our fingertips reach 25 mm beyond the tool origin. A cube 45 mm out (a small cube held at the
  // fingertips, the tool frame 15 mm outside it) is a grasp; 70 mm out, the fingers end 15 mm
  // short of it.
  const verify::Report at_tips = heldAt(0.045);
  INFO(describe(at_tips));
  CHECK(at_tips.count(ViolationKind::kGraspGeometry) == 0);
  const verify::Report beyond = heldAt(0.07);
  REQUIRE(beyond.count(ViolationKind::kGraspGeometry) > 0);
  CHECK_THAT(firstOf(beyond, ViolationKind::kGraspGeometry)->message,
             Catch::Contains("the fingers end 15.0 mm short of the cube"));
  // Towards the palm, the tool frame may not leave the cube through its far face.
  const verify::Report through = heldAt(-0.036);
  REQUIRE(through.count(ViolationKind::kGraspGeometry) > 0);
  CHECK_THAT(firstOf(through, ViolationKind::kGraspGeometry)->message,
             Catch::Contains("the tool frame is 6.0 mm outside the cube"));
}

TEST_CASE("a pick and place with the arm passes, a release from too high is a jump", "[verify]") {
  const testing::Synthetic s = testing::pickAndPlace(0.0003);  // settles by 0.3 mm
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.ok());
  // The fingers come within millimetres of the cube and the table: distances were measured.
  CHECK(report.min_distance < 0.006);

  const testing::Synthetic high = testing::pickAndPlace(0.002);  // a 2 mm drop
  const verify::Report dropped = verify::verifyResult(high.result);
  INFO(describe(dropped));
  CHECK(dropped.count(ViolationKind::kObjectContinuity) == 1);
  CHECK(onlyKinds(dropped, {ViolationKind::kObjectContinuity}));

  // Without the grasp mode the cube would fly with the gripper: the placement checks catch it.
  testing::Synthetic wrong = testing::pickAndPlace(0.0);
  const int table = testing::modeIndex(wrong.result, "table:-z");
  std::fill(wrong.result.trajectory.mode.begin(), wrong.result.trajectory.mode.end(), table);
  const verify::Report flying = verify::verifyResult(wrong.result);
  CHECK(flying.count(ViolationKind::kPlacementHeight) > 0);
  CHECK(flying.count(ViolationKind::kPlacementVelocity) > 0);
  CHECK(onlyKinds(flying, {ViolationKind::kPlacementHeight, ViolationKind::kPlacementVelocity,
                           ViolationKind::kPlacementSpin, ViolationKind::kPlacementTilt}));
}

TEST_CASE("time, start state, modes and the goal", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  s.result.trajectory.t[30] = s.result.trajectory.t[29];
  verify::Report report = verify::verifyResult(s.result);
  CHECK(report.count(ViolationKind::kTime) == 1);

  testing::Synthetic start = testing::benchmark1Clean();
  start.result.world.robots[1].start[2] += 0.01;
  report = verify::verifyResult(start.result);
  CHECK(report.count(ViolationKind::kStartState) == 1);
  CHECK(firstOf(report, ViolationKind::kStartState)->subject == "B/joint_3");

  testing::Synthetic mode = testing::benchmark1Clean();
  // table:-z -> belt:-z is not an edge (two surfaces): the cube cannot jump between them.
  const int belt = testing::modeIndex(mode.result, "belt:-z");
  for (std::size_t k = 100; k < mode.result.trajectory.mode.size(); ++k) mode.result.trajectory.mode[k] = belt;
  report = verify::verifyResult(mode.result);
  CHECK(report.count(ViolationKind::kMode) == 1);
  CHECK(report.count(ViolationKind::kPlacementExtent) > 0);  // and it is not on the belt
  CHECK(report.count(ViolationKind::kGoal) == 1);            // nor on the goal support

  testing::Synthetic goal = testing::benchmark1Clean();
  goal.result.world.goal_position_min = Eigen::Vector3d(0.5, 0.5, 0.0);
  goal.result.world.goal_position_max = Eigen::Vector3d(0.6, 0.6, 0.1);
  report = verify::verifyResult(goal.result);
  CHECK(report.count(ViolationKind::kGoal) == 1);
  CHECK(onlyKinds(report, {ViolationKind::kGoal}));
  CHECK_THAT(firstOf(report, ViolationKind::kGoal)->message, Catch::Contains("outside the goal box"));

  testing::Synthetic empty = testing::benchmark1Clean();
  empty.result = testing::skeleton("benchmark1").result;
  report = verify::verifyResult(empty.result);
  CHECK(report.count(ViolationKind::kNoTrajectory) == 1);
}

TEST_CASE("the goal's up face and yaw range: the final pose's face and its yaw on the table, modulo a turn",
          "[verify]") {
  // The synthetic plan ends with the cube as it started: +z up, its x axis along the table's.
  struct Case {
    std::string up_face;
    std::optional<Eigen::Vector2d> yaw_range;
    const char* violation;  // nullptr: passes
  };
  const Case cases[] = {{"+z", std::nullopt, nullptr},
                        {"-z", std::nullopt, "goal up face"},
                        {"+x", std::nullopt, "goal up face"},
                        {"", Eigen::Vector2d(-0.1, 0.1), nullptr},
                        {"", Eigen::Vector2d(2 * M_PI - 0.1, 2 * M_PI + 0.1), nullptr},
                        {"", Eigen::Vector2d(0.5, 1.0), "goal yaw"},
                        {"", Eigen::Vector2d(-1.0, -0.5), "goal yaw"},
                        {"+z", Eigen::Vector2d(-M_PI, M_PI), nullptr}};
  for (const Case& c : cases) {
    testing::Synthetic s = testing::benchmark1Clean();
    s.result.world.goal_up_face = c.up_face;
    s.result.world.goal_yaw_range = c.yaw_range;
    const verify::Report report = verify::verifyResult(s.result);
    INFO(c.up_face << " " << c.yaw_range.value_or(Eigen::Vector2d::Zero()).transpose() << "\n" << describe(report));
    if (c.violation == nullptr) {
      CHECK(report.ok());
    } else {
      CHECK(report.count(ViolationKind::kGoal) == 1);
      CHECK(onlyKinds(report, {ViolationKind::kGoal}));
      CHECK(firstOf(report, ViolationKind::kGoal)->subject == c.violation);
    }
  }
  // How far off: half a turn from +z up to -z up; 0.5 rad below a range that starts at 0.5.
  testing::Synthetic s = testing::benchmark1Clean();
  s.result.world.goal_up_face = "-z";
  CHECK(firstOf(verify::verifyResult(s.result), ViolationKind::kGoal)->worst_excess == Approx(M_PI));
  s.result.world.goal_up_face = "";
  s.result.world.goal_yaw_range = Eigen::Vector2d(0.5, 1.0);
  CHECK(firstOf(verify::verifyResult(s.result), ViolationKind::kGoal)->worst_excess == Approx(0.5));
}

TEST_CASE("the report groups violations by kind and limits the lines per kind", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  // Every other sample over the limit: 40 runs of one sample.
  const int c = testing::column(s.result, "A/joint_2");
  for (int k = 20; k < 100; k += 2) s.result.trajectory.q(k, c) = 3.0;
  const verify::Report report = verify::verifyResult(s.result);
  const std::string text = verify::formatReport(report, 3);
  CHECK_THAT(text, Catch::Contains("position_limit: 40 violating samples in 40 runs (first 3 shown)"));
  CHECK_THAT(text, Catch::Contains("t=0.200 s: A/joint_2 position 3.0000 rad outside"));
  CHECK_THAT(text, Catch::Contains("FAILED"));
  const std::string clean = verify::formatReport(verify::verifyResult(testing::benchmark1Clean().result));
  CHECK_THAT(clean, Catch::Contains("OK: no violations"));
}

TEST_CASE("a 3000-sample trajectory of two moving arms passes", "[verify]") {
  const testing::Synthetic s = testing::benchmark3LongSweep();
  REQUIRE(s.result.trajectory.size() == 3000);
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.ok());
  CHECK(report.distance_evaluations > 0);
}

TEST_CASE("joint torques: within the effort limits passes, a lower limit is reported, the held cube's mass counts",
          "[verify]") {
  testing::Synthetic s = heldCube();
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.count(ViolationKind::kTorqueLimit) == 0);
  REQUIRE(report.torques.size() == 2);
  const verify::RobotTorques& a = report.torques[0];
  REQUIRE(a.computed);
  REQUIRE(a.joints.size() == 7);
  const auto peak = std::max_element(a.joints.begin(), a.joints.end(),
                                     [](const auto& x, const auto& y) { return x.ratio < y.ratio; });
  CHECK(peak->ratio > 0.05);  // gravity alone loads the shoulder
  CHECK(peak->ratio < 1.0);
  CHECK(peak->ratio == Approx(std::abs(peak->torque) / peak->limit));
  CHECK_THAT(verify::formatReport(report), Catch::Contains("largest torque of A"));

  // A limit below that peak: reported at that joint, by the difference.
  testing::Synthetic low = heldCube();
  const auto j = static_cast<Eigen::Index>(peak - a.joints.begin());
  low.result.world.robots[0].effort_limit[j] = 0.5 * std::abs(peak->torque);
  const verify::Report over = verify::verifyResult(low.result);
  INFO(describe(over));
  REQUIRE(over.count(ViolationKind::kTorqueLimit) > 0);
  CHECK(onlyKinds(over, {ViolationKind::kTorqueLimit, ViolationKind::kGoal}));
  const verify::Violation* v = firstOf(over, ViolationKind::kTorqueLimit);
  CHECK(v->subject == peak->joint);
  CHECK(v->worst_excess == Approx(0.5 * std::abs(peak->torque)).epsilon(1e-9));
  CHECK_THAT(v->message, Catch::Contains("exceeds its effort limit"));

  // A heavier cube loads the holder (A) more, the other arm not at all.
  testing::Synthetic heavy = heldCube();
  heavy.result.world.object_mass = 5.0;
  const verify::Report loaded = verify::verifyResult(heavy.result);
  CHECK(loaded.torques[0].maxRatio() > a.maxRatio() + 0.01);
  CHECK(loaded.torques[1].maxRatio() == Approx(report.torques[1].maxRatio()));
}

TEST_CASE("a robot without inertials: its torques are not checked, and the report says so", "[verify]") {
  testing::Synthetic s = testing::benchmark1Clean();
  std::string& urdf = s.result.world.robots[1].urdf;
  for (std::size_t at; (at = urdf.find("<inertial>")) != std::string::npos;)
    urdf.erase(at, urdf.find("</inertial>", at) + 11 - at);
  s.result.world.robots[1].effort_limit.setConstant(1e-3);  // would fail at once if it were checked
  const verify::Report report = verify::verifyResult(s.result);
  INFO(describe(report));
  CHECK(report.ok());
  REQUIRE(report.torques.size() == 2);
  CHECK(report.torques[0].computed);
  CHECK_FALSE(report.torques[1].computed);
  CHECK_THAT(verify::formatReport(report), Catch::Contains("torques of B: not checked"));
}
