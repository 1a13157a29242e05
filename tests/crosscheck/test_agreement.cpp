// The two verifiers kind by kind on the synthetic trajectories of verify's own tests (clean ones and
// corrupted ones): the same number of violating samples of every check, the same runs, and the
// independent verifier's own refusals (a URDF that does not parse, a mesh that is not there).
#include <catch2/catch.hpp>
#include <functional>
#include <set>
#include <tuple>

#include "dcgplan/core/error.hpp"
#include "dcgplan/crosscheck/crosscheck.hpp"
#include "dcgplan/verify/verify.hpp"
#include "synthetic_result.hpp"

using namespace dcgplan;
using Catch::Matchers::Contains;
using K = crosscheck::ViolationKind;

namespace {

// Counts and runs (subject, first and last sample) of every check agree.
crosscheck::Report agree(const ResultFile& file) {
  const verify::Report fast = verify::verifyResult(file);
  const crosscheck::Report independent = crosscheck::crosscheckResult(file);
  INFO(verify::formatReport(fast) << crosscheck::formatReport(independent));
  for (int k = 0; k < crosscheck::kNumViolationKinds; ++k) {
    INFO(crosscheck::kindName(static_cast<K>(k)));
    CHECK(std::string(crosscheck::kindName(static_cast<K>(k))) ==
          verify::kindName(static_cast<verify::ViolationKind>(k)));
    CHECK(independent.counts[k] == fast.counts[k]);
    std::set<std::tuple<std::string, long, long>> a, b;
    for (const auto& v : fast.violations)
      if (static_cast<int>(v.kind) == k) a.emplace(v.subject, v.first_sample, v.last_sample);
    for (const auto& v : independent.violations)
      if (static_cast<int>(v.kind) == k) b.emplace(v.subject, v.first_sample, v.last_sample);
    CHECK(b == a);
  }
  CHECK(independent.ok() == fast.ok());
  if (fast.min_distance < 1e299) CHECK(std::abs(independent.min_distance - fast.min_distance) <= 1e-4);
  return independent;
}

// Arm A with the cube in its gripper (+z face at the palm) turns joint_1 and bends joint_4.
testing::Synthetic heldCube(double out_of_palm = 0.0) {
  testing::Synthetic s = testing::skeleton("benchmark1");
  Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
  delta[testing::column(s.result, "A/joint_1")] = -0.6;
  delta[testing::column(s.result, "A/joint_4")] = -0.3;
  delta[testing::column(s.result, "A/joint_6")] = 0.2;
  testing::setJointMotion(s.result, delta, 60, 20);
  testing::setCubeHeld(s.result, 0);
  for (Eigen::Index k = 0; out_of_palm != 0.0 && k < s.result.trajectory.object_pose.rows(); ++k) {
    const testing::ToolState tool = testing::toolState(s.result, 0, k);
    const Eigen::Vector3d offset = tool.pose.linear().col(2) * out_of_palm;
    s.result.trajectory.object_pose.row(k).head<3>() += offset.transpose();
    s.result.trajectory.object_twist.row(k).head<3>() += tool.w.cross(offset).transpose();
  }
  s.result.world.object_start_pose = s.result.trajectory.object_pose.row(0).transpose();
  return s;
}

}  // namespace

TEST_CASE("clean synthetic trajectories: both verifiers pass them", "[crosscheck]") {
  CHECK(agree(testing::benchmark1Clean().result).ok());
  CHECK(agree(testing::pickAndPlace(0.0003).result).ok());
  CHECK(agree(testing::benchmark3LongSweep().result).ok());
  CHECK(agree(heldCube(0.045).result).count(K::kGraspGeometry) == 0);  // held at the fingertips
}

TEST_CASE("corrupted synthetic trajectories: both verifiers find the same violations", "[crosscheck]") {
  SECTION("limits, continuity, time, start, modes, goal") {
    testing::Synthetic s = testing::benchmark1Clean();
    TrajectoryData& tr = s.result.trajectory;
    const int c = testing::column(s.result, "A/joint_4");
    for (Eigen::Index k = 50; k < 60; ++k) tr.qd(k, c) = 1.41;
    for (int k = 20; k < 100; k += 7) tr.q(k, testing::column(s.result, "A/joint_2")) = 3.0;
    tr.u(70, c) = 9.0;
    tr.t[30] = tr.t[29];
    s.result.world.robots[1].start[2] += 0.01;
    for (std::size_t k = 120; k < tr.mode.size(); ++k) tr.mode[k] = testing::modeIndex(s.result, "belt:-z");
    const crosscheck::Report report = agree(s.result);
    for (K kind : {K::kVelocityLimit, K::kPositionLimit, K::kAccelerationLimit, K::kJointContinuity, K::kTime,
                   K::kStartState, K::kMode, K::kPlacementExtent, K::kGoal})
      CHECK(report.count(kind) > 0);
  }
  SECTION("the cube teleports, turns without angular velocity, sinks, tilts, slides") {
    testing::Synthetic s = testing::benchmark1Clean();
    TrajectoryData& tr = s.result.trajectory;
    for (Eigen::Index k = 80; k < tr.object_pose.rows(); ++k) tr.object_pose(k, 0) += 0.05;
    const Eigen::Quaterniond turned(Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()));
    for (Eigen::Index k = 100; k < tr.object_pose.rows(); ++k)
      tr.object_pose.row(k).segment<4>(3) << turned.w(), turned.x(), turned.y(), turned.z();
    for (Eigen::Index k = 120; k < tr.object_pose.rows(); ++k) {
      tr.object_pose(k, 2) -= 0.01 * (tr.t[k] - tr.t[120]);
      if (k > 120) tr.object_twist(k, 2) = -0.01;
    }
    s.result.world.surfaces[0].velocity = Eigen::Vector3d(0.0, -0.05, 0.0);
    testing::goalAroundFinalCube(s.result);
    const crosscheck::Report report = agree(s.result);
    for (K kind : {K::kObjectContinuity, K::kPlacementHeight, K::kPlacementVelocity}) CHECK(report.count(kind) > 0);
  }
  SECTION("an arm through the lower wall of benchmark 2") {
    Eigen::VectorXd delta = Eigen::VectorXd::Zero(14);
    delta[0] = -1.5708;
    delta[1] = 0.7;
    const crosscheck::Report report = agree(testing::restingCubeMotion("benchmark2", delta, 120, 20).result);
    CHECK(report.count(K::kCollision) > 0);
    CHECK(report.min_distance < -0.01);
  }
  SECTION("grasps: a slip, the wrong face, the cube beyond the fingers or through the palm, a weak motor") {
    testing::Synthetic slip = heldCube();
    TrajectoryData& tr = slip.result.trajectory;
    for (Eigen::Index k = 40; k < tr.object_pose.rows(); ++k) {
      const Eigen::Vector3d along = testing::toolState(slip.result, 0, k).pose.linear().col(1);
      tr.object_pose.row(k).head<3>() += (0.01 * (tr.t[k] - tr.t[40]) * along).transpose();
      if (k > 40) tr.object_twist.row(k).head<3>() += (0.01 * along).transpose();
    }
    CHECK(agree(slip.result).count(K::kGraspDrift) > 0);

    testing::Synthetic wrong = heldCube();
    std::fill(wrong.result.trajectory.mode.begin(), wrong.result.trajectory.mode.end(),
              testing::modeIndex(wrong.result, "A:+x"));
    CHECK(agree(wrong.result).count(K::kGraspGeometry) == wrong.result.trajectory.size());

    const crosscheck::Report beyond = agree(heldCube(0.07).result);
    REQUIRE(beyond.count(K::kGraspGeometry) > 0);
    CHECK_THAT(crosscheck::formatReport(beyond), Contains("the fingers end 15.0 mm short of the cube"));
    CHECK(agree(heldCube(-0.036).result).count(K::kGraspGeometry) > 0);

    testing::Synthetic weak = heldCube();
    weak.result.world.robots[0].effort_limit *= 0.02;
    weak.result.world.object_mass = 3.0;
    CHECK(agree(weak.result).count(K::kTorqueLimit) > 0);
  }
  SECTION("a release from 2 mm above the table is a jump") {
    CHECK(agree(testing::pickAndPlace(0.002).result).count(K::kObjectContinuity) == 1);
  }
}

TEST_CASE("what the independent verifier cannot check: no trajectory, foreign joints, a URDF or a mesh it cannot read",
          "[crosscheck]") {
  CHECK(agree(testing::skeleton("benchmark1").result).count(K::kNoTrajectory) == 1);

  testing::Synthetic renamed = testing::benchmark1Clean();
  renamed.result.world.robots[0].joint_names[3] = "elbow";
  const crosscheck::Report foreign = crosscheck::crosscheckResult(renamed.result);
  CHECK(foreign.count(K::kStructure) > 0);
  CHECK_THAT(crosscheck::formatReport(foreign), Contains("stored joint elbow is not a joint of its URDF"));

  testing::Synthetic broken = testing::benchmark1Clean();
  broken.result.world.robots[1].urdf = "<robot name='B'><link name=";
  CHECK_THROWS_WITH(crosscheck::crosscheckResult(broken.result),
                    Contains("robot B: the stored URDF text does not parse"));

  testing::Synthetic missing = testing::benchmark1Clean();
  std::string& urdf = missing.result.world.robots[0].urdf;
  const std::size_t link = urdf.find("</link>");
  REQUIRE(link != std::string::npos);
  urdf.insert(link,
              "<collision><geometry><mesh filename='package://no_such_package/hand.stl'/></geometry></collision>");
  try {
    crosscheck::crosscheckResult(missing.result);
    FAIL("a missing mesh was not refused");
  } catch (const InputError& e) {
    CHECK_THAT(e.diagnostics().front().message,
               Contains("package://no_such_package/hand.stl") && Contains("no_such_package"));
  }
}

TEST_CASE("values no plan has (NaN, sizes of zero or below, indices out of range): reported, never a crash",
          "[crosscheck]") {
  using Edit = std::function<void(ResultFile&)>;
  const std::vector<std::pair<std::string, Edit>> edits = {
      {"a NaN joint value", [](ResultFile& r) { r.trajectory.q(40, 2) = NAN; }},
      {"an infinite joint velocity", [](ResultFile& r) { r.trajectory.qd(40, 9) = INFINITY; }},
      {"a NaN cube pose", [](ResultFile& r) { r.trajectory.object_pose(30, 4) = NAN; }},
      {"a cube position far away", [](ResultFile& r) { r.trajectory.object_pose(30, 0) = 1e30; }},
      {"a NaN base pose", [](ResultFile& r) { r.world.robots[1].base_pose[0] = NAN; }},
      {"a zero quaternion base pose", [](ResultFile& r) { r.world.robots[0].base_pose.tail<4>().setZero(); }},
      {"a base 5e199 m away", [](ResultFile& r) { r.world.robots[0].base_pose[0] = 5e199; }},
      {"a NaN surface pose", [](ResultFile& r) { r.world.surfaces[0].pose[2] = NAN; }},
      {"a cube of size zero", [](ResultFile& r) { r.world.object_size.setZero(); }},
      {"a cube of negative size", [](ResultFile& r) { r.world.object_size.x() = -0.06; }},
      {"a cube of 1e188 m", [](ResultFile& r) { r.world.object_size.y() = 1.4e188; }},
      {"a surface of negative extent", [](ResultFile& r) { r.world.surfaces[1].extent.y() = -1.0; }},
      {"a mode index out of range", [](ResultFile& r) { r.trajectory.mode[20] = 9999; }},
      {"a negative mode index", [](ResultFile& r) { r.trajectory.mode[0] = -3; }},
      {"a mode on an unknown support", [](ResultFile& r) { r.modes.support[0] = "nowhere"; }},
      {"a mode face out of range", [](ResultFile& r) { r.modes.face[0] = 17; }},
      {"no modes at all", [](ResultFile& r) { r.modes = {}; }},
      {"a NaN time", [](ResultFile& r) { r.trajectory.t[10] = NAN; }},
      {"a NaN effort limit", [](ResultFile& r) { r.world.robots[0].effort_limit[1] = NAN; }},
      {"a NaN cube mass", [](ResultFile& r) { r.world.object_mass = NAN; }},
      {"a URDF cylinder of radius zero",
       [](ResultFile& r) {
         std::string& urdf = r.world.robots[0].urdf;
         const std::size_t at = urdf.find("<cylinder radius=\"0.07\"");
         REQUIRE(at != std::string::npos);
         urdf.replace(at, 24, "<cylinder radius=\"0\"");
       }},
      {"a flat mesh obstacle",
       [](ResultFile& r) {
         ObstacleWorldData o;
         o.name = "sheet";
         o.shape = "mesh";
         o.pose << 0.0, 0.3, 0.5, 1.0, 0.0, 0.0, 0.0;
         o.vertices = Eigen::MatrixXd::Zero(4, 3);
         o.vertices.col(0) << 0.0, 0.1, 0.0, 0.1;
         o.vertices.col(1) << 0.0, 0.0, 0.1, 0.1;
         o.faces.resize(2, 3);
         o.faces << 0, 1, 2, 1, 3, 7;  // an index past the vertices, too
         r.world.obstacles.push_back(o);
       }},
  };
  for (const auto& [what, edit] : edits) {
    INFO(what);
    ResultFile file = testing::pickAndPlace(0.0).result;
    edit(file);
    const crosscheck::Report report = crosscheck::crosscheckResult(file);
    CHECK_FALSE(report.ok());
    CHECK_FALSE(crosscheck::formatReport(report).empty());
  }
}
