# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: benchmark 1's task with two Franka Pandas whose fingers move: open for the approach,
# closed on the cube in a grasp (its mimic finger follows), open again to let go.
# The Panda comes from example-robot-data: put the folder that holds example-robot-data on
# ROS_PACKAGE_PATH (or in package_paths).
name: panda_moving_fingers
description: "Benchmark 1's world and task, two Franka Pandas with moving fingers"

robots:
  - name: A
    urdf: package://example-robot-data/robots/panda_description/urdf/panda.urdf
    base_pose: {position: [-0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    tool_link: panda_hand_tcp
    gripper: {joints: [panda_finger_joint1], open: 0.04}
    start: [1.5708, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785, 0.04]
  - name: B
    urdf: package://example-robot-data/robots/panda_description/urdf/panda.urdf
    base_pose: {position: [0.55, 0.0, 0.0], rpy: [0.0, 0.0, 0.0]}
    tool_link: panda_hand_tcp
    gripper: {joints: [panda_finger_joint1], open: 0.04}
    start: [1.5708, -0.3, 0.0, -2.2, 0.0, 1.9, 0.785, 0.04]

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
