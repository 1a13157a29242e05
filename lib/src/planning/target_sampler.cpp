#include "target_sampler.hpp"

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/modes/mode_graph.hpp"

namespace dcgplan::planning {

namespace {

constexpr double kLimitMargin = 0.1;  // rad: uniform targets stay this far inside the limits
constexpr int kUniformDraws = 100;    // per target; a mode that refuses them all gives no target
constexpr int kHandOverAttempts = 6;
constexpr double kHandOverStandOff = 0.12;  // m: the taker waits this far out along the face normal
constexpr int kHandOverPointAttempts = 50;
constexpr int kRelayAttempts = 20;
constexpr int kGoalAttempts = 20;               // goal positions drawn until one leaves room for the box
constexpr double kRelayReachShare = 0.8;        // of both robots' reach: where a relay placement goes
constexpr double kHandOverReachShare = 0.9;     // of each robot's reach: the hand-over region
constexpr double kHandOverMinReachShare = 0.3;  // ... and not closer to a shoulder than this
constexpr double kHandOverSpread = 0.15;        // m, horizontally around the cube's way to the goal
constexpr double kHandOverHeightShare = 0.4;    // of the height from the floor to the common reach
constexpr double kGoalYawInset =
    0.1;  // rad: goal placements aim this far inside the yaw range (at most a quarter of it)
// Enclosed goals (docs/planner.md, "Approaches from the free side").
constexpr double kSweepStep = 0.02;         // m between the poses a sweep checks
constexpr double kOpenHeadroom = 0.15;      // m the box and the hand rise freely where it is open
constexpr double kMaxWayOut = 0.5;          // m: an enclosure deeper than this has no way out
constexpr double kStagingMargin = 0.03;     // m beyond the way out: where the box waits to go in
constexpr int kApproachYaws = 4;            // random yaws tried per target after the obstacles' sides
constexpr double kPushInProbability = 0.7;  // a box waiting in front of the way in goes in
constexpr double kStagedTolerance = 0.03;   // m and rad (tilt, height, aim) to count as waiting there
// Of the goal targets for an enclosed goal, and of the grasp targets for a box that rests under an
// obstacle; the others are an open goal's and an open box's (a shelf open at three sides is often
// entered that way).
constexpr double kEnclosedApproachShare = 0.5;

double uniformIn(std::mt19937_64& rng, double lo, double hi) {
  return std::uniform_real_distribution<double>(lo, hi)(rng);
}

}  // namespace

TargetSampler::TargetSampler(const control::System& system, TargetSampling mode, InformedTargets parts,
                             control::Worker& worker)
    : system_(system), mode_(mode), parts_(parts), worker_(worker) {
  for (const control::RobotSystem& robot : system.robots()) {
    data_.emplace_back(*robot.model);
    // Links are rigid: the distances between successive joints on the way to the tool are the
    // same in every configuration; their sum bounds how far the tool gets from the shoulder.
    kinematics::KinematicData& data = data_.back();
    kinematics::forwardKinematics(*robot.model, data, system.startConfiguration().segment(robot.offset, robot.nq),
                                  robot.spec->base_pose);
    std::vector<Eigen::Vector3d> chain;
    for (int joint : robot.model->supportingJoints(robot.tool_link))
      chain.push_back(data.linkPose(robot.model->joint(joint).child_link).translation());
    chain.push_back(data.linkPose(robot.tool_link).translation());
    const std::size_t shoulder = chain.size() > 2 ? 1 : 0;
    Reach reach{chain[shoulder], 0.0};
    for (std::size_t i = shoulder + 1; i < chain.size(); ++i) reach.radius += (chain[i] - chain[i - 1]).norm();
    reach_.push_back(reach);
  }
  const Scenario& scenario = system.scenario();
  highest_surface_ = -INFINITY;
  for (const SurfaceSpec& surface : scenario.surfaces)
    highest_surface_ = std::max(highest_surface_, surface.pose.translation().z());
  const auto& description = *system.sceneDescription();
  for (std::size_t o = 0; o < scenario.obstacles.size(); ++o) {
    for (const geometry::PlacedShape& shape : description.body(system.obstacleBody(static_cast<int>(o))).shapes) {
      obstacles_.emplace_back(shape.shape);
      obstacle_poses_.push_back(scenario.obstacles[o].pose * shape.offset);
    }
  }
  // The obstacles' sides: their frames' axes, both ways, each once.
  for (const Pose& pose : obstacle_poses_)
    for (int axis = 0; axis < 3; ++axis)
      for (const double sign : {1.0, -1.0}) {
        const Eigen::Vector3d side = sign * pose.linear().col(axis);
        if (std::none_of(obstacle_sides_.begin(), obstacle_sides_.end(),
                         [&](const Eigen::Vector3d& s) { return s.dot(side) > 0.9999; }))
          obstacle_sides_.push_back(side);
      }
  // Enclosed: the box, resting on its smallest face in the middle of the goal region (or over it
  // when no surface is named), could not be lifted straight out.
  const Eigen::Vector3d centre = (scenario.goal.position_min + scenario.goal.position_max) / 2;
  const SurfaceSpec* support =
      scenario.goal.support.empty() ? surfaceUnder(centre.head<2>()) : scenario.findSurface(scenario.goal.support);
  if (support != nullptr) {
    const double upright_height =
        system_.object().restingHeight(system_.object().restingFace(-Eigen::Vector3d::UnitZ()));
    Pose box = Pose::Identity();
    box.translation() =
        Eigen::Vector3d(centre.x(), centre.y(), support->pose.translation().z() + upright_height + 0.01);
    goal_enclosed_ = enclosedAbove(box);
  }
}

bool TargetSampler::enclosedAbove(const Pose& box) {
  if (obstacles_.empty()) return false;
  const geometry::ConvexShape shape(system_.object().collisionShape());
  for (double up = 0.0; up <= kOpenHeadroom; up += kSweepStep) {
    Pose at = box;
    at.translation().z() += up;
    for (std::size_t o = 0; o < obstacles_.size(); ++o)
      if (distance_.compute(shape, at, obstacles_[o], obstacle_poses_[o]).distance <= 0.0) return true;
  }
  return false;
}

bool TargetSampler::sweepsFree(int robot, const Pose& object, const Pose& tool_in_object, const Eigen::Vector3d& step,
                               int steps, bool carrying) {
  const std::vector<geometry::PlacedShape>& hand = system_.robot(robot).hand;  // in the tool frame
  const geometry::ConvexShape box(system_.object().collisionShape());
  const double margin = system_.scenario().controller.collision_margin;
  for (int k = 0; k <= steps; ++k) {
    Pose at = object;
    at.translation() += k * step;
    const Pose tool = at * tool_in_object;
    for (std::size_t o = 0; o < obstacles_.size(); ++o) {
      if (carrying && distance_.compute(box, at, obstacles_[o], obstacle_poses_[o]).distance <= margin) return false;
      for (const geometry::PlacedShape& s : hand)
        if (distance_.compute(geometry::ConvexShape(s.shape), tool * s.offset, obstacles_[o], obstacle_poses_[o])
                .distance <= margin)
          return false;
    }
  }
  return true;
}

std::optional<double> TargetSampler::wayOut(int robot, const Pose& object, const Pose& tool_in_object,
                                            const Eigen::Vector3d& direction, bool carrying) {
  const int rise = static_cast<int>(std::ceil(kOpenHeadroom / kSweepStep));
  for (double along = 0.0; along <= kMaxWayOut; along += kSweepStep) {
    Pose at = object;
    at.translation() += along * direction;
    if (!sweepsFree(robot, at, tool_in_object, Eigen::Vector3d::Zero(), 0, carrying)) return std::nullopt;
    if (sweepsFree(robot, at, tool_in_object, kSweepStep * Eigen::Vector3d::UnitZ(), rise, carrying)) return along;
  }
  return std::nullopt;
}

// An enclosed goal. A held box waiting in front of a way in (its goal face down, at the height to
// go in, the hand behind it) is pushed in horizontally, keeping its orientation, to a goal position
// the sweep reaches; otherwise it goes to such a wait: a goal pose (as placeHeldObject draws it)
// moved out along the direction in which the hand leads, for a yaw whose way out is free.
bool TargetSampler::heldObjectIntoEnclosure(const control::State& state, int robot, const Eigen::Vector2d& xy,
                                            const SurfaceSpec& surface, std::mt19937_64& rng, Eigen::VectorXd& q) {
  const GoalSpec& goal = system_.scenario().goal;
  const Pose tool_in_object = state.grasp.inverse();
  const Pose& held = state.object_pose;
  const Eigen::Matrix3d surface_rotation = surface.pose.linear();
  const Eigen::Vector3d normal = surface_rotation.col(2);
  // Where the hand leads out from a box at `rotation`: its palm side, in the surface's plane.
  const auto leadsOut = [&](const Eigen::Matrix3d& rotation) -> std::optional<Eigen::Vector3d> {
    Eigen::Vector3d out = -(rotation * tool_in_object.linear()).col(2);
    out -= out.dot(normal) * normal;
    if (out.norm() < 0.5) return std::nullopt;  // a hand above (or below) the box
    return out.normalized();
  };
  // The faces the box can go down on: free of the hand, and the goal's.
  std::vector<int> faces = control::freeFaces(state.grasp, system_.robot(robot).grasps);
  std::erase_if(faces, [&](int face) { return !goal.restsWithUpFace(face); });
  if (faces.empty()) return false;
  // Between 1 and 6 cm above the surface, as placeHeldObject's.
  const auto lowest = [&](int face) {
    return surface.pose.translation().z() + system_.object().restingHeight(face) + 0.01;
  };
  constexpr double kRange = 0.05;
  // In: a box waiting level, on one of those faces, goes to the goal position ahead of it
  // (opposite the way out).
  const int down = system_.object().restingFace(held.linear().transpose() * -normal);
  const std::optional<Eigen::Vector3d> out = leadsOut(held.linear());
  if (out && std::find(faces.begin(), faces.end(), down) != faces.end() &&
      uniformIn(rng, 0.0, 1.0) < kPushInProbability) {
    const double low = lowest(down), high = low + kRange;
    const double tilt =
        std::acos(std::clamp((held.linear() * system_.object().faceNormal(down)).dot(-normal), -1.0, 1.0));
    const double z = held.translation().z();
    Pose in = held;
    in.translation() = Eigen::Vector3d(xy.x(), xy.y(), std::clamp(z, low, high));
    const Eigen::Vector3d way = in.translation() - held.translation();
    const double length = way.norm();
    if (tilt < kStagedTolerance && z > low - kStagedTolerance && z < high + kStagedTolerance && length > 1e-3 &&
        way.normalized().dot(-*out) > std::cos(kStagedTolerance * 10) &&
        sweepsFree(robot, held, tool_in_object, way / std::ceil(length / kSweepStep),
                   static_cast<int>(std::ceil(length / kSweepStep)))) {
      control::IkTarget target;
      target.full_orientation = true;
      target.rotation = in.linear() * tool_in_object.linear();
      target.position = in * tool_in_object.translation();
      if (solve(robot, target, q)) return true;
    }
  }
  // Out: the wait in front of a way in. The directions tried for it: the obstacles' sides (an
  // enclosure's walls are usually square to its opening), in random order, then random ones; with
  // a yaw range, yaws drawn in it.
  const int face = faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
  Pose at = Pose::Identity();
  at.translation() = Eigen::Vector3d(xy.x(), xy.y(), lowest(face) + uniformIn(rng, 0.0, kRange));
  const std::optional<Eigen::Vector3d> unturned =
      leadsOut(system_.object().restingRotation(face, 0.0, surface_rotation));
  if (!unturned) return false;  // the hand is above the box whatever the yaw
  std::vector<double> yaws;
  if (goal.yaw_range) {
    const double inset = std::min(kGoalYawInset, (goal.yaw_range->y() - goal.yaw_range->x()) / 4);
    for (int k = 0; k < kApproachYaws; ++k)
      yaws.push_back(uniformIn(rng, goal.yaw_range->x() + inset, goal.yaw_range->y() - inset));
  } else {
    const auto yawFor = [&](const Eigen::Vector3d& way) {
      return std::atan2(unturned->cross(way).dot(normal), unturned->dot(way));
    };
    for (const Eigen::Vector3d& side : obstacle_sides_) {
      const Eigen::Vector3d in_plane = side - side.dot(normal) * normal;
      if (in_plane.norm() > 0.5) yaws.push_back(yawFor(in_plane.normalized()));
    }
    std::shuffle(yaws.begin(), yaws.end(), rng);
    for (int k = 0; k < kApproachYaws; ++k) yaws.push_back(uniformIn(rng, -M_PI, M_PI));
  }
  for (const double yaw : yaws) {
    at.linear() = system_.object().restingRotation(face, yaw, surface_rotation);
    const Eigen::Vector3d way = *leadsOut(at.linear());
    const std::optional<double> distance = wayOut(robot, at, tool_in_object, way);
    if (!distance) continue;
    Pose wait = at;
    wait.translation() += (*distance + kStagingMargin) * way;
    control::IkTarget target;
    target.full_orientation = true;
    target.rotation = wait.linear() * tool_in_object.linear();
    target.position = wait * tool_in_object.translation();
    return solveFromHereOrStart(robot, target, q);
  }
  return false;
}

bool TargetSampler::sampleHandOverPoint(const control::State& state, const control::RobotSystem& holder,
                                        const control::RobotSystem& taker, std::mt19937_64& rng,
                                        Eigen::Vector3d& point) {
  // Well inside both reaches (a stretched arm has no dexterity left), and not so close to a
  // shoulder that the arm folds onto itself.
  const Reach& a = at(reach_, &holder - system_.robots().data());
  const Reach& b = at(reach_, &taker - system_.robots().data());
  const double ra = kHandOverReachShare * a.radius, rb = kHandOverReachShare * b.radius;
  const Scenario& scenario = system_.scenario();
  // Room for the cube and the taker's fingers around it: half the cube's diagonal plus a margin,
  // and above the surfaces the stand-off of the taker's approach from below.
  const double room = system_.object().boundingRadius() + scenario.controller.collision_margin;
  const double floor = highest_surface_ + room + kHandOverStandOff;
  // On the way of the cube: near the segment from where it is to the goal, spread over the
  // lower part of the common reach.
  const Eigen::Vector3d goal = (scenario.goal.position_min + scenario.goal.position_max) / 2;
  const Eigen::Vector3d from = state.object_pose.translation();
  const double height = std::min(a.shoulder.z() + ra, b.shoulder.z() + rb) - floor;
  if (height <= 0.0) return false;
  const geometry::ConvexShape ball(geometry::Sphere{room});
  for (int attempt = 0; attempt < kHandOverPointAttempts; ++attempt) {
    const Eigen::Vector2d along = from.head<2>() + uniformIn(rng, 0.3, 0.7) * (goal - from).head<2>();
    const Eigen::Vector3d p(along.x() + uniformIn(rng, -kHandOverSpread, kHandOverSpread),
                            along.y() + uniformIn(rng, -kHandOverSpread, kHandOverSpread),
                            floor + uniformIn(rng, 0.0, kHandOverHeightShare) * height);
    if ((p - a.shoulder).norm() > ra || (p - b.shoulder).norm() > rb) continue;
    if ((p - a.shoulder).norm() < kHandOverMinReachShare * a.radius ||
        (p - b.shoulder).norm() < kHandOverMinReachShare * b.radius)
      continue;
    Pose at = Pose::Identity();
    at.translation() = p;
    bool free = true;
    for (std::size_t o = 0; o < obstacles_.size() && free; ++o)
      free = distance_.compute(ball, at, obstacles_[o], obstacle_poses_[o]).distance > 0.0;
    if (!free) continue;
    point = p;
    return true;
  }
  return false;
}

std::optional<Eigen::VectorXd> TargetSampler::uniformInMode(const control::State& state, std::mt19937_64& rng) {
  control::State target = state;
  target.qd.setZero();
  for (int draw = 0; draw < kUniformDraws; ++draw) {
    ++drawn_;
    for (int i = 0; i < system_.numJoints(); ++i)
      if (!system_.isFinger(i))
        target.q[i] =
            uniformIn(rng, system_.positionLower()[i] + kLimitMargin, system_.positionUpper()[i] - kLimitMargin);
    system_.holdFingers(state.mode, state.grasp, target.q);
    if (control::satisfiesMode(system_, worker_, target)) return target.q;
    ++rejected_;
  }
  return std::nullopt;
}

Eigen::VectorXd TargetSampler::uniformSubset(const control::State& state, std::mt19937_64& rng) {
  Eigen::VectorXd q = state.q;
  const int robots = static_cast<int>(system_.robots().size());
  const int subset = std::uniform_int_distribution<int>(1, (1 << robots) - 1)(rng);
  for (int r = 0; r < robots; ++r) {
    if (!((subset >> r) & 1)) continue;
    const control::RobotSystem& robot = system_.robot(r);
    for (int i = robot.offset; i < robot.offset + robot.nq; ++i)
      if (!system_.isFinger(i))
        q[i] = uniformIn(rng, system_.positionLower()[i] + kLimitMargin, system_.positionUpper()[i] - kLimitMargin);
  }
  return q;
}

bool TargetSampler::solve(int robot, const control::IkTarget& target, Eigen::VectorXd& q) {
  const control::RobotSystem& r = system_.robot(robot);
  Eigen::VectorXd joints = q.segment(r.offset, r.nq);
  if (!control::solveIk(r, at(data_, robot), target, joints)) return false;
  q.segment(r.offset, r.nq) = joints;
  return true;
}

bool TargetSampler::solveFromHereOrStart(int robot, const control::IkTarget& target, Eigen::VectorXd& q) {
  if (solve(robot, target, q)) return true;
  const control::RobotSystem& r = system_.robot(robot);
  Eigen::VectorXd from_start = q;
  from_start.segment(r.offset, r.nq) = system_.startConfiguration().segment(r.offset, r.nq);
  if (!solve(robot, target, from_start)) return false;
  q = from_start;
  return true;
}

// The held object just above a point of a surface: a face the gripper leaves free down, random
// yaw, so that a placement transition from there is short. For the goal, the face down is the one
// opposite the goal's up face and the yaw lies in its range, where the goal names them.
bool TargetSampler::placeHeldObject(const control::State& state, int robot, const Eigen::Vector2d& xy,
                                    const SurfaceSpec& surface, bool for_goal, std::mt19937_64& rng,
                                    Eigen::VectorXd& q) {
  const GoalSpec& goal = system_.scenario().goal;
  std::vector<int> faces = control::freeFaces(state.grasp, system_.robot(robot).grasps);
  // A relay placement puts the goal's resting face down where it can (another gripper then takes
  // the cube from above and keeps it so).
  const bool goal_face_free = std::any_of(faces.begin(), faces.end(),
                                          [&](int face) { return goal.up_face >= 0 && goal.restsWithUpFace(face); });
  if (for_goal || goal_face_free) std::erase_if(faces, [&](int face) { return !goal.restsWithUpFace(face); });
  if (faces.empty()) return false;
  const int face = faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
  const double half = system_.object().restingHeight(face);
  const Eigen::Vector3d object_position(xy.x(), xy.y(),
                                        surface.pose.translation().z() + half + uniformIn(rng, 0.01, 0.06));
  const Eigen::Matrix3d down = rotationBetween(system_.object().faceNormal(face), -Eigen::Vector3d::UnitZ());
  Eigen::Matrix3d object_rotation =
      Eigen::AngleAxisd(uniformIn(rng, -M_PI, M_PI), Eigen::Vector3d::UnitZ()).toRotationMatrix() * down;
  if (for_goal && goal.yaw_range) {  // turned about the surface's normal to a yaw in the range
    const double inset = std::min(kGoalYawInset, (goal.yaw_range->y() - goal.yaw_range->x()) / 4);
    const double yaw = uniformIn(rng, goal.yaw_range->x() + inset, goal.yaw_range->y() - inset);
    object_rotation = system_.object().restingRotation(face, yaw, surface.pose.linear());
  }
  const Pose tool_in_object = state.grasp.inverse();
  control::IkTarget target;
  target.full_orientation = true;
  target.rotation = object_rotation * tool_in_object.linear();
  target.position = object_position + object_rotation * tool_in_object.translation();
  return solve(robot, target, q);
}

// The held object above the goal region.
bool TargetSampler::heldObjectToGoal(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q) {
  const Scenario& scenario = system_.scenario();
  const SurfaceSpec* support = scenario.goal.support.empty() ? nullptr : scenario.findSurface(scenario.goal.support);
  const Eigen::Vector3d centre = (scenario.goal.position_min + scenario.goal.position_max) / 2;
  const Eigen::Vector3d span = (scenario.goal.position_max - scenario.goal.position_min) / 2;
  // The central 60 % of the region, or, where that part lies too near the surface's edge for a
  // placement (a region over the edge), anywhere in the region: only where the box can go down.
  const double room = scenario.object.placementRoom();
  for (int attempt = 0; attempt < kGoalAttempts; ++attempt) {
    const double share = attempt < kGoalAttempts / 2 ? 0.6 : 1.0;
    const Eigen::Vector2d xy(centre.x() + uniformIn(rng, -share, share) * span.x(),
                             centre.y() + uniformIn(rng, -share, share) * span.y());
    // Without a named support, the highest surface there (surfaceUnder leaves the same room).
    const SurfaceSpec* surface = support != nullptr ? support : surfaceUnder(xy);
    if (surface != nullptr && surface->isOver(Eigen::Vector3d(xy.x(), xy.y(), surface->pose.translation().z()), room))
      return goal_enclosed_ && uniformIn(rng, 0.0, 1.0) < kEnclosedApproachShare
                 ? heldObjectIntoEnclosure(state, robot, xy, *surface, rng, q)
                 : placeHeldObject(state, robot, xy, *surface, true, rng, q);
  }
  return false;
}

// The held object above a surface where it and another robot both reach well: a relay placement,
// for when no hand-over is possible (no free face fits the other gripper) or the arms cannot
// reach around an obstacle together.
bool TargetSampler::heldObjectToRelay(const control::State& state, int robot, std::mt19937_64& rng,
                                      Eigen::VectorXd& q) {
  const int robots = static_cast<int>(reach_.size());
  if (robots < 2) return false;
  const int other = (robot + 1 + std::uniform_int_distribution<int>(0, robots - 2)(rng)) % robots;
  // The discs that the two reaches cut from the plane of the highest surface.
  const Reach& a = at(reach_, robot);
  const Reach& b = at(reach_, other);
  auto disc = [&](const Reach& r) {
    const double radius = kRelayReachShare * r.radius, drop = r.shoulder.z() - highest_surface_;
    return radius > std::abs(drop) ? std::sqrt(radius * radius - drop * drop) : 0.0;
  };
  const double ra = disc(a), rb = disc(b);
  const Eigen::Array2d lo = (a.shoulder.head<2>().array() - ra).max(b.shoulder.head<2>().array() - rb);
  const Eigen::Array2d hi = (a.shoulder.head<2>().array() + ra).min(b.shoulder.head<2>().array() + rb);
  if ((lo > hi).any()) return false;
  for (int attempt = 0; attempt < kRelayAttempts; ++attempt) {
    const Eigen::Vector2d xy(uniformIn(rng, lo.x(), hi.x()), uniformIn(rng, lo.y(), hi.y()));
    if ((xy - a.shoulder.head<2>()).norm() > ra || (xy - b.shoulder.head<2>()).norm() > rb) continue;
    if (const SurfaceSpec* surface = surfaceUnder(xy))
      return placeHeldObject(state, robot, xy, *surface, false, rng, q);
  }
  return false;
}

// The highest surface whose extent holds the point (with room for the box), or nothing.
const SurfaceSpec* TargetSampler::surfaceUnder(const Eigen::Vector2d& xy) const {
  const Scenario& scenario = system_.scenario();
  const double margin = scenario.object.placementRoom();
  const SurfaceSpec* best = nullptr;
  for (const SurfaceSpec& surface : scenario.surfaces) {
    if (!surface.isOver(Eigen::Vector3d(xy.x(), xy.y(), surface.pose.translation().z()), margin)) continue;
    if (best == nullptr || surface.pose.translation().z() > best->pose.translation().z()) best = &surface;
  }
  return best;
}

// The held object between the robots' bases, in front of them, high enough for a hand-over,
// where another robot can grasp a free face: the holder goes there and the other robot to a pose
// just outside its grasp, so the hand-over transition that follows is short.
bool TargetSampler::handOverPose(const control::State& state, int robot, std::mt19937_64& rng, Eigen::VectorXd& q) {
  const Scenario& scenario = system_.scenario();
  const int robots = static_cast<int>(scenario.robots.size());
  if (robots < 2) return false;
  const Pose tool_in_object = state.grasp.inverse();
  const AxisSet busy = control::heldAxes(state.grasp, system_.robot(robot).grasps);
  const int other = (robot + 1 + std::uniform_int_distribution<int>(0, robots - 2)(rng)) % robots;
  const control::RobotSystem& taker = system_.robot(other);
  const control::RobotSystem& holder = system_.robot(robot);

  const Pose tool = state.object_pose * tool_in_object;
  for (int attempt = 0; attempt < kHandOverAttempts; ++attempt) {
    control::IkTarget target;
    Eigen::Vector3d object_position;
    if (!sampleHandOverPoint(state, holder, taker, rng, object_position)) return false;
    target.approach = tool.linear().col(2);  // keep the gripper's approach direction, or turn a
    if (uniformIn(rng, 0.0, 1.0) < 0.6) {    // face the taker can grasp towards it
      Eigen::Vector3d towards = taker.spec->base_pose.translation() - holder.spec->base_pose.translation();
      towards.z() = 0.0;
      const int face = faceForTaker(state.grasp, holder, taker, busy, rng);
      if (towards.norm() > 1e-9 && face >= 0) {
        target.approach = towards.normalized();
        target.tool_axis = state.grasp.linear() * system_.object().faceNormal(face);
      }
    }
    target.position = object_position + (tool.translation() - state.object_pose.translation());
    Eigen::VectorXd candidate = q;
    if (!solve(robot, target, candidate)) continue;
    // Where the object would be, and a free face the taker can reach there.
    auto& holder_data = at(data_, robot);
    kinematics::forwardKinematics(*holder.model, holder_data, candidate.segment(holder.offset, holder.nq),
                                  holder.spec->base_pose);
    const Pose object = holder_data.linkPose(holder.tool_link) * state.grasp;
    auto& taker_data = at(data_, other);
    kinematics::forwardKinematics(*taker.model, taker_data, candidate.segment(taker.offset, taker.nq),
                                  taker.spec->base_pose);
    const Eigen::Matrix3d taker_tool = taker_data.linkPose(taker.tool_link).linear();
    for (int face : control::freeFaces(state.grasp, holder.grasps)) {
      const std::optional<control::GraspChoice> choice =
          control::chooseGrasp(face, busy, object.linear(), taker_tool, taker.grasps);
      if (!choice) continue;
      const control::GraspFit& fit = choice->fit;
      control::IkTarget pre;
      pre.full_orientation = true;
      pre.rotation = object.linear() * choice->tool_in_object;
      pre.position = object.translation() + (fit.offset + std::max(kHandOverStandOff, fit.pre_grasp)) *
                                                (object.linear() * system_.object().faceNormal(face));
      if (solve(other, pre, candidate)) {
        q = candidate;
        return true;
      }
    }
  }
  return false;
}

// A face of the held object that the taker can grasp: the one opposite the holder's palm when it
// can (the shortest hand-over), else a random one; -1 if none.
int TargetSampler::faceForTaker(const Pose& grasp, const control::RobotSystem& holder,
                                const control::RobotSystem& taker, AxisSet busy, std::mt19937_64& rng) const {
  int palm_face = 0, closing_axis = 0;
  control::graspFaces(grasp, holder.grasps, palm_face, closing_axis);
  const int opposite = palm_face ^ 1;
  if (taker.grasps.canGrasp(opposite, busy)) return opposite;
  std::vector<int> faces;
  for (int face : control::freeFaces(grasp, holder.grasps))
    if (taker.grasps.canGrasp(face, busy)) faces.push_back(face);
  if (faces.empty()) return -1;
  return faces[std::uniform_int_distribution<std::size_t>(0, faces.size() - 1)(rng)];
}

// Whether another robot's gripper can take the held object at some free face.
bool TargetSampler::canHandOver(const control::State& state, int holder) const {
  const control::RobotSystem& h = system_.robot(holder);
  const AxisSet busy = control::heldAxes(state.grasp, h.grasps);
  for (const control::RobotSystem& taker : system_.robots()) {
    if (&taker == &h) continue;
    for (int face : control::freeFaces(state.grasp, h.grasps))
      if (taker.grasps.canGrasp(face, busy)) return true;
  }
  return false;
}

// A resting box that cannot be lifted straight out (on a shelf under a board, in a slot): a free
// gripper waits in front of a way in, turned for a side grasp of it, so that the grasp transition
// (its pre-grasp pose, then straight in) enters straight. The grasps tried: every one the planner
// could choose (graspChoices: the fingers along a free axis the box fits across, the hand not
// into the surface) whose approach is level, in random order; the way in is the hand's way out,
// swept as for a held box.
bool TargetSampler::gripperIntoEnclosure(const control::State& state, int robot, std::mt19937_64& rng,
                                         Eigen::VectorXd& q) {
  const control::RobotSystem& r = system_.robot(robot);
  const Pose& box = state.object_pose;
  const int surface_index = system_.surfaceOfMode(state.mode);
  if (surface_index < 0) return false;
  const SurfaceSpec& surface = system_.surface(surface_index);
  const Eigen::Vector3d normal = surface.pose.linear().col(2);
  const int resting = system_.object().restingFace(box.linear().transpose() * -normal);
  const AxisSet busy = AxisSet::of(system_.object().axisOfFace(resting));
  std::vector<Pose> tools;  // in the world
  for (int face = 0; face < system_.object().faceCount(); ++face) {
    if (face == resting) continue;
    for (const control::GraspChoice& choice : control::graspChoices(face, busy, r.grasps)) {
      const Pose tool_in_object = control::toolInObject(choice);
      if (!choice.fit.fits || control::handReachesIntoSurface(r.hand, system_.object(), tool_in_object.inverse(),
                                                              resting, surface, box.translation()))
        continue;
      const Pose tool = box * tool_in_object;
      if (std::abs(tool.linear().col(2).dot(normal)) < 0.5) tools.push_back(tool);
    }
  }
  std::shuffle(tools.begin(), tools.end(), rng);
  for (const Pose& tool : tools) {
    Eigen::Vector3d way = -tool.linear().col(2);
    way = (way - way.dot(normal) * normal).normalized();
    const std::optional<double> distance = wayOut(robot, tool, Pose::Identity(), way, false);
    if (!distance) continue;
    control::IkTarget target;
    target.full_orientation = true;
    target.rotation = tool.linear();
    target.position = tool.translation() + (*distance + kStagingMargin) * way;
    return solveFromHereOrStart(robot, target, q);
  }
  return false;
}

// A free gripper above a resting object (ahead of it on a moving surface), pointing down.
bool TargetSampler::gripperNearObject(const control::State& state, int robot, std::mt19937_64& rng,
                                      Eigen::VectorXd& q) {
  control::IkTarget target;
  const Eigen::Vector3d velocity = state.object_twist.head<3>();
  target.position =
      state.object_pose.translation() + velocity * uniformIn(rng, 0.5, 6.0) +
      Eigen::Vector3d(uniformIn(rng, -0.05, 0.05), uniformIn(rng, -0.05, 0.05), uniformIn(rng, 0.1, 0.25));
  target.approach = -Eigen::Vector3d::UnitZ();
  // A goal face up can need the fingers along one cube axis rather than the other (the face to
  // rest on must stay free of them, in this grasp or a hand-over's): half the targets then turn the
  // hand about the vertical onto one of the cube's horizontal axes, drawn, and the grasp closes
  // along it.
  if (system_.scenario().goal.up_face >= 0 && uniformIn(rng, 0.0, 1.0) < 0.5) {
    const Eigen::Vector3d cube_x = state.object_pose.linear().col(0);
    const double yaw = std::atan2(cube_x.y(), cube_x.x()) + M_PI / 2 * std::uniform_int_distribution<int>(0, 3)(rng);
    const Eigen::Vector3d& closing = system_.robot(robot).grasps.closingDirection();  // in the tool frame
    target.full_orientation = true;
    target.rotation =
        Eigen::AngleAxisd(yaw - std::atan2(-closing.y(), closing.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix() *
        Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();
    return solveFromHereOrStart(robot, target, q);
  }
  return solve(robot, target, q);
}

std::optional<Eigen::VectorXd> TargetSampler::sample(const control::State& state, std::mt19937_64& rng) {
  std::optional<Eigen::VectorXd> target = drawTarget(state, rng);
  // Moving fingers: a random motion keeps them where the mode wants them (open, or closed on the
  // held cube).
  if (target && system_.movingFingers()) system_.holdFingers(state.mode, state.grasp, *target);
  return target;
}

std::optional<Eigen::VectorXd> TargetSampler::drawTarget(const control::State& state, std::mt19937_64& rng) {
  if (mode_ == TargetSampling::kUniform) return uniformInMode(state, rng);
  const double choice = uniformIn(rng, 0.0, 1.0);
  Eigen::VectorXd q = state.q;
  const int holder = system_.robotOfMode(state.mode);
  const int robots = static_cast<int>(system_.robots().size());
  if (holder >= 0) {
    if (choice < 0.35 && parts_.goal && heldObjectToGoal(state, holder, rng, q)) return q;
    // A hand-over, or, without a face another gripper could take, a relay placement.
    if (choice >= 0.35 && choice < 0.7 && parts_.handover) {
      // With a goal face up, half of them relay: a hand-over can leave the face to rest on under
      // the taker's fingers, a relay placement puts it down (placeHeldObject).
      const bool relay =
          !canHandOver(state, holder) || (system_.scenario().goal.up_face >= 0 && uniformIn(rng, 0.0, 1.0) < 0.5);
      if (relay ? heldObjectToRelay(state, holder, rng, q) : handOverPose(state, holder, rng, q)) return q;
    }
  } else if (choice < 0.6 && parts_.grasp) {
    const int robot = std::uniform_int_distribution<int>(0, robots - 1)(rng);
    // Under an obstacle, half of them wait in front of a way in instead (kEnclosedApproachShare).
    const bool enclosed = enclosedAbove(state.object_pose) && uniformIn(rng, 0.0, 1.0) < kEnclosedApproachShare;
    if (enclosed ? gripperIntoEnclosure(state, robot, rng, q) : gripperNearObject(state, robot, rng, q)) return q;
  }
  return uniformSubset(state, rng);
}

}  // namespace dcgplan::planning
