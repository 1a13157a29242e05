#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/core/index.hpp"

#include <algorithm>
#include <memory>

namespace dcgplan::geometry {

Shape shapeFromGeometry(const kinematics::Geometry& geometry, MeshLoader& loader) {
  if (const auto* b = std::get_if<kinematics::Box>(&geometry)) return Box{b->size};
  if (const auto* c = std::get_if<kinematics::Cylinder>(&geometry)) return Cylinder{c->radius, c->length};
  if (const auto* s = std::get_if<kinematics::Sphere>(&geometry)) return Sphere{s->radius};
  const auto& m = std::get<kinematics::Mesh>(geometry);
  return loader.load(m.path.string(), m.scale);
}

RobotBodies addRobot(SceneDescription& description, const kinematics::KinematicModel& model, std::string_view prefix,
                     MeshLoader& loader) {
  RobotBodies robot;
  robot.prefix = std::string(prefix);
  robot.link_body.assign(static_cast<std::size_t>(model.numLinks()), std::nullopt);
  for (int l = 0; l < model.numLinks(); ++l) {
    const kinematics::Link& link = model.link(l);
    if (link.collisions.empty()) continue;
    BodyDescription body;
    body.name = robot.prefix + link.name;
    for (const kinematics::CollisionShape& c : link.collisions) {
      body.shapes.push_back(PlacedShape{shapeFromGeometry(c.geometry, loader), c.origin});
    }
    const BodyId id = description.addBody(std::move(body));
    at(robot.link_body, l) = id;
    robot.bodies.push_back(id);
    robot.body_link.push_back(l);
  }
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    for (std::size_t j = i + 1; j < robot.bodies.size(); ++j) {
      const int la = robot.body_link[i], lb = robot.body_link[j];
      if (model.rigidlyConnected(la, lb)) {
        description.acm().exclude(robot.bodies[i], robot.bodies[j], Exclusion::kRigid);
      } else if (model.adjacent(la, lb)) {
        description.acm().exclude(robot.bodies[i], robot.bodies[j], Exclusion::kAdjacent);
      }
    }
  }
  return robot;
}

void setRobotPoses(CollisionScene& scene, const RobotBodies& robot, const kinematics::KinematicData& data) {
  for (std::size_t i = 0; i < robot.bodies.size(); ++i)
    scene.setPose(robot.bodies[i], data.linkPose(robot.body_link[i]));
}

bool inHand(const kinematics::KinematicModel& model, int link, int tool_link, std::span<const int> finger_joints) {
  auto isFinger = [&](int joint) {
    const kinematics::Joint& j = model.joint(joint);
    const int driver = j.isMimic() ? j.mimic_of : joint;
    return std::find(finger_joints.begin(), finger_joints.end(), driver) != finger_joints.end();
  };
  // Up from the link until the tool's rigid body: every movable joint on the way is a finger's.
  for (int l = link; l >= 0; l = model.link(l).parent_link) {
    if (model.rigidlyConnected(l, tool_link)) return true;
    const int joint = model.link(l).parent_joint;
    if (joint < 0 || (model.joint(joint).movable() && !isFinger(joint))) return false;
  }
  return false;
}

std::vector<BodyId> gripperBodies(const RobotBodies& robot, const kinematics::KinematicModel& model, int tool_link,
                                  std::span<const int> finger_joints) {
  std::vector<BodyId> out;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i)
    if (inHand(model, robot.body_link[i], tool_link, finger_joints)) out.push_back(robot.bodies[i]);
  return out;
}

std::vector<PlacedShape> gripperShapes(const SceneDescription& description, const RobotBodies& robot,
                                       const kinematics::KinematicModel& model, int tool_link,
                                       const kinematics::KinematicData& data, std::span<const int> finger_joints) {
  const Pose tool_inverse = data.linkPose(tool_link).inverse();
  std::vector<PlacedShape> shapes;
  for (std::size_t i = 0; i < robot.bodies.size(); ++i) {
    if (!inHand(model, robot.body_link[i], tool_link, finger_joints)) continue;
    const Pose link_in_tool = tool_inverse * data.linkPose(robot.body_link[i]);
    for (const PlacedShape& shape : description.body(robot.bodies[i]).shapes)
      shapes.push_back({shape.shape, link_in_tool * shape.offset});
  }
  return shapes;
}

void appendHeldObjectPairs(std::span<const BodyId> gripper, BodyId object, std::vector<BodyPair>& out) {
  for (BodyId g : gripper) out.push_back({g, object});
}

}  // namespace dcgplan::geometry
