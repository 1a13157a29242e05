#include "dcgplan/control/hold_graph.hpp"
#include "dcgplan/core/index.hpp"

#include <deque>

#include "dcgplan/control/system.hpp"

namespace dcgplan::control {

namespace {

// Whether a hand holding the box with the palm on `palm` and the fingers along `closing` (either
// way round) stays clear of `surface` with the box resting on `face` at the surface's centre.
bool handClearOf(const RobotSystem& robot, const ObjectShape& object, int palm, int closing, int face,
                 const SurfaceSpec& surface) {
  const Eigen::Vector3d centre = surface.pose * Eigen::Vector3d(0, 0, object.restingHeight(face));
  for (const GraspChoice& choice : graspChoices(palm, AxisSet(), robot.grasps))
    if (choice.closing_axis == closing &&
        !handReachesIntoSurface(robot.hand, object, toolInObject(choice).inverse(), face, surface, centre))
      return true;
  return false;
}

}  // namespace

HoldGraph::HoldGraph(const System& system) {
  const Scenario& scenario = system.scenario();
  const int surfaces = static_cast<int>(scenario.surfaces.size());
  const int robots = static_cast<int>(system.robots().size());
  const ObjectShape& object = system.object();
  faces_ = object.faceCount();
  axes_ = object.axisCount();
  held_offset_ = surfaces * faces_;
  into_.resize(static_cast<std::size_t>(held_offset_ + robots * faces_ * axes_));
  auto fits = [&](int robot, int palm, int closing) {
    return closing != object.axisOfFace(palm) && system.robot(robot).grasps.fit(object.axisOfFace(palm), closing).fits;
  };
  for (int r = 0; r < robots; ++r) {
    const RobotSystem& robot = system.robot(r);
    for (int palm = 0; palm < faces_; ++palm) {
      for (int closing = 0; closing < axes_; ++closing) {
        if (!fits(r, palm, closing)) continue;
        const int holding = held(r, palm, closing);
        const std::vector<int> free = object.freeFaces(palm, closing);
        // Grasps of the resting cube and placements: the faces the grasp leaves free.
        for (int s = 0; s < surfaces; ++s)
          for (int face : free)
            if (handClearOf(robot, object, palm, closing, face, at(scenario.surfaces, s))) {
              link(resting(s, face), holding);
              link(holding, resting(s, face));
            }
        // Hand-overs: the taker's palm on a free face, its fingers along the one axis left.
        const AxisSet busy = object.graspAxes(palm, closing);
        for (int taker = 0; taker < robots; ++taker) {
          if (taker == r) continue;
          for (int taker_palm : free)
            for (int taker_closing = 0; taker_closing < axes_; ++taker_closing)
              if (!busy.contains(taker_closing) && fits(taker, taker_palm, taker_closing))
                link(holding, held(taker, taker_palm, taker_closing));
        }
      }
    }
  }
}

std::vector<int> HoldGraph::distancesTo(const std::vector<int>& targets) const {
  // Breadth first over the reversed edges.
  std::vector<int> distance(into_.size(), -1);
  std::deque<int> queue;
  for (int t : targets) {
    at(distance, t) = 0;
    queue.push_back(t);
  }
  while (!queue.empty()) {
    const int state = queue.front();
    queue.pop_front();
    for (int before : at(into_, state))
      if (at(distance, before) < 0) {
        at(distance, before) = at(distance, state) + 1;
        queue.push_back(before);
      }
  }
  return distance;
}

std::vector<int> HoldGraph::goalStates(const Scenario& scenario, const ObjectShape& object, int up_face) const {
  std::vector<int> states;
  for (std::size_t s = 0; s < scenario.surfaces.size(); ++s) {
    if (!scenario.goal.support.empty() && scenario.surfaces[s].name != scenario.goal.support) continue;
    for (int face = 0; face < faces_; ++face)
      if (up_face < 0 || object.oppositeFace(up_face) == face) states.push_back(resting(static_cast<int>(s), face));
  }
  return states;
}

}  // namespace dcgplan::control
