# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: benchmark 1's cube into an open bin on B's side: a 0.3 x 0.3 m floor 5 cm above the
# table with 0.15 m walls all round, so the cube and the hand must come in from above.
name: open_bin
description: "benchmark 1, the cube into an open bin (walls 0.15 m high all round its floor)"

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
  - name: bin
    pose: {position: [0.55, 0.6, 0.05]}
    extent: [0.3, 0.3]

obstacles:
  - name: bin_base
    pose: {position: [0.55, 0.6, 0.015]}
    box: {size: [0.34, 0.34, 0.03]}
  - name: bin_wall_near
    pose: {position: [0.55, 0.44, 0.125]}
    box: {size: [0.34, 0.02, 0.15]}
  - name: bin_wall_far
    pose: {position: [0.55, 0.76, 0.125]}
    box: {size: [0.34, 0.02, 0.15]}
  - name: bin_wall_left
    pose: {position: [0.39, 0.6, 0.125]}
    box: {size: [0.02, 0.30, 0.15]}
  - name: bin_wall_right
    pose: {position: [0.71, 0.6, 0.125]}
    box: {size: [0.02, 0.30, 0.15]}

goal:
  support: bin
  position_min: [0.50, 0.55, 0.05]
  position_max: [0.60, 0.65, 0.15]
