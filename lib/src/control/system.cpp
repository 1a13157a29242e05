#include "dcgplan/control/system.hpp"
#include "dcgplan/core/index.hpp"

#include <fmt/core.h>
#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

#include "dcgplan/core/error.hpp"
#include "dcgplan/geometry/kept_apart.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/modes/scenario_modes.hpp"
#include "tuning.hpp"

namespace dcgplan::control {

namespace {
constexpr double kTouchingTolerance = 1e-3;  // m: |distance| below this at the start is "touching"
}  // namespace

namespace {

// The scenario's world as the geometry module builds it (shared with the verifier).
geometry::WorldLayout worldLayout(const Scenario& scenario, geometry::MeshLoader& loader) {
  geometry::WorldLayout layout;
  for (const RobotSpec& spec : scenario.robots) {
    std::vector<int> fingers;
    if (spec.gripper)
      for (const std::string& joint : spec.gripper->joints) fingers.push_back(spec.model->jointIndex(joint));
    layout.robots.push_back({spec.name, spec.model.get(), spec.model->linkIndex(spec.tool_link), std::move(fingers)});
  }
  layout.object_name = scenario.object.name;
  layout.object_shape = makeObjectShape(scenario.object)->collisionShape();
  for (const SurfaceSpec& surface : scenario.surfaces)
    layout.surfaces.push_back({surface.name, surface.extent, surface.pose});
  for (const ObstacleSpec& obstacle : scenario.obstacles) {
    geometry::Shape shape = obstacle.shape == ObstacleSpec::Shape::kBox
                                ? geometry::Shape{geometry::Box{obstacle.size}}
                                : geometry::Shape{loader.load(obstacle.mesh_path.string(), obstacle.mesh_scale)};
    layout.obstacles.push_back({obstacle.name, std::move(shape), obstacle.pose});
  }
  return layout;
}

}  // namespace

namespace {

const Scenario& planningOneObject(const Scenario& scenario) {
  if (scenario.further_objects.empty()) return scenario;
  throw InputError(scenario.diagnosticAt(
      scenario.further_objects.front().object.pointer,
      fmt::format("dcgplan plans one object, this scenario has {} (dcgplan validate checks each of them, "
                  "dcgplan modes shows their modes)",
                  scenario.numObjects())));
}

}  // namespace

System::System(const Scenario& scenario)
    : scenario_(planningOneObject(scenario)), object_(makeObjectShape(scenario.object)),
      object_inertia_(object_->inertia(scenario.object.mass)), graph_(buildModeGraph(scenario)) {
  geometry::MeshLoader loader;
  const geometry::WorldLayout layout = worldLayout(scenario, loader);
  world_ = geometry::buildWorld(layout, loader);
  for (std::size_t r = 0; r < scenario.robots.size(); ++r) {
    const RobotSpec& spec = scenario.robots[r];
    RobotSystem robot;
    robot.spec = &spec;
    robot.model = spec.model.get();
    robot.tool_link = layout.robots[r].tool_link;
    robot.finger_joints = layout.robots[r].finger_joints;
    robot.offset = num_joints_;
    robot.nq = spec.model->nq();
    robot.bodies = world_.robots[r];
    robot.gripper = world_.grippers[r];
    if (spec.gripper) {
      const GripperSpec& fingers = *spec.gripper;
      robot.finger_open = fingers.open;
      robot.finger_closed_end.resize(fingers.open.size());
      for (std::size_t i = 0; i < fingers.coordinates.size(); ++i) {
        const int c = fingers.coordinates[i];
        robot.finger_q.push_back(robot.offset + c);
        finger_q_.push_back(robot.offset + c);
        const Eigen::Index k = static_cast<Eigen::Index>(i);
        // "contact": towards the limit farther from the opening.
        const double lower = spec.position_lower[c], upper = spec.position_upper[c], open = fingers.open[k];
        robot.finger_closed_end[k] =
            fingers.closed ? (*fingers.closed)[k] : (open - lower > upper - open ? lower : upper);
      }
      for (std::size_t b = 0; b < robot.bodies.bodies.size(); ++b)
        if (!robot.model->rigidlyConnected(robot.bodies.body_link[b], robot.tool_link) &&
            geometry::inHand(*robot.model, robot.bodies.body_link[b], robot.tool_link, robot.finger_joints))
          robot.finger_bodies.push_back(robot.bodies.bodies[b]);
    }
    num_joints_ += robot.nq;
    for (const std::string& joint : spec.model->jointNames()) joint_names_.push_back(spec.name + "/" + joint);
    robots_.push_back(std::move(robot));
  }
  auto stack = [&](auto member) {
    Eigen::VectorXd v(num_joints_);
    for (const RobotSystem& r : robots_) v.segment(r.offset, r.nq) = r.spec->*member;
    return v;
  };
  position_lower_ = stack(&RobotSpec::position_lower);
  position_upper_ = stack(&RobotSpec::position_upper);
  velocity_limit_ = stack(&RobotSpec::velocity_limit);
  acceleration_limit_ = stack(&RobotSpec::acceleration_limit);
  start_q_ = stack(&RobotSpec::start);
  limit_margin_.resize(num_joints_);
  is_finger_.assign(static_cast<std::size_t>(num_joints_), false);
  for (const RobotSystem& r : robots_) {
    for (int c = 0; c < r.nq; ++c) {
      const bool prismatic =
          r.model->joint(at(r.model->coordinateJoints(), c)).type == kinematics::JointType::kPrismatic;
      limit_margin_[r.offset + c] = prismatic ? tuning::kPrismaticLimitMargin : tuning::kLimitMargin;
    }
    for (int i : r.finger_q) at(is_finger_, i) = true;
  }
  indexBodies();

  // Pairs that touch in the start state (a robot's base on the table) are never checked: the same
  // rule as the verifier's.
  world_.excludeTouchingAtStart(
      [&](geometry::CollisionScene& scene) {
        for (const RobotSystem& robot : robots_) {
          kinematics::KinematicData data(*robot.model);
          kinematics::forwardKinematics(*robot.model, data, start_q_.segment(robot.offset, robot.nq),
                                        robot.spec->base_pose);
          geometry::setRobotPoses(scene, robot.bodies, data);
        }
        scene.setPose(world_.object, scenario.object.start_pose);
      },
      kTouchingTolerance);
  if (scenario.controller.skip_kept_apart_pairs) excludePairsKeptApart();
  fitGrippers(*world_.description);
  findStartAndGoalModes();
}

// Pairs of one robot's links that its joint limits keep apart need no barrier (the verifier still
// checks them): on an arm with a short wrist they are most of the pairs within the activation
// distance. Robots from the same URDF (the same model, the same locked joints) share the proof.
void System::excludePairsKeptApart() {
  geometry::CollisionScene scene(world_.description);
  std::vector<std::vector<geometry::KeptApartPair>> kept(robots_.size());
  for (std::size_t r = 0; r < robots_.size(); ++r) {
    const kinematics::KinematicModel& model = *robots_[r].model;
    const auto same =
        std::find_if(robots_.begin(), robots_.begin() + static_cast<std::ptrdiff_t>(r), [&](const RobotSystem& other) {
          return other.model->urdfPath() == model.urdfPath() && other.model->lockedJoints() == model.lockedJoints();
        });
    const geometry::RobotBodies& bodies = robots_[r].bodies;
    if (same == robots_.begin() + static_cast<std::ptrdiff_t>(r)) {
      kept[r] = geometry::pairsKeptApartByLimits(scene, bodies, model, scenario_.controller.collision_margin);
    } else {
      kept[r] = at(kept, same - robots_.begin());
      for (geometry::KeptApartPair& pair : kept[r])
        pair.pair = {bodies.bodies[pair.index_a], bodies.bodies[pair.index_b]};
    }
    for (const geometry::KeptApartPair& pair : kept[r]) {
      world_.description->acm().exclude(pair.pair.a, pair.pair.b, geometry::Exclusion::kKeptApart);
      ++kept_apart_pairs_;
    }
  }
}

// Which robot, link, gripper and surface each body is.
void System::indexBodies() {
  const std::size_t bodies = world_.description->bodyCount();
  gripper_owner_.assign(bodies, -1);
  surface_of_body_.assign(bodies, -1);
  robot_of_body_.assign(bodies, -1);
  link_of_body_.assign(bodies, -1);
  for (int r = 0; r < static_cast<int>(robots_.size()); ++r) {
    const RobotSystem& robot = at(robots_, r);
    for (std::size_t i = 0; i < robot.bodies.bodies.size(); ++i) {
      robot_of_body_[robot.bodies.bodies[i]] = r;
      link_of_body_[robot.bodies.bodies[i]] = robot.bodies.body_link[i];
    }
    for (geometry::BodyId body : robot.gripper) gripper_owner_[body] = r;
  }
  for (std::size_t s = 0; s < world_.surfaces.size(); ++s) surface_of_body_[world_.surfaces[s]] = static_cast<int>(s);
}

void System::findStartAndGoalModes() {
  const SurfaceSpec* start_surface = scenario_.findSurface(scenario_.object.start_support);
  start_mode_ = graph_.find(start_surface->name, restingFace(*object_, scenario_.object.start_pose, *start_surface));
  for (int m = 0; m < graph_.numModes(); ++m) {
    const int s = surfaceOfMode(m);
    if (s >= 0 && (scenario_.goal.support.empty() || at(scenario_.surfaces, s).name == scenario_.goal.support) &&
        scenario_.goal.restsWithUpFace(graph_.mode(m).face))
      goal_modes_.push_back(m);
  }
  goal_distance_ = graph_.distancesTo(goal_modes_);
  // A goal face up: some sequence of grasps, hand-overs and placements must turn the cube so.
  const int up_face = scenario_.goal.up_face;
  if (up_face < 0) return;
  holds_ = HoldGraph(*this);
  hold_distance_ = holds_.distancesTo(holds_.goalStates(scenario_, *object_, up_face));
  const int start = holds_.resting(surfaceOfMode(start_mode_), graph_.mode(start_mode_).face);
  if (at(hold_distance_, start) >= 0) return;
  std::string possible;
  for (int face = 0; face < object_->faceCount(); ++face)
    if (at(holds_.distancesTo(holds_.goalStates(scenario_, *object_, face)), start) >= 0)
      possible += (possible.empty() ? "" : ", ") + std::string(object_->faceName(face));
  const std::string up = std::string(object_->faceName(up_face)),
                    down = std::string(object_->faceName(object_->oppositeFace(up_face)));
  throw InputError(
      scenario_.diagnosticAt(scenario_.goal.pointer + "/up_face",
                             "the grippers cannot turn the cube to rest with " + up +
                                 " up: no sequence of grasps, hand-overs and placements " +
                                 "leads there from the start (a grasp that leaves " + down +
                                 " free must keep the hand clear of the surface with " + "the cube on " + down +
                                 ", and a hand-over needs an axis that neither gripper's palm nor fingers use)" +
                                 (possible.empty() ? "" : "; the faces that can end up: " + possible)));
}

namespace {

// The independent joints of a gripper's moving fingers, by name: movable joints that hang off the
// tool link's rigid body (or lie beyond it) without leading to the tool link, when they look like
// fingers (a prismatic joint, or more than one joint, mimics included). A lone revolute joint
// there is a wrist with the tool link named too early, not a hand.
std::vector<std::string> fingerJoints(const kinematics::KinematicModel& model, int tool_link) {
  std::vector<std::string> names;
  int movable = 0;
  bool prismatic = false;
  for (int j = 0; j < model.numJoints(); ++j) {
    const kinematics::Joint& joint = model.joint(j);
    if (!joint.movable() || model.isAncestor(joint.child_link, tool_link)) continue;
    if (!model.rigidlyConnected(joint.parent_link, tool_link) && !model.isAncestor(tool_link, joint.parent_link))
      continue;
    ++movable;
    prismatic = prismatic || joint.type == kinematics::JointType::kPrismatic;
    if (!joint.isMimic()) names.push_back(joint.name);
  }
  if (movable < 2 && !prismatic) names.clear();
  return names;
}

// For a tool frame turned the wrong way: the tool axis the palm faces along, when the box would fit
// between the fingers with the tool's z turned onto it; else nothing. In a tool frame as dcgplan
// takes it, the hand (palm, flange) reaches farthest behind the tool origin, along -z; a hand that
// reaches farthest along another axis a faces along -a.
const char* approachAxisThatFits(const std::vector<geometry::PlacedShape>& hand,
                                 const std::shared_ptr<const ObjectShape>& object) {
  struct Direction {
    const char* facing;  // the axis opposite this direction
    Eigen::Vector3d axis;
  };
  static const std::array<Direction, 6> kDirections{{{"-x", Eigen::Vector3d::UnitX()},
                                                     {"+x", -Eigen::Vector3d::UnitX()},
                                                     {"-y", Eigen::Vector3d::UnitY()},
                                                     {"+y", -Eigen::Vector3d::UnitY()},
                                                     {"-z", Eigen::Vector3d::UnitZ()},
                                                     {"+z", -Eigen::Vector3d::UnitZ()}}};
  const Direction* farthest = nullptr;
  double reach = -INFINITY;
  for (const Direction& direction : kDirections) {
    double along = -INFINITY;
    for (const geometry::PlacedShape& shape : hand)
      along = std::max(along, geometry::supportAlong(shape.shape, shape.offset, direction.axis));
    if (along > reach) {
      reach = along;
      farthest = &direction;
    }
  }
  if (farthest == nullptr || farthest->axis.z() < -0.5) return nullptr;  // behind the tool origin: as it should be
  Pose turn = Pose::Identity();  // the hand in a frame whose z is the axis the palm faces along
  turn.linear() = Eigen::Quaterniond::FromTwoVectors(-farthest->axis, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  std::vector<geometry::PlacedShape> turned = hand;
  for (geometry::PlacedShape& shape : turned) shape.offset = turn * shape.offset;
  return GripperGrasps(turned, object).canGraspAny() ? farthest->facing : nullptr;
}

}  // namespace

// The gripper's shapes in the tool frame (rigid to it: any configuration gives the same, but for
// moving fingers, which are measured open and, as they close, until they touch the box).
void System::fitGrippers(const geometry::SceneDescription& scene) {
  std::string names;
  for (RobotSystem& robot : robots_) {
    kinematics::KinematicData data(*robot.model);
    // The robot's configuration with its fingers a fraction `closing` of the way to their closed end.
    auto fingersAt = [&](double closing) {
      Eigen::VectorXd q = start_q_;
      closeFingersBy(robot, closing, q);
      return q.segment(robot.offset, robot.nq).eval();
    };
    kinematics::forwardKinematics(*robot.model, data, fingersAt(0.0));
    robot.hand = geometry::gripperShapes(scene, robot.bodies, *robot.model, robot.tool_link, data, robot.finger_joints);
    FingersAt fingers;
    if (robot.movingFingers())
      fingers = [&](double closing) {
        kinematics::KinematicData at(*robot.model);
        kinematics::forwardKinematics(*robot.model, at, fingersAt(closing));
        const Pose tool_inverse = at.linkPose(robot.tool_link).inverse();
        std::vector<geometry::PlacedShape> shapes;
        for (geometry::BodyId body : robot.finger_bodies) {
          const Pose link_in_tool = tool_inverse * at.linkPose(linkOfBody(body));
          for (const geometry::PlacedShape& shape : scene.body(body).shapes)
            shapes.push_back({shape.shape, link_in_tool * shape.offset});
        }
        return shapes;
      };
    robot.grasps = GripperGrasps(robot.hand, object_, fingers);
    names += (names.empty() ? "" : ", ") + robot.spec->name;
  }
  if (std::none_of(robots_.begin(), robots_.end(), [](const RobotSystem& r) { return r.grasps.canGraspAny(); })) {
    const Eigen::Vector3d& size = scenario_.object.size;
    std::string message = fmt::format(
        "no robot can grasp the {:g} x {:g} x {:g} m box: the bodies rigid to the tool link of {} hold no pair of "
        "fingers that closes on two opposite faces of it with {:g} mm clearance (a box too large or too small for "
        "the fingers, or a robot without a gripper)",
        size.x(), size.y(), size.z(), names, kGraspSideClearance * 1000);
    // Fingers on joints of their own (a gripper's prismatic fingers) are not rigid to the tool
    // link: the grasps need them locked at an opening that fits the box.
    std::string moving, example, gripping;
    for (const RobotSystem& robot : robots_) {
      if (robot.movingFingers()) {
        gripping += (gripping.empty() ? "" : ", ") + robot.spec->name;
        continue;
      }
      const std::vector<std::string> fingers = fingerJoints(*robot.model, robot.tool_link);
      if (fingers.empty()) continue;
      std::string list;
      for (const std::string& joint : fingers) list += (list.empty() ? "" : ", ") + joint;
      moving += (moving.empty() ? "" : ", ") + robot.spec->name + " (" + list + ")";
      if (example.empty()) example = fingers.front();
    }
    if (!moving.empty())
      message += fmt::format(
          "; the fingers of {0} move on joints of their own: name them as moving fingers (robots[i].gripper, e.g. "
          "{{joints: [{1}], open: VALUE}}) or lock them at an opening that fits the box (robots[i].locked_joints, "
          "e.g. {{{1}: VALUE}})",
          moving, example);
    if (!gripping.empty())
      message += "; the moving fingers of " + gripping +
                 " must leave that clearance open (gripper.open) and touch the box before they reach their closed end"
                 " (gripper.closed)";
    // A tool frame turned the wrong way: the fingers would hold the box about another tool axis.
    std::string turned;
    for (const RobotSystem& robot : robots_)
      if (const char* axis = approachAxisThatFits(robot.hand, object_))
        turned += (turned.empty() ? "" : ", ") + robot.spec->name + " (along its " + axis + " axis)";
    if (!turned.empty())
      message += "; the fingers of " + turned +
                 " would hold it if the tool frame's z axis pointed that way: the tool link's z must point out of the"
                 " palm, between the fingers";
    throw InputError(scenario_.diagnosticAt(scenario_.object.pointer + "/size", message));
  }
}

void System::closeFingersBy(const RobotSystem& robot, double closing, Eigen::VectorXd& q) const {
  for (std::size_t i = 0; i < robot.finger_q.size(); ++i) {
    const Eigen::Index k = static_cast<Eigen::Index>(i);
    // Inside the margin the joint limits keep (a finger open at its limit stops there).
    const int j = robot.finger_q[i];
    const double value = robot.finger_open[k] + closing * (robot.finger_closed_end[k] - robot.finger_open[k]);
    q[j] = std::clamp(value, position_lower_[j] + limit_margin_[j], position_upper_[j] - limit_margin_[j]);
  }
}

void System::openFingers(int r, Eigen::VectorXd& q) const { closeFingersBy(robot(r), 0.0, q); }

void System::closeFingers(int r, int palm_axis, int closing_axis, Eigen::VectorXd& q) const {
  const RobotSystem& holder = robot(r);
  closeFingersBy(holder, holder.grasps.fit(palm_axis, closing_axis).closing, q);
}

void System::holdFingers(int mode, const Pose& grasp, Eigen::VectorXd& q) const {
  const int holder = robotOfMode(mode);
  for (int r = 0; r < static_cast<int>(robots_.size()); ++r) {
    if (!robot(r).movingFingers()) continue;
    if (r != holder) {
      openFingers(r, q);
      continue;
    }
    int palm_face = 0, closing_axis = 0;
    graspFaces(grasp, robot(r).grasps, palm_face, closing_axis);
    closeFingers(r, object_->axisOfFace(palm_face), closing_axis, q);
  }
}

bool System::FingerOffset::settled() const {
  return error < tuning::kFingerTolerance && speed < tuning::kFingerVelocityTolerance;
}

System::FingerOffset System::fingerOffset(int r, const Eigen::VectorXd& setpoint, const Eigen::VectorXd& q,
                                          const Eigen::VectorXd& qd) const {
  FingerOffset offset;
  for (int i : robot(r).finger_q) {
    offset.error = std::max(offset.error, std::abs(setpoint[i] - q[i]));
    offset.speed = std::max(offset.speed, std::abs(qd[i]));
  }
  return offset;
}

int System::switchesToGoal(int mode, const Pose& grasp) const {
  const int distance = at(goal_distance_, mode);
  const int holder = robotOfMode(mode);
  if (holder < 0 || hold_distance_.empty() || distance < 0) return distance;
  int palm_face = 0, closing_axis = 0;
  graspFaces(grasp, robot(holder).grasps, palm_face, closing_axis);
  return std::max(distance, at(hold_distance_, holds_.held(holder, palm_face, closing_axis)));
}

bool System::yawInGoal(int mode, const Eigen::Matrix3d& object_rotation, double margin) const {
  if (!scenario_.goal.yaw_range || isGrasp(mode)) return !scenario_.goal.yaw_range.has_value();
  const SurfaceSpec& surface = at(scenario_.surfaces, surfaceOfMode(mode));
  return scenario_.goal.yawAllowed(GoalSpec::yawOn(object_rotation, surface.pose.linear()),
                                   margin > 0.0 ? tuning::kGoalYawMargin : 0.0);
}

bool System::inGoalRegion(const Eigen::Vector3d& c, double margin) const {
  const Eigen::Array3d lo = scenario_.goal.position_min.array(), hi = scenario_.goal.position_max.array();
  Eigen::Array3d inset = ((hi - lo) / 4).min(margin);
  inset.z() = 0.0;  // a resting cube's height is its support's: no margin there
  return (c.array() >= lo + inset).all() && (c.array() <= hi - inset).all();
}

}  // namespace dcgplan::control
