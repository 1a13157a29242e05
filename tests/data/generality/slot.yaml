# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: a slot open only at the front. One arm takes a tall box from the table and slides it,
# standing, into a slot in a cabinet: a floor 0.2 m up, a wall on either side (0.2 m apart), a
# back wall and a board 6 cm above the box's top. No hand fits in from above or from the sides:
# the only way in is straight in through the front, held by the face turned out of the slot.
name: slot
description: "one arm; a tall box from the table into a slot open only at the front, standing"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.04, 0.04, 0.14]
  start_pose: {position: [-0.25, 0.45, 0.07]}
  start_support: table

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
  support: slot_floor
  position_min: [-0.58, 0.9, 0.2]
  position_max: [-0.52, 0.97, 0.3]
  up_face: "+z"
