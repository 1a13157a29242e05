# The goal region lies inside a closed crate (four walls and a lid): within the arm's reach, so the
# scenario is valid, but no plan exists. The planner can only run out of time or be stopped.
name: enclosed_goal
robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
object:
  size: [0.06, 0.06, 0.06]
  start_pose: {position: [-0.55, 0.5, 0.03]}
  start_support: table
surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
obstacles:
  - {name: wall_west, pose: {position: [-0.39, 0.5, 0.07]}, box: {size: [0.02, 0.2, 0.14]}}
  - {name: wall_east, pose: {position: [-0.21, 0.5, 0.07]}, box: {size: [0.02, 0.2, 0.14]}}
  - {name: wall_south, pose: {position: [-0.3, 0.41, 0.07]}, box: {size: [0.2, 0.02, 0.14]}}
  - {name: wall_north, pose: {position: [-0.3, 0.59, 0.07]}, box: {size: [0.2, 0.02, 0.14]}}
  - {name: lid, pose: {position: [-0.3, 0.5, 0.15]}, box: {size: [0.2, 0.2, 0.02]}}
goal:
  support: table
  position_min: [-0.35, 0.45, 0.0]
  position_max: [-0.25, 0.55, 0.1]
