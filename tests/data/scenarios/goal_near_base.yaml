# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# The goal 0.40 m from the base of the only arm: its tool reaches the region's middle, but with
# no grasp of the cube resting there (the palm on top, at any yaw). Refused by validate and run
# before planning.
name: goal_near_base
robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
object:
  size: [0.06, 0.06, 0.06]
  start_pose: {position: [-0.30, 0.55, 0.03]}
  start_support: table
surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
goal:
  support: table
  position_min: [-0.60, 0.35, 0.0]
  position_max: [-0.50, 0.45, 0.1]
