#include "dcgplan/geometry/scene.hpp"

#include <algorithm>
#include <stdexcept>

namespace dcgplan::geometry {

const char* exclusionName(Exclusion reason) {
  switch (reason) {
    case Exclusion::kNone: return "none";
    case Exclusion::kBothStatic: return "both static";
    case Exclusion::kRigid: return "rigidly connected";
    case Exclusion::kAdjacent: return "adjacent";
    case Exclusion::kTouching: return "touching at reference configuration";
    case Exclusion::kKeptApart: return "kept apart by joint limits";
    case Exclusion::kUser: return "user";
  }
  return "?";
}

void AllowedCollisionMatrix::resize(std::size_t bodies) {
  std::vector<Exclusion> next(bodies * bodies, Exclusion::kNone);
  for (std::size_t i = 0; i < std::min(n_, bodies); ++i)
    for (std::size_t j = 0; j < std::min(n_, bodies); ++j) next[i * bodies + j] = reasons_[i * n_ + j];
  n_ = bodies;
  reasons_ = std::move(next);
}

void AllowedCollisionMatrix::exclude(BodyId a, BodyId b, Exclusion reason) {
  if (a >= n_ || b >= n_) throw std::out_of_range("AllowedCollisionMatrix: body id out of range");
  if (reason == Exclusion::kNone || reasons_[index(a, b)] != Exclusion::kNone) return;
  reasons_[index(a, b)] = reason;
  reasons_[index(b, a)] = reason;
}

void AllowedCollisionMatrix::include(BodyId a, BodyId b) {
  if (a >= n_ || b >= n_) throw std::out_of_range("AllowedCollisionMatrix: body id out of range");
  reasons_[index(a, b)] = reasons_[index(b, a)] = Exclusion::kNone;
}

std::vector<BodyPair> AllowedCollisionMatrix::excludedPairs() const {
  std::vector<BodyPair> out;
  for (BodyId a = 0; a < n_; ++a)
    for (BodyId b = a + 1; b < n_; ++b)
      if (excluded(a, b)) out.push_back({a, b});
  return out;
}

BodyId SceneDescription::addBody(BodyDescription body) {
  if (findBody(body.name)) throw std::invalid_argument("collision scene: duplicate body name '" + body.name + "'");
  for (const PlacedShape& s : body.shapes) ConvexShape check(s.shape);  // validates sizes now
  const BodyId id = static_cast<BodyId>(bodies_.size());
  bodies_.push_back(std::move(body));
  acm_.resize(bodies_.size());
  if (bodies_.back().is_static) {
    for (BodyId other = 0; other < id; ++other)
      if (bodies_[other].is_static) acm_.exclude(id, other, Exclusion::kBothStatic);
  }
  return id;
}

std::optional<BodyId> SceneDescription::findBody(std::string_view name) const {
  for (std::size_t i = 0; i < bodies_.size(); ++i)
    if (bodies_[i].name == name) return static_cast<BodyId>(i);
  return std::nullopt;
}

CollisionScene::CollisionScene(std::shared_ptr<const SceneDescription> description)
    : description_(std::move(description)) {
  if (!description_) throw std::invalid_argument("CollisionScene: no description");
  const auto& bodies = description_->bodies();
  poses_.assign(bodies.size(), Pose::Identity());
  ranges_.resize(bodies.size());
  for (BodyId id = 0; id < bodies.size(); ++id) {
    ranges_[id].first = static_cast<std::uint32_t>(shapes_.size());
    ranges_[id].count = static_cast<std::uint32_t>(bodies[id].shapes.size());
    for (const PlacedShape& s : bodies[id].shapes) {
      shapes_.push_back(ShapeInstance{id, ConvexShape(s.shape), s.offset, s.offset, Aabb{}});
    }
  }
  for (BodyId a = 0; a < bodies.size(); ++a) {
    updateBody(a);
    for (BodyId b = a + 1; b < bodies.size(); ++b) {
      if (ranges_[a].count == 0 || ranges_[b].count == 0) continue;
      if (bodies[a].is_static && bodies[b].is_static) continue;
      if (description_->acm().excluded(a, b)) continue;
      candidates_.push_back({a, b});
    }
  }
  buffer_.resize(candidates_.size());
  last_normals_.assign(shapes_.size() * shapes_.size(), Eigen::Vector3d::Zero());
}

void CollisionScene::forgetLastNormals() {
  std::fill(last_normals_.begin(), last_normals_.end(), Eigen::Vector3d::Zero());
  for (const ShapeInstance& s : shapes_) s.shape.resetSupportStarts();
}

void CollisionScene::setPose(BodyId body, const Pose& pose) {
  poses_.at(body) = pose;
  updateBody(body);
}

void CollisionScene::updateBody(BodyId body) {
  BodyRange& range = ranges_[body];
  range.bounds = Aabb{Eigen::Vector3d::Constant(INFINITY), Eigen::Vector3d::Constant(-INFINITY)};
  for (std::uint32_t i = range.first; i < range.first + range.count; ++i) {
    ShapeInstance& s = shapes_[i];
    s.world = poses_[body] * s.offset;
    s.bounds = s.shape.worldBounds(s.world);
    range.bounds.min = range.bounds.min.cwiseMin(s.bounds.min);
    range.bounds.max = range.bounds.max.cwiseMax(s.bounds.max);
  }
}

namespace {
// Boxes closer than `margin` along every axis (a necessary condition for a distance <= margin).
inline bool near(const Aabb& x, const Aabb& y, double margin) {
  return (x.min.array() <= y.max.array() + margin).all() && (y.min.array() <= x.max.array() + margin).all();
}
}  // namespace

bool CollisionScene::nearBodies(BodyId a, BodyId b, double margin) const {
  return near(ranges_[a].bounds, ranges_[b].bounds, margin);
}

bool CollisionScene::bodyDistance(BodyId a, BodyId b, double margin, bool use_bounds, SignedDistance& out) {
  bool found = false;
  const BodyRange& ra = ranges_[a];
  const BodyRange& rb = ranges_[b];
  for (std::uint32_t i = ra.first; i < ra.first + ra.count; ++i) {
    const ShapeInstance& sa = shapes_[i];
    for (std::uint32_t j = rb.first; j < rb.first + rb.count; ++j) {
      const ShapeInstance& sb = shapes_[j];
      if (use_bounds && !near(sa.bounds, sb.bounds, margin)) continue;
      ++last_narrow_phase_;
      if (use_bounds && DistanceSolver::fartherThan(sa.shape, sa.world, sb.shape, sb.world, margin)) continue;
      Eigen::Vector3d* last_normal = use_bounds ? &last_normals_[i * shapes_.size() + j] : nullptr;
      const SignedDistance d = solver_.compute(sa.shape, sa.world, sb.shape, sb.world, last_normal);
      if (last_normal != nullptr) *last_normal = d.normal;
      if (!found || d.distance < out.distance) out = d;
      found = true;
    }
  }
  return found;
}

bool CollisionScene::excludedNow(const DistanceQuery& query, BodyId a, BodyId b) {
  for (const BodyPair& p : query.also_excluded)
    if ((p.a == a && p.b == b) || (p.a == b && p.b == a)) return true;
  return false;
}

std::size_t CollisionScene::computeDistances(const DistanceQuery& query, std::span<PairDistance> out) {
  if (out.size() < candidates_.size())
    throw std::length_error("CollisionScene::computeDistances: buffer smaller than maxPairs()");
  last_narrow_phase_ = 0;
  const double margin = query.activation_distance;
  std::size_t n = 0;
  for (const BodyPair& pair : candidates_) {
    if (!nearBodies(pair.a, pair.b, margin)) continue;
    if (!query.also_excluded.empty() && excludedNow(query, pair.a, pair.b)) continue;
    PairDistance& slot = out[n];
    if (!bodyDistance(pair.a, pair.b, margin, true, slot.result)) continue;
    if (slot.result.distance > margin) continue;
    slot.a = pair.a;
    slot.b = pair.b;
    ++n;
  }
  return n;
}

std::span<const PairDistance> CollisionScene::computeDistances(const DistanceQuery& query) {
  const std::size_t n = computeDistances(query, std::span<PairDistance>(buffer_));
  return {buffer_.data(), n};
}

std::size_t CollisionScene::computeDistancesBruteForce(const DistanceQuery& query, std::span<PairDistance> out) {
  if (out.size() < candidates_.size())
    throw std::length_error("CollisionScene::computeDistancesBruteForce: buffer smaller than maxPairs()");
  last_narrow_phase_ = 0;
  std::size_t n = 0;
  for (const BodyPair& pair : candidates_) {
    if (excludedNow(query, pair.a, pair.b)) continue;
    PairDistance& slot = out[n];
    if (!bodyDistance(pair.a, pair.b, 0.0, false, slot.result)) continue;
    if (slot.result.distance > query.activation_distance) continue;
    slot.a = pair.a;
    slot.b = pair.b;
    ++n;
  }
  return n;
}

SignedDistance CollisionScene::distance(BodyId a, BodyId b) {
  if (a >= ranges_.size() || b >= ranges_.size())
    throw std::out_of_range("CollisionScene::distance: body id out of range");
  SignedDistance d;
  if (!bodyDistance(a, b, 0.0, false, d)) throw std::invalid_argument("CollisionScene::distance: a body has no shapes");
  return d;
}

std::vector<BodyPair> touchingPairs(CollisionScene& scene, double tolerance) {
  std::vector<PairDistance> buffer(scene.maxPairs());
  const std::size_t n = scene.computeDistances(DistanceQuery{tolerance, {}}, buffer);
  std::vector<BodyPair> out;
  for (std::size_t i = 0; i < n; ++i) out.push_back({buffer[i].a, buffer[i].b});
  return out;
}

std::vector<BodyPair> excludeTouchingPairs(SceneDescription& description, CollisionScene& scene,
                                           std::span<const BodyId> mode_dependent, double tolerance) {
  auto involved = [&](BodyId body) {
    return std::find(mode_dependent.begin(), mode_dependent.end(), body) != mode_dependent.end();
  };
  std::vector<BodyPair> excluded;
  for (const BodyPair& pair : touchingPairs(scene, tolerance)) {
    if (involved(pair.a) || involved(pair.b) || scene.distance(pair.a, pair.b).distance < -tolerance) continue;
    description.acm().exclude(pair.a, pair.b, Exclusion::kTouching);
    excluded.push_back(pair);
  }
  return excluded;
}

}  // namespace dcgplan::geometry
