#include "dcgplan/geometry/kept_apart.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>
#include <queue>

#include "dcgplan/geometry/distance.hpp"
#include "dcgplan/kinematics/algorithms.hpp"

namespace dcgplan::geometry {
namespace {

// The joints on the tree path from link `from` to link `to`, in that order (fixed ones included).
std::vector<int> pathJoints(const kinematics::KinematicModel& model, int from, int to) {
  const int top = model.commonAncestor(from, to);
  std::vector<int> up, down;
  for (int l = from; l != top; l = model.link(l).parent_link) up.push_back(model.link(l).parent_joint);
  for (int l = to; l != top; l = model.link(l).parent_link) down.push_back(model.link(l).parent_joint);
  up.insert(up.end(), down.rbegin(), down.rend());
  return up;
}

// An upper bound of the distance between the frames of links a and b in any configuration: a
// revolute joint turns its child frame about the frame's own origin, so only the joints' offsets
// add up.
double frameDistanceBound(const kinematics::KinematicModel& model, int a, int b) {
  double length = 0.0;
  for (int j : pathJoints(model, a, b)) length += model.joint(j).origin.translation().norm();
  return length;
}

// The corners of the bounding boxes of a body's shapes, in its link's frame.
std::vector<Eigen::Vector3d> bodyCorners(const BodyDescription& body) {
  std::vector<Eigen::Vector3d> corners;
  for (const PlacedShape& placed : body.shapes) {
    const ConvexShape shape(placed.shape);  // a mesh's hull: made once per body
    const Aabb& bounds = shape.localBounds();
    for (int corner = 0; corner < 8; ++corner) {
      const Eigen::Vector3d local((corner & 1) ? bounds.max.x() : bounds.min.x(),
                                  (corner & 2) ? bounds.max.y() : bounds.min.y(),
                                  (corner & 4) ? bounds.max.z() : bounds.min.z());
      corners.push_back(placed.offset * local);
    }
  }
  return corners;
}

double distanceToLine(const Eigen::Vector3d& point, const Eigen::Vector3d& on_line, const Eigen::Vector3d& direction) {
  const Eigen::Vector3d offset = point - on_line;
  return (offset - offset.dot(direction) * direction).norm();
}

// How fast turning joint `j` can move the points of the body on link `x` relative to the other
// side of the joint, per radian: a bound of their distance from j's axis in any configuration.
// `reference` holds the link poses of any one configuration. Up to the first movable joint k on
// the way from j to x everything is rigid with j's axis, so the distance is exact there; beyond
// it, the frame offsets to x add up. A body rigid with the joint's side: the corners' distance.
double axisReach(const kinematics::KinematicModel& model, const kinematics::KinematicData& reference, int j, int x,
                 const std::vector<Eigen::Vector3d>& corners) {
  const kinematics::Joint& joint = model.joint(j);
  const Pose& child = reference.linkPose(joint.child_link);
  const Eigen::Vector3d on_axis = child.translation(), direction = (child.linear() * joint.axis).normalized();
  const int side = model.isAncestor(joint.child_link, x) ? joint.child_link : joint.parent_link;
  for (int k : pathJoints(model, side, x)) {
    if (!model.joint(k).movable()) continue;
    const int pivot = model.joint(k).child_link;  // k turns about its child frame's origin
    double radius = 0.0;
    for (const Eigen::Vector3d& corner : corners) radius = std::max(radius, corner.norm());
    return distanceToLine(reference.linkPose(pivot).translation(), on_axis, direction) +
           frameDistanceBound(model, pivot, x) + radius;
  }
  const Pose& link = reference.linkPose(x);
  double reach = 0.0;
  for (const Eigen::Vector3d& corner : corners)
    reach = std::max(reach, distanceToLine(link * corner, on_axis, direction));
  return reach;
}

struct Cell {
  std::vector<double> centre, half;  // per path coordinate
  double distance = 0.0;             // at the centre
  double bound = 0.0;                // lower bound of the distance over the cell
};

struct ByBound {
  bool operator()(const Cell& x, const Cell& y) const { return x.bound > y.bound; }  // smallest first
};

class PairProof {
 public:
  PairProof(CollisionScene& scene, const RobotBodies& robot, const kinematics::KinematicModel& model,
            Eigen::VectorXd base_q)
      : scene_(scene), robot_(robot), model_(model), data_(model), reference_(model), q_(std::move(base_q)) {
    kinematics::forwardKinematics(model_, reference_, q_);
    for (BodyId body : robot_.bodies) corners_.push_back(bodyCorners(scene_.description().body(body)));
  }

  // The proved lower bound (>= clearance), or nullopt.
  std::optional<KeptApartPair> prove(std::size_t body_a, std::size_t body_b, double clearance,
                                     const KeptApartOptions& options) {
    const int la = robot_.body_link[body_a], lb = robot_.body_link[body_b];
    a_ = robot_.bodies[body_a];
    b_ = robot_.bodies[body_b];
    link_a_ = la;
    link_b_ = lb;

    // The coordinates that move the pair (refused before any work if there are too many), then
    // the Lipschitz constant of the distance in each.
    coordinates_.clear();
    std::vector<int> moving;
    for (int j : pathJoints(model_, la, lb)) {
      const kinematics::Joint& joint = model_.joint(j);
      if (!joint.movable()) continue;
      if (joint.type == kinematics::JointType::kPrismatic) return std::nullopt;
      moving.push_back(j);
      if (std::find(coordinates_.begin(), coordinates_.end(), joint.q_index) == coordinates_.end())
        coordinates_.push_back(joint.q_index);
    }
    if (coordinates_.empty() || static_cast<int>(coordinates_.size()) > options.max_coordinates) return std::nullopt;
    lipschitz_.assign(coordinates_.size(), 0.0);
    for (int j : moving) {
      const kinematics::Joint& joint = model_.joint(j);
      const double reach = std::min(axisReach(model_, reference_, j, la, corners_[body_a]),
                                    axisReach(model_, reference_, j, lb, corners_[body_b]));
      const auto at = std::find(coordinates_.begin(), coordinates_.end(), joint.q_index);
      dcgplan::at(lipschitz_, at - coordinates_.begin()) += std::abs(joint.multiplier) * reach;
    }

    Cell root;
    for (int c : coordinates_) {
      double lower = model_.positionLower()[c], upper = model_.positionUpper()[c];
      if (!std::isfinite(lower) || !std::isfinite(upper)) {
        // A continuous joint: a full turn covers every pose when each joint it drives turns once
        // per turn of the coordinate.
        for (int j : moving)
          if (model_.joint(j).q_index == c && std::abs(model_.joint(j).multiplier) != 1.0) return std::nullopt;
        lower = -std::numbers::pi;
        upper = std::numbers::pi;
      }
      root.centre.push_back(0.5 * (lower + upper));
      root.half.push_back(0.5 * (upper - lower));
    }
    KeptApartPair result;
    result.pair = a_ < b_ ? BodyPair{a_, b_} : BodyPair{b_, a_};
    result.index_a = body_a;
    result.index_b = body_b;
    result.lower_bound = std::numeric_limits<double>::infinity();
    std::priority_queue<Cell, std::vector<Cell>, ByBound> open;
    if (!evaluate(root, clearance, result)) return std::nullopt;
    open.push(std::move(root));
    while (!open.empty()) {
      Cell cell = open.top();
      open.pop();
      if (cell.bound >= clearance) {
        result.lower_bound = std::min(result.lower_bound, cell.bound);
        continue;
      }
      if (result.evaluations + 2 > options.max_evaluations) return std::nullopt;
      std::size_t widest = 0;
      for (std::size_t i = 1; i < cell.half.size(); ++i)
        if (lipschitz_[i] * cell.half[i] > lipschitz_[widest] * cell.half[widest]) widest = i;
      for (double side : {-0.5, 0.5}) {
        Cell child{cell.centre, cell.half, 0.0, 0.0};
        child.half[widest] *= 0.5;
        child.centre[widest] += side * cell.half[widest];
        if (!evaluate(child, clearance, result)) return std::nullopt;
        open.push(std::move(child));
      }
    }
    return result;
  }

 private:
  // The distance at the cell's centre and the cell's bound; false when the centre itself is
  // closer than the clearance (the pair is not kept apart).
  bool evaluate(Cell& cell, double clearance, KeptApartPair& result) {
    for (std::size_t i = 0; i < coordinates_.size(); ++i) q_[coordinates_[i]] = cell.centre[i];
    kinematics::forwardKinematics(model_, data_, q_);
    scene_.setPose(a_, data_.linkPose(link_a_));  // only the pair: a mesh's
    scene_.setPose(b_, data_.linkPose(link_b_));  // bounds cost its vertices
    cell.distance = scene_.distance(a_, b_).distance;
    ++result.evaluations;
    double spread = kSolverTolerance;
    for (std::size_t i = 0; i < coordinates_.size(); ++i) spread += lipschitz_[i] * cell.half[i];
    cell.bound = cell.distance - spread;
    return cell.distance >= clearance;
  }

  static constexpr double kSolverTolerance = 1e-6;  // m: well above the exact queries' accuracy

  CollisionScene& scene_;
  const RobotBodies& robot_;
  const kinematics::KinematicModel& model_;
  kinematics::KinematicData data_, reference_;
  Eigen::VectorXd q_;
  BodyId a_ = 0, b_ = 0;
  int link_a_ = 0, link_b_ = 0;
  std::vector<std::vector<Eigen::Vector3d>> corners_;  // per body of the robot, in its link's frame
  std::vector<int> coordinates_;
  std::vector<double> lipschitz_;
};

}  // namespace

std::vector<KeptApartPair> pairsKeptApartByLimits(CollisionScene& scene, const RobotBodies& robot,
                                                  const kinematics::KinematicModel& model, double clearance,
                                                  const KeptApartOptions& options) {
  // The coordinates off the path do not move the pair; any value within the limits will do.
  Eigen::VectorXd base_q = Eigen::VectorXd::Zero(model.nq());
  for (int c = 0; c < model.nq(); ++c) base_q[c] = std::clamp(0.0, model.positionLower()[c], model.positionUpper()[c]);
  PairProof proof(scene, robot, model, base_q);
  std::vector<KeptApartPair> kept;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < robot.bodies.size(); ++j) {
      if (scene.description().acm().excluded(robot.bodies[i], robot.bodies[j])) continue;
      if (auto pair = proof.prove(i, j, clearance, options)) kept.push_back(*pair);
    }
  }
  return kept;
}

}  // namespace dcgplan::geometry
