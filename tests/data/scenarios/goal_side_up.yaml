# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# The cube to end on its side (+x up): the hand, wider than the cube, would reach into the table
# with the cube on a side face, and two grippers cannot hand it over into a grasp from above that
# leaves -x free. Refused by validate and run before planning, naming the faces that can end up.
name: goal_side_up

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
  - name: B
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.06, 0.06, 0.06]
  start_pose: {position: [-0.55, 0.55, 0.03]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: belt
    pose: {position: [-0.95, 0.3, 0.0]}
    extent: [0.3, 1.8]

goal:
  support: table
  position_min: [0.50, 0.50, 0.0]
  position_max: [0.60, 0.60, 0.10]
  up_face: "+x"
