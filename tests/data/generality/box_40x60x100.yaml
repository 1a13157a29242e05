# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: benchmark 1's task with a 0.04 x 0.06 x 0.10 box lying on its largest face
name: box_40x60x100
description: "benchmark 1's task with a 0.04 x 0.06 x 0.10 box lying on its largest face"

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
  size: [0.04, 0.06, 0.10]
  start_pose: {position: [-0.55, 0.55, 0.02], rpy: [0.0, 1.5708, 0.0]}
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
