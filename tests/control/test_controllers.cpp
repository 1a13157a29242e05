#include <catch2/catch.hpp>
#include <limits>
#include <random>

#include "allocation_counter.hpp"
#include "dcgplan/control/controller.hpp"
#include "dcgplan/control/inverse_kinematics.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/kinematics/dynamics.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;
using namespace dcgplan::control;

namespace {

Scenario benchmark(int k) {
  return loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" /
                      ("benchmark" + std::to_string(k) + ".yaml"));
}

Pose toolPose(const System& system, int robot, const Eigen::VectorXd& q) {
  const RobotSystem& r = system.robot(robot);
  kinematics::KinematicData data(*r.model);
  kinematics::forwardKinematics(*r.model, data, q.segment(r.offset, r.nq), r.spec->base_pose);
  return data.link_pose[static_cast<std::size_t>(r.tool_link)];
}

// Every sample of a segment within the position, velocity and acceleration limits.
void checkLimits(const System& system, const std::vector<Sample>& samples) {
  for (const Sample& s : samples) {
    CHECK((s.q.array() >= system.positionLower().array()).all());
    CHECK((s.q.array() <= system.positionUpper().array()).all());
    CHECK((s.qd.cwiseAbs().array() <= system.velocityLimit().array() * (1 + 1e-9)).all());
    CHECK((s.u.cwiseAbs().array() <= system.accelerationLimit().array() * (1 + 1e-9)).all());
  }
}

Eigen::VectorXd ikTarget(const System& system, const Eigen::VectorXd& q, int robot, const Eigen::Vector3d& position,
                         const Eigen::Vector3d& approach) {
  const RobotSystem& r = system.robot(robot);
  kinematics::KinematicData data(*r.model);
  Eigen::VectorXd joints = q.segment(r.offset, r.nq);
  IkTarget target{position, approach};
  REQUIRE(solveIk(r, data, target, joints));
  Eigen::VectorXd result = q;
  result.segment(r.offset, r.nq) = joints;
  return result;
}

// Smallest signed distance over the samples between bodies the controllers must keep apart
// (all candidate pairs but the cube with the gripper holding it and with the surface it rests on).
double smallestDistance(const System& system, const std::vector<Sample>& samples) {
  geometry::CollisionScene scene(system.sceneDescription());
  system.placeStaticBodies(scene);
  std::vector<kinematics::KinematicData> data;
  for (const RobotSystem& r : system.robots()) data.emplace_back(*r.model);
  std::vector<geometry::PairDistance> pairs(scene.maxPairs());
  double smallest = std::numeric_limits<double>::infinity();
  for (const Sample& sample : samples) {
    for (std::size_t r = 0; r < data.size(); ++r) {
      const RobotSystem& robot = system.robots()[r];
      kinematics::forwardKinematics(*robot.model, data[r], sample.q.segment(robot.offset, robot.nq),
                                    robot.spec->base_pose);
      geometry::setRobotPoses(scene, robot.bodies, data[r]);
    }
    scene.setPose(system.objectBody(), fromPoseVector(sample.object_pose));
    std::vector<geometry::BodyPair> excluded;
    const int holder = system.robotOfMode(sample.mode);
    if (holder >= 0)
      geometry::appendHeldObjectPairs(system.robot(holder).gripper, system.objectBody(), excluded);
    else {
      const geometry::BodyId a = system.objectBody(), b = system.surfaceBody(system.surfaceOfMode(sample.mode));
      excluded.push_back(a < b ? geometry::BodyPair{a, b} : geometry::BodyPair{b, a});
    }
    const std::size_t n = scene.computeDistances({1.0, excluded}, pairs);
    for (std::size_t i = 0; i < n; ++i) smallest = std::min(smallest, pairs[i].result.distance);
  }
  return smallest;
}

// Tool frame in the object's frame must be one of the grasp frames of `face`, within 1 mm / 0.5 deg.
void checkGraspPose(const Pose& tool, const Pose& object, int face) {
  const BoxShape box(Eigen::Vector3d::Constant(0.06));  // the face numbering
  const Pose relative = object.inverse() * tool;
  CHECK(relative.translation().norm() < 1e-3);
  const Eigen::Vector3d approach = relative.linear().col(2);
  CHECK(approach.dot(-box.faceNormal(face)) > std::cos(0.0087));
  const Eigen::Vector3d closing = relative.linear().col(0);
  CHECK(closing.cwiseAbs().maxCoeff() > std::cos(0.0087));
}

struct GraspedState {
  State state;
  std::vector<Sample> samples;
};

GraspedState graspFromTable(const System& system, Worker& worker, int face) {
  const State start = startState(system);
  REQUIRE(checkStartState(system, worker, start).empty());
  const int mode = system.graph().find("A", face);
  const SimulationResult grasp = simulateController(system, worker, start, Controller::transition(mode));
  INFO("grasp outcome " << outcomeName(grasp.outcome) << " after " << grasp.samples.size() << " steps");
  REQUIRE(grasp.outcome == Outcome::kSwitched);
  REQUIRE(grasp.final_state.mode == mode);
  return {grasp.final_state, grasp.samples};
}

// A grasps the cube from the table with its palm on +z, then carries it to (-0.3, 0.45, 0.2) with
// the gripper tilted `degrees` from pointing down: the state a placement test starts from.
State carriedTilted(const System& system, Worker& worker, double degrees) {
  const GraspedState grasped = graspFromTable(system, worker, 4);  // A's palm on +z: -z faces the approach
  const double tilt = degrees * M_PI / 180.0;
  const Eigen::VectorXd target =
      ikTarget(system, grasped.state.q, 0, {-0.3, 0.45, 0.2}, {std::sin(tilt), 0.0, -std::cos(tilt)});
  const SimulationResult carry = simulateController(system, worker, grasped.state, Controller::random(target));
  REQUIRE(carry.outcome == Outcome::kConverged);
  return carry.final_state;
}

}  // namespace

TEST_CASE("benchmark 1: grasping the cube from the table switches with < 1 mm / 0.5 deg error") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  Worker worker(system);
  const GraspedState grasped = graspFromTable(system, worker, 4);
  checkGraspPose(toolPose(system, 0, grasped.state.q), grasped.state.object_pose, 4);
  checkLimits(system, grasped.samples);
  // Until the switch the cube rests where it started.
  for (const Sample& s : grasped.samples) {
    CHECK(s.mode == system.startMode());
    CHECK(fromPoseVector(s.object_pose).isApprox(scenario.object.start_pose, 1e-12));
  }
  // The approach ends along the approach axis: over the last 5 cm the tool moves straight down.
  const Eigen::Vector3d cube = scenario.object.start_pose.translation();
  for (const Sample& s : grasped.samples) {
    const Eigen::Vector3d p = toolPose(system, 0, s.q).translation();
    if (p.z() - cube.z() < 0.05) CHECK((p - cube).head<2>().norm() < 2e-3);
  }
}

TEST_CASE("benchmark 1: hand-over from A to B keeps every constraint and the cube in A's gripper") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  Worker worker(system);
  const GraspedState grasped = graspFromTable(system, worker, 4);  // A's palm on +z

  // Carry the cube to the middle, 0.45 m high, gripper pointing down.
  const Eigen::VectorXd target = ikTarget(system, grasped.state.q, 0, {0.0, 0.4, 0.45}, -Eigen::Vector3d::UnitZ());
  const SimulationResult carry = simulateController(system, worker, grasped.state, Controller::random(target));
  INFO("carry outcome " << outcomeName(carry.outcome));
  REQUIRE(carry.outcome == Outcome::kConverged);
  checkLimits(system, carry.samples);
  for (const Sample& s : carry.samples) {  // the cube follows A's tool exactly
    const Pose expected = toolPose(system, 0, s.q) * grasped.state.grasp;
    CHECK((fromPoseVector(s.object_pose).translation() - expected.translation()).norm() < 1e-12);
  }

  const int handed = system.graph().find("B", 5);  // B's palm under the cube
  const SimulationResult handover =
      simulateController(system, worker, carry.final_state, Controller::transition(handed));
  INFO("hand-over outcome " << outcomeName(handover.outcome) << " after " << handover.samples.size() << " steps");
  REQUIRE(handover.outcome == Outcome::kSwitched);
  checkLimits(system, handover.samples);
  const Pose grasp_a = grasped.state.grasp;
  for (const Sample& s : handover.samples) {
    CHECK(s.mode == grasped.state.mode);
    const Pose expected = toolPose(system, 0, s.q) * grasp_a;
    CHECK((fromPoseVector(s.object_pose).translation() - expected.translation()).norm() < 1e-12);
  }
  checkGraspPose(toolPose(system, 1, handover.final_state.q), handover.final_state.object_pose, 5);
  CHECK(handover.final_state.mode == handed);
  // No collision along the way (the tolerance of dcgplan verify: -1 mm; the cube lifts off the
  // table at distance 0).
  for (const std::vector<Sample>* segment : {&grasped.samples, &carry.samples, &handover.samples})
    CHECK(smallestDistance(system, *segment) >= -1e-3);
}

TEST_CASE("placing a grasped cube on the table ends at rest within 0.5 mm / 0.5 deg") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  Worker worker(system);
  const GraspedState grasped = graspFromTable(system, worker, 4);
  const Eigen::VectorXd target = ikTarget(system, grasped.state.q, 0, {-0.25, 0.5, 0.12}, -Eigen::Vector3d::UnitZ());
  const SimulationResult carry = simulateController(system, worker, grasped.state, Controller::random(target));
  REQUIRE(carry.outcome == Outcome::kConverged);
  const int placed = system.graph().find("table", 5);
  const SimulationResult place = simulateController(system, worker, carry.final_state, Controller::transition(placed));
  INFO("placement outcome " << outcomeName(place.outcome) << " after " << place.samples.size() << " steps");
  REQUIRE(place.outcome == Outcome::kSwitched);
  checkLimits(system, place.samples);
  const State& s = place.final_state;
  CHECK(s.mode == placed);
  // Resting: centre half an edge above the table, -z face down, at rest.
  const Pose& cube = s.object_pose;
  const Pose& before = fromPoseVector(place.samples.back().object_pose);
  CHECK(std::abs(before.translation().z() - 0.03) < 5e-4);  // already there before the switch
  CHECK(std::abs(cube.translation().z() - 0.03) < 1e-12);
  CHECK(std::acos(std::min(1.0, cube.linear().col(2).dot(Eigen::Vector3d::UnitZ()))) < 0.0087);
  CHECK(place.samples.back().object_twist.head<3>().norm() < 1e-3);
  CHECK(s.object_twist.norm() == 0.0);
  CHECK((cube.translation() - carry.final_state.object_pose.translation()).head<2>().norm() < 2e-3);  // straight down
}

TEST_CASE("a placement corrects a tilt of 70 degrees, a face that points up is refused at once") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  Worker worker(system);
  const State carried = carriedTilted(system, worker, 70.0);
  const Eigen::Vector3d down_face = carried.object_pose.linear() * system.object().faceNormal(5);
  CHECK(std::acos(-down_face.z()) == Approx(70.0 * M_PI / 180.0).margin(0.02));

  const int placed = system.graph().find("table", 5);
  const SimulationResult place = simulateController(system, worker, carried, Controller::transition(placed));
  INFO("placement outcome " << outcomeName(place.outcome) << " after " << place.samples.size() << " steps");
  REQUIRE(place.outcome == Outcome::kSwitched);
  checkLimits(system, place.samples);
  CHECK(smallestDistance(system, place.samples) >= -1e-3);
  const Pose& cube = place.final_state.object_pose;
  CHECK(std::abs(cube.translation().z() - 0.03) < 1e-12);
  CHECK(std::acos(std::min(1.0, cube.linear().col(2).dot(Eigen::Vector3d::UnitZ()))) < 0.0087);

  // The palm's face, +z, points up while the gripper points down: a placement on it is hopeless.
  const SimulationResult upside_down =
      simulateController(system, worker, carried, Controller::transition(system.graph().find("table", 4)));
  CHECK(upside_down.outcome == Outcome::kHopeless);
  CHECK(upside_down.samples.empty());
}

TEST_CASE("a placement whose cube drifts past the surface's edge fails as object_lost, not put down in mid-air") {
  // The placement of the tilt test above moves the cube's centre from (-0.30, 0.45) to about
  // (-0.40, 0.37) while it turns the cube. With the table's edge at y = 0.40 the placement starts
  // with room for the cube (5 cm) but would end with its centre beyond the edge.
  Scenario scenario = benchmark(1);
  for (SurfaceSpec& surface : scenario.surfaces) {
    if (surface.name != "table") continue;
    surface.pose.translation().y() = 0.8;
    surface.extent.y() = 0.8;  // y from 0.40 to 1.20
  }
  const System system(scenario);
  Worker worker(system);
  const State carried = carriedTilted(system, worker, 70.0);
  const SurfaceSpec& table = *system.scenario().findSurface("table");
  REQUIRE(table.isOver(carried.object_pose.translation(), system.scenario().object.placementRoom()));

  const SimulationResult place =
      simulateController(system, worker, carried, Controller::transition(system.graph().find("table", 5)));
  INFO("placement outcome " << outcomeName(place.outcome) << " after " << place.samples.size() << " steps");
  CHECK(place.outcome == Outcome::kObjectLost);
  CHECK_FALSE(place.final_state.mode == system.graph().find("table", 5));
  REQUIRE_FALSE(place.samples.empty());
  // It ended where the cube had come down beside the table.
  const Eigen::Vector3d last = fromPoseVector(place.samples.back().object_pose).translation();
  CHECK(last.y() < 0.40 + 0.01);
  CHECK(last.z() < 0.03 + 0.001);
}

// A fail-fast rule: with it the transition `run(fail_fast)` ends at once as `refusal`; without it
// the same transition runs and still never switches.
template <typename Run>
void checkRefusedAtOnce(const Run& run, Outcome refusal) {
  const SimulationResult refused = run(true);
  CHECK(refused.outcome == refusal);
  CHECK(refused.samples.empty());
  const SimulationResult tried = run(false);
  INFO("without fail-fast: " << outcomeName(tried.outcome) << " after " << tried.samples.size() << " steps");
  CHECK(tried.outcome != Outcome::kSwitched);
  CHECK(!tried.samples.empty());
}

TEST_CASE(
    "a placement that would put the hand into the table is refused at once, without fail-fast it never switches") {
  // A's palm on +z, tilted 45 degrees: a side face that the fingers leave free can face down, but
  // the hand, wider than the cube, reaches past that face's plane.
  auto placeOnSide = [](bool fail_fast) {
    Scenario scenario = benchmark(1);
    scenario.controller.fail_fast = fail_fast;
    const System system(scenario);
    Worker worker(system);
    const State carried = carriedTilted(system, worker, 45.0);
    int palm_face = 0, closing_axis = 0;
    graspFaces(carried.grasp, system.robot(0).grasps, palm_face, closing_axis);
    REQUIRE(system.object().axisOfFace(palm_face) == 2);
    const int side_axis =
        3 - system.object().axisOfFace(palm_face) - closing_axis;  // neither the palm's nor the fingers'
    int face = 2 * side_axis;
    auto downward = [&](int f) { return -(carried.object_pose.linear() * system.object().faceNormal(f)).z(); };
    if (downward(face + 1) > downward(face)) face += 1;
    REQUIRE(downward(face) > 0.5);  // facing down within 60 degrees: the tilt rule lets it through
    return simulateController(system, worker, carried, Controller::transition(system.graph().find("table", face)));
  };
  checkRefusedAtOnce(placeOnSide, Outcome::kHopeless);
}

TEST_CASE(
    "a grasp whose hand would reach into the table under the cube is refused at once, without fail-fast it never "
    "switches") {
  // A's palm on the cube's -y face: the fingers close along x, and link 7 (4.5 cm in radius, rigid
  // with the tool) lies behind the palm, lower than the 3 cm half-height of the resting cube.
  auto graspFromSide = [](bool fail_fast) {
    Scenario scenario = benchmark(1);
    scenario.controller.fail_fast = fail_fast;
    const System system(scenario);
    Worker worker(system);
    const State start = startState(system);
    return simulateController(system, worker, start, Controller::transition(system.graph().find("A", 3)));
  };
  checkRefusedAtOnce(graspFromSide, Outcome::kNoGrasp);

  // The rule itself: the same side grasp of a box twice as tall leaves the hand above the table,
  // and the grasp from above never reaches past the face the cube rests on.
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  const RobotSystem& arm = system.robot(0);
  const SurfaceSpec& table = scenario.surfaces[0];
  const Eigen::Vector3d on_table = scenario.object.start_pose.translation();
  constexpr int kMinusY = 3, kPlusZ = 4, kMinusZ = 5;
  const auto grasp = [&](int palm_face, const GripperGrasps& grasps) {
    const auto choice =
        chooseGrasp(palm_face, AxisSet::of(2), Eigen::Matrix3d::Identity(), Eigen::Matrix3d::Identity(), grasps);
    REQUIRE(choice.has_value());
    return toolInObject(*choice).inverse();
  };
  const ObjectShape& cube = system.object();
  CHECK(handReachesIntoSurface(arm.hand, cube, grasp(kMinusY, arm.grasps), kMinusZ, table, on_table));
  CHECK_FALSE(handReachesIntoSurface(arm.hand, cube, grasp(kPlusZ, arm.grasps), kMinusZ, table, on_table));
  const GripperGrasps tall(arm.hand, std::make_shared<BoxShape>(Eigen::Vector3d(0.06, 0.06, 0.12)));
  CHECK_FALSE(handReachesIntoSurface(arm.hand, tall.object(), grasp(kMinusY, tall), kMinusZ, table, on_table));
  // Beyond the table's edge the hand has room below the surface's plane.
  const Eigen::Vector3d at_edge(0.0, 1.2, 0.03);
  CHECK_FALSE(handReachesIntoSurface(arm.hand, cube, grasp(kMinusY, arm.grasps), kMinusZ, table, at_edge));
}

TEST_CASE("benchmark 5: grasping the cube from the moving belt") {
  const Scenario scenario = benchmark(5);
  const System system(scenario);
  Worker worker(system);
  const State start = startState(system);
  REQUIRE(checkStartState(system, worker, start).empty());
  // Move between two poses above the belt while it brings the cube into reach.
  const Eigen::VectorXd wait_a = ikTarget(system, start.q, 0, {-0.95, 0.55, 0.25}, -Eigen::Vector3d::UnitZ());
  const Eigen::VectorXd wait_b = ikTarget(system, start.q, 0, {-0.85, 0.45, 0.35}, -Eigen::Vector3d::UnitZ());
  const Eigen::Vector3d belt(0, -0.05, 0);
  SimulationResult waiting;
  waiting.final_state = start;
  for (int k = 0; waiting.final_state.object_pose.translation().y() > 0.7; ++k) {
    REQUIRE(k < 20);
    waiting = simulateController(system, worker, waiting.final_state, Controller::random(k % 2 ? wait_b : wait_a));
    REQUIRE(producesState(waiting.outcome));
    for (const Sample& s : waiting.samples) {  // the cube's motion is exactly the belt's
      const Eigen::Vector3d expected = scenario.object.start_pose.translation() + belt * s.t;
      CHECK((fromPoseVector(s.object_pose).translation() - expected).norm() < 1e-9);
      CHECK((s.object_twist.head<3>() - belt).norm() == 0.0);
    }
  }
  const int grasp_top = system.graph().find("A", 4);
  const SimulationResult grasp =
      simulateController(system, worker, waiting.final_state, Controller::transition(grasp_top));
  INFO("belt grasp outcome " << outcomeName(grasp.outcome) << " after " << grasp.samples.size() << " steps");
  REQUIRE(grasp.outcome == Outcome::kSwitched);
  checkLimits(system, grasp.samples);
  for (const Sample& s : grasp.samples) {
    const Eigen::Vector3d expected = scenario.object.start_pose.translation() + belt * s.t;
    CHECK((fromPoseVector(s.object_pose).translation() - expected).norm() < 1e-9);
  }
  // Relative velocity at the switch: the gripper moves with the belt.
  const State& s = grasp.final_state;
  const RobotSystem& a = system.robot(0);
  kinematics::KinematicData data(*a.model);
  kinematics::forwardKinematics(*a.model, data, s.q.segment(a.offset, a.nq), s.qd.segment(a.offset, a.nq),
                                a.spec->base_pose);
  const Vector6d tool_twist =
      kinematics::pointVelocity(*a.model, data, a.tool_link, Eigen::Vector3d::Zero(), kinematics::PointFrame::kLink);
  CHECK((tool_twist.head<3>() - belt).norm() < 1e-3);
}

TEST_CASE("benchmark 2: an arm driven towards a target behind the wall stops at the margin") {
  const Scenario scenario = benchmark(2);
  const System system(scenario);
  Worker worker(system);
  const State start = startState(system);
  // A target for A low on B's side of the wall: the straight joint-space path goes through it.
  const Eigen::VectorXd target = ikTarget(system, start.q, 0, {0.1, 0.35, 0.12}, -Eigen::Vector3d::UnitZ());
  const SimulationResult run = simulateController(system, worker, start, Controller::random(target));
  INFO("outcome " << outcomeName(run.outcome));
  CHECK(run.outcome != Outcome::kCollision);
  checkLimits(system, run.samples);
  geometry::CollisionScene scene(system.sceneDescription());
  const geometry::BodyId wall = system.obstacleBody(0);  // lower_wall
  system.placeStaticBodies(scene);
  const RobotSystem& a = system.robot(0);
  kinematics::KinematicData data(*a.model);
  double closest = 1e9;
  for (const Sample& s : run.samples) {
    kinematics::forwardKinematics(*a.model, data, s.q.segment(a.offset, a.nq), a.spec->base_pose);
    geometry::setRobotPoses(scene, a.bodies, data);
    for (geometry::BodyId body : a.bodies.bodies) closest = std::min(closest, scene.distance(body, wall).distance);
  }
  CHECK(closest >= scenario.controller.collision_margin - 1e-3);
  CHECK(closest < scenario.controller.collision_margin + 0.02);  // it did get close: the barrier acted
}

TEST_CASE(
    "a timed random motion moves at the limits to its target, the PD pull stops where its tail begins, both within "
    "every limit") {
  Scenario scenario = benchmark(1);
  const State start = [&] {
    const System system(scenario);
    return startState(system);
  }();
  const Eigen::VectorXd target = [&] {
    const System system(scenario);
    return ikTarget(system, start.q, 0, {-0.3, 0.3, 0.4}, -Eigen::Vector3d::UnitZ());
  }();
  auto motion = [&](RandomMotion kind, double max_error) {
    scenario.controller.random_motion = kind;
    scenario.controller.random_max_error = max_error;
    const System system(scenario);
    Worker worker(system);
    SimulationResult r = simulateController(system, worker, start, Controller::random(target));
    INFO("outcome " << outcomeName(r.outcome));
    REQUIRE(r.outcome == Outcome::kConverged);
    // The timed line ends at its target; the PD pull once every joint is within 0.05 rad of it.
    const double error = (r.final_state.q - target).cwiseAbs().maxCoeff();
    CHECK(error < (kind == RandomMotion::kTimed ? 0.01 : 0.05));
    if (kind == RandomMotion::kPd) CHECK(error > 0.01);
    checkLimits(system, r.samples);
    CHECK(smallestDistance(system, r.samples) > scenario.controller.collision_margin - 1e-3);
    double fastest = 0.0;  // the largest share of its velocity limit any joint reaches
    for (const Sample& s : r.samples)
      fastest = std::max(fastest, (s.qd.array() / system.velocityLimit().array()).abs().maxCoeff());
    return std::pair{r.samples.size(), fastest};
  };
  const auto [timed_steps, timed_fastest] = motion(RandomMotion::kTimed, 0.0);
  const auto [pd_steps, pd_fastest] = motion(RandomMotion::kPd, 0.25);
  const auto [free_steps, free_fastest] = motion(RandomMotion::kPd, 0.0);
  INFO("timed " << timed_steps << " steps, PD clamped " << pd_steps << ", PD unclamped " << free_steps);
  CHECK(timed_fastest > 0.85);  // the slowest joint's line runs at 90 % of its limit
  CHECK(timed_fastest < 0.95);
  CHECK(free_fastest > timed_fastest);  // unclamped, the pull runs a joint at its limit
  // Cut at 0.05 rad, the pull's exponential tail costs no more than the timed line's last part.
  CHECK(pd_steps < timed_steps);
  CHECK(free_steps <= pd_steps);
}

TEST_CASE("a random motion cut short stops where the whole motion was at that time, still moving") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  Worker worker(system);
  const State start = startState(system);
  const Eigen::VectorXd target = ikTarget(system, start.q, 0, {-0.3, 0.3, 0.4}, -Eigen::Vector3d::UnitZ());
  const SimulationResult whole = simulateController(system, worker, start, Controller::random(target));
  REQUIRE(whole.outcome == Outcome::kConverged);
  Controller cut = Controller::random(target);
  cut.duration = 0.3;
  const SimulationResult part = simulateController(system, worker, start, cut);
  CHECK(part.outcome == Outcome::kTimeout);
  REQUIRE(part.samples.size() == 30);  // 0.3 s of 10 ms steps
  CHECK(part.final_state.t == Approx(start.t + 0.3));
  // The same motion up to the cut: the whole one's state 30 steps in.
  const Sample& at_cut = whole.samples[30];
  CHECK(part.final_state.q == at_cut.q);
  CHECK(part.final_state.qd == at_cut.qd);
  CHECK(part.final_state.qd.norm() > 0.1);  // cut in motion, not at rest
}

TEST_CASE("simulation is deterministic: the same inputs give bit-identical segments") {
  const Scenario scenario = benchmark(3);
  const System system(scenario);
  Worker worker_a(system), worker_b(system);
  const State start = startState(system);
  const Controller grasp = Controller::transition(system.graph().find("A", 4));
  const SimulationResult first = simulateController(system, worker_a, start, grasp);
  simulateController(system, worker_a, start, Controller::transition(system.graph().find("A", 0)));  // other history
  const SimulationResult again = simulateController(system, worker_a, start, grasp);
  const SimulationResult other = simulateController(system, worker_b, start, grasp);
  for (const SimulationResult* r : {&again, &other}) {
    REQUIRE(r->samples.size() == first.samples.size());
    CHECK(r->outcome == first.outcome);
    for (std::size_t i = 0; i < first.samples.size(); ++i) {
      CHECK(r->samples[i].q == first.samples[i].q);
      CHECK(r->samples[i].u == first.samples[i].u);
      CHECK(r->samples[i].object_pose == first.samples[i].object_pose);
    }
  }
}

TEST_CASE("inverse kinematics reaches a pose above the table") {
  const Scenario scenario = benchmark(1);
  const System system(scenario);
  const RobotSystem& robot = system.robot(1);
  kinematics::KinematicData data(*robot.model);
  Eigen::VectorXd q = system.startConfiguration().segment(robot.offset, robot.nq);
  IkTarget target;
  target.position = Eigen::Vector3d(0.0, 0.4, 0.45);
  target.approach = Eigen::Vector3d::UnitZ();
  REQUIRE(solveIk(robot, data, target, q));
  kinematics::forwardKinematics(*robot.model, data, q, robot.spec->base_pose);
  const Pose& tool = data.link_pose[static_cast<std::size_t>(robot.tool_link)];
  CHECK((tool.translation() - target.position).norm() < 1e-3);
  CHECK(tool.linear().col(2).dot(target.approach) > std::cos(0.01));
  CHECK((q.array() >= robot.spec->position_lower.array()).all());
  CHECK((q.array() <= robot.spec->position_upper.array()).all());
}

TEST_CASE("a control step does not allocate: a controller's allocations do not grow with its length") {
  // Whatever a simulation allocates once (its state, its result) is the same for a short and a
  // long one; anything allocated per step would make the long one allocate more.
  const Scenario scenario = benchmark(3);
  REQUIRE(scenario.controller.torque_limits);  // the torque rows are among those that must not allocate
  const System system(scenario);
  Worker worker(system);
  const State start = startState(system);
  const Controller grasp = Controller::transition(system.graph().find("A", 4));
  const Eigen::VectorXd near = ikTarget(system, start.q, 0, {-0.5, 0.45, 0.35}, -Eigen::Vector3d::UnitZ());
  const Eigen::VectorXd far = ikTarget(system, start.q, 0, {-0.2, 0.3, 0.3}, -Eigen::Vector3d::UnitZ());
  simulateController(system, worker, start, grasp, false);  // warm-up: solvers and buffers sized
  simulateController(system, worker, start, Controller::random(far), false);
  auto allocationsOf = [&](const Controller& c, std::int64_t& steps) {
    const dcgplan::testing::AllocationCounter counter;
    const SimulationResult r = simulateController(system, worker, start, c, false);
    steps = r.statistics.control_steps;
    return counter.count();
  };
  std::int64_t short_steps = 0, long_steps = 0;
  const long short_run = allocationsOf(Controller::random(near), short_steps);
  const long long_run = allocationsOf(Controller::random(far), long_steps);
  INFO("short " << short_steps << " steps: " << short_run << ", long " << long_steps << " steps: " << long_run);
  REQUIRE(long_steps > short_steps + 30);
  CHECK(long_run == short_run);
  // The same grasp cut short by the horizon after an eighth and after half of its steps allocates
  // the same: its constraint models and their data are made once, when it starts.
  const SimulationResult whole = simulateController(system, worker, start, grasp, false);
  REQUIRE(whole.outcome == Outcome::kSwitched);
  const double grasp_duration = static_cast<double>(whole.statistics.control_steps) * scenario.controller.dt;
  auto cutGraspAllocations = [&](double horizon, std::int64_t& steps) {
    Scenario cut = scenario;
    cut.controller.horizon = horizon;
    const System cut_system(cut);
    Worker cut_worker(cut_system);
    simulateController(cut_system, cut_worker, start, grasp, false);  // warm-up
    const dcgplan::testing::AllocationCounter counter;
    const SimulationResult r = simulateController(cut_system, cut_worker, start, grasp, false);
    REQUIRE(r.outcome == Outcome::kTimeout);
    steps = r.statistics.control_steps;
    return counter.count();
  };
  std::int64_t early_steps = 0, late_steps = 0;
  const long early = cutGraspAllocations(grasp_duration / 8, early_steps);
  const long late = cutGraspAllocations(grasp_duration / 2, late_steps);
  INFO("grasp cut after " << early_steps << " steps: " << early << ", after " << late_steps << " steps: " << late);
  REQUIRE(late_steps >= early_steps + 40);
  CHECK(late == early);
}

// Each sample's joint torques, τ = M(q) u + h(q, q̇) (kinematics' own dynamics, no payload: the cube rests).
std::vector<Eigen::VectorXd> torquesOf(const System& system, const std::vector<Sample>& samples) {
  std::vector<Eigen::VectorXd> torques;
  for (const Sample& s : samples) {
    Eigen::VectorXd tau(system.numJoints());
    for (const RobotSystem& r : system.robots()) {
      kinematics::KinematicData kin(*r.model);
      kinematics::DynamicsData dyn(*r.model);
      kinematics::forwardKinematics(*r.model, kin, s.q.segment(r.offset, r.nq), s.qd.segment(r.offset, r.nq),
                                    r.spec->base_pose);
      kinematics::inverseDynamics(*r.model, kin, dyn, s.u.segment(r.offset, r.nq));
      tau.segment(r.offset, r.nq) = dyn.tau;
    }
    torques.push_back(tau);
  }
  return torques;
}

TEST_CASE("torque limits: the torque rows hold every joint within its effort limit, and bind where the limit is low") {
  // Effort limits a little above what gravity needs at the start: a random motion to a far target
  // needs more than that to accelerate, so the rows must bind.
  Scenario scenario = benchmark(3);
  REQUIRE(scenario.controller.torque_limits);
  const System probe(scenario);
  const State start = startState(probe);
  const Eigen::VectorXd far = ikTarget(probe, start.q, 0, {-0.2, 0.3, 0.3}, -Eigen::Vector3d::UnitZ());
  const std::vector<Eigen::VectorXd> at_rest =
      torquesOf(probe, {sampleOf(start, Eigen::VectorXd::Zero(probe.numJoints()))});
  for (std::size_t r = 0; r < scenario.robots.size(); ++r)
    scenario.robots[r].effort_limit =
        at_rest[0]
            .segment(probe.robot(static_cast<int>(r)).offset, probe.robot(static_cast<int>(r)).nq)
            .cwiseAbs()
            .array() +
        4.0;

  const auto run = [&](bool torque_limits) {
    Scenario s = scenario;
    s.controller.torque_limits = torque_limits;
    const System system(s);
    Worker worker(system);
    const SimulationResult result = simulateController(system, worker, start, Controller::random(far));
    REQUIRE(result.samples.size() > 50);
    double worst = 0.0;  // largest |τ| / τ_max
    for (const Eigen::VectorXd& tau : torquesOf(system, result.samples))
      for (std::size_t r = 0; r < s.robots.size(); ++r) {
        const RobotSystem& robot = system.robot(static_cast<int>(r));
        worst = std::max(
            worst,
            (tau.segment(robot.offset, robot.nq).cwiseAbs().array() / s.robots[r].effort_limit.array()).maxCoeff());
      }
    return worst;
  };
  const double limited = run(true);
  const double kept = 1.0 - scenario.controller.torque_margin;  // the rows keep the margin free
  REQUIRE(kept < 1.0);
  CHECK(limited <= kept + 1e-9);
  CHECK(limited >= kept - 1e-3);  // it binds
  CHECK(run(false) > 1.05);       // without the rows the same motion asks for more
}

TEST_CASE(
    "a configuration satisfies its mode exactly when every pair keeps its margin (checked against the scene's "
    "distances)") {
  const Scenario s = benchmark(2);  // the lower wall between the robots
  const System system(s);
  Worker worker(system);
  State start = startState(system);
  CHECK(satisfiesMode(system, worker, start));
  // Random configurations: those refused have a pair closer than the smallest margin or a joint
  // out of range; those accepted keep every pair at least the smallest margin apart. Both occur.
  std::mt19937_64 rng(5);
  int accepted = 0, refused = 0;
  for (int k = 0; k < 200; ++k) {
    State state = start;
    for (int i = 0; i < system.numJoints(); ++i)
      state.q[i] = std::uniform_real_distribution<double>(system.positionLower()[i], system.positionUpper()[i])(rng);
    Sample sample;
    sample.mode = state.mode;
    sample.q = state.q;
    sample.object_pose = toPoseVector(state.object_pose);
    const double smallest = smallestDistance(system, {sample});
    const bool ok = satisfiesMode(system, worker, state);
    if (ok) CHECK(smallest >= s.controller.gripper_object_margin);
    if (smallest >= s.controller.collision_margin) CHECK(ok);
    (ok ? accepted : refused) += 1;
  }
  CHECK(accepted > 10);
  CHECK(refused > 10);
  // Out of the joint limits.
  State beyond = start;
  beyond.q[1] = system.positionUpper()[1] + 0.01;
  CHECK_FALSE(satisfiesMode(system, worker, beyond));
}

double collisionMargin(const System& system) { return system.scenario().controller.collision_margin; }

TEST_CASE("a held cube under the table does not satisfy its mode even where it touches nothing") {
  const Scenario s = benchmark(1);
  const System system(s);
  Worker worker(system);
  const State held = graspFromTable(system, worker, 4).state;  // A's palm on +z, the tool pointing down
  // Just grasped, the cube still touches the table: a target must keep the held cube clear of it.
  State just_grasped = held;
  CHECK_FALSE(satisfiesMode(system, worker, just_grasped));
  // Lifted 0.25 m, it is clear of everything.
  State lifted = held;
  lifted.q = ikTarget(system, held.q, 0, held.object_pose.translation() + Eigen::Vector3d(0, 0, 0.25),
                      -Eigen::Vector3d::UnitZ());
  CHECK(satisfiesMode(system, worker, lifted));
  // The same grasp with the cube 0.6 m further along the tool's axis: below the table top, clear
  // of every body.
  State below = lifted;
  below.grasp.translation() += Eigen::Vector3d(0, 0, 0.6);
  CHECK_FALSE(satisfiesMode(system, worker, below));
  CHECK(below.object_pose.translation().z() < -0.2);
  Sample sample;
  sample.mode = below.mode;
  sample.q = below.q;
  sample.object_pose = toPoseVector(below.object_pose);
  CHECK(smallestDistance(system, {sample}) > collisionMargin(system));
}

TEST_CASE("pairs the joint limits keep apart have no barrier, and a wrist folded to its limit still keeps them apart") {
  Scenario scenario = benchmark(1);
  scenario.controller.skip_kept_apart_pairs = false;
  const System checked(scenario);
  scenario.controller.skip_kept_apart_pairs = true;
  const System skipping(scenario);
  CHECK(checked.keptApartPairs() == 0);
  REQUIRE(skipping.keptApartPairs() > 0);
  // Every pair left out is one robot's own, and only those are left out.
  const geometry::AllowedCollisionMatrix& all = checked.sceneDescription()->acm();
  const geometry::AllowedCollisionMatrix& fewer = skipping.sceneDescription()->acm();
  int left_out = 0;
  for (std::size_t a = 0; a < all.size(); ++a) {
    for (std::size_t b = a + 1; b < all.size(); ++b) {
      const auto ia = static_cast<geometry::BodyId>(a), ib = static_cast<geometry::BodyId>(b);
      if (fewer.reason(ia, ib) == all.reason(ia, ib)) continue;
      CHECK(fewer.reason(ia, ib) == geometry::Exclusion::kKeptApart);
      CHECK(all.reason(ia, ib) == geometry::Exclusion::kNone);
      CHECK(skipping.robotOfBody(ia) >= 0);
      CHECK(skipping.robotOfBody(ia) == skipping.robotOfBody(ib));
      ++left_out;
    }
  }
  CHECK(left_out == skipping.keptApartPairs());
  // Link 5 and the palm come closest with joint 6 at its limit, where link 5 and link 7 touch
  // (that pair keeps its barrier). Fold A's wrist most of the way with the barriers that leave the
  // palm out; every pair, measured with the full matrix, keeps its margin.
  const State start = startState(skipping);
  Eigen::VectorXd target = start.q;
  target[5] = skipping.positionUpper()[5] - 0.3;
  Worker worker(skipping);
  const SimulationResult folded = simulateController(skipping, worker, start, Controller::random(target));
  INFO("outcome " << outcomeName(folded.outcome) << ", joint 6 at " << folded.final_state.q[5]);
  REQUIRE(folded.outcome == Outcome::kConverged);
  CHECK(smallestDistance(checked, folded.samples) >= scenario.controller.collision_margin - 1e-3);
}
