#include "dcgplan/modes/mode_product.hpp"

#include <stdexcept>

namespace dcgplan {

namespace {

int grippersOf(const ModeGraph& graph) {
  int grippers = 0;
  for (const Support& support : graph.supports())
    if (support.kind == SupportKind::kGripper) grippers = std::max(grippers, support.index + 1);
  return grippers;
}

bool sameSupports(const ModeGraph& a, const ModeGraph& b) {
  if (a.supports().size() != b.supports().size()) return false;
  for (std::size_t s = 0; s < a.supports().size(); ++s) {
    const Support &x = a.supports()[s], &y = b.supports()[s];
    if (x.name != y.name || x.kind != y.kind || x.index != y.index) return false;
  }
  return true;
}

}  // namespace

ModeProduct::ModeProduct(std::vector<Object> objects) : objects_(std::move(objects)) {
  if (objects_.empty()) throw std::invalid_argument("a mode product needs at least one object");
  for (const Object& object : objects_)
    if (!sameSupports(object.graph, objects_.front().graph))
      throw std::invalid_argument("the mode graphs of '" + objects_.front().name + "' and '" + object.name +
                                  "' have different supports");
  grippers_ = grippersOf(objects_.front().graph);
  if (grippers_ > kMaxGrippers)
    throw std::invalid_argument("a mode product counts at most " + std::to_string(kMaxGrippers) + " grippers");
}

bool ModeProduct::allowed(const Modes& modes) const {
  if (static_cast<int>(modes.size()) != numObjects()) return false;
  std::vector<bool> holding(static_cast<std::size_t>(grippers_), false);
  for (int k = 0; k < numObjects(); ++k) {
    const int mode = at(modes, k);
    if (mode < 0 || mode >= object(k).graph.numModes()) return false;
    const int gripper = gripperOf(k, mode);
    if (gripper < 0) continue;
    if (at(holding, gripper)) return false;
    at(holding, gripper) = true;
  }
  return true;
}

std::int64_t ModeProduct::count() const {
  // Over the objects in turn, the number of ways to reach each set of grippers in use.
  std::vector<std::int64_t> ways(std::size_t{1} << grippers_, 0);
  ways[0] = 1;
  for (int k = 0; k < numObjects(); ++k) {
    std::int64_t resting = 0;
    std::vector<std::int64_t> held(static_cast<std::size_t>(grippers_), 0);  // modes per gripper
    for (int m = 0; m < object(k).graph.numModes(); ++m) {
      const int gripper = gripperOf(k, m);
      if (gripper < 0)
        ++resting;
      else
        ++at(held, gripper);
    }
    std::vector<std::int64_t> next(ways.size(), 0);
    for (std::size_t used = 0; used < ways.size(); ++used) {
      if (ways[used] == 0) continue;
      next[used] += ways[used] * resting;
      for (int g = 0; g < grippers_; ++g) {
        const std::size_t bit = std::size_t{1} << g;
        if (!(used & bit)) next[used | bit] += ways[used] * at(held, g);
      }
    }
    ways = std::move(next);
  }
  std::int64_t total = 0;
  for (std::int64_t w : ways) total += w;
  return total;
}

std::vector<ModeProduct::Modes> ModeProduct::neighbours(const Modes& modes) const {
  std::vector<Modes> result;
  if (!allowed(modes)) return result;
  std::vector<int> holder(static_cast<std::size_t>(grippers_), -1);  // the object each gripper holds
  for (int k = 0; k < numObjects(); ++k)
    if (const int g = gripperOf(k, at(modes, k)); g >= 0) at(holder, g) = k;
  for (int k = 0; k < numObjects(); ++k) {
    for (int next : object(k).graph.neighbours(at(modes, k))) {
      const int g = gripperOf(k, next);
      if (g >= 0 && at(holder, g) >= 0 && at(holder, g) != k) continue;  // it holds another object
      Modes switched = modes;
      at(switched, k) = next;
      result.push_back(std::move(switched));
    }
  }
  return result;
}

std::string ModeProduct::name(const Modes& modes) const {
  std::string text;
  for (int k = 0; k < numObjects() && k < static_cast<int>(modes.size()); ++k) {
    const int mode = at(modes, k);
    const bool valid = mode >= 0 && mode < object(k).graph.numModes();
    text += (k ? ", " : "") + object(k).name + " " + (valid ? object(k).graph.mode(mode).name : "?");
  }
  return text;
}

}  // namespace dcgplan
