#include <catch2/catch.hpp>
#include <set>

#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;

namespace {
std::filesystem::path benchmark(int k) {
  return std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / ("benchmark" + std::to_string(k) + ".yaml");
}
}  // namespace

TEST_CASE("benchmark 1 has 24 modes and 150 edges") {
  const Scenario scenario = loadScenario(benchmark(1));
  const ModeGraph graph = buildModeGraph(scenario);
  REQUIRE(graph.numModes() == 24);  // (table, belt, gripper A, gripper B) x 6 faces
  // Edges by hand: a pair of supports can exchange the cube when they differ and one of them is a
  // gripper: {table,A} {table,B} {belt,A} {belt,B} {A,B} = 5 pairs (table-belt is not an edge).
  // For each pair the faces must differ: 6 x 5 = 30 ordered face pairs. 5 x 30 = 150 edges.
  CHECK(graph.numEdges() == 150);

  CHECK(graph.mode(0).name == "table:+x");
  CHECK(graph.mode(5).name == "table:-z");
  CHECK(graph.mode(6).name == "belt:+x");
  CHECK(graph.mode(12).name == "A:+x");
  CHECK(graph.mode(23).name == "B:-z");
  CHECK(graph.isGrasp(12));
  CHECK_FALSE(graph.isGrasp(11));
  CHECK(graph.find("table", 5) == 5);
  CHECK(graph.find("B", 0) == 18);
  CHECK(graph.find("shelf", 0) == -1);

  for (int a = 0; a < graph.numModes(); ++a) {
    CHECK_FALSE(graph.adjacent(a, a));
    for (int b = 0; b < graph.numModes(); ++b) {
      CHECK(graph.adjacent(a, b) == graph.adjacent(b, a));
      const bool expected = graph.mode(a).support != graph.mode(b).support && (graph.isGrasp(a) || graph.isGrasp(b)) &&
                            graph.mode(a).face != graph.mode(b).face;
      CHECK(graph.adjacent(a, b) == expected);
    }
    // Surface modes: 2 grippers x 5 faces; grasp modes: 3 other supports x 5 faces.
    CHECK(graph.neighbours(a).size() == (graph.isGrasp(a) ? 15u : 10u));
  }
  CHECK_FALSE(graph.adjacent(graph.find("table", 5), graph.find("belt", 4)));  // no surface-to-surface
  CHECK_FALSE(graph.adjacent(graph.find("table", 5), graph.find("A", 5)));     // the same face
  CHECK(graph.adjacent(graph.find("table", 5), graph.find("A", 4)));           // grasp from above
  CHECK(graph.adjacent(graph.find("A", 4), graph.find("B", 0)));               // hand-over
}

TEST_CASE("distances in the mode graph") {
  const ModeGraph graph = buildModeGraph(loadScenario(benchmark(1)));
  std::vector<int> goal;
  for (int face = 0; face < 6; ++face) goal.push_back(graph.find("table", face));
  const std::vector<int> distance = graph.distancesTo(goal);
  CHECK(distance[static_cast<std::size_t>(graph.find("table", 5))] == 0);
  CHECK(distance[static_cast<std::size_t>(graph.find("A", 4))] == 1);
  CHECK(distance[static_cast<std::size_t>(graph.find("belt", 5))] == 2);  // belt -> gripper -> table
}

TEST_CASE("the resting face follows the object's orientation") {
  SurfaceSpec table;
  table.name = "table";
  const BoxShape box(Eigen::Vector3d::Constant(0.06));
  Pose cube = Pose::Identity();
  CHECK(restingFace(box, cube, table) == 5);  // -z down
  cube.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  CHECK(restingFace(box, cube, table) == 3);  // -y now points down
  cube.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitY()).toRotationMatrix();
  CHECK(restingFace(box, cube, table) == 4);
}

TEST_CASE("the DOT export has one node per mode and one line per edge") {
  const ModeGraph graph = buildModeGraph(loadScenario(benchmark(1)));
  const std::string dot = graph.toDot("benchmark1");
  int edges = 0;
  for (std::size_t at = 0; (at = dot.find(" -- ", at)) != std::string::npos; ++at) ++edges;
  CHECK(edges == graph.numEdges());
  for (const Mode& mode : graph.modes()) CHECK(dot.find("\"" + mode.name + "\";") != std::string::npos);
  CHECK(dot.rfind("graph \"benchmark1\" {", 0) == 0);
}

TEST_CASE("a mode's surface or robot is the support's own index, whatever order the supports come in") {
  // Grippers listed before surfaces, and indices that are not positions in the list.
  const ModeGraph graph({{"B", SupportKind::kGripper, 1},
                         {"belt", SupportKind::kSurface, 1},
                         {"A", SupportKind::kGripper, 0},
                         {"table", SupportKind::kSurface, 0}},
                        BoxShape(Eigen::Vector3d::Constant(0.06)));
  const int held_by_b = graph.find("B", 4), on_belt = graph.find("belt", 5), on_table = graph.find("table", 0);
  CHECK(graph.robotOf(held_by_b) == 1);
  CHECK(graph.surfaceOf(held_by_b) == -1);
  CHECK(graph.surfaceOf(on_belt) == 1);
  CHECK(graph.robotOf(on_belt) == -1);
  CHECK(graph.surfaceOf(on_table) == 0);
  CHECK(graph.robotOf(graph.find("A", 2)) == 0);

  const Scenario scenario = loadScenario(benchmark(1));
  const ModeGraph built = buildModeGraph(scenario);
  for (int m = 0; m < built.numModes(); ++m) {
    const Support& support = built.supportOf(m);
    if (built.isGrasp(m))
      CHECK(scenario.robots[static_cast<std::size_t>(built.robotOf(m))].name == support.name);
    else
      CHECK(scenario.surfaces[static_cast<std::size_t>(built.surfaceOf(m))].name == support.name);
  }
}
