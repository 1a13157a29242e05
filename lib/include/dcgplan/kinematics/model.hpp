#pragma once
// The immutable kinematic model of one robot, built from a URDF (parsed by urdfdom).
//
// A KinematicModel is a plain value: once built it never changes, so any number of threads may
// read one model at the same time (each with its own KinematicData, see algorithms.hpp).
//
// Indexing conventions (all indices are `int`, -1 meaning "none"):
// - links are stored in depth-first pre-order from the root (link 0); a link's parent always has
//   a smaller index. Siblings are ordered by the name of the joint leading to them (urdfdom keeps
//   joints in a name-sorted map, so this order is independent of the file's element order).
// - joints are stored in the same order: joint j connects link joint(j).parent_link to
//   joint(j).child_link, and parents come before children. Every link but the root has exactly one
//   parent joint.
// - the configuration q holds one coordinate per *independent* movable joint (revolute,
//   continuous, prismatic; not fixed, not locked, not mimic), in joint order, i.e. depth-first from
//   the root towards the tips. nq() is its size; jointNames() names its entries.
// - a mimic joint (URDF <mimic>) moves with the joint it mimics:
//   value = multiplier * q[master's coordinate] + offset. It has no coordinate of its own.
// - a locked joint (ModelOptions::locked_joints) becomes a fixed joint whose origin includes its
//   motion at the locked value. Mimics of a locked joint are locked with it.
//
// URDF conventions: a joint's frame coincides with its child link's frame; the joint origin is the
// pose of that frame in the parent link's frame at zero joint value; the axis is given in the joint
// frame (normalised here). Units SI, angles in radians.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "dcgplan/core/pose.hpp"

namespace dcgplan::kinematics {

// ---------------------------------------------------------------------------------------------
// Collision geometry as plain data (turned into collision shapes by the geometry module).

struct Box {
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // full edge lengths along the shape's x, y, z
};
struct Cylinder {
  double radius = 0.0;
  double length = 0.0;  // along the shape's z axis, centred on its origin (URDF convention)
};
struct Sphere {
  double radius = 0.0;
};
struct Mesh {
  std::filesystem::path path;                       // absolute path of an existing file
  std::string uri;                                  // the filename attribute as written in the URDF
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();  // per-axis scale of the mesh vertices
};
using Geometry = std::variant<Box, Cylinder, Sphere, Mesh>;

struct CollisionShape {
  std::string name;                // the <collision name="..."> attribute; may be empty
  Pose origin = Pose::Identity();  // pose of the shape in its link's frame
  Geometry geometry;
};

// Visual geometry (what a viewer draws). A visual mesh whose URI does not resolve keeps its `uri`
// and an empty `path`: planning needs only the collision geometry, so it is not an error here.
struct VisualShape {
  std::string name;                // the <visual name="..."> attribute; may be empty
  Pose origin = Pose::Identity();  // pose of the shape in its link's frame
  Geometry geometry;
  std::optional<Eigen::Vector4d> color;  // rgba of its <material><color>, if any
};

// "box", "cylinder", "sphere" or "mesh".
const char* geometryTypeName(const Geometry& geometry);

// The mass properties of a link (URDF <inertial>), in the link's frame.
struct Inertial {
  double mass = 0.0;                                  // kg
  Eigen::Vector3d com = Eigen::Vector3d::Zero();      // centre of mass
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();  // about the centre of mass, link axes
};

// ---------------------------------------------------------------------------------------------
// Links and joints.

enum class JointType { kFixed, kRevolute, kContinuous, kPrismatic };
const char* jointTypeName(JointType type);  // "fixed", "revolute", "continuous", "prismatic"

struct JointLimits {
  // Position range; -inf/+inf for continuous joints. For fixed joints both are 0.
  double lower = 0.0;
  double upper = 0.0;
  // Velocity and effort limits as written in <limit>; +inf when the URDF gives none
  // (continuous joint without <limit>, fixed joints).
  double velocity = 0.0;
  double effort = 0.0;
};

struct Joint {
  std::string name;
  JointType type = JointType::kFixed;       // after locking: locked joints are kFixed
  JointType urdf_type = JointType::kFixed;  // as written in the URDF
  int parent_link = -1;
  int child_link = -1;
  // Pose of the child link frame in the parent link frame at zero joint value. For a locked joint
  // the motion at the locked value is already folded in.
  Pose origin = Pose::Identity();
  Eigen::Vector3d axis = Eigen::Vector3d::UnitX();  // unit vector in the joint (= child) frame
  JointLimits limits;
  // The coordinate in q that drives this joint, -1 for fixed (and locked) joints. For an
  // independent joint multiplier = 1 and offset = 0; for a mimic joint they come from <mimic>.
  int q_index = -1;
  double multiplier = 1.0;
  double offset = 0.0;
  int mimic_of = -1;                   // joint index of the mimicked joint, -1 if not a mimic
  std::optional<double> locked_value;  // set when the joint was locked at this value

  bool movable() const { return type != JointType::kFixed; }
  bool isMimic() const { return mimic_of >= 0; }
};

struct Link {
  std::string name;
  int parent_joint = -1;  // -1 for the root
  int parent_link = -1;   // -1 for the root
  std::vector<int> child_joints;
  std::vector<CollisionShape> collisions;
  std::vector<VisualShape> visuals;
  std::optional<Inertial> inertial;  // as written in the URDF (its <origin> rotation folded in)
  // Links joined by fixed (or locked) joints only form one rigid body; this is the index of that
  // body's top-most link. Two links move rigidly together iff their rigid_root is equal.
  int rigid_root = 0;
};

// ---------------------------------------------------------------------------------------------
// Building a model.

struct ModelOptions {
  // Folders searched for `package://NAME/...` URIs, before the ROS_PACKAGE_PATH entries. A folder
  // DIR provides package NAME if DIR/NAME is a folder, or if DIR's own name is NAME.
  std::vector<std::filesystem::path> package_paths;
  // Also search the entries of the ROS_PACKAGE_PATH environment variable (':'-separated).
  bool use_ros_package_path = true;
  // Joints to lock at a fixed value (name -> position), e.g. a real gripper's finger joints.
  // Unknown names, fixed joints and values outside the joint's limits are input errors.
  std::map<std::string, double, std::less<>> locked_joints;
};

// Resolves mesh URIs the way ROS tools do (see ModelOptions::package_paths).
class PackageResolver {
 public:
  // Reads ROS_PACKAGE_PATH once, now, if use_ros_package_path.
  explicit PackageResolver(std::vector<std::filesystem::path> package_paths = {}, bool use_ros_package_path = true);

  // The folders searched, in order: the given package paths, then ROS_PACKAGE_PATH's entries.
  const std::vector<std::filesystem::path>& searchPath() const { return search_path_; }

  // All folders that provide package `name`, in search order.
  std::vector<std::filesystem::path> findPackage(std::string_view name) const;

  // Resolves `package://NAME/rel` (first package folder in which rel exists), `file:///abs`,
  // `file://rel`, an absolute path or a relative path (against base_dir) to an absolute, lexically
  // normalised path of an existing file. On failure returns nullopt and, if `why` is given, sets it
  // to a human-readable reason.
  std::optional<std::filesystem::path> resolve(std::string_view uri, const std::filesystem::path& base_dir,
                                               std::string* why = nullptr) const;

 private:
  std::vector<std::filesystem::path> search_path_;
};

class KinematicModel {
 public:
  // Parses the URDF file. Throws dcgplan::InputError (naming the file) for an unreadable or
  // malformed URDF, unsupported joint types (floating, planar), a collision mesh that does not
  // resolve to an existing file (naming the link and the URI) and bad locked_joints.
  static KinematicModel fromUrdfFile(const std::filesystem::path& urdf_file, const ModelOptions& options = {});
  // Same from URDF text; relative mesh paths resolve against base_dir; `source_name` is used as
  // the file name in error messages.
  static KinematicModel fromUrdfString(std::string_view urdf_xml, const std::filesystem::path& base_dir,
                                       const ModelOptions& options = {}, std::string source_name = "<string>");

  const std::string& name() const { return name_; }  // the <robot name="...">
  // Absolute path of the URDF file; empty when built from a string.
  const std::filesystem::path& urdfPath() const { return urdf_path_; }

  // --- links and joints
  int numLinks() const { return static_cast<int>(links_.size()); }
  int numJoints() const { return static_cast<int>(joints_.size()); }
  const std::vector<Link>& links() const { return links_; }
  const std::vector<Joint>& joints() const { return joints_; }
  const Link& link(int index) const { return links_.at(static_cast<std::size_t>(index)); }
  const Joint& joint(int index) const { return joints_.at(static_cast<std::size_t>(index)); }
  int rootLink() const { return 0; }

  std::optional<int> findLink(std::string_view name) const;
  std::optional<int> findJoint(std::string_view name) const;
  // Like find*, but throws dcgplan::InputError ("robot R has no link 'X'; links are: ...").
  int linkIndex(std::string_view name) const;
  int jointIndex(std::string_view name) const;

  // --- the configuration q
  int nq() const { return static_cast<int>(q_joints_.size()); }
  // Joint index of each coordinate of q (the independent movable joints, root to tip).
  const std::vector<int>& coordinateJoints() const { return q_joints_; }
  // Names of the joints driving q, in q order.
  const std::vector<std::string>& jointNames() const { return q_names_; }
  // Limits per coordinate of q (size nq).
  const Eigen::VectorXd& positionLower() const { return position_lower_; }
  const Eigen::VectorXd& positionUpper() const { return position_upper_; }
  const Eigen::VectorXd& velocityLimit() const { return velocity_limit_; }
  const Eigen::VectorXd& effortLimit() const { return effort_limit_; }
  // Whether the URDF gives mass properties: every link a joint moves, or one of the links rigidly
  // fixed to it, has an <inertial> with a positive mass. Joint torques need them.
  bool hasInertia() const;
  // Values of the locked joints, as requested at construction.
  const std::map<std::string, double, std::less<>>& lockedJoints() const { return locked_; }

  // --- topology (for allowed-collision matrices)
  // Joints on the path from the root to `link` that move it (movable joints, mimics included),
  // root first. These are the joints whose columns a Jacobian of a point on `link` can fill.
  const std::vector<int>& supportingJoints(int link) const { return support_.at(static_cast<std::size_t>(link)); }
  // Nearest common ancestor link of a and b.
  int commonAncestor(int a, int b) const;
  // Number of movable joints (mimics included) on the tree path between links a and b.
  int movableJointsBetween(int a, int b) const;
  // a and b are joined by fixed (or locked) joints only: they never move relative to each other.
  bool rigidlyConnected(int a, int b) const { return link(a).rigid_root == link(b).rigid_root; }
  // The tree path between a and b crosses exactly one movable joint (and any number of fixed
  // ones): the rigid bodies of a and b are parent and child, e.g. link_3 and link_4 of an arm.
  bool adjacent(int a, int b) const { return movableJointsBetween(a, b) == 1; }
  // True if `ancestor` lies on the path from the root to `link` (a link is its own ancestor).
  bool isAncestor(int ancestor, int link) const;

 private:
  KinematicModel() = default;
  friend class ModelBuilder;

  std::string name_;
  std::filesystem::path urdf_path_;
  std::vector<Link> links_;
  std::vector<Joint> joints_;
  std::vector<int> q_joints_;
  std::vector<std::string> q_names_;
  Eigen::VectorXd position_lower_, position_upper_, velocity_limit_, effort_limit_;
  std::map<std::string, double, std::less<>> locked_;
  std::vector<std::vector<int>> support_;
  std::vector<int> depth_;  // number of links above each link
};

}  // namespace dcgplan::kinematics
