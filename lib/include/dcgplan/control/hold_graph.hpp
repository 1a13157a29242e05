#pragma once
// The ways the object can be held, finer than the mode graph: a surface and the face the object
// rests on, or a robot and the grasp its gripper has (the palm's face and the object's axis the
// fingers close along). Edges are the switches the controllers can make, judged by geometry alone (no arm's
// reach): a grasp of a resting cube (the palm and the fingers off the resting face, the hand not
// reaching into the surface), a hand-over (the taker's palm on a face the holder leaves free, its
// fingers along an axis neither the holder's palm nor its fingers use), and a placement (a face
// the grasp leaves free, the hand clear of the surface). Its distances say which faces the cube can
// end up on at all, and how many switches a held cube still needs when the goal wants a face up
// (the mode graph does not know which axis the fingers use).

#include <vector>

#include "dcgplan/core/index.hpp"
#include "dcgplan/modes/object_shape.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::control {

class System;

class HoldGraph {
 public:
  HoldGraph() = default;
  // Every way of holding the cube in `system`'s scenario, and the switches between them.
  explicit HoldGraph(const System& system);

  // The index of a resting state (surface index, resting face) or a held one (robot, palm face,
  // closing axis).
  int resting(int surface, int face) const { return surface * faces_ + face; }
  int held(int robot, int palm_face, int closing_axis) const {
    return held_offset_ + (robot * faces_ + palm_face) * axes_ + closing_axis;
  }
  int size() const { return static_cast<int>(into_.size()); }

  // Fewest switches from every state to one of `targets` (-1: never).
  std::vector<int> distancesTo(const std::vector<int>& targets) const;
  // The resting states on the goal's support (any surface without one) with `up_face` up (any
  // face: -1).
  std::vector<int> goalStates(const Scenario& scenario, const ObjectShape& object, int up_face) const;

 private:
  // Edges are kept reversed (into each state), the way distancesTo walks them.
  void link(int from, int to) { at(into_, to).push_back(from); }

  int faces_ = 0, axes_ = 0;  // the object's
  int held_offset_ = 0;
  std::vector<std::vector<int>> into_;  // per state: the states with an edge into it
};

}  // namespace dcgplan::control
