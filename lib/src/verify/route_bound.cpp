#include "dcgplan/verify/route_bound.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace dcgplan::verify {

double minimumTravelTime(double distance, double velocity_limit, double acceleration_limit, double start_speed,
                         double end_speed) {
  const double d = std::max(distance, 0.0);
  const double v_max = velocity_limit, a_max = acceleration_limit;
  if (std::isinf(v_max) && std::isinf(a_max)) return 0.0;
  // Speeds the joint can actually use at either end: no more than its limit, and no more than it
  // can still change by within the distance.
  const double start =
      std::min({std::max(start_speed, 0.0), v_max, std::sqrt(end_speed * end_speed + 2.0 * a_max * d)});
  const double end = std::min({std::max(end_speed, 0.0), v_max, std::sqrt(start * start + 2.0 * a_max * d)});
  // Accelerate to a peak speed, then brake: d = (peak² − start²)/2a + (peak² − end²)/2a.
  const double peak = std::sqrt(a_max * d + 0.5 * (start * start + end * end));
  if (peak <= v_max) return (2.0 * peak - start - end) / a_max;
  const double ramps = (2.0 * v_max * v_max - start * start - end * end) / (2.0 * a_max);
  return (2.0 * v_max - start - end) / a_max + (d - ramps) / v_max;
}

namespace {

// Index of the robot that holds the cube in `mode`, or -1 when a surface supports it.
int holderOf(const ResultFile& r, std::int32_t mode) {
  const std::string& support = r.modes.support.at(static_cast<std::size_t>(mode));
  for (std::size_t i = 0; i < r.world.robots.size(); ++i)
    if (r.world.robots[i].name == support) return static_cast<int>(i);
  return -1;
}

bool onMovingSurface(const ResultFile& r, std::int32_t mode) {
  const std::string& support = r.modes.support.at(static_cast<std::size_t>(mode));
  for (const SurfaceWorldData& s : r.world.surfaces)
    if (s.name == support) return s.velocity.norm() > 0.0;
  return false;
}

}  // namespace

RouteBound routeBound(const ResultFile& r) {
  RouteBound bound;
  const TrajectoryData& tr = r.trajectory;
  if (tr.size() == 0) return bound;

  // Column of each robot's first joint in the trajectory (robots in scenario order).
  std::vector<Eigen::Index> first_column;
  Eigen::Index columns = 0;
  for (const RobotWorldData& robot : r.world.robots) {
    first_column.push_back(columns);
    columns += static_cast<Eigen::Index>(robot.joint_names.size());
  }
  if (columns != tr.q.cols() || columns != tr.qd.cols() || tr.mode.size() != tr.size())
    throw std::invalid_argument("route bound: the trajectory's joints do not match the world's robots");
  for (std::int32_t m : tr.mode)
    if (m < 0 || static_cast<std::size_t>(m) >= r.modes.support.size())
      throw std::invalid_argument("route bound: a trajectory mode is not in /modes");

  // Shortest time for robot `i` from sample `a` to sample `b`: its slowest joint.
  auto travelTime = [&](std::size_t i, Eigen::Index a, Eigen::Index b) {
    const RobotWorldData& robot = r.world.robots[i];
    double time = 0.0;
    for (Eigen::Index j = 0; j < static_cast<Eigen::Index>(robot.joint_names.size()); ++j) {
      const Eigen::Index c = first_column[i] + j;
      time =
          std::max(time, minimumTravelTime(std::abs(tr.q(b, c) - tr.q(a, c)), robot.velocity_limit[j],
                                           robot.acceleration_limit[j], std::abs(tr.qd(a, c)), std::abs(tr.qd(b, c))));
    }
    return time;
  };

  // The contacts form a chain: each happens no earlier than the one before, and no earlier than
  // each of its robots can come from its own previous contact (or the start).
  std::vector<Eigen::Index> last_sample(r.world.robots.size(), 0);
  std::vector<double> last_time(r.world.robots.size(), 0.0);
  double previous_plan_time = tr.t[0], previous_earliest = 0.0;
  for (Eigen::Index k = 1; k < static_cast<Eigen::Index>(tr.size()); ++k) {
    const std::int32_t from = at(tr.mode, k - 1), to = at(tr.mode, k);
    if (from == to) continue;
    RouteContact contact;
    contact.from_mode = from;
    contact.to_mode = to;
    contact.plan_time = tr.t[k] - tr.t[0];
    double earliest = previous_earliest;
    // A belt carries the cube from the contact before to this one in a time the two positions fix.
    contact.carried_by_surface = onMovingSurface(r, from);
    if (contact.carried_by_surface)
      earliest = std::max(earliest, previous_earliest + contact.plan_time - previous_plan_time);
    std::vector<std::size_t> robots;
    for (int holder : {holderOf(r, from), holderOf(r, to)})
      if (holder >= 0 && std::find(robots.begin(), robots.end(), static_cast<std::size_t>(holder)) == robots.end())
        robots.push_back(static_cast<std::size_t>(holder));
    for (std::size_t i : robots) {
      earliest = std::max(earliest, last_time[i] + travelTime(i, last_sample[i], k));
      contact.robots.push_back(r.world.robots[i].name);
    }
    for (std::size_t i : robots) {
      last_sample[i] = k;
      last_time[i] = earliest;
    }
    contact.earliest_time = earliest;
    bound.contacts.push_back(contact);
    previous_plan_time = contact.plan_time;
    previous_earliest = earliest;
  }
  bound.seconds = previous_earliest;
  return bound;
}

RouteBound routeBoundOrNone(const ResultFile& result) {
  try {
    return routeBound(result);
  } catch (const std::invalid_argument&) {
    return {};
  }
}

}  // namespace dcgplan::verify
