#pragma once
// A plan replayed in a physics engine (MuJoCo), as a check that shares no dynamics with the
// planner (docs/simulate.md). The model is written as MJCF from the result file's /world: the
// robots as articulated bodies with their URDF inertias and collision geometry, the surfaces and
// obstacles as static boxes (a moving surface as a body driven at its velocity), the cube as a
// free body with its mass and friction. The arms are torque controlled (computed torque on the
// planned q(t) with PD feedback, MuJoCo's own mass matrix and bias forces, saturated at the
// effort limits); a grasp is a weld switched on and off at the plan's mode switches.
//
//   const simulate::Simulation simulation(readResultFile("b1.h5"), options);  // InputError if unusable
//   const simulate::Report report = simulation.run();
//   std::cout << simulate::reportText(report);
//   return report.ok() ? 0 : 1;

#include <Eigen/Core>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dcgplan/io/result_data.hpp"
#include "dcgplan/kinematics/model.hpp"

namespace dcgplan::simulate {

struct Options {
  double settle = 1.0;      // s the world runs on after the plan's end
  double timestep = 0.001;  // s, MuJoCo's step (the controller runs every step)
  // Computed-torque gains: critically damped at 40 rad/s (the error's time constant is 25 ms).
  double kp = 1600.0;  // 1/s^2
  double kd = 80.0;    // 1/s
  // The checks (docs/simulate.md, "Report").
  double penetration_tolerance = 1e-3;  // m: a contact deeper than this between bodies the plan keeps apart
  double tracking_tolerance = 0.01;     // m: the tool link's position against the plan's
  double grasp_position_tolerance =
      0.01;  // m: a grasp engages only with the cube this near where the plan has it in the gripper
  double grasp_angle_tolerance = 0.1;    // rad: ... and turned by at most this
  double slip_tolerance = 0.01;          // m/s: the cube's speed along the moving surface it rests on, relative to it
  double rest_tilt_tolerance = 0.035;    // rad: the cube rests on a face (about 2 degrees)
  double rest_height_tolerance = 0.002;  // m: ... at its height on the surface
  double rest_speed_tolerance = 0.01;    // m/s: ... and moves with it
  // Drop the phantom contacts of MuJoCo 2.2.2's box-box collider (deeper than the thinner box;
  // docs/simulate.md). Off only for the test that shows them.
  bool drop_phantom_contacts = true;
  bool record = false;       // keep the simulated trajectory as a result file (Report::trajectory)
  std::string command_line;  // recorded in that file
};

// The effort limit of each of a robot's actuated joints (N m or N), as the simulation saturates
// the torques: the stored /world/robots/R effort_limit (the scenario's limits.effort, else the
// URDF's <limit effort>; +inf where neither gives one), or the URDF's in a file without it.
Eigen::VectorXd effortLimits(const RobotWorldData& robot, const kinematics::KinematicModel& model);

struct JointTorque {
  std::string joint;       // "robot/joint"
  double limit = 0.0;      // tau_max
  double max_abs = 0.0;    // largest |tau| the controller asked for (before saturation)
  double max_ratio = 0.0;  // max_abs / limit
  double time = 0.0;       // s, when
  // The same for the plan's own torque, M q''_ref + b (+ the held cube): without the feedback on
  // the tracking error, the torque the planned motion needs by MuJoCo's dynamics.
  double max_feedforward_ratio = 0.0;
};

struct RobotReport {
  std::string name;
  double max_torque_ratio = 0.0;
  double max_feedforward_torque_ratio = 0.0;
  double max_tracking_error_m = 0.0;  // the tool link's position against the plan's
  double tracking_error_time = 0.0;
  std::vector<JointTorque> joints;
};

// A contact deeper than the tolerance between two bodies the plan keeps apart, over a run of
// consecutive steps; described at its deepest.
struct Contact {
  std::string body_a, body_b;  // as the verifier names them ("A/link_5", "cube", "surface/table")
  double time = 0.0;           // s, at the deepest
  double depth = 0.0;          // m, penetration
  double t_first = 0.0, t_last = 0.0;
};

// A switch of the holder at one of the plan's mode switches.
struct GraspEvent {
  std::string robot;
  std::string kind;  // "grasp" | "release"
  double time = 0.0;
  double offset_m = 0.0;   // grasp: the cube's position in the tool frame against the plan's
  double angle_rad = 0.0;  // ... and its orientation
  bool engaged = true;     // grasp: within the tolerances (else the gripper closes on nothing)
};

struct Report {
  bool goal_reached = false;
  std::string goal_detail;  // why (not), in words
  double max_torque_ratio = 0.0;
  double max_feedforward_torque_ratio = 0.0;  // the plan's own torques (JointTorque::max_feedforward_ratio)
  double max_tracking_error_m = 0.0;
  std::vector<RobotReport> robots;
  std::vector<Contact> contacts;
  std::size_t contacts_left_off = 0;   // runs beyond the first 1000
  double penetration_tolerance = 0.0;  // m, Options::penetration_tolerance
  // The deepest contact of any depth between bodies the plan keeps apart (0 without one).
  double max_penetration_m = 0.0;
  std::string max_penetration_bodies;  // "A/finger_left | cube"
  double max_penetration_time = 0.0;
  std::vector<GraspEvent> grasps;
  double max_object_error_m = 0.0;  // the cube's centre against the plan's, at the plan's samples
  double object_error_time = 0.0;
  double max_slip_speed_mps = 0.0;  // along a moving surface the plan has the cube resting on, relative to it
  double slip_time = 0.0;
  Eigen::Matrix<double, 7, 1> final_object_pose = Eigen::Matrix<double, 7, 1>::Zero();
  Eigen::Matrix<double, 7, 1> planned_final_object_pose = Eigen::Matrix<double, 7, 1>::Zero();
  double final_object_error_m = 0.0;  // distance of the final cube centre from the plan's
  double final_tilt_rad = 0.0;        // of the cube's nearest face normal from the vertical
  double final_speed_mps = 0.0;
  bool final_held = false;            // a weld still holds the cube
  long phantom_contacts_dropped = 0;  // MuJoCo's (Options::drop_phantom_contacts)
  double plan_duration_s = 0.0;
  double simulated_s = 0.0;  // plan plus settle
  double seconds = 0.0;      // wall time
  long steps = 0;
  std::vector<std::string> failures;     // failed checks: "goal", "torque", "tracking", "contacts", "grasp", "slip"
  std::optional<ResultFile> trajectory;  // with Options::record

  bool ok() const { return failures.empty(); }
};

// The report as one JSON object: goal_reached, goal_detail, ok, failures, max_torque_ratio,
// max_tracking_error_m, robots [{name, max_torque_ratio, max_tracking_error_m, joints [{joint,
// limit, max_abs, max_ratio, time}]}], contacts [{bodies, time, depth, t_first, t_last}],
// max_penetration_m (of any depth), max_penetration_bodies, max_penetration_time,
// grasps, max_object_error_m, max_slip_speed_mps, final_object_pose, planned_final_object_pose, final_object_error_m,
// final_tilt_deg, final_speed_mps, phantom_contacts_dropped, plan_duration_s, simulated_s, steps, seconds.
std::string reportJson(const Report& report);
// A short human-readable summary (a few lines).
std::string reportText(const Report& report, const std::string& file);

class Simulation {
 public:
  // Throws InputError (key "plan", "robot" or "simulate") for a file without a trajectory, a robot
  // whose URDF lacks <inertial> (naming it), a mimic joint, a world MuJoCo refuses, or options
  // out of range.
  Simulation(ResultFile plan, Options options);
  ~Simulation();
  Simulation(const Simulation&) = delete;
  Simulation& operator=(const Simulation&) = delete;

  const std::string& mjcf() const;  // the generated model
  Report run() const;

 private:
  struct Impl;
  ResultFile plan_;
  Options options_;
  std::unique_ptr<Impl> impl_;
};

}  // namespace dcgplan::simulate
