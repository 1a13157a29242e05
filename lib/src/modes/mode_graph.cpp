#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/core/index.hpp"

#include <deque>
#include <stdexcept>

namespace dcgplan {

ModeGraph::ModeGraph(std::vector<Support> supports, const ObjectShape& object) : supports_(std::move(supports)) {
  for (int s = 0; s < static_cast<int>(supports_.size()); ++s)
    for (int face = 0; face < object.faceCount(); ++face)
      modes_.push_back({s, face, at(supports_, s).name + ":" + std::string(object.faceName(face))});

  const int n = numModes();
  adjacency_.assign(static_cast<std::size_t>(n * n), 0);
  neighbours_.assign(static_cast<std::size_t>(n), {});
  for (int a = 0; a < n; ++a) {
    for (int b = 0; b < n; ++b) {
      const Mode& ma = at(modes_, a);
      const Mode& mb = at(modes_, b);
      const bool some_gripper = isGrasp(a) || isGrasp(b);
      if (ma.support != mb.support && some_gripper && ma.face != mb.face) {
        at(adjacency_, a * n + b) = 1;
        at(neighbours_, a).push_back(b);
      }
    }
  }
}

int ModeGraph::find(std::string_view support, int face) const {
  for (int i = 0; i < numModes(); ++i)
    if (supportOf(i).name == support && mode(i).face == face) return i;
  return -1;
}

int ModeGraph::numEdges() const {
  int directed = 0;
  for (const auto& list : neighbours_) directed += static_cast<int>(list.size());
  return directed / 2;
}

std::vector<int> ModeGraph::distancesTo(const std::vector<int>& targets) const {
  std::vector<int> distance(static_cast<std::size_t>(numModes()), -1);
  std::deque<int> queue;
  for (int t : targets) {
    distance.at(static_cast<std::size_t>(t)) = 0;
    queue.push_back(t);
  }
  while (!queue.empty()) {  // the graph is undirected: a breadth-first search from the targets
    const int m = queue.front();
    queue.pop_front();
    for (int next : neighbours(m)) {
      if (at(distance, next) >= 0) continue;
      at(distance, next) = at(distance, m) + 1;
      queue.push_back(next);
    }
  }
  return distance;
}

std::string ModeGraph::toDot(std::string_view graph_name) const {
  std::string out = "graph \"" + std::string(graph_name) + "\" {\n  node [shape=box, fontname=\"Helvetica\"];\n";
  for (int s = 0; s < static_cast<int>(supports_.size()); ++s) {
    const Support& support = at(supports_, s);
    out += "  subgraph \"cluster_" + support.name + "\" {\n    label=\"" + support.name +
           (support.kind == SupportKind::kGripper ? " (gripper)" : " (surface)") + "\";\n";
    for (int i = 0; i < numModes(); ++i)
      if (mode(i).support == s) out += "    \"" + mode(i).name + "\";\n";
    out += "  }\n";
  }
  for (int a = 0; a < numModes(); ++a)
    for (int b : neighbours(a))
      if (a < b) out += "  \"" + mode(a).name + "\" -- \"" + mode(b).name + "\";\n";
  return out + "}\n";
}

}  // namespace dcgplan
