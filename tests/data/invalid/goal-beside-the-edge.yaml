# The goal region lies over the outer 2 cm of the table: no placement can put the 6 cm cube there.
name: goal_beside_the_edge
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
goal:
  support: table
  position_min: [0.78, 0.45, 0.0]
  position_max: [0.90, 0.55, 0.1]
