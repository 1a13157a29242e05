# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: a shelf with a board 6 cm above the top of the box to go on it (a bookcase, a
# rack): no hand fits above the box there, so it goes in held by a side face. The box is
# 0.04 x 0.04 x 0.14 m, standing: a 6 cm cube would need a side grasp next to the table, where our
# arm's hand, wider than the cube, reaches into the table (dcgplan validate says so for such goals).
name: shelf_under_board
description: "one arm; a tall box from the table onto a shelf under a board, standing"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.04, 0.04, 0.14]
  start_pose: {position: [-0.55, 0.55, 0.07]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
  - name: shelf
    pose: {position: [-0.05, 0.55, 0.2]}
    extent: [0.3, 0.3]

obstacles:
  - name: shelf_body
    pose: {position: [-0.05, 0.55, 0.09]}
    box: {size: [0.3, 0.3, 0.18]}
  - name: board
    pose: {position: [-0.05, 0.55, 0.41]}
    box: {size: [0.3, 0.3, 0.02]}

goal:
  support: shelf
  position_min: [-0.10, 0.50, 0.2]
  position_max: [0.00, 0.60, 0.3]
  up_face: "+z"
