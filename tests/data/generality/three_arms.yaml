# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: three of our arms in a row, 1 m apart. The cube starts in front of A and must end in
# front of C, out of A's and B's reach: two hand-overs (or placements) in a row, 24 modes.
name: three_arms
description: "Three arms in a row; the cube goes from A's side to C's"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-1.0, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
  - name: B
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [0.0, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
  - name: C
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [1.0, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.06, 0.06, 0.06]
  start_pose: {position: [-1.0, 0.55, 0.03]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [2.6, 1.8]

obstacles: []

goal:
  support: table
  position_min: [0.95, 0.50, 0.0]
  position_max: [1.05, 0.60, 0.10]
