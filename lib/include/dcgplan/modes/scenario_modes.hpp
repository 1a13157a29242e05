#pragma once
// The mode graph of a scenario: its surfaces (in file order), then its robots' grippers.

#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan {

ModeGraph buildModeGraph(const Scenario& scenario);

// The face of the object that lies on its start support (from its start pose).
int restingFace(const ObjectShape& object, const Pose& object_pose, const SurfaceSpec& surface);

}  // namespace dcgplan
