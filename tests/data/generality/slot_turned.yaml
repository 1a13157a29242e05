# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: the slot of slot.yaml in a cabinet turned 35 degrees about the vertical, its opening
# facing the arm's base from ahead and to the right: the way in lies along no axis of the world,
# only along the cabinet's own.
name: slot_turned
description: "one arm; a tall box into a slot open only at the front, in a cabinet turned 35 degrees"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.04, 0.04, 0.14]
  start_pose: {position: [-0.45, 0.5, 0.07]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: slot_floor
    pose: {position: [-0.0338, 0.7372, 0.2], rpy: [0.0, 0.0, -0.6109]}
    extent: [0.2, 0.3]

obstacles:
  - name: cabinet_base
    pose: {position: [-0.0338, 0.7372, 0.09], rpy: [0.0, 0.0, -0.6109]}
    box: {size: [0.24, 0.3, 0.18]}
  - name: left_wall
    pose: {position: [-0.1239, 0.8003, 0.31], rpy: [0.0, 0.0, -0.6109]}
    box: {size: [0.02, 0.3, 0.22]}
  - name: right_wall
    pose: {position: [0.0563, 0.6741, 0.31], rpy: [0.0, 0.0, -0.6109]}
    box: {size: [0.02, 0.3, 0.22]}
  - name: back_wall
    pose: {position: [0.0580, 0.8683, 0.31], rpy: [0.0, 0.0, -0.6109]}
    box: {size: [0.24, 0.02, 0.22]}
  - name: board
    pose: {position: [-0.0338, 0.7372, 0.41], rpy: [0.0, 0.0, -0.6109]}
    box: {size: [0.24, 0.34, 0.02]}

goal:
  support: slot_floor
  position_min: [-0.026, 0.755, 0.2]
  position_max: [0.004, 0.785, 0.3]
  up_face: "+z"
