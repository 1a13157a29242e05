// The route bound: one joint's minimum travel time against an independent numerical oracle, and
// the chain of contacts on hand-made trajectories whose bound is worked out by hand.
#include <catch2/catch.hpp>
#include <cmath>
#include <random>

#include "dcgplan/verify/route_bound.hpp"

using namespace dcgplan;
using verify::minimumTravelTime;

namespace {

// The farthest one joint can go in `time` from a speed of at most s0 to one of at most s1: at
// every instant as fast as the start allows, the limit allows and braking to s1 by the end
// allows. Integrated numerically; the minimum time is where it reaches the distance.
double farthestDistance(double time, double v_max, double a_max, double s0, double s1) {
  const int n = 20000;
  double distance = 0.0;
  for (int i = 0; i < n; ++i) {
    const double t = (i + 0.5) * time / n;
    distance += std::min({s0 + a_max * t, v_max, s1 + a_max * (time - t)}) * time / n;
  }
  return distance;
}

double oracleTime(double distance, double v_max, double a_max, double s0, double s1) {
  double lo = 0.0, hi = 1.0;
  while (farthestDistance(hi, v_max, a_max, s0, s1) < distance) hi *= 2.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (farthestDistance(mid, v_max, a_max, s0, s1) < distance ? lo : hi) = mid;
  }
  return hi;
}

// Two robots of one joint each (velocity limit 1 rad/s, acceleration limit 2 rad/s²), a table and
// a conveyor; modes: the cube on either, or held by A or B.
ResultFile twoOneJointRobots() {
  ResultFile r;
  for (const char* name : {"A", "B"}) {
    RobotWorldData robot;
    robot.name = name;
    robot.joint_names = {"j"};
    robot.velocity_limit = Eigen::VectorXd::Constant(1, 1.0);
    robot.acceleration_limit = Eigen::VectorXd::Constant(1, 2.0);
    robot.effort_limit = Eigen::VectorXd::Constant(1, 10.0);
    robot.position_lower = Eigen::VectorXd::Constant(1, -10.0);
    robot.position_upper = Eigen::VectorXd::Constant(1, 10.0);
    robot.start = Eigen::VectorXd::Zero(1);
    r.world.robots.push_back(robot);
  }
  SurfaceWorldData table, belt;
  table.name = "table";
  belt.name = "belt";
  belt.velocity = Eigen::Vector3d(0.1, 0.0, 0.0);
  r.world.surfaces = {table, belt};
  r.modes.name = {"table:-z", "A:+z", "B:-z", "belt:-z"};
  r.modes.support = {"table", "A", "B", "belt"};
  return r;
}

// A trajectory through the given samples (t, q of A, q of B, mode), at rest at every sample.
void setSamples(ResultFile& r, const std::vector<std::tuple<double, double, double, int>>& samples) {
  const auto n = static_cast<Eigen::Index>(samples.size());
  r.trajectory.joint_names = {"A/j", "B/j"};
  r.trajectory.t.resize(n);
  r.trajectory.q.resize(n, 2);
  r.trajectory.qd = Eigen::MatrixXd::Zero(n, 2);
  r.trajectory.mode.clear();
  for (Eigen::Index k = 0; k < n; ++k) {
    const auto& [t, qa, qb, mode] = samples[static_cast<std::size_t>(k)];
    r.trajectory.t[k] = t;
    r.trajectory.q.row(k) << qa, qb;
    r.trajectory.mode.push_back(mode);
  }
}

}  // namespace

TEST_CASE("minimum travel time: rest to rest by the closed forms, with end speeds by a numerical oracle",
          "[verify][bound]") {
  // Rest to rest: a triangle below v²/a, a trapezoid above it.
  CHECK(minimumTravelTime(0.25, 1.0, 2.0, 0.0, 0.0) == Approx(2.0 * std::sqrt(0.25 / 2.0)));
  CHECK(minimumTravelTime(2.0, 1.0, 2.0, 0.0, 0.0) == Approx(2.0 / 1.0 + 1.0 / 2.0));
  CHECK(minimumTravelTime(0.0, 1.0, 2.0, 0.0, 0.0) == 0.0);
  // Already at the limit at both ends: distance over the limit.
  CHECK(minimumTravelTime(3.0, 1.5, 2.0, 1.5, 1.5) == Approx(2.0));

  std::mt19937 rng(11);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (int i = 0; i < 200; ++i) {
    const double v = 0.2 + 2.0 * unit(rng), a = 0.5 + 10.0 * unit(rng);
    const double d = 3.0 * unit(rng) * unit(rng);
    const double s0 = unit(rng) < 0.3 ? 0.0 : 1.2 * v * unit(rng);  // sometimes beyond the limit
    const double s1 = unit(rng) < 0.3 ? 0.0 : 1.2 * v * unit(rng);
    INFO("d " << d << " v " << v << " a " << a << " s0 " << s0 << " s1 " << s1);
    CHECK(minimumTravelTime(d, v, a, s0, s1) ==
          Approx(oracleTime(d, v, a, std::min(s0, v), std::min(s1, v))).margin(1e-4).epsilon(1e-4));
  }
}

TEST_CASE("route bound: a grasp, a hand-over and a placement, the taker approaching while the holder carries",
          "[verify][bound]") {
  ResultFile r = twoOneJointRobots();
  // A grasps 2 rad away (2/1 + 1/2 = 2.5 s), carries 1 rad back (1.5 s: ready at 4.0 s) while B
  // comes 3 rad from its start (3.5 s); B places 1 rad on (1.5 s after the hand-over).
  setSamples(r, {{0.0, 0.0, 0.0, 0}, {5.0, 2.0, 0.0, 1}, {8.0, 1.0, 3.0, 2}, {12.0, 1.0, 4.0, 0}});
  const verify::RouteBound bound = verify::routeBound(r);
  REQUIRE(bound.contacts.size() == 3);
  CHECK(bound.contacts[0].robots == std::vector<std::string>{"A"});
  CHECK(bound.contacts[1].robots == std::vector<std::string>{"A", "B"});
  CHECK(bound.contacts[2].robots == std::vector<std::string>{"B"});
  CHECK(bound.contacts[0].earliest_time == Approx(2.5));
  CHECK(bound.contacts[1].earliest_time == Approx(4.0));
  CHECK(bound.contacts[2].earliest_time == Approx(5.5));
  CHECK(bound.contacts[2].plan_time == Approx(12.0));
  CHECK(bound.seconds == Approx(5.5));

  // A taker that must come from farther (B at 6 rad: 6.5 s) delays the hand-over instead.
  setSamples(r, {{0.0, 0.0, 0.0, 0}, {5.0, 2.0, 0.0, 1}, {8.0, 1.0, 6.0, 2}, {12.0, 1.0, 7.0, 0}});
  CHECK(verify::routeBound(r).contacts[1].earliest_time == Approx(6.5));
  CHECK(verify::routeBound(r).seconds == Approx(8.0));

  // The plan's speed at a contact may be kept: A passing its grasp at 1 rad/s loses no braking.
  setSamples(r, {{0.0, 0.0, 0.0, 0}, {5.0, 2.0, 0.0, 1}});
  r.trajectory.qd(1, 0) = 1.0;
  CHECK(verify::routeBound(r).seconds == Approx(2.0 + 0.25));
}

TEST_CASE("route bound: a belt fixes the time between putting the cube on it and taking it off", "[verify][bound]") {
  ResultFile r = twoOneJointRobots();
  // The cube rides the belt from the start; A takes it at 6 s of the plan although it could be
  // there in 1.5 s, so the grasp stays at 6 s. A then places it on the table 1 rad on (1.5 s).
  setSamples(r, {{0.0, 0.0, 0.0, 3}, {6.0, 1.0, 0.0, 1}, {9.0, 2.0, 0.0, 0}});
  verify::RouteBound bound = verify::routeBound(r);
  REQUIRE(bound.contacts.size() == 2);
  CHECK(bound.contacts[0].carried_by_surface);
  CHECK_FALSE(bound.contacts[1].carried_by_surface);
  CHECK(bound.contacts[0].earliest_time == Approx(6.0));
  CHECK(bound.seconds == Approx(7.5));

  // Put on the belt at the bound's 1.5 s (the plan's 2 s) and taken off 3 s later in the plan:
  // the bound keeps the 3 s.
  setSamples(r, {{0.0, 0.0, 0.0, 1}, {2.0, 1.0, 0.0, 3}, {5.0, 1.0, 0.0, 1}});
  bound = verify::routeBound(r);
  CHECK(bound.contacts[0].earliest_time == Approx(1.5));
  CHECK(bound.contacts[1].earliest_time == Approx(4.5));
}

TEST_CASE("route bound: no contact is no time, and a trajectory that does not fit its world is refused",
          "[verify][bound]") {
  ResultFile r = twoOneJointRobots();
  CHECK(std::isnan(verify::routeBound(r).seconds));  // no trajectory
  setSamples(r, {{0.0, 0.0, 0.0, 0}, {1.0, 1.0, 1.0, 0}});
  CHECK(verify::routeBound(r).seconds == 0.0);
  CHECK(verify::routeBound(r).contacts.empty());
  r.trajectory.q.conservativeResize(Eigen::NoChange, 1);
  CHECK_THROWS_AS(verify::routeBound(r), std::invalid_argument);
  CHECK(std::isnan(verify::routeBoundOrNone(r).seconds));  // what a summary shows instead
  CHECK(verify::routeBoundOrNone(r).contacts.empty());
  setSamples(r, {{0.0, 0.0, 0.0, 0}, {1.0, 1.0, 1.0, 9}});
  CHECK_THROWS_AS(verify::routeBound(r), std::invalid_argument);
}
