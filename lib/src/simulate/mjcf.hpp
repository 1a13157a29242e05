#pragma once
// The MuJoCo model of a result file's world, as MJCF text, and what its names mean
// (docs/simulate.md, "The model").

#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "dcgplan/geometry/world.hpp"
#include "dcgplan/io/result_data.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::simulate::detail {

// One robot of the world: its model rebuilt from the stored URDF, where its joints start in the
// trajectory, its effort limits and the MJCF names of its parts.
struct RobotModel {
  const RobotWorldData* world = nullptr;
  std::unique_ptr<kinematics::KinematicModel> model;
  int offset = 0;  // first column in /trajectory q
  int nq = 0;
  int tool_link = -1;
  Eigen::VectorXd effort;                   // tau_max per actuated joint
  std::vector<std::string> joint_names;     // MJCF joint (and motor) names, "robot/joint"
  std::string tool_body;                    // MJCF body carrying the tool link (its rigid group)
  std::string tool_site;                    // MJCF site at the tool link frame
  std::vector<std::string> gripper_bodies;  // MJCF bodies rigidly attached to the tool link (one)
  // Mimic joints (a gripper's second finger): no motor, an equality holds each at
  // multiplier * q[coordinate] + offset.
  struct Mimic {
    std::string joint;    // MJCF joint name
    int coordinate = -1;  // of the robot's actuated joints
    double multiplier = 1.0, offset = 0.0;
  };
  std::vector<Mimic> mimics;
};

// The world as the verifier builds it (same body names, same pairs never checked), and the
// robots' models.
struct WorldModel {
  std::vector<RobotModel> robots;
  geometry::World bodies;
};

// Rebuilds the robots (InputError naming a robot without inertias or a URDF that does not load) and the collision
// bodies of the stored world.
WorldModel buildWorldModel(const ResultFile& file);

struct MjcfOptions {
  double timestep = 0.001;
  double duration = 0.0;  // s the simulation runs: a moving surface's slab covers its extent this long
};

// The MJCF text. Geoms are named "b<BODY>/<k>" with BODY the geometry body id they belong to;
// bodies "<robot>/<link>" (a rigid group under its top-most link), "surface/<name>",
// "obstacle/<name>" and the object's name; the moving surfaces' slide joints "belt/<name>"; the
// welds "grasp/<robot>".
std::string writeMjcf(const ResultFile& file, const WorldModel& world, const MjcfOptions& options);

}  // namespace dcgplan::simulate::detail
