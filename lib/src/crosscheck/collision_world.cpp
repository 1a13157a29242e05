#include "collision_world.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "convex_hull.hpp"
#include "dcgplan/core/error.hpp"
#include "mesh_file.hpp"

namespace dcgplan::crosscheck {

namespace {

fcl::Transform3d fclPose(const Eigen::Isometry3d& pose) {
  fcl::Transform3d t = fcl::Transform3d::Identity();
  t.linear() = pose.linear();
  t.translation() = pose.translation();
  return t;
}

std::shared_ptr<fcl::CollisionGeometryd> convexOf(const HullMesh& hull) {
  auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(hull.vertices.begin(), hull.vertices.end());
  auto faces = std::make_shared<std::vector<int>>();
  for (const std::array<int, 3>& t : hull.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
  return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(hull.triangles.size()), faces);
}

std::shared_ptr<fcl::CollisionGeometryd> bvhOf(const std::vector<Eigen::Vector3d>& vertices,
                                               const std::vector<std::array<int, 3>>& triangles) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  std::vector<fcl::Vector3d> points(vertices.begin(), vertices.end());
  std::vector<fcl::Triangle> faces;
  faces.reserve(triangles.size());
  for (const std::array<int, 3>& t : triangles)
    faces.emplace_back(static_cast<std::size_t>(t[0]), static_cast<std::size_t>(t[1]), static_cast<std::size_t>(t[2]));
  model->beginModel(static_cast<int>(faces.size()), static_cast<int>(points.size()));
  model->addSubModel(points, faces);
  model->endModel();
  return model;
}

BodyShape boxShape(const Eigen::Vector3d& size, const Eigen::Isometry3d& offset) {
  BodyShape s;
  s.kind = CollisionElement::Kind::kBox;
  s.size = size;
  s.offset = offset;
  s.solid = std::make_shared<fcl::Boxd>(size.x(), size.y(), size.z());
  return s;
}

[[noreturn]] void refuseMesh(const std::string& file, const std::string& message) {
  Diagnostic d;
  d.file = file;
  d.message = message;
  throw InputError(std::move(d));
}

}  // namespace

const char* pairRuleName(PairRule rule) {
  switch (rule) {
    case PairRule::kChecked: return "";
    case PairRule::kStatic: return "static";
    case PairRule::kRigid: return "rigid";
    case PairRule::kAdjacent: return "adjacent";
    case PairRule::kTouching: return "touching at start";
  }
  return "?";
}

double BodyShape::reach(const Eigen::Isometry3d& pose, const Eigen::Vector3d& direction) const {
  const Eigen::Vector3d local = pose.linear().transpose() * direction;  // in the shape's frame
  const double centre = direction.dot(pose.translation());
  switch (kind) {
    case CollisionElement::Kind::kBox: return centre + 0.5 * size.cwiseProduct(local.cwiseAbs()).sum();
    case CollisionElement::Kind::kSphere: return centre + radius;
    case CollisionElement::Kind::kCylinder:
      return centre + radius * local.head<2>().norm() + 0.5 * length * std::abs(local.z());
    case CollisionElement::Kind::kMesh: {
      double farthest = -1e300;
      for (const Eigen::Vector3d& v : *hull_vertices) farthest = std::max(farthest, local.dot(v));
      return centre + farthest;
    }
  }
  return centre;
}

BodyShape CollisionWorld::meshShape(const CollisionElement& element) {
  std::ostringstream key;
  key.precision(17);
  key << element.mesh_file.string() << '|' << element.scale.transpose();
  auto cached = mesh_cache_.find(key.str());
  if (cached == mesh_cache_.end()) {
    const TriangleSoup soup = readMeshFile(element.mesh_file, element.scale);
    HullMesh hull;
    try {
      hull = convexHull(soup.vertices);
    } catch (const std::invalid_argument& e) {
      refuseMesh(element.mesh_file.string(), std::string("the mesh has no solid convex hull: ") + e.what());
    }
    BodyShape s;
    s.kind = CollisionElement::Kind::kMesh;
    s.hull_vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(hull.vertices);
    s.solid = convexOf(hull);
    s.mesh = bvhOf(soup.vertices, soup.triangles);
    cached = mesh_cache_.emplace(key.str(), std::move(s)).first;
  }
  BodyShape s = cached->second;
  s.offset = element.origin;
  return s;
}

CollisionWorld::CollisionWorld(const WorldData& world, std::vector<StoredRobot>& robots,
                               std::vector<std::string>& bad_obstacles) {
  for (std::size_t r = 0; r < robots.size(); ++r) {
    const StoredRobot& robot = robots[r];
    robot_links_.emplace_back(robot.links().size(), kNone);
    for (std::size_t l = 0; l < robot.links().size(); ++l) {
      const RobotLink& link = robot.links()[l];
      if (link.collisions.empty()) continue;
      Body body;
      body.name = robot.name() + "/" + link.name;
      body.robot = static_cast<int>(r);
      body.link = static_cast<int>(l);
      for (const CollisionElement& e : link.collisions) {
        if (e.kind == CollisionElement::Kind::kMesh) {
          body.shapes.push_back(meshShape(e));
          continue;
        }
        BodyShape s;
        s.kind = e.kind;
        s.offset = e.origin;
        s.size = e.size;
        s.radius = e.radius;
        s.length = e.length;
        if (e.kind == CollisionElement::Kind::kBox)
          s.solid = std::make_shared<fcl::Boxd>(e.size.x(), e.size.y(), e.size.z());
        else if (e.kind == CollisionElement::Kind::kCylinder)
          s.solid = std::make_shared<fcl::Cylinderd>(e.radius, e.length);
        else
          s.solid = std::make_shared<fcl::Sphered>(e.radius);
        body.shapes.push_back(std::move(s));
      }
      robot_links_[r][l] = addBody(std::move(body), Eigen::Isometry3d::Identity());
    }
  }
  Body cube;
  cube.name = world.object_name;
  cube.shapes.push_back(boxShape(world.object_size, Eigen::Isometry3d::Identity()));
  object_ = addBody(std::move(cube), Eigen::Isometry3d::Identity());
  for (const SurfaceWorldData& s : world.surfaces) {
    Body slab;
    slab.name = "surface/" + s.name;
    slab.is_static = true;
    Eigen::Isometry3d under_top = Eigen::Isometry3d::Identity();
    under_top.translation().z() = -0.5 * kSurfaceSlabThickness;
    slab.shapes.push_back(boxShape(Eigen::Vector3d(s.extent.x(), s.extent.y(), kSurfaceSlabThickness), under_top));
    surfaces_.push_back(addBody(std::move(slab), poseOf(s.pose)));
  }
  for (const ObstacleWorldData& o : world.obstacles) {
    Body obstacle;
    obstacle.name = "obstacle/" + o.name;
    obstacle.is_static = true;
    if (o.shape == "box") {
      obstacle.shapes.push_back(boxShape(o.size, Eigen::Isometry3d::Identity()));
    } else {
      std::vector<Eigen::Vector3d> points;
      for (Eigen::Index i = 0; i < o.vertices.rows(); ++i) points.emplace_back(o.vertices.row(i).transpose());
      HullMesh hull;
      try {
        hull = convexHull(points);
      } catch (const std::invalid_argument& e) {
        bad_obstacles.push_back("obstacle " + o.name + ": its stored mesh has no solid hull (" + e.what() + ")");
        continue;
      }
      BodyShape s;
      s.kind = CollisionElement::Kind::kMesh;
      s.hull_vertices = std::make_shared<const std::vector<Eigen::Vector3d>>(hull.vertices);
      s.solid = convexOf(hull);
      std::vector<std::array<int, 3>> triangles;
      bool indices_ok = o.faces.rows() > 0;
      for (Eigen::Index f = 0; f < o.faces.rows(); ++f) {
        triangles.push_back({o.faces(f, 0), o.faces(f, 1), o.faces(f, 2)});
        for (int c = 0; c < 3; ++c) indices_ok = indices_ok && o.faces(f, c) >= 0 && o.faces(f, c) < o.vertices.rows();
      }
      if (indices_ok) s.mesh = bvhOf(points, triangles);
      obstacle.shapes.push_back(std::move(s));
    }
    addBody(std::move(obstacle), poseOf(o.pose));
  }

  // The pairs never checked, but for the touching ones (excludeTouching, at the start).
  const std::size_t n = bodies_.size();
  rules_.assign(n * n, PairRule::kChecked);
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = a + 1; b < n; ++b) {
      const Body& x = bodies_[a];
      const Body& y = bodies_[b];
      if (x.is_static && y.is_static) {
        setRule(a, b, PairRule::kStatic);
      } else if (x.robot >= 0 && x.robot == y.robot) {
        const StoredRobot& robot = robots[static_cast<std::size_t>(x.robot)];
        if (robot.rigid(x.link, y.link))
          setRule(a, b, PairRule::kRigid);
        else if (robot.movingJointsBetween(x.link, y.link) == 1)
          setRule(a, b, PairRule::kAdjacent);
      }
    }
  }
  for (std::size_t r = 0; r < robots.size(); ++r) {
    std::vector<std::size_t> gripper;
    const int tool = robots[r].toolLink();
    for (std::size_t l = 0; tool >= 0 && l < robots[r].links().size(); ++l)
      if (robot_links_[r][l] != kNone && robots[r].rigid(static_cast<int>(l), tool))
        gripper.push_back(robot_links_[r][l]);
    grippers_.push_back(std::move(gripper));
  }
}

std::size_t CollisionWorld::addBody(Body body, const Eigen::Isometry3d& pose) {
  std::vector<Placed> placed;
  for (const BodyShape& s : body.shapes) {
    Placed p;
    p.solid = std::make_unique<fcl::CollisionObjectd>(s.solid);
    if (s.mesh) p.mesh = std::make_unique<fcl::CollisionObjectd>(s.mesh);
    placed.push_back(std::move(p));
  }
  bodies_.push_back(std::move(body));
  placed_.push_back(std::move(placed));
  poses_.push_back(Eigen::Isometry3d::Identity());
  finite_.push_back(true);
  bounds_.emplace_back();
  setPose(bodies_.size() - 1, pose);
  return bodies_.size() - 1;
}

void CollisionWorld::setRule(std::size_t a, std::size_t b, PairRule rule) {
  rules_[a * bodies_.size() + b] = rule;
  rules_[b * bodies_.size() + a] = rule;
}

void CollisionWorld::setPose(std::size_t body, const Eigen::Isometry3d& pose) {
  poses_[body] = pose;
  finite_[body] = pose.matrix().allFinite();  // a NaN joint value: reported by the joint checks
  if (!finite_[body]) return;
  const Body& b = bodies_[body];
  fcl::AABBd box;
  for (std::size_t i = 0; i < b.shapes.size(); ++i) {
    const fcl::Transform3d world = fclPose(pose * b.shapes[i].offset);
    Placed& p = placed_[body][i];
    p.solid->setTransform(world);
    p.solid->computeAABB();
    if (p.mesh) {
      p.mesh->setTransform(world);
      p.mesh->computeAABB();
    }
    if (i == 0)
      box = p.solid->getAABB();
    else
      box += p.solid->getAABB();
  }
  bounds_[body] = box;
}

void CollisionWorld::setRobotPoses(int robot, const std::vector<Eigen::Isometry3d>& link_poses) {
  const std::vector<std::size_t>& links = robot_links_[static_cast<std::size_t>(robot)];
  for (std::size_t l = 0; l < links.size(); ++l)
    if (links[l] != kNone) setPose(links[l], link_poses[l]);
}

namespace {

// GJK gives the distance of shapes apart. For shapes in contact the depth comes from FCL's
// contact (MPR; the separating axes for two boxes), an upper bound of the penetration depth: when
// it is below kShallow that is close enough for every decision (tolerances are 1 mm). A deeper one
// is measured exactly by EPA, which is not called for shapes barely touching: there FCL's EPA can
// meet a degenerate polytope (two faces flush, a base standing on the table) and abort.
double measuredDistance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b) {
  constexpr double kShallow = 1e-4;
  fcl::DistanceRequestd request;
  request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::DistanceResultd result;
  fcl::distance(&a, &b, request, result);
  if (result.min_distance > 0.0) return result.min_distance;
  fcl::CollisionRequestd contact_request(1, true);
  contact_request.gjk_solver_type = fcl::GST_LIBCCD;
  fcl::CollisionResultd contacts;
  fcl::collide(&a, &b, contact_request, contacts);
  double depth = 0.0;
  for (std::size_t i = 0; i < contacts.numContacts(); ++i)
    depth = std::max(depth, contacts.getContact(i).penetration_depth);
  if (depth <= kShallow) return -depth;
  request.enable_signed_distance = true;
  result.clear();
  fcl::distance(&a, &b, request, result);
  return result.min_distance;
}

}  // namespace

double signedDistance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b) {
  try {
    return measuredDistance(a, b);
  } catch (const std::exception&) {  // FCL refused a degenerate simplex (coordinates far beyond any world)
    return std::numeric_limits<double>::quiet_NaN();
  }
}

double CollisionWorld::shapeDistance(fcl::CollisionObjectd& a, fcl::CollisionObjectd& b) {
  ++queries_;
  return signedDistance(a, b);
}

namespace {
// The largest gap between two boxes along an axis: a lower bound of the distance of what they hold.
double boxGap(const fcl::AABBd& a, const fcl::AABBd& b) {
  return std::max({a.min_.x() - b.max_.x(), b.min_.x() - a.max_.x(), a.min_.y() - b.max_.y(), b.min_.y() - a.max_.y(),
                   a.min_.z() - b.max_.z(), b.min_.z() - a.max_.z()});
}
}  // namespace

std::optional<double> CollisionWorld::distance(std::size_t a, std::size_t b, double margin) {
  if (!finite_[a] || !finite_[b] || boxGap(bounds_[a], bounds_[b]) > margin) return std::nullopt;
  std::optional<double> least;
  for (Placed& x : placed_[a]) {
    for (Placed& y : placed_[b]) {
      if (boxGap(x.solid->getAABB(), y.solid->getAABB()) > margin) continue;
      const double d = shapeDistance(*x.solid, *y.solid);
      if (std::isnan(d)) return d;  // not measured: the caller reports it
      if (!least || d < *least) least = d;
    }
  }
  return least;
}

double CollisionWorld::meshDistance(std::size_t a, std::size_t b) {
  double least = 1e300;
  if (!finite_[a] || !finite_[b]) return std::numeric_limits<double>::quiet_NaN();
  for (Placed& x : placed_[a])
    for (Placed& y : placed_[b])
      least = std::min(least, shapeDistance(x.mesh ? *x.mesh : *x.solid, y.mesh ? *y.mesh : *y.solid));
  return least;
}

bool CollisionWorld::hasMesh(std::size_t body) const {
  for (const Placed& p : placed_[body])
    if (p.mesh) return true;
  return false;
}

void CollisionWorld::excludeTouching(double tolerance) {
  for (std::size_t a = 0; a < bodies_.size(); ++a) {
    for (std::size_t b = a + 1; b < bodies_.size(); ++b) {
      if (rule(a, b) != PairRule::kChecked || a == object_ || b == object_) continue;
      const std::optional<double> d = distance(a, b, tolerance);
      if (d && std::abs(*d) <= tolerance) setRule(a, b, PairRule::kTouching);
    }
  }
}

std::size_t CollisionWorld::checkedPairs() const {
  std::size_t n = 0;
  for (std::size_t a = 0; a < bodies_.size(); ++a)
    for (std::size_t b = a + 1; b < bodies_.size(); ++b) n += rule(a, b) == PairRule::kChecked ? 1 : 0;
  return n;
}

}  // namespace dcgplan::crosscheck
