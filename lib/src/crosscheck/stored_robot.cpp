#include "stored_robot.hpp"

#include <urdf_parser/urdf_parser.h>
#include <algorithm>
#include <cmath>
#include <functional>
#include <kdl_parser/kdl_parser.hpp>
#include <map>

#include "dcgplan/core/error.hpp"
#include "mesh_file.hpp"

namespace dcgplan::crosscheck {

namespace {

Eigen::Isometry3d poseOfUrdf(const urdf::Pose& p) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  return pose;
}

Eigen::Isometry3d poseOfKdl(const KDL::Frame& f) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r) {
    pose.translation()[r] = f.p(r);
    for (int c = 0; c < 3; ++c) pose.linear()(r, c) = f.M(r, c);
  }
  return pose;
}

bool movableType(int type) {
  return type == urdf::Joint::REVOLUTE || type == urdf::Joint::CONTINUOUS || type == urdf::Joint::PRISMATIC;
}

[[noreturn]] void refuse(const RobotWorldData& robot, const std::string& message) {
  Diagnostic d;
  d.file = robot.urdf_path.empty() ? "/world/robots/" + robot.name + "/urdf" : robot.urdf_path;
  d.message = message;
  throw InputError(std::move(d));
}

}  // namespace

Eigen::Isometry3d poseOf(const Eigen::Matrix<double, 7, 1>& v) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  const Eigen::Quaterniond q(v[3], v[4], v[5], v[6]);
  if (q.norm() > 0.0 && v.allFinite()) pose.linear() = q.normalized().toRotationMatrix();
  pose.translation() = v.head<3>();
  return pose;
}

StoredRobot::StoredRobot(const RobotWorldData& stored) : stored_(&stored), base_(poseOf(stored.base_pose)) {
  const urdf::ModelInterfaceSharedPtr model = urdf::parseURDF(stored.urdf);
  if (!model || !model->getRoot()) refuse(stored, "robot " + stored.name + ": the stored URDF text does not parse");

  // Locked joints and mimics: each URDF joint's value as gain * coordinate + offset.
  std::map<std::string, int> column;
  for (std::size_t i = 0; i < stored.joint_names.size(); ++i) column[stored.joint_names[i]] = static_cast<int>(i);
  std::map<std::string, double> locked;
  for (std::size_t i = 0; i < stored.locked_joints.size(); ++i)
    locked[stored.locked_joints[i]] = static_cast<Eigen::Index>(i) < stored.locked_values.size()
                                          ? stored.locked_values[static_cast<Eigen::Index>(i)]
                                          : 0.0;
  std::map<std::string, JointSource> source;
  std::function<JointSource(const std::string&, int)> resolve = [&](const std::string& joint,
                                                                    int depth) -> JointSource {
    if (const auto known = source.find(joint); known != source.end()) return known->second;
    JointSource s;  // a constant 0 unless found otherwise
    const auto it = model->joints_.find(joint);
    if (it == model->joints_.end() || depth > 64) return s;
    const urdf::Joint& j = *it->second;
    if (const auto l = locked.find(joint); l != locked.end()) {
      s.offset = l->second;
    } else if (!movableType(j.type)) {
    } else if (j.mimic) {
      const JointSource master = resolve(j.mimic->joint_name, depth + 1);
      s = {master.column, j.mimic->multiplier * master.gain, j.mimic->multiplier * master.offset + j.mimic->offset};
    } else if (const auto c = column.find(joint); c != column.end()) {
      s = {c->second, 1.0, 0.0};
    }
    source[joint] = s;
    return s;
  };

  for (const auto& [name, joint] : model->joints_) {
    if (joint->type == urdf::Joint::FLOATING || joint->type == urdf::Joint::PLANAR)
      problems_.push_back("robot " + stored.name + ": joint " + name + " is floating or planar");
    if (movableType(joint->type) && !joint->mimic && !locked.count(name) && !column.count(name))
      problems_.push_back("robot " + stored.name + ": joint " + name +
                          " moves but is not among the stored joint_names");
  }
  for (const auto& [name, value] : locked)
    if (!model->joints_.count(name))
      problems_.push_back("robot " + stored.name + ": locked joint " + name + " is not in its URDF");
  for (const std::string& name : stored.joint_names) {
    const auto it = model->joints_.find(name);
    if (it == model->joints_.end() || !movableType(it->second->type) || it->second->mimic || locked.count(name))
      problems_.push_back("robot " + stored.name + ": stored joint " + name +
                          " is not a joint of its URDF that moves on its own");
  }
  const auto n = static_cast<Eigen::Index>(stored.joint_names.size());
  if (stored.position_lower.size() != n || stored.position_upper.size() != n || stored.velocity_limit.size() != n ||
      stored.acceleration_limit.size() != n || stored.effort_limit.size() != n || stored.start.size() != n)
    problems_.push_back("robot " + stored.name + ": the stored limits or start do not have one value per joint");

  // The links depth first, children by the names of their joints.
  const std::filesystem::path urdf_folder = std::filesystem::path(stored.urdf_path).parent_path();
  std::function<void(const urdf::Link&, int)> visit = [&](const urdf::Link& link, int parent) {
    RobotLink out;
    out.name = link.name;
    out.parent = parent;
    if (parent >= 0) {
      const RobotLink& up = links_[static_cast<std::size_t>(parent)];
      const JointSource s = resolve(link.parent_joint->name, 0);
      out.joint_moves = movableType(link.parent_joint->type) && s.column >= 0 && s.gain != 0.0;
      out.depth = up.depth + 1;
      out.rigid_root = out.joint_moves ? static_cast<int>(links_.size()) : up.rigid_root;
    }
    out.massive = link.inertial && link.inertial->mass > 0.0;
    for (const urdf::CollisionSharedPtr& c : link.collision_array) {
      if (!c || !c->geometry) continue;
      CollisionElement e;
      e.origin = poseOfUrdf(c->origin);
      switch (c->geometry->type) {
        case urdf::Geometry::BOX: {
          const auto& b = static_cast<const urdf::Box&>(*c->geometry);
          e.kind = CollisionElement::Kind::kBox;
          e.size = Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z);
          break;
        }
        case urdf::Geometry::CYLINDER: {
          const auto& y = static_cast<const urdf::Cylinder&>(*c->geometry);
          e.kind = CollisionElement::Kind::kCylinder;
          e.radius = y.radius;
          e.length = y.length;
          break;
        }
        case urdf::Geometry::SPHERE:
          e.kind = CollisionElement::Kind::kSphere;
          e.radius = static_cast<const urdf::Sphere&>(*c->geometry).radius;
          break;
        case urdf::Geometry::MESH: {
          const auto& m = static_cast<const urdf::Mesh&>(*c->geometry);
          e.kind = CollisionElement::Kind::kMesh;
          e.scale = Eigen::Vector3d(m.scale.x, m.scale.y, m.scale.z);
          std::string why;
          const std::optional<std::filesystem::path> file =
              resolveMeshUri(m.filename, urdf_folder, stored.package_paths, why);
          if (!file) refuse(stored, "link " + link.name + ": collision mesh '" + m.filename + "': " + why);
          e.mesh_file = *file;
          break;
        }
        default: continue;
      }
      // From 1 µm to 10 km, as FCL can measure them.
      const auto fits = [](double x) { return std::isfinite(x) && std::abs(x) >= 1e-6 && std::abs(x) <= 1e4; };
      const bool sized = e.kind == CollisionElement::Kind::kBox
                             ? fits(e.size.x()) && fits(e.size.y()) && fits(e.size.z()) && (e.size.array() > 0.0).all()
                         : e.kind == CollisionElement::Kind::kMesh
                             ? fits(e.scale.x()) && fits(e.scale.y()) && fits(e.scale.z())
                             : fits(e.radius) && e.radius > 0.0 &&
                                   (e.kind == CollisionElement::Kind::kSphere || (fits(e.length) && e.length > 0.0));
      if (!sized || !e.origin.matrix().allFinite() || e.origin.translation().cwiseAbs().maxCoeff() > 1e4)
        problems_.push_back("robot " + stored.name + ": a collision element of link " + link.name +
                            " has a size or pose that is not finite or not between 1 µm and 10 km");
      out.collisions.push_back(std::move(e));
    }
    const int self = static_cast<int>(links_.size());
    links_.push_back(std::move(out));
    std::vector<urdf::JointSharedPtr> children = link.child_joints;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& j : children) {
      const auto child = model->links_.find(j->child_link_name);
      if (child != model->links_.end()) visit(*child->second, self);
    }
  };
  visit(*model->getRoot(), -1);
  if (const std::optional<int> tool = findLink(stored.tool_link))
    tool_link_ = *tool;
  else
    problems_.push_back("robot " + stored.name + ": tool link '" + stored.tool_link + "' is not in its URDF");

  // KDL ignores the root link's inertia (it is fixed to the base) and warns about it: drop it.
  const urdf::LinkSharedPtr root = std::const_pointer_cast<urdf::Link>(model->getRoot());
  root->inertial.reset();
  tree_ = std::make_unique<KDL::Tree>();
  if (!kdl_parser::treeFromUrdfModel(*model, *tree_))
    refuse(stored, "robot " + stored.name + ": kdl_parser cannot make a tree of its URDF");
  sources_.assign(tree_->getNrOfJoints(), JointSource{});
  for (const auto& [segment_name, element] : tree_->getSegments()) {
    const KDL::Joint& joint = GetTreeElementSegment(element).getJoint();
    if (joint.getType() == KDL::Joint::None) continue;
    sources_.at(GetTreeElementQNr(element)) = resolve(joint.getName(), 0);
  }
  joint_values_.resize(tree_->getNrOfJoints());
  fk_ = std::make_unique<KDL::TreeFkSolverPos_recursive>(*tree_);
}

std::optional<int> StoredRobot::findLink(const std::string& name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int StoredRobot::movingJointsBetween(int a, int b) const {
  int count = 0;
  while (a != b) {
    const RobotLink& la = links_[static_cast<std::size_t>(a)];
    const RobotLink& lb = links_[static_cast<std::size_t>(b)];
    if (la.depth >= lb.depth) {
      count += la.joint_moves ? 1 : 0;
      a = la.parent;
    } else {
      count += lb.joint_moves ? 1 : 0;
      b = lb.parent;
    }
  }
  return count;
}

bool StoredRobot::hasInertia() const {
  std::vector<bool> massive(links_.size(), false);  // by rigid body
  for (const RobotLink& l : links_)
    if (l.massive) massive[static_cast<std::size_t>(l.rigid_root)] = true;
  for (const RobotLink& l : links_)
    if (l.joint_moves && !massive[static_cast<std::size_t>(l.rigid_root)]) return false;
  return true;
}

void StoredRobot::kdlJoints(const Eigen::VectorXd& x, KDL::JntArray& out, bool rates) const {
  if (out.rows() != sources_.size()) out.resize(static_cast<unsigned>(sources_.size()));
  for (std::size_t i = 0; i < sources_.size(); ++i) {
    const JointSource& s = sources_[i];
    const double coordinate = s.column >= 0 && s.column < x.size() ? x[s.column] : 0.0;
    out(static_cast<unsigned>(i)) = s.gain * coordinate + (rates ? 0.0 : s.offset);
  }
}

Eigen::VectorXd StoredRobot::coordinateTorques(const KDL::JntArray& kdl_torques) const {
  Eigen::VectorXd tau = Eigen::VectorXd::Zero(joints());
  for (std::size_t i = 0; i < sources_.size(); ++i)
    if (sources_[i].column >= 0 && sources_[i].column < tau.size())
      tau[sources_[i].column] += sources_[i].gain * kdl_torques(static_cast<unsigned>(i));
  return tau;
}

void StoredRobot::linkPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses) {
  kdlJoints(q, joint_values_, false);
  poses.resize(links_.size());
  for (std::size_t l = 0; l < links_.size(); ++l) {
    KDL::Frame frame = KDL::Frame::Identity();
    if (fk_->JntToCart(joint_values_, frame, links_[l].name) < 0)
      throw std::logic_error("KDL has no segment " + links_[l].name);  // kdl_parser makes one per link
    poses[l] = base_ * poseOfKdl(frame);
  }
}

}  // namespace dcgplan::crosscheck
