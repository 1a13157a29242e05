# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Two cubes on benchmark 1's table, one on each side, their goals swapped: the objects: form.
# dcgplan validate checks each cube and dcgplan modes shows their modes; dcgplan run plans one
# object and refuses this file.
name: two_cubes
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
objects:
  - name: red
    size: [0.06, 0.06, 0.06]
    start_pose: {position: [-0.55, 0.55, 0.03]}
    start_support: table
    goal: {support: table, position_min: [0.50, 0.50, 0.0], position_max: [0.60, 0.60, 0.10]}
  - name: blue
    size: [0.06, 0.06, 0.06]
    start_pose: {position: [0.55, 0.55, 0.03]}
    start_support: table
    goal: {support: table, position_min: [-0.60, 0.50, 0.0], position_max: [-0.50, 0.60, 0.10]}
surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: belt
    pose: {position: [-0.95, 0.3, 0.0]}
    extent: [0.3, 1.8]
    velocity: [0.0, 0.0, 0.0]
