#pragma once
// The collision bodies of a stored world in FCL, and which of their pairs are checked.
//
// Bodies: every robot link with collision elements ("ROBOT/LINK"), the cube (its name), every
// surface as a slab 0.02 m thick under its top face ("surface/NAME"), every obstacle
// ("obstacle/NAME"). URDF boxes, cylinders and spheres are FCL's primitives; a mesh is the convex
// hull of its vertices (fcl::Convex), and also, for the closest approach, the mesh itself (an FCL
// BVH of its triangles). A mesh obstacle is the hull of its stored vertices.
//
// Pairs never checked: two static bodies (surfaces, obstacles); two links of one robot that never
// move relative to each other or that one moving joint joins; pairs whose distance lies within
// +-touching at the start (not the cube's: its contacts depend on the mode).

#include <fcl/fcl.h>
#include <Eigen/Geometry>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "stored_robot.hpp"

namespace dcgplan::crosscheck {

inline constexpr double kSurfaceSlabThickness = 0.02;

// The signed distance of two placed shapes: exact when apart (GJK) and when they overlap by more
// than 0.1 mm (EPA); for a shallower contact an upper bound of the depth (FCL's contact). NaN
// when FCL cannot measure it.
double signedDistance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b);

enum class PairRule : std::uint8_t { kChecked, kStatic, kRigid, kAdjacent, kTouching };
const char* pairRuleName(PairRule rule);  // "rigid", "adjacent", "touching at start" (and "static", "")

struct BodyShape {
  CollisionElement::Kind kind = CollisionElement::Kind::kBox;
  Eigen::Isometry3d offset = Eigen::Isometry3d::Identity();  // in the body's frame
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  double radius = 0.0, length = 0.0;
  std::shared_ptr<const std::vector<Eigen::Vector3d>> hull_vertices;  // meshes
  std::shared_ptr<fcl::CollisionGeometryd> solid;                     // the primitive or the hull
  std::shared_ptr<fcl::CollisionGeometryd> mesh;                      // meshes: the triangles themselves
  // How far the shape at `pose` reaches along the unit vector `direction`.
  double reach(const Eigen::Isometry3d& pose, const Eigen::Vector3d& direction) const;
};

struct Body {
  std::string name;
  bool is_static = false;
  int robot = -1, link = -1;  // a robot link's
  std::vector<BodyShape> shapes;
};

class CollisionWorld {
 public:
  // Throws InputError for a robot mesh that cannot be read or has no solid hull; an obstacle whose
  // stored mesh has no hull is left out and named in `bad_obstacles`.
  CollisionWorld(const WorldData& world, std::vector<StoredRobot>& robots, std::vector<std::string>& bad_obstacles);

  const std::vector<Body>& bodies() const { return bodies_; }
  std::size_t robotBody(int robot, int link) const {
    return robot_links_[static_cast<std::size_t>(robot)][static_cast<std::size_t>(link)];
  }
  static constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t object() const { return object_; }
  std::size_t surface(std::size_t index) const { return surfaces_[index]; }
  // The bodies rigid to the robot's tool link (its gripper).
  const std::vector<std::size_t>& gripper(int robot) const { return grippers_[static_cast<std::size_t>(robot)]; }

  void setPose(std::size_t body, const Eigen::Isometry3d& pose);
  // Every link of the robot from the link poses (StoredRobot::linkPoses).
  void setRobotPoses(int robot, const std::vector<Eigen::Isometry3d>& link_poses);
  const Eigen::Isometry3d& pose(std::size_t body) const { return poses_[body]; }

  PairRule rule(std::size_t a, std::size_t b) const { return rules_[a * bodies_.size() + b]; }
  // Pairs within +-tolerance now become kTouching (call with the start poses).
  void excludeTouching(double tolerance);
  std::size_t checkedPairs() const;

  // The signed distance of the two bodies (the least over their shapes; meshes as hulls), or
  // nullopt when their bounding boxes are farther apart than `margin` or a pose is not finite; NaN
  // when FCL cannot measure a pair of their shapes.
  std::optional<double> distance(std::size_t a, std::size_t b, double margin);
  // The same with the meshes themselves (exact when apart; FCL's penetration estimate otherwise).
  double meshDistance(std::size_t a, std::size_t b);
  bool hasMesh(std::size_t body) const;
  std::size_t queries() const { return queries_; }

 private:
  struct Placed {
    std::unique_ptr<fcl::CollisionObjectd> solid;
    std::unique_ptr<fcl::CollisionObjectd> mesh;  // meshes only
  };
  std::size_t addBody(Body body, const Eigen::Isometry3d& pose);
  BodyShape meshShape(const CollisionElement& element);
  void setRule(std::size_t a, std::size_t b, PairRule rule);
  double shapeDistance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b);

  std::vector<Body> bodies_;
  std::vector<Eigen::Isometry3d> poses_;
  std::vector<std::vector<Placed>> placed_;  // per body, per shape
  std::vector<fcl::AABBd> bounds_;           // per body, of its shapes
  std::vector<bool> finite_;                 // per body: its pose is finite (else it is not measured)
  std::vector<std::vector<std::size_t>> robot_links_;
  std::vector<std::vector<std::size_t>> grippers_;
  std::size_t object_ = kNone;
  std::vector<std::size_t> surfaces_;
  std::vector<PairRule> rules_;
  std::size_t queries_ = 0;
  std::map<std::string, BodyShape> mesh_cache_;  // by file and scale: two robots share their meshes
};

}  // namespace dcgplan::crosscheck
