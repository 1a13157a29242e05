# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: benchmark 1 with B on a 0.2 m pedestal beside the table
name: different_heights
description: "benchmark 1 with B on a 0.2 m pedestal beside the table"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
  - name: B
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [0.95, 0.2, 0.2], rpy: [0.0, 0.0, 1.5708]}
    tool_link: tool
    start: [0.0, 0.4, 0.0, 1.6, 0.0, 1.0, 0.0]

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

obstacles:
  - name: pedestal
    pose: {position: [0.95, 0.2, 0.1]}
    box: {size: [0.2, 0.2, 0.2]}

goal:
  support: table
  position_min: [0.50, 0.50, 0.0]
  position_max: [0.60, 0.60, 0.10]
