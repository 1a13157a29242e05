#include "dcgplan/kinematics/model.hpp"
#include "dcgplan/core/index.hpp"

#include <console_bridge/console.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <limits>
#include <mutex>
#include <sstream>

#include "dcgplan/core/error.hpp"
#include "urdf_location.hpp"

namespace dcgplan::kinematics {

namespace fs = std::filesystem;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// urdfdom reports parse errors through console_bridge; collect them for our error message.
class CapturingOutputHandler : public console_bridge::OutputHandler {
 public:
  void log(const std::string& text, console_bridge::LogLevel level, const char*, int) override {
    if (level >= console_bridge::CONSOLE_BRIDGE_LOG_WARN) messages.push_back(text);
  }
  std::vector<std::string> messages;
};

std::mutex& consoleMutex() {
  static std::mutex mutex;
  return mutex;
}

urdf::ModelInterfaceSharedPtr parseUrdfCapturing(const std::string& xml, std::vector<std::string>& messages) {
  std::lock_guard<std::mutex> lock(consoleMutex());
  CapturingOutputHandler handler;
  console_bridge::useOutputHandler(&handler);
  urdf::ModelInterfaceSharedPtr model;
  try {
    model = urdf::parseURDF(xml);
  } catch (...) {
    console_bridge::restorePreviousOutputHandler();
    throw;
  }
  console_bridge::restorePreviousOutputHandler();
  messages = std::move(handler.messages);
  return model;
}

Pose toPose(const urdf::Pose& p) {
  Pose pose = Pose::Identity();
  pose.translation() = Eigen::Vector3d(p.position.x, p.position.y, p.position.z);
  pose.linear() =
      Eigen::Quaterniond(p.rotation.w, p.rotation.x, p.rotation.y, p.rotation.z).normalized().toRotationMatrix();
  return pose;
}

// The joint's own motion at value v (in the joint frame).
Pose jointMotion(JointType type, const Eigen::Vector3d& axis, double v) {
  Pose m = Pose::Identity();
  if (type == JointType::kRevolute || type == JointType::kContinuous) {
    m.linear() = Eigen::AngleAxisd(v, axis).toRotationMatrix();
  } else if (type == JointType::kPrismatic) {
    m.translation() = axis * v;
  }
  return m;
}

std::string joinNames(const std::vector<std::string>& names, std::size_t max_count = 40) {
  std::string out;
  for (std::size_t i = 0; i < names.size() && i < max_count; ++i) out += (i ? ", " : "") + names[i];
  if (names.size() > max_count) out += ", ...";
  return out;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

const char* geometryTypeName(const Geometry& geometry) {
  static constexpr const char* kNames[] = {"box", "cylinder", "sphere", "mesh"};
  return kNames[geometry.index()];
}

const char* jointTypeName(JointType type) {
  switch (type) {
    case JointType::kFixed: return "fixed";
    case JointType::kRevolute: return "revolute";
    case JointType::kContinuous: return "continuous";
    case JointType::kPrismatic: return "prismatic";
  }
  return "?";
}

// ---------------------------------------------------------------------------------------------
// PackageResolver

PackageResolver::PackageResolver(std::vector<fs::path> package_paths, bool use_ros_package_path)
    : search_path_(std::move(package_paths)) {
  if (use_ros_package_path) {
    if (const char* env = std::getenv("ROS_PACKAGE_PATH")) {
      std::string_view rest(env);
      while (!rest.empty()) {
        const std::size_t colon = rest.find(':');
        const std::string_view entry = rest.substr(0, colon);
        if (!entry.empty()) search_path_.emplace_back(entry);
        if (colon == std::string_view::npos) break;
        rest.remove_prefix(colon + 1);
      }
    }
  }
}

std::vector<fs::path> PackageResolver::findPackage(std::string_view name) const {
  std::vector<fs::path> found;
  if (name.empty()) return found;
  std::error_code ec;
  for (const fs::path& dir : search_path_) {
    fs::path normal = dir.lexically_normal();
    if (normal.has_filename() == false && normal.has_parent_path()) normal = normal.parent_path();  // "a/b/"
    const fs::path nested = normal / fs::path(name);
    if (fs::is_directory(nested, ec)) {
      found.push_back(fs::absolute(nested, ec).lexically_normal());
    } else if (normal.filename() == fs::path(name) && fs::is_directory(normal, ec)) {
      found.push_back(fs::absolute(normal, ec).lexically_normal());
    }
  }
  return found;
}

std::optional<fs::path> PackageResolver::resolve(std::string_view uri, const fs::path& base_dir,
                                                 std::string* why) const {
  auto fail = [why](std::string reason) -> std::optional<fs::path> {
    if (why) *why = std::move(reason);
    return std::nullopt;
  };
  auto existing = [&](const fs::path& p) -> std::optional<fs::path> {
    std::error_code ec;
    fs::path abs = fs::absolute(p, ec).lexically_normal();
    if (fs::is_regular_file(abs, ec)) return abs;
    return std::nullopt;
  };
  constexpr std::string_view kPackage = "package://";
  constexpr std::string_view kFile = "file://";

  if (uri.empty()) return fail("empty mesh file name");
  if (uri.starts_with(kPackage)) {
    const std::string_view rest = uri.substr(kPackage.size());
    const std::size_t slash = rest.find('/');
    const std::string_view name = rest.substr(0, slash);
    const std::string_view rel = slash == std::string_view::npos ? std::string_view{} : rest.substr(slash + 1);
    if (name.empty() || rel.empty()) return fail("malformed package URI (expected package://NAME/PATH)");
    const std::vector<fs::path> packages = findPackage(name);
    for (const fs::path& package : packages) {
      if (auto p = existing(package / fs::path(rel))) return p;
    }
    if (packages.empty()) {
      std::vector<std::string> dirs;
      for (const fs::path& d : search_path_) dirs.push_back(d.string());
      return fail("package '" + std::string(name) + "' not found in the package search path" +
                  (dirs.empty() ? std::string(" (it is empty: give package paths or set ROS_PACKAGE_PATH)")
                                : " (searched: " + joinNames(dirs) + ")"));
    }
    return fail("package '" + std::string(name) + "' (found at " + packages.front().string() + ") has no file '" +
                std::string(rel) + "'");
  }
  fs::path path;
  if (uri.starts_with(kFile)) {
    path = fs::path(uri.substr(kFile.size()));
  } else if (uri.find("://") != std::string_view::npos) {
    return fail("unsupported URI scheme (use package://, file:// or a path)");
  } else {
    path = fs::path(uri);
  }
  if (path.is_relative()) path = base_dir / path;
  if (auto p = existing(path)) return p;
  return fail("no such file: " + path.lexically_normal().string());
}

// ---------------------------------------------------------------------------------------------
// Building

class ModelBuilder {
 public:
  ModelBuilder(const urdf::ModelInterface& urdf, const std::string& xml, const fs::path& base_dir,
               const ModelOptions& options, std::string source_name)
      : urdf_(urdf), xml_(xml), base_dir_(base_dir), options_(options), source_(std::move(source_name)),
        resolver_(options.package_paths, options.use_ros_package_path) {}

  KinematicModel build() {
    m_.name_ = urdf_.getName();
    const urdf::LinkConstSharedPtr root = urdf_.getRoot();
    if (!root) error("the URDF has no root link");
    addLink(*root, -1);
    applyLocks();
    resolveMimics();
    assignCoordinates();
    computeTopology();
    return std::move(m_);
  }

 private:
  // A problem of the URDF, at the joint or link the message names.
  [[noreturn]] void error(const std::string& message) const {
    const TextPosition at = locateInUrdf(xml_, message);
    throw InputError(Diagnostic{source_, at.line, at.column, "", message});
  }
  // A problem of what the caller asked for (locked joints), not of the URDF's text.
  [[noreturn]] void requestError(const std::string& message) const {
    throw InputError(Diagnostic{source_, 0, 0, "", message});
  }

  // Depth-first pre-order; siblings by joint name.
  void addLink(const urdf::Link& ulink, int parent_joint) {
    const int index = static_cast<int>(m_.links_.size());
    Link link;
    link.name = ulink.name;
    link.parent_joint = parent_joint;
    link.parent_link = parent_joint >= 0 ? at(m_.joints_, parent_joint).parent_link : -1;
    for (const urdf::CollisionSharedPtr& c : ulink.collision_array) {
      if (!c || !c->geometry) continue;
      link.collisions.push_back(convertCollision(ulink.name, *c));
    }
    for (const urdf::VisualSharedPtr& v : ulink.visual_array) {
      if (!v || !v->geometry) continue;
      if (std::optional<VisualShape> shape = convertVisual(*v)) link.visuals.push_back(std::move(*shape));
    }
    if (ulink.inertial) {
      const urdf::Inertial& u = *ulink.inertial;
      const Pose frame = toPose(u.origin);
      Eigen::Matrix3d inertia;
      inertia << u.ixx, u.ixy, u.ixz, u.ixy, u.iyy, u.iyz, u.ixz, u.iyz, u.izz;
      link.inertial = Inertial{u.mass, frame.translation(), frame.linear() * inertia * frame.linear().transpose()};
    }
    m_.links_.push_back(std::move(link));
    if (parent_joint >= 0) at(m_.joints_, parent_joint).child_link = index;

    std::vector<urdf::JointSharedPtr> children = ulink.child_joints;
    std::sort(children.begin(), children.end(), [](const auto& a, const auto& b) { return a->name < b->name; });
    for (const urdf::JointSharedPtr& ujoint : children) {
      const int j = addJoint(*ujoint, index);
      at(m_.links_, index).child_joints.push_back(j);
      const urdf::LinkConstSharedPtr child = urdf_.getLink(ujoint->child_link_name);
      if (!child) error("joint '" + ujoint->name + "' has unknown child link '" + ujoint->child_link_name + "'");
      addLink(*child, j);
    }
  }

  int addJoint(const urdf::Joint& uj, int parent_link) {
    Joint joint;
    joint.name = uj.name;
    joint.parent_link = parent_link;
    joint.origin = toPose(uj.parent_to_joint_origin_transform);
    switch (uj.type) {
      case urdf::Joint::REVOLUTE: joint.type = JointType::kRevolute; break;
      case urdf::Joint::CONTINUOUS: joint.type = JointType::kContinuous; break;
      case urdf::Joint::PRISMATIC: joint.type = JointType::kPrismatic; break;
      case urdf::Joint::FIXED: joint.type = JointType::kFixed; break;
      case urdf::Joint::FLOATING: error("joint '" + uj.name + "': floating joints are not supported");
      case urdf::Joint::PLANAR: error("joint '" + uj.name + "': planar joints are not supported");
      default: error("joint '" + uj.name + "' has an unknown type");
    }
    joint.urdf_type = joint.type;
    if (joint.type != JointType::kFixed) {
      const Eigen::Vector3d axis(uj.axis.x, uj.axis.y, uj.axis.z);
      if (!(axis.norm() > 1e-12) || !axis.allFinite()) error("joint '" + uj.name + "' has a zero or invalid axis");
      joint.axis = axis.normalized();
    }
    JointLimits& lim = joint.limits;
    if (joint.type == JointType::kFixed) {
      lim = JointLimits{0.0, 0.0, kInf, kInf};
    } else if (joint.type == JointType::kContinuous) {
      lim = JointLimits{-kInf, kInf, kInf, kInf};
      if (uj.limits) {
        lim.velocity = uj.limits->velocity;
        lim.effort = uj.limits->effort;
      }
    } else {
      if (!uj.limits) error("joint '" + uj.name + "' has no <limit>");  // urdfdom already refuses this
      lim = JointLimits{uj.limits->lower, uj.limits->upper, uj.limits->velocity, uj.limits->effort};
      if (!(lim.lower <= lim.upper))
        error("joint '" + uj.name + "': lower limit " + formatNumber(lim.lower) + " is above upper limit " +
              formatNumber(lim.upper));
    }
    if (uj.mimic) mimic_names_[static_cast<int>(m_.joints_.size())] = uj.mimic;
    m_.joints_.push_back(std::move(joint));
    return static_cast<int>(m_.joints_.size()) - 1;
  }

  // A URDF box, cylinder or sphere (`g.type` is one of them) as our shape.
  static Geometry primitive(const urdf::Geometry& g) {
    switch (g.type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(g);
        return Box{Eigen::Vector3d(b.dim.x, b.dim.y, b.dim.z)};
      }
      case urdf::Geometry::CYLINDER: {
        const auto& cy = static_cast<const urdf::Cylinder&>(g);
        return Cylinder{cy.radius, cy.length};
      }
      default: return Sphere{static_cast<const urdf::Sphere&>(g).radius};
    }
  }

  std::optional<VisualShape> convertVisual(const urdf::Visual& v) const {
    VisualShape shape;
    shape.name = v.name;
    shape.origin = toPose(v.origin);
    const urdf::Geometry& g = *v.geometry;
    switch (g.type) {
      case urdf::Geometry::BOX:
      case urdf::Geometry::CYLINDER:
      case urdf::Geometry::SPHERE: shape.geometry = primitive(g); break;
      case urdf::Geometry::MESH: {  // an unresolved URI leaves the path empty (see VisualShape)
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        const std::optional<fs::path> path = resolver_.resolve(mesh.filename, base_dir_);
        shape.geometry =
            Mesh{path.value_or(fs::path()), mesh.filename, Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z)};
        break;
      }
      default: return std::nullopt;  // nothing to draw
    }
    if (v.material && v.material->texture_filename.empty())
      shape.color = Eigen::Vector4d(v.material->color.r, v.material->color.g, v.material->color.b, v.material->color.a);
    return shape;
  }

  CollisionShape convertCollision(const std::string& link_name, const urdf::Collision& c) const {
    CollisionShape shape;
    shape.name = c.name;
    shape.origin = toPose(c.origin);
    const urdf::Geometry& g = *c.geometry;
    switch (g.type) {
      case urdf::Geometry::BOX:
      case urdf::Geometry::CYLINDER:
      case urdf::Geometry::SPHERE: shape.geometry = primitive(g); break;
      case urdf::Geometry::MESH: {
        const auto& mesh = static_cast<const urdf::Mesh&>(g);
        std::string why;
        std::optional<fs::path> path = resolver_.resolve(mesh.filename, base_dir_, &why);
        if (!path) error("link '" + link_name + "': cannot resolve collision mesh '" + mesh.filename + "': " + why);
        shape.geometry = Mesh{*path, mesh.filename, Eigen::Vector3d(mesh.scale.x, mesh.scale.y, mesh.scale.z)};
        break;
      }
      default: error("link '" + link_name + "': unknown collision geometry type");
    }
    return shape;
  }

  Joint& joint(int j) { return at(m_.joints_, j); }

  void lock(int j, double value) {
    Joint& jt = joint(j);
    jt.origin = jt.origin * jointMotion(jt.type, jt.axis, value);
    jt.type = JointType::kFixed;
    jt.locked_value = value;
  }

  void applyLocks() {
    for (const auto& [name, value] : options_.locked_joints) {
      const std::optional<int> j = m_.findJoint(name);
      if (!j) requestError("cannot lock joint '" + name + "': robot '" + m_.name_ + "' has no such joint");
      const Joint& jt = joint(*j);
      if (jt.type == JointType::kFixed) requestError("cannot lock joint '" + name + "': it is a fixed joint");
      if (!std::isfinite(value)) requestError("cannot lock joint '" + name + "' at a non-finite value");
      if (value < jt.limits.lower || value > jt.limits.upper)
        requestError("cannot lock joint '" + name + "' at " + formatNumber(value) + ": outside its limits [" +
                     formatNumber(jt.limits.lower) + ", " + formatNumber(jt.limits.upper) + "]");
      lock(*j, value);
      m_.locked_[name] = value;
    }
  }

  // Mimic joints: follow chains to an independent joint; lock a mimic whose master is locked.
  void resolveMimics() {
    for (const auto& [j, mimic] : mimic_names_) {
      if (joint(j).locked_value) continue;  // locked explicitly: no longer follows anything
      double multiplier = 1.0, offset = 0.0;
      int current = j;
      std::shared_ptr<urdf::JointMimic> step = mimic;
      for (int hops = 0;; ++hops) {
        if (hops > static_cast<int>(m_.joints_.size()))
          error("joint '" + joint(j).name + "': mimic joints form a cycle");
        const std::optional<int> master = m_.findJoint(step->joint_name);
        if (!master) error("joint '" + joint(current).name + "' mimics unknown joint '" + step->joint_name + "'");
        // value(current) = step.multiplier * value(master) + step.offset
        offset = multiplier * step->offset + offset;
        multiplier = multiplier * step->multiplier;
        const Joint& mj = joint(*master);
        if (mj.locked_value) {
          lock(j, multiplier * *mj.locked_value + offset);
          break;
        }
        if (mj.urdf_type == JointType::kFixed)
          error("joint '" + joint(current).name + "' mimics the fixed joint '" + mj.name + "'");
        auto next = mimic_names_.find(*master);
        if (next == mimic_names_.end()) {
          Joint& jt = joint(j);
          jt.mimic_of = *master;
          jt.multiplier = multiplier;
          jt.offset = offset;
          break;
        }
        current = *master;
        step = next->second;
      }
    }
  }

  void assignCoordinates() {
    const int n = m_.numJoints();
    for (int j = 0; j < n; ++j) {
      Joint& jt = joint(j);
      if (!jt.movable() || jt.isMimic()) continue;
      jt.q_index = static_cast<int>(m_.q_joints_.size());
      m_.q_joints_.push_back(j);
      m_.q_names_.push_back(jt.name);
    }
    for (int j = 0; j < n; ++j) {
      Joint& jt = joint(j);
      if (jt.movable() && jt.isMimic()) jt.q_index = joint(jt.mimic_of).q_index;
    }
    const Eigen::Index nq = static_cast<Eigen::Index>(m_.q_joints_.size());
    m_.position_lower_.resize(nq);
    m_.position_upper_.resize(nq);
    m_.velocity_limit_.resize(nq);
    m_.effort_limit_.resize(nq);
    for (Eigen::Index i = 0; i < nq; ++i) {
      const JointLimits& lim = joint(at(m_.q_joints_, i)).limits;
      m_.position_lower_[i] = lim.lower;
      m_.position_upper_[i] = lim.upper;
      m_.velocity_limit_[i] = lim.velocity;
      m_.effort_limit_[i] = lim.effort;
    }
  }

  void computeTopology() {
    const std::size_t n = m_.links_.size();
    m_.support_.assign(n, {});
    m_.depth_.assign(n, 0);
    for (std::size_t i = 0; i < n; ++i) {
      Link& link = m_.links_[i];
      if (link.parent_joint < 0) {
        link.rigid_root = static_cast<int>(i);
        continue;
      }
      const std::size_t parent = static_cast<std::size_t>(link.parent_link);
      const Joint& pj = joint(link.parent_joint);
      m_.depth_[i] = m_.depth_[parent] + 1;
      m_.support_[i] = m_.support_[parent];
      if (pj.movable()) {
        m_.support_[i].push_back(link.parent_joint);
        link.rigid_root = static_cast<int>(i);
      } else {
        link.rigid_root = m_.links_[parent].rigid_root;
      }
    }
  }

  const urdf::ModelInterface& urdf_;
  const std::string& xml_;
  fs::path base_dir_;
  const ModelOptions& options_;
  std::string source_;
  PackageResolver resolver_;
  KinematicModel m_;
  std::map<int, std::shared_ptr<urdf::JointMimic>> mimic_names_;
};

KinematicModel KinematicModel::fromUrdfString(std::string_view urdf_xml, const fs::path& base_dir,
                                              const ModelOptions& options, std::string source_name) {
  std::vector<std::string> messages;
  // TinyXML trusts a UTF-8 lead byte and reads the bytes it announces, past the end of the text.
  if (std::optional<Diagnostic> bad = notUtf8(urdf_xml, source_name, "URDF files are read as UTF-8"))
    throw InputError(*bad);
  const std::string xml(urdf_xml);
  const urdf::ModelInterfaceSharedPtr urdf = parseUrdfCapturing(xml, messages);
  if (!urdf) {
    std::string message = "not a valid URDF";
    if (!messages.empty()) {
      message += ": ";
      for (std::size_t i = 0; i < messages.size(); ++i) message += (i ? "; " : "") + messages[i];
    }
    const TextPosition at = locateInUrdf(xml, message);
    throw InputError(Diagnostic{source_name, at.line, at.column, "", message});
  }
  return ModelBuilder(*urdf, xml, base_dir, options, std::move(source_name)).build();
}

KinematicModel KinematicModel::fromUrdfFile(const fs::path& urdf_file, const ModelOptions& options) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(urdf_file, ec).lexically_normal();
  std::ifstream in(absolute, std::ios::binary);
  if (!in || fs::is_directory(absolute, ec)) {
    throw InputError(Diagnostic{urdf_file.string(), 0, 0, "", "cannot read the URDF file"});
  }
  std::ostringstream text;
  text << in.rdbuf();
  KinematicModel model = fromUrdfString(text.str(), absolute.parent_path(), options, urdf_file.string());
  model.urdf_path_ = absolute;
  return model;
}

// ---------------------------------------------------------------------------------------------
// Queries

std::optional<int> KinematicModel::findLink(std::string_view name) const {
  for (std::size_t i = 0; i < links_.size(); ++i)
    if (links_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

std::optional<int> KinematicModel::findJoint(std::string_view name) const {
  for (std::size_t i = 0; i < joints_.size(); ++i)
    if (joints_[i].name == name) return static_cast<int>(i);
  return std::nullopt;
}

int KinematicModel::linkIndex(std::string_view name) const {
  if (std::optional<int> i = findLink(name)) return *i;
  std::vector<std::string> names;
  for (const Link& l : links_) names.push_back(l.name);
  throw InputError(Diagnostic{
      "", 0, 0, "", "robot '" + name_ + "' has no link '" + std::string(name) + "'; links are: " + joinNames(names)});
}

int KinematicModel::jointIndex(std::string_view name) const {
  if (std::optional<int> i = findJoint(name)) return *i;
  std::vector<std::string> names;
  for (const Joint& j : joints_) names.push_back(j.name);
  throw InputError(Diagnostic{
      "", 0, 0, "", "robot '" + name_ + "' has no joint '" + std::string(name) + "'; joints are: " + joinNames(names)});
}

int KinematicModel::commonAncestor(int a, int b) const {
  (void)link(a);
  (void)link(b);  // range checks
  while (at(depth_, a) > at(depth_, b)) a = at(links_, a).parent_link;
  while (at(depth_, b) > at(depth_, a)) b = at(links_, b).parent_link;
  while (a != b) {
    a = at(links_, a).parent_link;
    b = at(links_, b).parent_link;
  }
  return a;
}

int KinematicModel::movableJointsBetween(int a, int b) const {
  const int top = commonAncestor(a, b);
  int count = 0;
  for (int l : {a, b}) {
    while (l != top) {
      const Link& lk = at(links_, l);
      if (at(joints_, lk.parent_joint).movable()) ++count;
      l = lk.parent_link;
    }
  }
  return count;
}

bool KinematicModel::isAncestor(int ancestor, int l) const {
  (void)link(ancestor);
  (void)link(l);
  while (l >= 0) {
    if (l == ancestor) return true;
    l = at(links_, l).parent_link;
  }
  return false;
}

bool KinematicModel::hasInertia() const {
  std::vector<bool> massive(links_.size(), false);  // by rigid_root
  for (const Link& l : links_)
    if (l.inertial && l.inertial->mass > 0.0) at(massive, l.rigid_root) = true;
  for (const Joint& j : joints_)
    if (j.movable() && !at(massive, link(j.child_link).rigid_root)) return false;
  return true;
}

}  // namespace dcgplan::kinematics
