// The informed targets' parts (planner.informed_targets): each part, switched off, leaves its
// draws to the fallback (a random subset of the robots at uniform joint values), so the task-space
// poses it aims at become as rare as under uniform draws.
#include <catch2/catch.hpp>

#include "dcgplan/kinematics/algorithms.hpp"
#include "planning_helpers.hpp"
#include "target_sampler.hpp"

using namespace dcgplan;
using namespace dcgplan::planning;

namespace {

constexpr int kDraws = 300;

Pose toolPose(const control::System& system, int robot, const Eigen::VectorXd& q) {
  const control::RobotSystem& r = system.robot(robot);
  kinematics::KinematicData data(*r.model);
  kinematics::forwardKinematics(*r.model, data, q.segment(r.offset, r.nq), r.spec->base_pose);
  return data.link_pose[static_cast<std::size_t>(r.tool_link)];
}

// The share of `kDraws` targets from `state` for which `hit` holds.
template <typename Hit>
double shareOfTargets(const control::System& system, const control::State& state, InformedTargets parts, Hit hit) {
  control::Worker worker(system);
  TargetSampler sampler(system, TargetSampling::kInformed, parts, worker);
  std::mt19937_64 rng(5);
  int hits = 0;
  for (int i = 0; i < kDraws; ++i) {
    const std::optional<Eigen::VectorXd> q = sampler.sample(state, rng);
    REQUIRE(q);
    if (hit(*q)) ++hits;
  }
  return static_cast<double>(hits) / kDraws;
}

// `hit` holds for more than `least` of the targets with every part, for less than 5 % without
// the one part in `without_part`.
template <typename Hit>
void checkPartMatters(const control::System& system, const control::State& state, InformedTargets without_part, Hit hit,
                      double least) {
  const double with = shareOfTargets(system, state, InformedTargets{}, hit);
  const double without = shareOfTargets(system, state, without_part, hit);
  INFO("share of targets: " << with << " with the part, " << without << " without");
  CHECK(with > least);
  CHECK(without < 0.05);
}

// A's grasp from the table, palm on the cube's +z face: the held state goal targets start from.
control::State heldFromTable(const control::System& system) {
  control::Worker worker(system);
  const control::SimulationResult grasp = control::simulateController(
      system, worker, control::startState(system), control::Controller::transition(system.graph().find("A", 4)));
  REQUIRE(grasp.outcome == control::Outcome::kSwitched);
  return grasp.final_state;
}

// Whether the held cube's centre lies over the goal region (x and y).
bool overGoalRegion(const Scenario& scenario, const Eigen::Vector3d& cube) {
  return (cube.head<2>().array() >= scenario.goal.position_min.head<2>().array()).all() &&
         (cube.head<2>().array() <= scenario.goal.position_max.head<2>().array()).all();
}

}  // namespace

TEST_CASE("informed targets: with the grasp part a free gripper goes above the resting cube, without it rarely") {
  const Scenario scenario = testing::scenario("one_arm");
  const control::System system(scenario);
  const control::State start = control::startState(system);
  const Eigen::Vector3d cube = start.object_pose.translation();
  const auto above_cube = [&](const Eigen::VectorXd& q) {
    const Eigen::Vector3d tool = toolPose(system, 0, q).translation();
    return (tool - cube).head<2>().norm() < 0.1 && tool.z() > cube.z() && tool.z() < cube.z() + 0.35;
  };
  checkPartMatters(system, start, InformedTargets{true, true, false}, above_cube, 0.3);  // the part: 60 % of the draws
}

TEST_CASE("informed targets: with the goal part the held cube goes above the goal region, without it rarely") {
  const Scenario scenario = testing::scenario("one_arm");
  const control::System system(scenario);
  const control::State held = heldFromTable(system);
  const auto above_goal = [&](const Eigen::VectorXd& q) {
    return overGoalRegion(scenario, (toolPose(system, 0, q) * held.grasp).translation());
  };
  checkPartMatters(system, held, InformedTargets{false, true, true}, above_goal, 0.2);  // the part: 35 % of the draws
}

TEST_CASE(
    "goal targets over a surface's edge hold the cube only where it can be put down, also without a named support") {
  // The table ends at x = -0.27 inside the goal region (x from -0.35 to -0.25): a placement needs
  // the cube's centre 3 cm inside the edge, so only x <= -0.30 can take it.
  Scenario scenario = testing::scenario("one_arm");
  scenario.surfaces[0].pose.translation().x() = -0.535;
  scenario.surfaces[0].extent.x() = 0.53;
  scenario.goal.support.clear();
  const control::System system(scenario);
  const control::State held = heldFromTable(system);
  int over_goal = 0, beyond_room = 0;
  // Goal targets hold the cube just above the surface; the other parts' targets rarely do that there.
  const double share = shareOfTargets(system, held, InformedTargets{}, [&](const Eigen::VectorXd& q) {
    const Eigen::Vector3d cube = (toolPose(system, 0, q) * held.grasp).translation();
    const bool above = overGoalRegion(scenario, cube) && cube.z() < 0.12;
    over_goal += above;
    beyond_room += above && cube.x() > -0.30 + 0.005;
    return above;
  });
  INFO(over_goal << " targets just above the goal region, " << beyond_room << " of them where no placement can go");
  CHECK(share > 0.1);
  CHECK(beyond_room == 0);
}

TEST_CASE("informed targets' parts by name: a comma-separated list, each once, or none") {
  CHECK(informedTargetsName(InformedTargets{}) == "goal,handover,grasp");
  CHECK(informedTargetsName(InformedTargets{false, false, false}) == "none");
  CHECK(informedTargetsNamed("grasp,goal") == InformedTargets{true, false, true});
  CHECK(informedTargetsNamed("none") == InformedTargets{false, false, false});
  CHECK(informedTargetsNamed(informedTargetsName(InformedTargets{false, true, false})) ==
        InformedTargets{false, true, false});
  CHECK_FALSE(informedTargetsNamed("goal,goal"));
  CHECK_FALSE(informedTargetsNamed("goal,"));
  CHECK_FALSE(informedTargetsNamed(""));
  CHECK_FALSE(informedTargetsNamed("relay"));
  CHECK(informedTargetsParts(InformedTargets{true, false, true}) == std::vector<std::string>{"goal", "grasp"});
  CHECK(informedTargetsFromParts({"handover"}) == InformedTargets{false, true, false});
  CHECK(informedTargetsFromParts({}) == InformedTargets{false, false, false});
  CHECK_FALSE(informedTargetsFromParts({"grasp", "grasp"}));
}

TEST_CASE(
    "an enclosed goal: the held box waits in front of the slot, the hand behind it, and from there goes straight in") {
  // tests/data/generality/slot.yaml: a slot 0.2 m wide (x from -0.65 to -0.45) from y = 0.75 to a
  // back wall at y = 1.05, its floor at z = 0.2, a board 6 cm above the standing box, open only
  // towards -y. The goal region: x from -0.58 to -0.52, y from 0.90 to 0.97.
  const Scenario scenario =
      loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "generality" / "slot.yaml");
  const control::System system(scenario);
  control::Worker worker(system);
  // A grasp of the standing box by a side face (the first of +x, -x, +y, -y the arm takes).
  std::optional<control::State> side;
  for (int face = 0; face < 4 && !side; ++face) {
    const control::SimulationResult grasp = control::simulateController(
        system, worker, control::startState(system), control::Controller::transition(system.graph().find("A", face)));
    if (grasp.outcome == control::Outcome::kSwitched) side = grasp.final_state;
  }
  REQUIRE(side);
  const control::State held = *side;
  const double standing = 0.2 + 0.07;  // the box's centre resting on the slot's floor
  const auto boxAt = [&](const Eigen::VectorXd& q) { return Pose(toolPose(system, 0, q) * held.grasp); };
  const auto upright = [&](const Pose& box) { return box.linear().col(2).z() > 0.999; };
  // Waiting: upright, in front of the opening, at the height to go in, the hand behind the box.
  const auto waiting = [&](const Eigen::VectorXd& q) {
    const Pose box = boxAt(q), tool = toolPose(system, 0, q);
    const Eigen::Vector3d c = box.translation();
    return upright(box) && c.y() < 0.75 - 0.02 && c.y() > 0.5 && std::abs(c.x() + 0.55) < 0.1 &&
           c.z() > standing + 0.005 && c.z() < standing + 0.065 && tool.translation().y() < c.y() - 0.005;
  };
  TargetSampler sampler(system, TargetSampling::kInformed, InformedTargets{}, worker);
  std::mt19937_64 rng(7);
  std::optional<Eigen::VectorXd> wait;
  int waits = 0;
  for (int i = 0; i < kDraws; ++i) {
    const std::optional<Eigen::VectorXd> q = sampler.sample(held, rng);
    REQUIRE(q);
    if (!waiting(*q)) continue;
    ++waits;
    if (!wait) wait = q;
  }
  // Few: the goal part's share of the draws, half of it for the wait, and inverse kinematics
  // reaches the wait (the arm nearly folded, the hand level) from few configurations. Without
  // these targets none would (the goal part's others hold the box inside the slot, uniform ones
  // rarely level).
  INFO(waits << " of " << kDraws << " targets wait in front of the slot");
  CHECK(waits >= 2);
  REQUIRE(wait);

  // From there: targets that keep the box's orientation and put it over the goal region inside.
  control::State waiting_state = held;
  waiting_state.q = *wait;
  waiting_state.qd.setZero();
  waiting_state.object_pose = boxAt(*wait);
  int in = 0;
  for (int i = 0; i < kDraws; ++i) {
    const std::optional<Eigen::VectorXd> q = sampler.sample(waiting_state, rng);
    REQUIRE(q);
    const Pose box = boxAt(*q);
    const double turn = Eigen::AngleAxisd(box.linear() * waiting_state.object_pose.linear().transpose()).angle();
    if (overGoalRegion(scenario, box.translation()) && turn < 1e-3 && box.translation().z() < standing + 0.065) ++in;
  }
  INFO(in << " of " << kDraws << " targets from there go straight in");
  CHECK(in > kDraws / 20);
}

TEST_CASE("a box resting in the slot: free grippers wait in front of it, level, pointing in") {
  // tests/data/generality/slot_out.yaml: the tall box stands in slot.yaml's slot (its centre at
  // x = -0.55, y = 0.935), which opens towards -y at y = 0.75.
  const Scenario scenario =
      loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "generality" / "slot_out.yaml");
  const control::System system(scenario);
  control::Worker worker(system);
  const control::State start = control::startState(system);
  const auto waiting = [&](const Eigen::VectorXd& q) {
    const Pose tool = toolPose(system, 0, q);
    const Eigen::Vector3d p = tool.translation();
    return tool.linear().col(2).y() > 0.99 && p.y() < 0.75 && p.y() > 0.5 && std::abs(p.x() + 0.55) < 0.05 &&
           std::abs(p.z() - 0.27) < 0.05;
  };
  const double share = shareOfTargets(system, start, InformedTargets{}, waiting);
  const double without = shareOfTargets(system, start, InformedTargets{true, true, false}, waiting);
  INFO("share of targets waiting in front of the slot: " << share << " with the grasp part, " << without << " without");
  CHECK(share > 0.05);
  CHECK(without < 0.01);
}
