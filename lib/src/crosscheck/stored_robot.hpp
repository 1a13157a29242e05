#pragma once
// A robot as the result file stores it (/world/robots/NAME): the URDF text read with urdfdom for
// its tree, joints and collision elements, and the KDL tree kdl_parser makes of it for forward
// kinematics and dynamics. The stored locked joints are held at their values; a mimic joint
// follows its master (kdl_parser knows neither: every URDF joint that moves is a KDL joint, and
// its value is given here).

#include <Eigen/Geometry>
#include <filesystem>
#include <kdl/jntarray.hpp>
#include <kdl/tree.hpp>
#include <kdl/treefksolverpos_recursive.hpp>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"

namespace dcgplan::crosscheck {

// One <collision> element, in its link's frame.
struct CollisionElement {
  enum class Kind { kBox, kCylinder, kSphere, kMesh };
  Kind kind = Kind::kBox;
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // box edges
  double radius = 0.0, length = 0.0;               // cylinder (along z, centred), sphere
  std::filesystem::path mesh_file;                 // resolved
  Eigen::Vector3d scale = Eigen::Vector3d::Ones();
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
};

struct RobotLink {
  std::string name;
  int parent = -1;           // link index, -1 for the root
  bool joint_moves = false;  // its parent joint moves: not fixed, not locked
  int rigid_root = 0;        // the top link of the rigid body it belongs to
  int depth = 0;             // links above it
  bool massive = false;      // an <inertial> with a positive mass
  std::vector<CollisionElement> collisions;
};

class StoredRobot {
 public:
  // Throws InputError for URDF text that does not parse or a collision mesh that does not
  // resolve to a file. What does not fit the stored joints and limits is in problems().
  explicit StoredRobot(const RobotWorldData& stored);

  const std::string& name() const { return stored_->name; }
  const RobotWorldData& stored() const { return *stored_; }
  // Depth first from the root, children in the order of the names of their joints.
  const std::vector<RobotLink>& links() const { return links_; }
  std::optional<int> findLink(const std::string& name) const;
  int toolLink() const { return tool_link_; }  // -1 when the stored tool link is not in the URDF
  int joints() const { return static_cast<int>(stored_->joint_names.size()); }
  // Why the stored robot and its URDF disagree (joint names, limits, tool link); empty if they fit.
  const std::vector<std::string>& problems() const { return problems_; }

  // The two links never move relative to each other (joined by fixed or locked joints only).
  bool rigid(int a, int b) const {
    return links_[static_cast<std::size_t>(a)].rigid_root == links_[static_cast<std::size_t>(b)].rigid_root;
  }
  // Joints that move on the tree path between the two links.
  int movingJointsBetween(int a, int b) const;
  // Every joint that moves carries a link with mass (on its own rigid body): torques are possible.
  bool hasInertia() const;

  // World poses of all links (links() order) for this robot's coordinates q.
  void linkPoses(const Eigen::VectorXd& q, std::vector<Eigen::Isometry3d>& poses);

  // The KDL tree and the value of each KDL joint from the coordinates: value = gain * x[column]
  // + offset (column -1: constant), for x = q; rates and accelerations take the gain only.
  const KDL::Tree& tree() const { return *tree_; }
  void kdlJoints(const Eigen::VectorXd& x, KDL::JntArray& out, bool rates) const;
  // The torque of each coordinate from the torques of the KDL joints.
  Eigen::VectorXd coordinateTorques(const KDL::JntArray& kdl_torques) const;

 private:
  struct JointSource {
    int column = -1;
    double gain = 0.0, offset = 0.0;
  };

  const RobotWorldData* stored_;
  std::vector<RobotLink> links_;
  int tool_link_ = -1;
  std::vector<std::string> problems_;
  // Held by pointer: KDL's dynamics solver keeps a reference to its tree, which must not move with the robot.
  std::unique_ptr<KDL::Tree> tree_;
  std::vector<JointSource> sources_;  // by KDL joint number
  std::unique_ptr<KDL::TreeFkSolverPos_recursive> fk_;
  KDL::JntArray joint_values_;
  Eigen::Isometry3d base_ = Eigen::Isometry3d::Identity();
};

// x y z qw qx qy qz -> pose (the quaternion normalised; the identity for a zero one).
Eigen::Isometry3d poseOf(const Eigen::Matrix<double, 7, 1>& v);

}  // namespace dcgplan::crosscheck
