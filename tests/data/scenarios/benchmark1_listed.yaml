# Benchmark 1 with its cube given as a list of one (objects:): it must plan exactly as benchmark 1.
# yaml-language-server: $schema=../schemas/scenario.schema.json
# Benchmark 1: no obstacles, the belt stands still.
# Two-robot object passing (docs/benchmarks.md): the cube starts on the table at (-0.55, 0.55),
# out of B's reach, and must end resting on the table within 5 cm of (+0.55, +0.55), out of A's
# reach.
name: benchmark1_listed
description: "Benchmark 1: no obstacles, the belt stands still."

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    tool_link: tool
    # Facing +y, elbow up, gripper pointing down about 0.35 m above the table.
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
  - name: B
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]


surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}   # x in [-0.80, 0.80], y in [-0.60, 1.20]
    extent: [1.6, 1.8]
  - name: belt
    pose: {position: [-0.95, 0.3, 0.0]}  # x in [-1.10, -0.80], flush with the table
    extent: [0.3, 1.8]
    velocity: [0.0, 0.0, 0.0]

obstacles: []

objects:
  - name: cube
    size: [0.06, 0.06, 0.06]
    start_pose: {position: [-0.55, 0.55, 0.03], rpy: [0.0, 0.0, 0.0]}
    start_support: table
    goal:
      support: table
      position_min: [0.50, 0.50, 0.0]
      position_max: [0.60, 0.60, 0.10]
