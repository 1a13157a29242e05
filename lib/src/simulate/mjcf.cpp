// The MJCF of a stored world: robots as articulated bodies (one MuJoCo body per rigid group of
// links, with the group's combined inertia), surfaces and obstacles as static boxes or hulls, a
// moving surface on a slide joint, the cube as a free body, a motor per actuated joint and a weld
// per gripper.
#include "mjcf.hpp"

#include <fmt/core.h>
#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <limits>
#include <sstream>

#include "dcgplan/core/error.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/core/overloaded.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/shapes.hpp"
#include "dcgplan/io/world_layout.hpp"
#include "dcgplan/kinematics/algorithms.hpp"
#include "dcgplan/simulate/simulate.hpp"

namespace dcgplan::simulate {

Eigen::VectorXd effortLimits(const RobotWorldData& robot, const kinematics::KinematicModel& model) {
  // The limits the planner used (the scenario's limits.effort, else the URDF's), as stored; a file
  // written before they were stored has none: the URDF's.
  if (robot.effort_limit.size() == model.nq()) return robot.effort_limit;
  return model.effortLimit();
}

namespace detail {

namespace {

constexpr double kSurfaceSlab = geometry::kSurfaceSlabThickness;
constexpr double kBeltMass = 1000.0;  // kg: the contacts barely push it (its velocity is set every step anyway)

[[noreturn]] void refuse(const std::string& key, const std::string& message) {
  throw InputError(Diagnostic{"", 0, 0, key, message});
}

std::string num(double v) { return fmt::format("{:.10g}", v); }
std::string vec(const Eigen::Vector3d& v) { return num(v.x()) + " " + num(v.y()) + " " + num(v.z()); }
std::string quat(const Eigen::Matrix3d& r) {
  const Eigen::Quaterniond q(r);
  return num(q.w()) + " " + num(q.x()) + " " + num(q.y()) + " " + num(q.z());
}
std::string posQuat(const Pose& p) { return "pos=\"" + vec(p.translation()) + "\" quat=\"" + quat(p.linear()) + "\""; }

// XML attribute text: names come from URDFs and scenarios.
std::string escaped(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '"')
      out += "&quot;";
    else
      out += c;
  }
  return out;
}

kinematics::KinematicModel storedModel(const RobotWorldData& rw) {
  kinematics::ModelOptions mo;
  for (const std::string& p : rw.package_paths) mo.package_paths.emplace_back(p);
  for (std::size_t i = 0; i < rw.locked_joints.size(); ++i)
    if (static_cast<Eigen::Index>(i) < rw.locked_values.size())
      mo.locked_joints[rw.locked_joints[i]] = rw.locked_values[static_cast<Eigen::Index>(i)];
  const std::filesystem::path urdf_path(rw.urdf_path);
  return kinematics::KinematicModel::fromUrdfString(
      rw.urdf, urdf_path.parent_path(), mo, rw.urdf_path.empty() ? "/world/robots/" + rw.name + "/urdf" : rw.urdf_path);
}

class Writer {
 public:
  Writer(const ResultFile& file, const WorldModel& world, const MjcfOptions& options)
      : file_(file), world_(world), options_(options) {}

  std::string write() {
    const WorldData& w = file_.world;
    body_ << "  <worldbody>\n";
    for (std::size_t s = 0; s < w.surfaces.size(); ++s) surface(s);
    for (std::size_t o = 0; o < w.obstacles.size(); ++o) obstacle(o);
    for (const RobotModel& r : world_.robots) robot(r);
    object();
    body_ << "  </worldbody>\n";

    std::ostringstream out;
    out << "<mujoco model=\"dcgplan\">\n"
        << "  <compiler angle=\"radian\" inertiafromgeom=\"false\" balanceinertia=\"true\" boundmass=\"1e-6\" "
           "boundinertia=\"1e-9\"/>\n"
        << "  <option timestep=\"" << num(options_.timestep) << "\" gravity=\"0 0 -9.81\" integrator=\"Euler\"/>\n"
        << "  <size njmax=\"4000\" nconmax=\"1000\"/>\n"
        // Contacts: friction is the larger of the two geoms' (every geom but the cube has none),
        // so every contact with the cube has its coefficient; stiffer than MuJoCo's default.
        << "  <default>\n    <geom friction=\"0 0.005 0.0001\" solref=\"0.01 1\" rgba=\"0.7 0.7 0.7 1\"/>\n"
        << "    <equality solref=\"0.01 1\"/>\n  </default>\n";
    if (!assets_.str().empty()) out << "  <asset>\n" << assets_.str() << "  </asset>\n";
    out << body_.str();
    out << "  <actuator>\n" << actuators_.str() << "  </actuator>\n";
    out << "  <equality>\n" << equality_.str() << "  </equality>\n";
    if (!excludes_.str().empty()) out << "  <contact>\n" << excludes_.str() << "  </contact>\n";
    out << "</mujoco>\n";
    return out.str();
  }

 private:
  std::string geomName(geometry::BodyId body) {
    return "b" + std::to_string(body) + "/" + std::to_string(geom_count_[body]++);
  }

  void geomOf(geometry::BodyId body, const geometry::Shape& shape, const Pose& pose, const std::string& indent) {
    std::visit(Overloaded{
                   [&](const geometry::Box& b) {
                     body_ << indent << "<geom name=\"" << geomName(body) << "\" type=\"box\" size=\""
                           << vec(b.size / 2) << "\" " << posQuat(pose) << "/>\n";
                   },
                   [&](const geometry::Sphere& s) {
                     body_ << indent << "<geom name=\"" << geomName(body) << "\" type=\"sphere\" size=\""
                           << num(s.radius) << "\" " << posQuat(pose) << "/>\n";
                   },
                   [&](const geometry::Cylinder& c) {
                     body_ << indent << "<geom name=\"" << geomName(body) << "\" type=\"cylinder\" size=\""
                           << num(c.radius) << " " << num(c.length / 2) << "\" " << posQuat(pose) << "/>\n";
                   },
                   [&](const geometry::Capsule& c) {
                     body_ << indent << "<geom name=\"" << geomName(body) << "\" type=\"capsule\" size=\""
                           << num(c.radius) << " " << num(c.length / 2) << "\" " << posQuat(pose) << "/>\n";
                   },
                   [&](const geometry::ConvexHull& h) {
                     // MuJoCo collides a mesh as its convex hull: the hull's vertices are enough.
                     const std::string mesh = "mesh" + std::to_string(mesh_count_++);
                     assets_ << "    <mesh name=\"" << mesh << "\" vertex=\"";
                     for (const Eigen::Vector3d& v : *h.vertices) assets_ << vec(v) << " ";
                     assets_ << "\"/>\n";
                     body_ << indent << "<geom name=\"" << geomName(body) << "\" type=\"mesh\" mesh=\"" << mesh << "\" "
                           << posQuat(pose) << "/>\n";
                   },
               },
               shape);
  }

  // The shapes of a geometry body (as the collision scene has them) at `pose` in the MJCF body.
  void geomsOf(geometry::BodyId body, const Pose& pose, const std::string& indent) {
    for (const geometry::PlacedShape& s : world_.bodies.description->body(body).shapes)
      geomOf(body, s.shape, pose * s.offset, indent);
  }

  void surface(std::size_t s) {
    const SurfaceWorldData& sw = file_.world.surfaces[s];
    const geometry::BodyId id = world_.bodies.surfaces[s];
    const std::string name = "surface/" + escaped(sw.name);
    const Pose pose = fromPoseVector(sw.pose);
    body_ << "    <body name=\"" << name << "\" " << posQuat(pose) << ">\n";
    const double speed = sw.velocity.norm();
    if (speed > 0.0) {
      // A belt: its slab slides at its velocity (set every step) and is longer upstream by the
      // distance it travels, so that its top covers the surface's extent the whole time.
      const Eigen::Vector3d axis = pose.linear().transpose() * sw.velocity / speed;
      const double travel = speed * options_.duration;
      const Eigen::Vector3d size(sw.extent.x() + travel * std::abs(axis.x()),
                                 sw.extent.y() + travel * std::abs(axis.y()), kSurfaceSlab);
      const Eigen::Vector3d centre =
          -0.5 * travel * Eigen::Vector3d(axis.x(), axis.y(), 0.0) + Eigen::Vector3d(0, 0, -kSurfaceSlab / 2);
      body_ << "      <joint name=\"belt/" << escaped(sw.name) << "\" type=\"slide\" axis=\"" << vec(axis) << "\"/>\n"
            << "      <inertial pos=\"0 0 0\" mass=\"" << num(kBeltMass) << "\" diaginertia=\"1 1 1\"/>\n"
            << "      <geom name=\"" << geomName(id) << "\" type=\"box\" size=\"" << vec(size / 2) << "\" pos=\""
            << vec(centre) << "\"/>\n";
      // It touches the table it lies flush with, and every static body is welded to the world.
      for (const std::string& other : static_bodies_)
        excludes_ << "    <exclude body1=\"" << name << "\" body2=\"" << other << "\"/>\n";
      moving_.push_back(name);
    } else {
      geomsOf(id, Pose::Identity(), "      ");
      for (const std::string& belt : moving_)
        excludes_ << "    <exclude body1=\"" << belt << "\" body2=\"" << name << "\"/>\n";
      static_bodies_.push_back(name);
    }
    body_ << "    </body>\n";
  }

  void obstacle(std::size_t o) {
    const ObstacleWorldData& ow = file_.world.obstacles[o];
    if (o >= world_.bodies.obstacles.size()) return;
    const std::string name = "obstacle/" + escaped(ow.name);
    body_ << "    <body name=\"" << name << "\" " << posQuat(fromPoseVector(ow.pose)) << ">\n";
    geomsOf(world_.bodies.obstacles[o], Pose::Identity(), "      ");
    body_ << "    </body>\n";
    for (const std::string& belt : moving_)
      excludes_ << "    <exclude body1=\"" << belt << "\" body2=\"" << name << "\"/>\n";
    static_bodies_.push_back(name);
  }

  void robot(const RobotModel& r) {
    const kinematics::KinematicModel& model = *r.model;
    kinematics::KinematicData data(model);
    kinematics::forwardKinematics(model, data, Eigen::VectorXd::Zero(model.nq()));  // rigid offsets
    robot_ = &r;
    data_ = &data;
    const std::size_t robot_index = static_cast<std::size_t>(&r - world_.robots.data());
    robot_bodies_ = &world_.bodies.robots[robot_index];
    group(model.rootLink(), fromPoseVector(r.world->base_pose), "    ", true);
  }

  // The MuJoCo body of the rigid group whose top-most link is `root`, at `pose` in its parent.
  void group(int root, const Pose& pose, const std::string& indent, bool fixed_to_world) {
    const kinematics::KinematicModel& model = *robot_->model;
    const std::string prefix = escaped(robot_->world->name) + "/";
    const std::string name = prefix + escaped(model.link(root).name);
    body_ << indent << "<body name=\"" << name << "\" " << posQuat(pose) << ">\n";
    const std::string inner = indent + "  ";
    const Pose root_pose = at(data_->link_pose, root);
    if (fixed_to_world) {
      for (const std::string& belt : moving_)
        excludes_ << "    <exclude body1=\"" << belt << "\" body2=\"" << name << "\"/>\n";
    } else {
      const kinematics::Joint& j = model.joint(model.link(root).parent_joint);
      const bool prismatic = j.type == kinematics::JointType::kPrismatic;
      body_ << inner << "<joint name=\"" << prefix << escaped(j.name) << "\" type=\"" << (prismatic ? "slide" : "hinge")
            << "\" axis=\"" << vec(j.axis) << "\"";
      if (j.type != kinematics::JointType::kContinuous && std::isfinite(j.limits.lower) &&
          std::isfinite(j.limits.upper))
        body_ << " limited=\"true\" range=\"" << num(j.limits.lower) << " " << num(j.limits.upper) << "\"";
      body_ << "/>\n";
      if (j.isMimic()) {
        // No motor: an equality keeps it at multiplier * (the joint it follows) + offset.
        equality_ << "    <joint name=\"mimic/" << prefix << escaped(j.name) << "\" joint1=\"" << prefix
                  << escaped(j.name) << "\" joint2=\"" << prefix << escaped(model.joint(j.mimic_of).name)
                  << "\" polycoef=\"" << num(j.offset) << " " << num(j.multiplier) << " 0 0 0\"/>\n";
      } else {
        const double effort = robot_->effort[j.q_index];
        actuators_ << "    <motor name=\"" << prefix << escaped(j.name) << "\" joint=\"" << prefix << escaped(j.name)
                   << "\" gear=\"1\"";
        if (std::isfinite(effort))
          actuators_ << " ctrllimited=\"true\" ctrlrange=\"" << num(-effort) << " " << num(effort) << "\"";
        actuators_ << "/>\n";
      }
    }
    // The group's links: their mass properties combined, their shapes, the tool site.
    double mass = 0.0;
    Eigen::Vector3d first_moment = Eigen::Vector3d::Zero();
    std::vector<std::pair<int, Pose>> links;
    for (int l = 0; l < model.numLinks(); ++l) {
      if (model.link(l).rigid_root != root) continue;
      const Pose in_group = root_pose.inverse() * at(data_->link_pose, l);
      links.emplace_back(l, in_group);
      if (const auto& in = model.link(l).inertial; in && in->mass > 0.0) {
        mass += in->mass;
        first_moment += in->mass * (in_group * in->com);
      }
    }
    if (!fixed_to_world && mass > 0.0) {
      const Eigen::Vector3d com = first_moment / mass;
      Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
      for (const auto& [l, in_group] : links) {
        const auto& in = model.link(l).inertial;
        if (!in || !(in->mass > 0.0)) continue;
        const Eigen::Matrix3d r = in_group.linear();
        const Eigen::Vector3d d = in_group * in->com - com;
        inertia += r * in->inertia * r.transpose() +
                   in->mass * (d.squaredNorm() * Eigen::Matrix3d::Identity() - d * d.transpose());
      }
      body_ << inner << "<inertial pos=\"" << vec(com) << "\" mass=\"" << num(mass) << "\" fullinertia=\""
            << num(inertia(0, 0)) << " " << num(inertia(1, 1)) << " " << num(inertia(2, 2)) << " " << num(inertia(0, 1))
            << " " << num(inertia(0, 2)) << " " << num(inertia(1, 2)) << "\"/>\n";
    }
    for (const auto& [l, in_group] : links) {
      if (const auto& body = at(robot_bodies_->link_body, l)) geomsOf(*body, in_group, inner);
      if (l == robot_->tool_link)
        body_ << inner << "<site name=\"" << escaped(robot_->tool_site) << "\" " << posQuat(in_group) << "/>\n";
    }
    if (model.link(robot_->tool_link).rigid_root == root) {
      equality_ << "    <weld name=\"grasp/" << escaped(robot_->world->name) << "\" body1=\"" << name << "\" body2=\""
                << escaped(objectName()) << "\" active=\"false\"/>\n";
    }
    // The groups below, across the movable joints.
    for (const auto& [l, in_group] : links)
      for (int j : model.link(l).child_joints) {
        const kinematics::Joint& joint = model.joint(j);
        if (!joint.movable()) continue;
        group(joint.child_link, root_pose.inverse() * at(data_->link_pose, joint.child_link), inner, false);
      }
    body_ << indent << "</body>\n";
  }

  std::string objectName() const { return file_.world.object_name.empty() ? "object" : file_.world.object_name; }

  void object() {
    const WorldData& w = file_.world;
    const TrajectoryData& tr = file_.trajectory;
    const Pose start = fromPoseVector(tr.object_pose.row(0).transpose());
    const Eigen::Vector3d s2 = w.object_size.cwiseProduct(w.object_size);
    const Eigen::Vector3d inertia =
        Eigen::Vector3d(s2.y() + s2.z(), s2.x() + s2.z(), s2.x() + s2.y()) * (w.object_mass / 12.0);
    body_ << "    <body name=\"" << escaped(objectName()) << "\" " << posQuat(start) << ">\n"
          << "      <freejoint name=\"" << escaped(objectName()) << "\"/>\n"
          << "      <inertial pos=\"0 0 0\" mass=\"" << num(w.object_mass) << "\" diaginertia=\"" << vec(inertia)
          << "\"/>\n"
          << "      <geom name=\"" << geomName(world_.bodies.object) << "\" type=\"box\" size=\""
          << vec(w.object_size / 2) << "\" friction=\"" << num(w.object_friction)
          << " 0.005 0.0001\" rgba=\"0.9 0.3 0.2 1\"/>\n"
          << "    </body>\n";
  }

  const ResultFile& file_;
  const WorldModel& world_;
  const MjcfOptions& options_;
  std::ostringstream body_, assets_, actuators_, equality_, excludes_;
  std::map<geometry::BodyId, int> geom_count_;
  int mesh_count_ = 0;
  std::vector<std::string> moving_, static_bodies_;
  const RobotModel* robot_ = nullptr;
  const kinematics::KinematicData* data_ = nullptr;
  const geometry::RobotBodies* robot_bodies_ = nullptr;
};

}  // namespace

WorldModel buildWorldModel(const ResultFile& file) {
  WorldModel out;
  const WorldData& w = file.world;
  int offset = 0;
  out.robots.reserve(w.robots.size());
  for (const RobotWorldData& rw : w.robots) {
    RobotModel r;
    r.world = &rw;
    r.model = std::make_unique<kinematics::KinematicModel>(storedModel(rw));
    const kinematics::KinematicModel& m = *r.model;
    if (!m.hasInertia())
      refuse("robot",
             "robot " + rw.name + ": its URDF (" + (rw.urdf_path.empty() ? "stored" : rw.urdf_path) +
                 ") lacks <inertial> on a link a joint moves; simulate needs every moving link's mass and inertia");
    for (const kinematics::Joint& j : m.joints())
      if (j.isMimic() && j.movable()) r.mimics.push_back({rw.name + "/" + j.name, j.q_index, j.multiplier, j.offset});
    const std::optional<int> tool = m.findLink(rw.tool_link);
    if (!tool) refuse("robot", "robot " + rw.name + ": tool link '" + rw.tool_link + "' is not in its URDF");
    r.tool_link = *tool;
    r.nq = m.nq();
    r.offset = offset;
    offset += r.nq;
    r.effort = effortLimits(rw, m);
    for (const std::string& j : m.jointNames()) r.joint_names.push_back(rw.name + "/" + j);
    r.tool_body = rw.name + "/" + m.link(m.link(r.tool_link).rigid_root).name;
    r.tool_site = rw.name + "/tool/" + rw.tool_link;
    out.robots.push_back(std::move(r));
  }
  geometry::WorldLayout layout = storedWorldLayout(w, [](const ObstacleWorldData& o, const std::string& why) {
    refuse("world", "obstacle " + o.name + ": " + why);
  });
  for (const RobotModel& r : out.robots)
    layout.robots.push_back(storedRobotLayout(*r.world, r.model.get(), r.tool_link));
  try {
    geometry::MeshLoader loader;
    out.bodies = geometry::buildWorld(layout, loader);
  } catch (const std::invalid_argument& e) {
    refuse("world", e.what());
  }
  return out;
}

std::string writeMjcf(const ResultFile& file, const WorldModel& world, const MjcfOptions& options) {
  return Writer(file, world, options).write();
}

}  // namespace detail
}  // namespace dcgplan::simulate
