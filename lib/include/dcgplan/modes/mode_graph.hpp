#pragma once
// The dynamic constrained graph's discrete part: one mode per (support, object face), where the
// supports are the placement surfaces and the robots' grippers. Two modes are neighbours when the
// cube can pass from one support to the other: the supports differ, at least one is a gripper,
// and the faces differ (two supports cannot hold the same face).
//
// Faces are the object's (ObjectShape). For a surface the face is the one lying on it; for a gripper
// it is the face the palm approaches (the fingers close on two faces orthogonal to it).

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/core/index.hpp"
#include "dcgplan/modes/object_shape.hpp"

namespace dcgplan {

enum class SupportKind { kSurface, kGripper };

struct Support {
  std::string name;  // a surface's name, or the name of the robot whose gripper it is
  SupportKind kind = SupportKind::kSurface;
  int index = 0;  // which surface (kSurface) or which robot (kGripper), in the scenario's lists
};

struct Mode {
  int support = 0;  // index into ModeGraph::supports()
  int face = 0;
  std::string name;  // "<support>:<face>", e.g. "table:-z", "A:+x"
};

class ModeGraph {
 public:
  // Modes are ordered support by support (in the given order), then by the object's faces.
  ModeGraph(std::vector<Support> supports, const ObjectShape& object);

  const std::vector<Support>& supports() const { return supports_; }
  const std::vector<Mode>& modes() const { return modes_; }
  int numModes() const { return static_cast<int>(modes_.size()); }
  const Mode& mode(int index) const { return modes_.at(static_cast<std::size_t>(index)); }
  const Support& supportOf(int mode_index) const {
    return supports_.at(static_cast<std::size_t>(mode(mode_index).support));
  }
  bool isGrasp(int mode_index) const { return supportOf(mode_index).kind == SupportKind::kGripper; }
  // The surface a mode rests on (-1 in a grasp mode), the robot holding the cube (-1 on a surface).
  int surfaceOf(int mode_index) const { return isGrasp(mode_index) ? -1 : supportOf(mode_index).index; }
  int robotOf(int mode_index) const { return isGrasp(mode_index) ? supportOf(mode_index).index : -1; }

  // Index of the mode (support name, face), or -1.
  int find(std::string_view support, int face) const;

  bool adjacent(int a, int b) const { return at(adjacency_, a * numModes() + b) != 0; }
  const std::vector<int>& neighbours(int mode_index) const {
    return neighbours_.at(static_cast<std::size_t>(mode_index));
  }
  // Number of undirected edges.
  int numEdges() const;

  // Fewest mode switches from each mode to any mode in `targets` (-1 when unreachable).
  std::vector<int> distancesTo(const std::vector<int>& targets) const;

  // Graphviz DOT text of the graph: modes as nodes grouped by support, edges undirected.
  std::string toDot(std::string_view graph_name) const;

 private:
  std::vector<Support> supports_;
  std::vector<Mode> modes_;
  std::vector<unsigned char> adjacency_;  // row-major numModes x numModes
  std::vector<std::vector<int>> neighbours_;
};

}  // namespace dcgplan
