#include "convex_hull.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <unordered_map>

namespace dcgplan::crosscheck {

namespace {

struct Face {
  std::array<int, 3> v{};
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
  double offset = 0.0;       // normal . x + offset = signed distance of x
  std::vector<int> outside;  // points above this face, to be added
  bool alive = true;
  int seen = -1;  // the point whose visible set last reached this face
};

std::uint64_t edgeKey(int from, int to) {
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(from)) << 32) | static_cast<std::uint32_t>(to);
}

class Quickhull {
 public:
  Quickhull(const std::vector<Eigen::Vector3d>& points, double eps) : p_(points), eps_(eps) {}

  HullMesh run() {
    start();
    while (true) {
      int face = -1;
      for (std::size_t f = 0; f < faces_.size() && face < 0; ++f)
        if (faces_[f].alive && !faces_[f].outside.empty()) face = static_cast<int>(f);
      if (face < 0) break;
      addPoint(face, farthestOutside(face));
    }
    return collect();
  }

 private:
  double height(const Face& f, int point) const { return f.normal.dot(p_[static_cast<std::size_t>(point)]) + f.offset; }

  int makeFace(int a, int b, int c) {
    Face f;
    f.v = {a, b, c};
    const Eigen::Vector3d& pa = p_[static_cast<std::size_t>(a)];
    f.normal = (p_[static_cast<std::size_t>(b)] - pa).cross(p_[static_cast<std::size_t>(c)] - pa).normalized();
    f.offset = -f.normal.dot(pa);
    const int id = static_cast<int>(faces_.size());
    faces_.push_back(std::move(f));
    for (int e = 0; e < 3; ++e)
      edges_[edgeKey(faces_.back().v[static_cast<std::size_t>(e)],
                     faces_.back().v[static_cast<std::size_t>((e + 1) % 3)])] = id;
    return id;
  }

  // A tetrahedron of extreme points, its faces turned outwards, every other point given to the
  // face it lies farthest above.
  void start() {
    const int n = static_cast<int>(p_.size());
    if (n < 4) throw std::invalid_argument("fewer than 4 points: no solid hull");
    int i0 = 0;
    for (int i = 1; i < n; ++i)
      if (p_[static_cast<std::size_t>(i)].x() < p_[static_cast<std::size_t>(i0)].x()) i0 = i;
    auto farthest = [&](auto&& measure) {
      int best = -1;
      double best_value = -1.0;
      for (int i = 0; i < n; ++i) {
        const double value = measure(p_[static_cast<std::size_t>(i)]);
        if (value > best_value) best_value = value, best = i;
      }
      return std::make_pair(best, best_value);
    };
    const Eigen::Vector3d a = p_[static_cast<std::size_t>(i0)];
    const auto [i1, d1] = farthest([&](const Eigen::Vector3d& x) { return (x - a).norm(); });
    if (d1 <= eps_) throw std::invalid_argument("all points coincide: no solid hull");
    const Eigen::Vector3d ab = (p_[static_cast<std::size_t>(i1)] - a).normalized();
    const auto [i2, d2] = farthest([&](const Eigen::Vector3d& x) { return ab.cross(x - a).norm(); });
    if (d2 <= eps_) throw std::invalid_argument("all points on a line: no solid hull");
    const Eigen::Vector3d normal = ab.cross(p_[static_cast<std::size_t>(i2)] - a).normalized();
    const auto [i3, d3] = farthest([&](const Eigen::Vector3d& x) { return std::abs(normal.dot(x - a)); });
    if (d3 <= eps_) throw std::invalid_argument("all points on a plane: no solid hull");

    const int corner[4] = {i0, i1, i2, i3};
    const Eigen::Vector3d centre = 0.25 * (p_[static_cast<std::size_t>(i0)] + p_[static_cast<std::size_t>(i1)] +
                                           p_[static_cast<std::size_t>(i2)] + p_[static_cast<std::size_t>(i3)]);
    const int sides[4][3] = {{0, 1, 2}, {0, 3, 1}, {1, 3, 2}, {2, 3, 0}};
    for (const auto& s : sides) {
      int x = corner[s[0]], y = corner[s[1]], z = corner[s[2]];
      const Eigen::Vector3d& px = p_[static_cast<std::size_t>(x)];
      const Eigen::Vector3d side_normal =
          (p_[static_cast<std::size_t>(y)] - px).cross(p_[static_cast<std::size_t>(z)] - px);
      if (side_normal.dot(centre - px) > 0.0) std::swap(y, z);
      makeFace(x, y, z);
    }
    std::vector<int> rest;
    for (int i = 0; i < n; ++i)
      if (i != i0 && i != i1 && i != i2 && i != i3) rest.push_back(i);
    assign(rest, 0);
  }

  // Gives each point to the live face from `first_face` on that it lies farthest above.
  void assign(const std::vector<int>& points, std::size_t first_face) {
    for (int point : points) {
      int best = -1;
      double best_height = eps_;
      for (std::size_t f = first_face; f < faces_.size(); ++f) {
        if (!faces_[f].alive) continue;
        const double h = height(faces_[f], point);
        if (h > best_height) best_height = h, best = static_cast<int>(f);
      }
      if (best >= 0) faces_[static_cast<std::size_t>(best)].outside.push_back(point);
    }
  }

  int farthestOutside(int face) const {
    const Face& f = faces_[static_cast<std::size_t>(face)];
    int best = f.outside.front();
    for (int point : f.outside)
      if (height(f, point) > height(f, best)) best = point;
    return best;
  }

  // The faces `point` sees, found from `face` across shared edges; their boundary (the horizon)
  // is joined to the point by new faces, and their points go to the new faces.
  void addPoint(int face, int point) {
    std::vector<int> visible = {face};
    faces_[static_cast<std::size_t>(face)].seen = point;
    std::vector<std::pair<int, int>> horizon;
    for (std::size_t i = 0; i < visible.size(); ++i) {
      const std::array<int, 3> v = faces_[static_cast<std::size_t>(visible[i])].v;
      for (int e = 0; e < 3; ++e) {
        const int from = v[static_cast<std::size_t>(e)], to = v[static_cast<std::size_t>((e + 1) % 3)];
        const auto across = edges_.find(edgeKey(to, from));
        if (across == edges_.end()) continue;  // cannot happen on a closed hull
        Face& neighbour = faces_[static_cast<std::size_t>(across->second)];
        if (neighbour.seen == point) continue;
        if (height(neighbour, point) > eps_) {
          neighbour.seen = point;
          visible.push_back(across->second);
        } else {
          horizon.emplace_back(from, to);
        }
      }
    }
    std::vector<int> orphans;
    for (int f : visible) {
      Face& dead = faces_[static_cast<std::size_t>(f)];
      dead.alive = false;
      for (int e = 0; e < 3; ++e) {
        const auto it =
            edges_.find(edgeKey(dead.v[static_cast<std::size_t>(e)], dead.v[static_cast<std::size_t>((e + 1) % 3)]));
        if (it != edges_.end() && it->second == f) edges_.erase(it);
      }
      for (int o : dead.outside)
        if (o != point) orphans.push_back(o);
      dead.outside.clear();
    }
    const std::size_t first_new = faces_.size();
    for (const auto& [from, to] : horizon) makeFace(from, to, point);
    assign(orphans, first_new);
  }

  HullMesh collect() const {
    HullMesh hull;
    std::unordered_map<int, int> index;
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      std::array<int, 3> t{};
      for (std::size_t i = 0; i < 3; ++i) {
        const auto [it, added] = index.emplace(f.v[i], static_cast<int>(hull.vertices.size()));
        if (added) hull.vertices.push_back(p_[static_cast<std::size_t>(f.v[i])]);
        t[i] = it->second;
      }
      hull.triangles.push_back(t);
    }
    return hull;
  }

  const std::vector<Eigen::Vector3d>& p_;
  const double eps_;
  std::vector<Face> faces_;
  std::unordered_map<std::uint64_t, int> edges_;  // directed edge -> the live face that has it
};

}  // namespace

HullMesh convexHull(const std::vector<Eigen::Vector3d>& points) {
  if (points.size() < 4) throw std::invalid_argument("fewer than 4 points: no solid hull");
  Eigen::Vector3d low = points.front(), high = points.front();
  for (const Eigen::Vector3d& p : points) {
    if (!p.allFinite()) throw std::invalid_argument("a point is not finite");
    low = low.cwiseMin(p);
    high = high.cwiseMax(p);
  }
  const double size = (high - low).norm();
  return Quickhull(points, std::max(1e-9 * size, 1e-15)).run();
}

}  // namespace dcgplan::crosscheck
