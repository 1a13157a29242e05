# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: benchmark 2 with a 2 cm cube, held at the fingertips (the tool frame 1 cm outside it)
name: cube_20mm
description: "benchmark 2 with a 2 cm cube, held at the fingertips"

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
  size: [0.02, 0.02, 0.02]
  start_pose: {position: [-0.55, 0.55, 0.01]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: belt
    pose: {position: [-0.95, 0.3, 0.0]}
    extent: [0.3, 1.8]

obstacles:
  - name: lower_wall
    pose: {position: [0.0, 0.25, 0.125]}
    box: {size: [0.04, 2.5, 0.25]}

goal:
  support: table
  position_min: [0.50, 0.50, 0.0]
  position_max: [0.60, 0.60, 0.10]
