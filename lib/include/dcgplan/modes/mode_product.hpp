#pragma once
// The modes of several objects: one mode of each object's own graph, with each gripper holding at
// most one object. The product is never enumerated: a product mode is a list of per-object modes,
// its neighbours are generated when asked (one object switches along an edge of its own graph
// while the others stay as they are, and the gripper it goes to holds no other object), and the
// number of product modes is counted over the grippers in use, not over the tuples.
//
//   ModeProduct product({{"red", graph}, {"blue", graph}});
//   product.allowed({on_table, held_by_a});   // true: A holds only blue
//   product.neighbours(modes);                // every single-object switch the rule allows

#include <cstdint>
#include <string>
#include <vector>

#include "dcgplan/modes/mode_graph.hpp"

namespace dcgplan {

class ModeProduct {
 public:
  struct Object {
    std::string name;
    ModeGraph graph;  // over the same supports, in the same order, as every other object's
  };
  using Modes = std::vector<int>;  // one mode of each object's graph, in the objects' order

  // Throws std::invalid_argument for no object, graphs over different supports, or more
  // grippers than the count can track (kMaxGrippers).
  explicit ModeProduct(std::vector<Object> objects);
  static constexpr int kMaxGrippers = 20;

  int numObjects() const { return static_cast<int>(objects_.size()); }
  const Object& object(int index) const { return at(objects_, index); }

  // Whether every object's mode is one of its graph's and no gripper holds two objects.
  bool allowed(const Modes& modes) const;
  // The number of allowed product modes.
  std::int64_t count() const;
  // The allowed product modes one switch away: object k moves to a neighbour of its mode (the
  // others keep theirs), into a gripper that holds no other object. Ordered by object, then by
  // its graph's neighbour order.
  std::vector<Modes> neighbours(const Modes& modes) const;
  // "red table:-z, blue A:+x".
  std::string name(const Modes& modes) const;

 private:
  // The gripper (robot index) a mode of object k's graph is held by, -1 on a surface.
  int gripperOf(int object, int mode) const { return at(objects_, object).graph.robotOf(mode); }

  std::vector<Object> objects_;
  int grippers_ = 0;
};

}  // namespace dcgplan
