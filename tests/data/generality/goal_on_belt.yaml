# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: the cube starts near B and must end on the (still) belt beside A
name: goal_on_belt
description: "the cube starts near B and must end on the (still) belt beside A"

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
  start_pose: {position: [0.55, 0.55, 0.03]}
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
  support: belt
  position_min: [-1.00, 0.45, 0.0]
  position_max: [-0.90, 0.65, 0.10]
