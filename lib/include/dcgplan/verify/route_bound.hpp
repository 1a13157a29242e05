#pragma once
// A lower bound of a plan's execution time for its route: the earliest time at which the robots
// could make the plan's contacts (every grasp, hand-over and placement, in the plan's order, each
// robot in the configuration it had there) moving at the limits of their joints.
//
// The bound holds for every trajectory that starts at the scenario's start, makes the same
// contacts in the same configurations, and moves each joint no faster at a contact than the plan
// did (the plan's own trajectory is one of them, so the bound never exceeds its execution time).
// Between the contacts it takes part in, each robot's joints move independently, each at its
// velocity and acceleration limit; a robot that is not part of a contact may be anywhere at it
// (so the taker approaches while the holder carries); collisions are ignored. A cube resting on a
// moving surface (a belt) fixes the time between the contacts that put it there and take it off.
//
// It measures how much time a plan loses between its contacts, not whether other contacts
// (another hand-over point, another grasp) would be faster.
//
//   const ResultFile file = readResultFile("out.h5");
//   const verify::RouteBound bound = verify::routeBound(file);
//   std::cout << bound.seconds << " s at the earliest, against " << file.result.execution_time_s;

#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"

namespace dcgplan::verify {

struct RouteContact {
  std::int32_t from_mode = -1, to_mode = -1;
  std::vector<std::string> robots;  // the robots taking part (the holder before, after, or both)
  double plan_time = 0.0;           // when the plan makes it
  double earliest_time = 0.0;       // the bound's time for it
  bool carried_by_surface = false;  // the cube came to it on a moving surface
};

struct RouteBound {
  double seconds = std::numeric_limits<double>::quiet_NaN();  // NaN without a trajectory
  std::vector<RouteContact> contacts;
};

// Shortest time in which one joint covers `distance` (>= 0) with |velocity| <= `velocity_limit`
// and |acceleration| <= `acceleration_limit`, starting at a speed of at most `start_speed` and
// ending at a speed of at most `end_speed`: accelerate, cruise at the limit if there is room,
// brake.
double minimumTravelTime(double distance, double velocity_limit, double acceleration_limit, double start_speed,
                         double end_speed);

// The bound for the trajectory of `result` (NaN when it has none). Throws std::invalid_argument
// when the trajectory's joints do not match the world's robots.
RouteBound routeBound(const ResultFile& result);

// The same, but no bound (NaN, no contacts) for a trajectory that does not fit its world: what a
// summary shows (`dcgplan info`, Python's summary()); `verify` is what reports such a file.
RouteBound routeBoundOrNone(const ResultFile& result);

}  // namespace dcgplan::verify
