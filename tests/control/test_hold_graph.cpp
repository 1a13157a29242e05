// The hold graph (control/hold_graph.hpp): which faces the grippers can turn the cube to, and in
// how many switches, against the axes worked out by hand for benchmark 1's two arms and 6 cm cube.
#include <catch2/catch.hpp>

#include "dcgplan/control/hold_graph.hpp"
#include "dcgplan/control/system.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;
using namespace dcgplan::control;

namespace {

constexpr int kPlusZ = 4, kMinusZ = 5, kPlusX = 0;  // BoxShape's face numbers

// Fewest switches from the cube resting on the table with -z down to resting there with `up` up.
int switchesToUpFace(const System& system, const HoldGraph& holds, int up) {
  const int table = 0;
  return holds.distancesTo(holds.goalStates(system.scenario(), system.object(),
                                            up))[static_cast<std::size_t>(holds.resting(table, kMinusZ))];
}

}  // namespace

TEST_CASE("hold graph of benchmark 1: the cube turns over only by a hand-over, and never onto a side") {
  const Scenario scenario = loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / "benchmark1.yaml");
  const System system(scenario);
  const HoldGraph holds(system);
  // Already +z up: nothing to do. -z up: a grasp from above (the palm on +z), a hand-over to the
  // other arm's palm on -z (from below, its fingers along the axis the first one's leave), and a
  // placement on +z: three switches; one arm alone cannot, its palm would have to go under the cube.
  CHECK(switchesToUpFace(system, holds, kPlusZ) == 0);
  CHECK(switchesToUpFace(system, holds, kMinusZ) == 3);
  // A side up: the cube rests on a side face only if the hand holding it stays clear of the table
  // beside it, and the hand with the wrist it is fixed to is wider than the cube.
  for (int face = 0; face < 4; ++face) CHECK(switchesToUpFace(system, holds, face) == -1);
  // A held cube: from A's palm on +z with the fingers along y, a hand-over and a placement.
  const std::vector<int> flipped = holds.distancesTo(holds.goalStates(scenario, system.object(), kMinusZ));
  CHECK(flipped[static_cast<std::size_t>(holds.held(0, kPlusZ, 1))] == 2);
  // ... and a grasp whose fingers close along z does not exist (the palm's axis).
  CHECK(holds.distancesTo(
            holds.goalStates(scenario, system.object(), -1))[static_cast<std::size_t>(holds.held(0, kPlusZ, 2))] == -1);
  CHECK(switchesToUpFace(system, holds, kPlusX) == -1);
}

TEST_CASE("hold graph of a tall box: held by a side face it can be stood up again or laid down") {
  const Scenario scenario = loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "tests" / "data" / "generality" /
                                         "tall_box_near_base.yaml");
  const System system(scenario);
  const HoldGraph holds(system);
  CHECK(switchesToUpFace(system, holds, kPlusZ) == 0);
  // One arm: a grasp by a side face and a placement on another side face lays it down.
  int lying = 0;
  for (int face = 0; face < 4; ++face) lying += switchesToUpFace(system, holds, face) == 2;
  CHECK(lying >= 2);
}
