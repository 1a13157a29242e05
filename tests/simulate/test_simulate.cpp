// The plan replayed in MuJoCo: a benchmark plan holds up under physics; a cube released above
// the table falls; a cube put down half over the table's edge topples; the torque check and the
// inertia requirement.
#include <Eigen/Geometry>
#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <regex>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/io/result_file.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/run/run.hpp"
#include "dcgplan/scenario/loader.hpp"
#include "dcgplan/simulate/simulate.hpp"
#include "temp_dir.hpp"

using namespace dcgplan;

namespace {

// Benchmark 1's plan (a grasp, a hand-over, a placement) as `dcgplan run` writes it, read back
// from its file; one thread and a fixed seed, so that it is the same plan on every machine.
const ResultFile& benchmark1Plan() {
  static const ResultFile plan = [] {
    run::RunChoices choices;
    choices.seed = 1;
    choices.threads = 1;
    choices.time_limit = 600.0;  // only ends a search gone wrong: the plan is the same at any speed (sanitizers)
    const run::Run prepared(loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / "benchmark1.yaml"),
                            choices);
    run::RunOutcome outcome = prepared.solve({}, "test");
    REQUIRE(outcome.status == planning::PlannerStatus::kSolved);
    TempDir dir;
    writeResultFile(dir.path() / "plan.h5", outcome.result);
    return readResultFile(dir.path() / "plan.h5");
  }();
  return plan;
}

simulate::Report simulated(const ResultFile& file, double settle = 1.0, bool record = false) {
  simulate::Options options;
  options.settle = settle;
  options.record = record;
  return simulate::Simulation(file, options).run();
}

bool grasps(const ResultFile& file, std::int32_t mode) {
  return file.modes.support[static_cast<std::size_t>(mode)] != "table" &&
         file.modes.support[static_cast<std::size_t>(mode)] != "belt";
}

// The last sample at which the plan switches from a grasp to a placement (the put-down).
Eigen::Index lastRelease(const ResultFile& file) {
  const TrajectoryData& tr = file.trajectory;
  for (Eigen::Index k = static_cast<Eigen::Index>(tr.size()) - 1; k > 0; --k)
    if (grasps(file, tr.mode[static_cast<std::size_t>(k - 1)]) && !grasps(file, tr.mode[static_cast<std::size_t>(k)]))
      return k;
  return -1;
}

// The plan cut after sample `last` (inclusive).
ResultFile cutAfter(const ResultFile& file, Eigen::Index last) {
  ResultFile out = file;
  TrajectoryData& tr = out.trajectory;
  const Eigen::Index n = last + 1;
  tr.t.conservativeResize(n);
  tr.q.conservativeResize(n, Eigen::NoChange);
  tr.qd.conservativeResize(n, Eigen::NoChange);
  tr.u.conservativeResize(n, Eigen::NoChange);
  tr.object_pose.conservativeResize(n, Eigen::NoChange);
  tr.object_twist.conservativeResize(n, Eigen::NoChange);
  tr.mode.resize(static_cast<std::size_t>(n));
  return out;
}

}  // namespace

TEST_CASE(
    "benchmark 1's plan holds up in MuJoCo: the cube ends in the goal, torques within the limits, the tool within 5 "
    "mm") {
  const ResultFile& plan = benchmark1Plan();
  const simulate::Report report = simulated(plan, 1.0, true);
  INFO(simulate::reportText(report, "benchmark1"));
  CHECK(report.goal_reached);
  CHECK(report.ok());
  CHECK(report.max_torque_ratio > 0.0);  // the arms carry their own weight
  CHECK(report.max_torque_ratio <= 1.0);
  CHECK(report.max_tracking_error_m <= 0.005);
  CHECK(report.contacts.empty());
  CHECK(report.final_object_error_m < 0.01);
  CHECK(report.simulated_s == Approx(report.plan_duration_s + 1.0));
  REQUIRE(report.robots.size() == 2);
  CHECK(report.robots[0].joints.size() == 7);
  // The grasps the plan makes: A picks up, B takes over; every one engaged.
  REQUIRE(report.grasps.size() >= 2);
  for (const simulate::GraspEvent& g : report.grasps) CHECK(g.engaged);

  // The simulated trajectory, in the result format: the tool (our own kinematics on the simulated
  // joints) stays where the weld holds the cube, as the plan has it, so MuJoCo's model of the
  // arm is our URDF's and the weld keeps the relative pose it was made with.
  REQUIRE(report.trajectory);
  const TrajectoryData& sim = report.trajectory->trajectory;
  const TrajectoryData& tr = plan.trajectory;
  CHECK(sim.size() == tr.size() + static_cast<std::size_t>(std::lround(1.0 / (tr.t[1] - tr.t[0]))));
  CHECK(sim.joint_names == tr.joint_names);
  std::vector<std::unique_ptr<kinematics::KinematicModel>> models;
  for (const RobotWorldData& rw : plan.world.robots) {
    kinematics::ModelOptions mo;
    for (std::size_t i = 0; i < rw.locked_joints.size(); ++i)
      mo.locked_joints[rw.locked_joints[i]] = rw.locked_values[static_cast<Eigen::Index>(i)];
    models.push_back(std::make_unique<kinematics::KinematicModel>(
        kinematics::KinematicModel::fromUrdfString(rw.urdf, std::filesystem::path(rw.urdf_path).parent_path(), mo)));
  }
  const auto toolToCube = [&](const TrajectoryData& t, Eigen::Index k, int robot) {
    const kinematics::KinematicModel& m = *models[static_cast<std::size_t>(robot)];
    kinematics::KinematicData data(m);
    kinematics::forwardKinematics(m, data, t.q.row(k).segment(robot * 7, 7).transpose(),
                                  fromPoseVector(plan.world.robots[static_cast<std::size_t>(robot)].base_pose));
    const Pose tool = data.link_pose[static_cast<std::size_t>(
        m.linkIndex(plan.world.robots[static_cast<std::size_t>(robot)].tool_link))];
    return Eigen::Vector3d(tool.inverse() * t.object_pose.row(k).head<3>().transpose());
  };
  int held_samples = 0;
  double worst = 0.0;
  for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(tr.size()); ++k) {
    const std::string& support = plan.modes.support[static_cast<std::size_t>(tr.mode[static_cast<std::size_t>(k)])];
    const int robot = support == "A" ? 0 : support == "B" ? 1 : -1;
    if (robot < 0) continue;
    ++held_samples;
    worst = std::max(worst, (toolToCube(sim, k, robot) - toolToCube(tr, k, robot)).norm());
  }
  CHECK(held_samples > 50);
  CHECK(worst < 0.003);
}

TEST_CASE("the controller knows the held cube's mass: a 5 kg cube is carried within a millimetre") {
  ResultFile heavy = benchmark1Plan();
  heavy.world.object_mass = 5.0;
  const simulate::Report report = simulated(heavy, 0.5);
  INFO(simulate::reportText(report, "5 kg cube"));
  CHECK(report.goal_reached);
  CHECK(report.max_tracking_error_m < 0.001);
  // Heavier than the 0.2 kg the plan was made for: the holder's shoulder works harder.
  CHECK(report.robots[0].max_torque_ratio > simulated(benchmark1Plan(), 0.5).robots[0].max_torque_ratio + 0.05);
}

TEST_CASE("physics disagrees with a plan that lets the cube go 5 cm above the table: it falls") {
  const ResultFile& plan = benchmark1Plan();
  const Eigen::Index release = lastRelease(plan);
  REQUIRE(release > 0);
  const TrajectoryData& tr = plan.trajectory;
  const double rest_z = tr.object_pose(release, 2);
  // The sample of the last carry where the cube is 5 cm above where it is put down.
  Eigen::Index drop = -1;
  for (Eigen::Index k = release - 1; k > 0 && grasps(plan, tr.mode[static_cast<std::size_t>(k)]); --k)
    if (tr.object_pose(k, 2) >= rest_z + 0.05) {
      drop = k;
      break;
    }
  REQUIRE(drop > 0);
  // The plan cut there, its last sample in the placement mode: the gripper lets go mid-air.
  ResultFile edited = cutAfter(plan, drop);
  edited.trajectory.mode.back() = tr.mode[static_cast<std::size_t>(release)];
  const double release_z = edited.trajectory.object_pose(drop, 2);
  const simulate::Report report = simulated(edited);
  INFO(simulate::reportText(report, "dropped"));
  REQUIRE(!report.grasps.empty());
  CHECK(report.grasps.back().kind == "release");
  CHECK(report.final_object_pose[2] < release_z - 0.04);               // it fell
  CHECK(report.final_object_pose[2] == Approx(rest_z).margin(0.003));  // onto the table
  CHECK(report.final_object_error_m > 0.04);                           // not where the plan leaves it
  // The unedited plan leaves it where the plan does (the same measure, the same code).
  CHECK(simulated(plan).final_object_error_m < 0.01);
}

TEST_CASE("physics disagrees with a plan that puts the cube down half over the table's edge: it topples") {
  const ResultFile& plan = benchmark1Plan();
  const Eigen::Index release = lastRelease(plan);
  REQUIRE(release > 0);
  const double x = plan.trajectory.object_pose(release, 0);
  ResultFile edited = plan;
  // The table ends 5 mm short of the cube's centre where the plan puts it down (its other edge
  // where it was): the cube's centre of mass is over the void.
  SurfaceWorldData* table = nullptr;
  for (SurfaceWorldData& s : edited.world.surfaces)
    if (s.name == "table") table = &s;
  REQUIRE(table);
  const double low = table->pose[0] - table->extent.x() / 2, high = x - 0.005;
  REQUIRE(high > plan.trajectory.object_pose(0, 0) + 0.1);  // the cube's start stays on it
  table->pose[0] = (low + high) / 2;
  table->extent.x() = high - low;
  const simulate::Report report = simulated(edited);
  INFO(simulate::reportText(report, "over the edge"));
  CHECK_FALSE(report.goal_reached);
  CHECK_FALSE(report.ok());
  CHECK(std::find(report.failures.begin(), report.failures.end(), "goal") != report.failures.end());
  // Tipped over the edge: fallen below the table, or at a tilt (the plan ends with the gripper
  // still open around the cube, and its finger catches it: about 9 degrees).
  CHECK((report.final_object_pose[2] < -0.05 || report.final_tilt_rad > 0.08));
  // The same plan on the whole table ends in the goal, flat.
  const simulate::Report whole = simulated(plan);
  CHECK(whole.goal_reached);
  CHECK(whole.final_tilt_rad < 0.01);
}

TEST_CASE(
    "a moving surface carries what rests on it by friction: a table that moves takes the cube away from the grasp") {
  const ResultFile& plan = benchmark1Plan();
  ResultFile moving = plan;
  for (SurfaceWorldData& s : moving.world.surfaces)
    if (s.name == "table") s.velocity = Eigen::Vector3d(0.0, 0.05, 0.0);
  const Eigen::Index first_grasp = [&] {
    for (Eigen::Index k = 0; k < static_cast<Eigen::Index>(plan.trajectory.size()); ++k)
      if (grasps(plan, plan.trajectory.mode[static_cast<std::size_t>(k)])) return k;
    return Eigen::Index{-1};
  }();
  REQUIRE(first_grasp > 0);
  const double carried = 0.05 * (plan.trajectory.t[first_grasp] - plan.trajectory.t[0]);
  REQUIRE(carried > 0.03);
  SECTION("with friction the cube rides along, and the gripper closes where it was") {
    const simulate::Report report = simulated(moving, 0.2, true);
    INFO(simulate::reportText(report, "moving table"));
    // Before the gripper arrives (it comes down where the plan has the cube, and its finger
    // meets the cube there), the cube moves with the table.
    const TrajectoryData& sim = report.trajectory->trajectory;
    const Eigen::Index before = first_grasp / 2;
    CHECK(sim.object_pose(before, 1) - sim.object_pose(0, 1) ==
          Approx(0.05 * (sim.t[before] - sim.t[0])).margin(0.002));
    CHECK(sim.object_twist(before, 1) == Approx(0.05).margin(0.002));
    REQUIRE(!report.grasps.empty());
    CHECK(report.grasps.front().kind == "grasp");
    CHECK(report.grasps.front().offset_m > 0.02);
    CHECK_FALSE(report.grasps.front().engaged);
    CHECK(std::find(report.failures.begin(), report.failures.end(), "grasp") != report.failures.end());
    CHECK_FALSE(report.goal_reached);
  }
  SECTION("with little friction the table slides under it") {
    moving.world.object_friction = 0.001;  // 1 cm/s^2: the cube barely picks up speed
    const simulate::Report report = simulated(moving, 0.2);
    INFO(simulate::reportText(report, "slippery cube"));
    CHECK(report.max_slip_speed_mps > 0.04);
    CHECK(std::find(report.failures.begin(), report.failures.end(), "slip") != report.failures.end());
    CHECK(report.grasps.front().offset_m < 0.01);  // it stayed about where the plan grasps it
  }
}

TEST_CASE("MuJoCo's phantom box-box contact is dropped: a cube at rest stays at rest") {
  // The last state of a benchmark 2 plan (seed 10, two threads) in which MuJoCo 2.2.2's box-box
  // collider, after 0.9 s of rest, reported a contact 1.45 m deep between the cube and the table
  // and flung the cube into the gripper; here in benchmark 1's world (the same table and arms),
  // the plan made of that state alone.
  ResultFile rest = benchmark1Plan();
  TrajectoryData& tr = rest.trajectory;
  tr.resize(2, 14);
  tr.t << 0.0, 0.01;
  const double q[14] = {1.4018272185434104,  1.4705199358101038,  -1.4265371614363376, 1.2028590713814238,
                        -0.9709391094914085, 0.10832918989919711, 0.2474778495752759,  -1.9502381130707196,
                        -1.1892963000995007, -2.5510205396016725, 1.5504470967987294,  2.2148015799838734,
                        -0.7025465362976,    2.6630004473437308};
  const double pose[7] = {0.5361287943789476, 0.5664606534260093,    0.03, -4.201305509823823e-18, 0.2150285272817712,
                          0.976607767967792,  -5.089572858685522e-17};
  for (int k = 0; k < 2; ++k) {
    for (int j = 0; j < 14; ++j) tr.q(k, j) = q[j];
    for (int i = 0; i < 7; ++i) tr.object_pose(k, i) = pose[i];
  }
  tr.qd.setZero();
  tr.u.setZero();
  const auto table_z = std::find(rest.modes.name.begin(), rest.modes.name.end(), "table:+z");
  REQUIRE(table_z != rest.modes.name.end());
  tr.mode.assign(2, static_cast<std::int32_t>(table_z - rest.modes.name.begin()));
  simulate::Options options;
  options.settle = 2.0;
  const simulate::Report kept = simulate::Simulation(rest, options).run();
  INFO(simulate::reportText(kept, "at rest"));
  CHECK(kept.phantom_contacts_dropped > 0);
  CHECK(kept.final_object_error_m < 0.001);
  CHECK(kept.contacts.empty());
  options.drop_phantom_contacts = false;
  const simulate::Report flung = simulate::Simulation(rest, options).run();
  INFO(simulate::reportText(flung, "at rest, MuJoCo's contacts as they come"));
  CHECK(flung.phantom_contacts_dropped == 0);
  CHECK(flung.final_object_error_m > 0.005);
}

TEST_CASE(
    "torques beyond the effort limits fail the check, a robot without inertias is refused by name, a mimic joint "
    "follows") {
  const ResultFile& plan = benchmark1Plan();
  SECTION("weak motors: the same plan needs more than they give") {
    ResultFile weak = plan;
    weak.world.robots[0].effort_limit.setConstant(5.0);  // as limits.effort: 5 stores them
    const simulate::Report report = simulated(weak, 0.2);
    CHECK(report.robots[0].max_torque_ratio > 1.0);
    CHECK(report.robots[1].max_torque_ratio <= 1.0);
    CHECK(std::find(report.failures.begin(), report.failures.end(), "torque") != report.failures.end());
    CHECK_FALSE(report.ok());
  }
  SECTION("a file without stored effort limits: the URDF's") {
    ResultFile old = plan;
    for (RobotWorldData& r : old.world.robots) r.effort_limit.resize(0);
    old.world.robots[0].urdf =
        std::regex_replace(old.world.robots[0].urdf, std::regex("effort=\"[0-9.]+\""), "effort=\"5\"");
    const simulate::Report report = simulated(old, 0.2);
    CHECK(report.robots[0].joints[0].limit == 5.0);
    CHECK(report.robots[1].joints[0].limit == 320.0);
    CHECK(report.robots[0].max_torque_ratio > 1.0);
  }
  SECTION("no <inertial>") {
    ResultFile massless = plan;
    massless.world.robots[1].urdf =
        std::regex_replace(massless.world.robots[1].urdf, std::regex("<inertial>[\\s\\S]*?</inertial>"), "");
    try {
      simulate::Simulation simulation(massless, {});
      FAIL("a robot without inertias was accepted");
    } catch (const InputError& e) {
      CHECK_THAT(e.diagnostics().front().message, Catch::Contains("robot B") && Catch::Contains("lacks <inertial>"));
    }
  }
  SECTION("a mimic joint: no motor of its own, an equality holds it to the joint it follows") {
    ResultFile mimic = plan;
    mimic.world.robots[0].urdf =
        std::regex_replace(mimic.world.robots[0].urdf, std::regex("<joint name=\"finger_left_mount\" type=\"fixed\">"),
                           "<joint name=\"finger_left_mount\" type=\"prismatic\"><axis xyz=\"1 0 0\"/><limit "
                           "lower=\"-1\" upper=\"1\" effort=\"10\" "
                           "velocity=\"1\"/><mimic joint=\"joint_7\" multiplier=\"0.01\" offset=\"0.002\"/>");
    REQUIRE(mimic.world.robots[0].urdf != plan.world.robots[0].urdf);
    simulate::Simulation simulation(mimic, {});
    CHECK_THAT(simulation.mjcf(),
               Catch::Contains("<joint name=\"mimic/A/finger_left_mount\" joint1=\"A/finger_left_mount\" "
                               "joint2=\"A/joint_7\" polycoef=\"0.002 0.01 0 0 0\"/>"));
    CHECK_THAT(simulation.mjcf(), !Catch::Contains("<motor name=\"A/finger_left_mount\""));
    const simulate::Report report = simulation.run();
    INFO(simulate::reportText(report, "mimic"));
    CHECK(report.ok());
    CHECK(report.max_tracking_error_m <= 0.005);
  }
  SECTION("no trajectory") {
    ResultFile empty = plan;
    empty.trajectory = {};
    CHECK_THROWS_AS(simulate::Simulation(empty, {}), InputError);
  }
}
