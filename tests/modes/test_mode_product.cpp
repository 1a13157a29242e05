// The modes of several objects (modes/mode_product.hpp): counts worked out by hand for benchmark
// 1's supports (table, belt, grippers A and B; 6 faces: 12 resting and 6 + 6 held modes per
// object), and the lazy neighbours against a brute-force enumeration of the whole product.
#include <catch2/catch.hpp>
#include <map>
#include <set>

#include "dcgplan/modes/mode_product.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "dcgplan/scenario/loader.hpp"

using namespace dcgplan;

namespace {

ModeGraph benchmarkOneGraph() {
  return buildModeGraph(loadScenario(std::filesystem::path(DCGPLAN_SOURCE_DIR) / "scenarios" / "benchmark1.yaml"));
}

ModeProduct productOf(int objects) {
  std::vector<ModeProduct::Object> list;
  for (int k = 0; k < objects; ++k) list.push_back({"box" + std::to_string(k), benchmarkOneGraph()});
  return ModeProduct(std::move(list));
}

// Every tuple of per-object modes, allowed or not.
std::vector<ModeProduct::Modes> allTuples(const ModeProduct& product) {
  std::vector<ModeProduct::Modes> tuples{{}};
  for (int k = 0; k < product.numObjects(); ++k) {
    std::vector<ModeProduct::Modes> longer;
    for (const ModeProduct::Modes& t : tuples)
      for (int m = 0; m < product.object(k).graph.numModes(); ++m) {
        ModeProduct::Modes next = t;
        next.push_back(m);
        longer.push_back(next);
      }
    tuples = std::move(longer);
  }
  return tuples;
}

}  // namespace

TEST_CASE("mode product: one object is its own graph") {
  const ModeProduct one = productOf(1);
  CHECK(one.count() == 24);
  const ModeGraph graph = benchmarkOneGraph();
  for (int m = 0; m < graph.numModes(); ++m) {
    std::vector<int> expected = graph.neighbours(m);
    std::vector<int> got;
    for (const ModeProduct::Modes& n : one.neighbours({m})) got.push_back(n[0]);
    CHECK(got == expected);
  }
}

TEST_CASE("mode product: counts for 2 and 3 objects with at most one object per gripper, by hand") {
  // Two objects: 24 x 24 = 576 tuples, less those with both in A (6 x 6) or both in B (6 x 6).
  // Equally, by where they are: both resting 12 x 12 = 144; one held by A or B and the other
  // resting 2 x 2 x 6 x 12 = 288; one in each gripper 2 x 6 x 6 = 72; 144 + 288 + 72 = 504.
  CHECK(productOf(2).count() == 504);
  // Three objects: all resting 12^3 = 1728; exactly one held (3 objects x 2 grippers x 6 faces x
  // 12^2) = 5184; one in A and another in B (3 x 2 orders x 6 x 6 x 12) = 2592. Total 9504.
  CHECK(productOf(3).count() == 9504);
  // The same against brute force over all tuples.
  for (int objects : {2, 3}) {
    const ModeProduct product = productOf(objects);
    std::int64_t allowed = 0;
    for (const ModeProduct::Modes& t : allTuples(product)) allowed += product.allowed(t) ? 1 : 0;
    CHECK(allowed == product.count());
  }
}

TEST_CASE("mode product: the rule refuses a second object in a gripper and foreign modes") {
  const ModeProduct product = productOf(2);
  const ModeGraph& graph = product.object(0).graph;
  const int on_table = graph.find("table", 5), held_by_a = graph.find("A", 4), also_a = graph.find("A", 0);
  const int held_by_b = graph.find("B", 4);
  CHECK(product.allowed({on_table, held_by_a}));
  CHECK(product.allowed({held_by_b, held_by_a}));
  CHECK_FALSE(product.allowed({also_a, held_by_a}));
  CHECK_FALSE(product.allowed({on_table}));
  CHECK_FALSE(product.allowed({on_table, 24}));
  CHECK(product.name({on_table, held_by_a}) == "box0 table:-z, box1 A:+z");
  // Box 1 in A: box 0 may not be grasped by A, but by B; box 1 may be handed to B or put down.
  for (const ModeProduct::Modes& n : product.neighbours({on_table, held_by_a})) {
    CHECK(product.allowed(n));
    if (n[1] == held_by_a) CHECK(graph.robotOf(n[0]) != 0);
  }
}

TEST_CASE("mode product: lazy neighbours equal the brute-force single-object switches") {
  for (int objects : {2, 3}) {
    const ModeProduct product = productOf(objects);
    const std::vector<ModeProduct::Modes> tuples = allTuples(product);
    std::int64_t edges = 0;
    int checked = 0;
    for (std::size_t i = 0; i < tuples.size(); i += (objects == 3 ? 37 : 1)) {  // every 37th of 13,824
      const ModeProduct::Modes& from = tuples[i];
      if (!product.allowed(from)) {
        CHECK(product.neighbours(from).empty());
        continue;
      }
      // By definition: allowed tuples that differ from `from` in exactly one object, by an edge
      // of that object's graph.
      std::set<ModeProduct::Modes> expected;
      for (const ModeProduct::Modes& to : tuples) {
        if (!product.allowed(to)) continue;
        int differing = -1, count = 0;
        for (int k = 0; k < objects; ++k)
          if (to[k] != from[k]) differing = k, ++count;
        if (count == 1 && product.object(differing).graph.adjacent(from[differing], to[differing])) expected.insert(to);
      }
      const std::vector<ModeProduct::Modes> got = product.neighbours(from);
      CHECK(std::set<ModeProduct::Modes>(got.begin(), got.end()) == expected);
      CHECK(got.size() == expected.size());  // no duplicates
      edges += static_cast<std::int64_t>(got.size());
      ++checked;
    }
    CHECK(checked > 100);
    CHECK(edges > 0);
  }
}

TEST_CASE("mode product: graphs over different supports are refused") {
  const ModeGraph graph = benchmarkOneGraph();
  const ModeGraph other({{"table", SupportKind::kSurface, 0}, {"A", SupportKind::kGripper, 0}},
                        BoxShape(Eigen::Vector3d::Constant(0.06)));
  CHECK_THROWS_AS(ModeProduct({{"a", graph}, {"b", other}}), std::invalid_argument);
  CHECK_THROWS_AS(ModeProduct({}), std::invalid_argument);
}
