#pragma once
// Collision scenes: an immutable description shared by all threads (bodies made of convex shapes,
// an allowed-collision matrix) and a per-worker CollisionScene that owns its Bullet shapes, takes
// the body poses of each step and reports every non-excluded pair within an activation distance.
//
//   auto description = std::make_shared<SceneDescription>();
//   BodyId link = description->addBody({"A/link_1", {{Cylinder{0.065, 0.2}, offset}}, false});
//   ...exclude pairs...
//   CollisionScene scene(description);           // one per worker thread
//   scene.setPose(link, link_pose);              // every step, for every moving body
//   std::span<const PairDistance> pairs = scene.computeDistances({.activation_distance = 0.1});

#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/distance.hpp"
#include "dcgplan/geometry/shapes.hpp"

namespace dcgplan::geometry {

using BodyId = std::uint32_t;

struct BodyDescription {
  std::string name;
  std::vector<PlacedShape> shapes;  // offsets relative to the body frame (the pose set per step)
  // Static bodies (obstacles, surfaces) never move: pairs of two static bodies are never checked.
  bool is_static = false;
};

struct BodyPair {
  BodyId a = 0;
  BodyId b = 0;
  friend bool operator==(const BodyPair&, const BodyPair&) = default;
};

// Why a pair is never checked.
enum class Exclusion : std::uint8_t {
  kNone = 0,
  kBothStatic,  // two static bodies
  kRigid,       // same rigid body of a robot (links joined by fixed joints only)
  kAdjacent,    // robot links whose rigid bodies are joined by one movable joint
  kTouching,    // already in contact at the reference (zero / start) configuration
  kKeptApart,   // robot links that the joint limits keep apart (kept_apart.hpp; controllers only)
  kUser,        // excluded by the caller
};
const char* exclusionName(Exclusion reason);

// Symmetric matrix of exclusions over the bodies of a scene.
class AllowedCollisionMatrix {
 public:
  explicit AllowedCollisionMatrix(std::size_t bodies = 0) { resize(bodies); }
  void resize(std::size_t bodies);
  std::size_t size() const { return n_; }
  // Records the first reason given for a pair (later calls for an excluded pair are ignored).
  void exclude(BodyId a, BodyId b, Exclusion reason = Exclusion::kUser);
  void include(BodyId a, BodyId b);  // checks the pair again
  bool excluded(BodyId a, BodyId b) const { return reason(a, b) != Exclusion::kNone; }
  Exclusion reason(BodyId a, BodyId b) const { return reasons_[index(a, b)]; }
  std::vector<BodyPair> excludedPairs() const;  // a < b

 private:
  std::size_t index(BodyId a, BodyId b) const { return static_cast<std::size_t>(a) * n_ + b; }
  std::size_t n_ = 0;
  std::vector<Exclusion> reasons_;
};

// The immutable part of a scene. Build it, then share it (as shared_ptr<const SceneDescription>)
// between the CollisionScene of every worker.
class SceneDescription {
 public:
  // Adds a body; pairs of static bodies are excluded (kBothStatic). Throws std::invalid_argument
  // for a duplicate name or an invalid shape.
  BodyId addBody(BodyDescription body);

  std::size_t bodyCount() const { return bodies_.size(); }
  const BodyDescription& body(BodyId id) const { return bodies_.at(id); }
  const std::vector<BodyDescription>& bodies() const { return bodies_; }
  std::optional<BodyId> findBody(std::string_view name) const;

  AllowedCollisionMatrix& acm() { return acm_; }
  const AllowedCollisionMatrix& acm() const { return acm_; }

 private:
  std::vector<BodyDescription> bodies_;
  AllowedCollisionMatrix acm_;
};

// One non-excluded pair within the activation distance. The body with the smaller id is A.
struct PairDistance {
  BodyId a = 0;
  BodyId b = 0;
  SignedDistance result;  // closest pair of shapes of the two bodies; normal from B towards A
};

struct DistanceQuery {
  double activation_distance = 0.10;  // report pairs with distance <= this
  // Pairs excluded for this query only, on top of the matrix: mode-dependent exclusions such as
  // the cube and the gripper holding it, or the cube and the surface it rests on.
  std::span<const BodyPair> also_excluded = {};
};

// Per-thread collision scene: owns its Bullet shapes, solver and buffers. Nothing is shared and
// mutated; after construction, setPose/computeDistances do not allocate.
class CollisionScene {
 public:
  explicit CollisionScene(std::shared_ptr<const SceneDescription> description);

  const SceneDescription& description() const { return *description_; }
  std::size_t bodyCount() const { return poses_.size(); }

  void setPose(BodyId body, const Pose& pose);
  const Pose& pose(BodyId body) const { return poses_.at(body); }

  // Upper bound of the number of pairs a query reports (the candidate pairs: not excluded by the
  // matrix, both bodies with shapes, not both static).
  std::size_t maxPairs() const { return candidates_.size(); }

  // Broad phase (AABBs expanded by the activation distance) then narrow phase on the overlapping
  // shape pairs; writes the pairs with distance <= activation_distance to `out` (in candidate
  // order: by body a, then b) and returns how many there are. `out` must hold maxPairs() entries
  // (std::length_error otherwise, before any work).
  std::size_t computeDistances(const DistanceQuery& query, std::span<PairDistance> out);
  // Same into an internal buffer, valid until the next call.
  std::span<const PairDistance> computeDistances(const DistanceQuery& query);

  // Reference: narrow phase on every candidate pair, no broad phase (tests, verification).
  std::size_t computeDistancesBruteForce(const DistanceQuery& query, std::span<PairDistance> out);

  // Exact distance of any two bodies with shapes (ignores the matrix and the activation distance).
  SignedDistance distance(BodyId a, BodyId b);

  // Narrow-phase shape pairs of the last computeDistances call: those whose bounding boxes are
  // near, each bounded from below and, unless the bound proves it far, measured exactly.
  std::size_t lastNarrowPhaseCount() const { return last_narrow_phase_; }
  std::size_t fallbackCount() const { return solver_.fallbackCount(); }
  // computeDistances starts each shape pair's GJK from the normal it found for that pair last
  // time. The distances then depend on the queries before, within DistanceSolver's accuracy:
  // forgetting them makes a sequence of queries give the same results wherever it runs (as does
  // forgetting where the hulls start climbing to their support points).
  void forgetLastNormals();
  // See DistanceSolver::setAccuracy.
  void setAccuracy(double accuracy) { solver_.setAccuracy(accuracy); }

 private:
  struct ShapeInstance {
    BodyId body;
    ConvexShape shape;
    Pose offset;
    Pose world;
    Aabb bounds;
  };
  struct BodyRange {
    std::uint32_t first = 0;
    std::uint32_t count = 0;
    Aabb bounds;
  };

  void updateBody(BodyId body);
  bool nearBodies(BodyId a, BodyId b, double margin) const;
  // Minimum over the shape pairs of the two bodies; false if no shape pair is within `margin` by
  // the AABB test (when use_bounds).
  bool bodyDistance(BodyId a, BodyId b, double margin, bool use_bounds, SignedDistance& out);
  static bool excludedNow(const DistanceQuery& query, BodyId a, BodyId b);

  std::shared_ptr<const SceneDescription> description_;
  std::vector<ShapeInstance> shapes_;
  std::vector<BodyRange> ranges_;
  std::vector<Pose> poses_;
  std::vector<BodyPair> candidates_;
  std::vector<PairDistance> buffer_;
  DistanceSolver solver_;
  std::vector<Eigen::Vector3d> last_normals_;  // by shape pair (i * shapes + j), zero: none yet
  std::size_t last_narrow_phase_ = 0;
};

// Pairs (not excluded yet, not both static) whose distance at the scene's current poses is at most
// `tolerance`: the pairs "touching at the reference configuration" to exclude.
std::vector<BodyPair> touchingPairs(CollisionScene& scene, double tolerance = 1e-3);

// The one rule for which pairs a scene never checks, shared by the controllers' barriers and the
// verifier: besides rigid and adjacent links (addRobot) and two static bodies, the pairs that touch
// in the start state, i.e. whose signed distance at the scene's current poses lies within
// +-tolerance (a robot's base standing on the table, links of a real arm whose meshes meet at a
// joint). Pairs involving a body in `mode_dependent` (the cube: its contacts depend on the mode)
// are kept, and so are deeper overlaps, so that an invalid start is reported rather than hidden.
// Excludes them in `description` (Exclusion::kTouching) and returns them. `scene` must have been
// made from `description` and hold the start poses.
std::vector<BodyPair> excludeTouchingPairs(SceneDescription& description, CollisionScene& scene,
                                           std::span<const BodyId> mode_dependent, double tolerance = 1e-3);

}  // namespace dcgplan::geometry
