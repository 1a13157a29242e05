#pragma once
// The planning system built once from a scenario and shared (read-only) by all worker threads:
// robots with their kinematic models, the stacked joint vector of all robots, the collision scene
// description with its allowed-collision matrix, and the mode graph.

#include <algorithm>
#include <memory>
#include <string>
#include <vector>

#include "dcgplan/control/grasp.hpp"
#include "dcgplan/control/hold_graph.hpp"
#include "dcgplan/core/index.hpp"
#include "dcgplan/core/pose.hpp"
#include "dcgplan/geometry/robot.hpp"
#include "dcgplan/geometry/scene.hpp"
#include "dcgplan/geometry/world.hpp"
#include "dcgplan/modes/mode_graph.hpp"
#include "dcgplan/scenario/scenario.hpp"

namespace dcgplan::control {

struct RobotSystem {
  const RobotSpec* spec = nullptr;
  const kinematics::KinematicModel* model = nullptr;
  int tool_link = -1;
  int offset = 0;  // first index of this robot's joints in the stacked joint vector
  int nq = 0;
  geometry::RobotBodies bodies;
  std::vector<geometry::BodyId> gripper;    // bodies rigidly attached to the tool link
  std::vector<geometry::PlacedShape> hand;  // their shapes, posed in the tool frame
  GripperGrasps grasps;                     // how the gripper holds the scenario's object
  // Moving fingers (robots[i].gripper), else all empty: their coordinates in the stacked joint
  // vector, the bodies they move, their opening and the end they close towards (GraspFit::closing
  // says how far they get).
  std::vector<int> finger_joints;  // their joints (indices of the model)
  std::vector<int> finger_q;
  std::vector<geometry::BodyId> finger_bodies;
  Eigen::VectorXd finger_open, finger_closed_end;
  bool movingFingers() const { return !finger_q.empty(); }
};

class System {
 public:
  // Throws InputError when no robot's gripper can hold the object (no pair of opposite faces fits
  // between its fingers).
  explicit System(const Scenario& scenario);

  const Scenario& scenario() const { return scenario_; }
  const SurfaceSpec& surface(int index) const { return scenario_.surfaces[static_cast<std::size_t>(index)]; }
  const ObjectShape& object() const { return *object_; }                    // the manipulated object's shape
  const Eigen::Matrix3d& objectInertia() const { return object_inertia_; }  // about its centre, its frame
  const ModeGraph& graph() const { return graph_; }
  const std::vector<RobotSystem>& robots() const { return robots_; }
  const RobotSystem& robot(int index) const { return robots_.at(static_cast<std::size_t>(index)); }
  int numJoints() const { return num_joints_; }                                // J: all robots' actuated joints
  const std::vector<std::string>& jointNames() const { return joint_names_; }  // "robot/joint"

  // Stacked limits (size J).
  const Eigen::VectorXd& positionLower() const { return position_lower_; }
  const Eigen::VectorXd& positionUpper() const { return position_upper_; }
  const Eigen::VectorXd& velocityLimit() const { return velocity_limit_; }
  const Eigen::VectorXd& accelerationLimit() const { return acceleration_limit_; }
  const Eigen::VectorXd& startConfiguration() const { return start_q_; }
  // What the controllers keep from the position limits: kLimitMargin (rad), for a prismatic joint
  // kPrismaticLimitMargin (m: a finger's whole stroke may be a few centimetres).
  const Eigen::VectorXd& limitMargin() const { return limit_margin_; }

  std::shared_ptr<const geometry::SceneDescription> sceneDescription() const { return world_.description; }
  geometry::BodyId objectBody() const { return world_.object; }
  geometry::BodyId surfaceBody(int surface) const { return world_.surfaces.at(static_cast<std::size_t>(surface)); }
  geometry::BodyId obstacleBody(int obstacle) const { return world_.obstacles.at(static_cast<std::size_t>(obstacle)); }
  // Sets the poses of the bodies that never move (surfaces, obstacles) in a worker's scene.
  void placeStaticBodies(geometry::CollisionScene& scene) const { world_.placeStaticBodies(scene); }
  bool isGripperBody(geometry::BodyId body) const { return gripper_owner_.at(body) >= 0; }
  bool isSurfaceBody(geometry::BodyId body) const { return surface_of_body_.at(body) >= 0; }
  int surfaceOfBody(geometry::BodyId body) const { return surface_of_body_.at(body); }
  // Robot index owning the body, -1 for the object and static bodies.
  int robotOfBody(geometry::BodyId body) const { return robot_of_body_.at(body); }
  int linkOfBody(geometry::BodyId body) const { return link_of_body_.at(body); }

  // Mode queries. A mode's support is a surface (index into scenario().surfaces) or a robot.
  bool isGrasp(int mode) const { return graph_.isGrasp(mode); }
  int surfaceOfMode(int mode) const { return graph_.surfaceOf(mode); }  // -1 for grasp modes
  int robotOfMode(int mode) const { return graph_.robotOf(mode); }      // -1 for placement modes
  int startMode() const { return start_mode_; }
  // Pairs of one robot's links left out of the barriers: the joint limits keep them apart.
  int keptApartPairs() const { return kept_apart_pairs_; }
  const std::vector<int>& goalModes() const { return goal_modes_; }
  // Fewest mode switches from each mode to a goal mode.
  const std::vector<int>& modeDistanceToGoal() const { return goal_distance_; }

  // Fewest mode switches from a state to the goal (a held one's grasp, the cube's pose in the tool
  // frame, with it): the mode graph's distance, or, when the goal wants a face up, the distance in
  // the hold graph (which knows the axis the fingers use).
  int switchesToGoal(int mode, const Pose& grasp) const;

  // Whether an object centre lies in the goal region (the mode must be a goal mode too), at least
  // `margin` inside it along x and y (at most a quarter of the region's size there).
  bool inGoalRegion(const Eigen::Vector3d& object_centre, double margin = 0.0) const;
  // Whether a resting object's yaw (GoalSpec::yawOn, on the surface of `mode`) lies in the goal's
  // yaw range; with `margin` > 0 the range is shrunk by a few degrees at both ends.
  bool yawInGoal(int mode, const Eigen::Matrix3d& object_rotation, double margin = 0.0) const;
  // Whether a state ends the task: a goal mode (on the goal's support, with its up face up) with
  // the cube's centre in the goal region, `margin` inside it (as inGoalRegion), and its yaw in the
  // goal's range.
  bool inGoal(int mode, const Pose& object_pose, double margin = 0.0) const {
    return std::find(goal_modes_.begin(), goal_modes_.end(), mode) != goal_modes_.end() &&
           inGoalRegion(object_pose.translation(), margin) && yawInGoal(mode, object_pose.linear(), margin);
  }

  // Moving fingers. Whether any robot has them, and their coordinates in the stacked joint vector.
  bool movingFingers() const { return !finger_q_.empty(); }
  const std::vector<int>& fingerCoordinates() const { return finger_q_; }
  bool isFinger(int coordinate) const { return at(is_finger_, coordinate); }
  // Robot r's fingers in `q` (stacked): open, or closed on the box held by a grasp whose palm is on
  // a face of `palm_axis` with the fingers closing along `closing_axis`.
  void openFingers(int robot, Eigen::VectorXd& q) const;
  void closeFingers(int robot, int palm_axis, int closing_axis, Eigen::VectorXd& q) const;
  // Where every robot's fingers belong in a mode: closed on the box (by `grasp`, the cube's pose in
  // the tool frame) for the robot that holds it, open for the others. Writes only their entries.
  void holdFingers(int mode, const Pose& grasp, Eigen::VectorXd& q) const;
  // How far robot r's fingers at `q` are from `setpoint` (the largest of them) and how fast they
  // move at `qd`; settled within the finger tolerances.
  struct FingerOffset {
    double error = 0.0, speed = 0.0;
    bool settled() const;
  };
  FingerOffset fingerOffset(int robot, const Eigen::VectorXd& setpoint, const Eigen::VectorXd& q,
                            const Eigen::VectorXd& qd) const;

  // Fault injection for tests: the controllers stop keeping these pairs apart (no barrier rows,
  // no collision failure), while the verifier, which builds its own scene, still checks them.
  // Call before making workers (their scenes take the matrix when made).
  void ignoreInBarriersForTesting(const std::vector<geometry::BodyPair>& pairs) {
    for (const geometry::BodyPair& p : pairs) world_.description->acm().exclude(p.a, p.b, geometry::Exclusion::kUser);
  }

 private:
  void indexBodies();
  void excludePairsKeptApart();
  void fitGrippers(const geometry::SceneDescription& scene);
  // Sets a robot's fingers in `q` a fraction `closing` of the way from open to their closed end.
  void closeFingersBy(const RobotSystem& robot, double closing, Eigen::VectorXd& q) const;
  void findStartAndGoalModes();

  const Scenario& scenario_;
  std::shared_ptr<const ObjectShape> object_;
  Eigen::Matrix3d object_inertia_;  // of the scenario's mass
  ModeGraph graph_;
  std::vector<RobotSystem> robots_;
  int num_joints_ = 0;
  std::vector<std::string> joint_names_;
  Eigen::VectorXd position_lower_, position_upper_, velocity_limit_, acceleration_limit_, start_q_;
  geometry::World world_;
  std::vector<int> gripper_owner_, surface_of_body_, robot_of_body_, link_of_body_;
  int start_mode_ = 0;
  int kept_apart_pairs_ = 0;
  std::vector<int> goal_modes_, goal_distance_;
  HoldGraph holds_;
  std::vector<int> hold_distance_;  // switches from every hold to the goal's up face (with one)
  std::vector<int> finger_q_;       // all robots' finger coordinates
  std::vector<bool> is_finger_;     // per coordinate
  Eigen::VectorXd limit_margin_;
};

}  // namespace dcgplan::control
