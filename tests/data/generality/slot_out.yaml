# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: the way of slot.yaml backwards. The tall box stands in a slot open only at the front
# (a floor 0.2 m up, walls 0.2 m apart on either side, a back wall, a board 6 cm above the box's
# top) and goes onto the table, standing: no hand reaches it from above or from the sides, so the
# grasp comes in straight through the front, by the face turned out of the slot.
name: slot_out
description: "one arm; a tall box out of a slot open only at the front, onto the table"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.04, 0.04, 0.14]
  start_pose: {position: [-0.55, 0.935, 0.27]}
  start_support: slot_floor

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: slot_floor
    pose: {position: [-0.55, 0.9, 0.2]}
    extent: [0.2, 0.3]

obstacles:
  - name: cabinet_base
    pose: {position: [-0.55, 0.9, 0.09]}
    box: {size: [0.24, 0.3, 0.18]}
  - name: left_wall
    pose: {position: [-0.66, 0.9, 0.31]}
    box: {size: [0.02, 0.3, 0.22]}
  - name: right_wall
    pose: {position: [-0.44, 0.9, 0.31]}
    box: {size: [0.02, 0.3, 0.22]}
  - name: back_wall
    pose: {position: [-0.55, 1.06, 0.31]}
    box: {size: [0.24, 0.02, 0.22]}
  - name: board
    pose: {position: [-0.55, 0.9, 0.41]}
    box: {size: [0.24, 0.34, 0.02]}

goal:
  support: table
  position_min: [-0.30, 0.40, 0.0]
  position_max: [-0.20, 0.50, 0.2]
  up_face: "+z"
