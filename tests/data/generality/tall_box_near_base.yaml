# yaml-language-server: $schema=../../../schemas/scenario.schema.json
# Generality: a tall box (0.04 x 0.04 x 0.14 m, standing) 0.40 m from the base of the only arm,
# where a 6 cm cube is refused (no grasp pose from above is within reach: see
# tests/data/scenarios/cube_near_base.yaml). The arm takes it by a side face.
name: tall_box_near_base
description: "one arm; a tall box close to its base, taken by a side face and stood up again further out"

robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]

object:
  size: [0.04, 0.04, 0.14]
  start_pose: {position: [-0.55, 0.4, 0.07]}
  start_support: table

surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]

goal:
  support: table
  position_min: [-0.35, 0.45, 0.0]
  position_max: [-0.25, 0.55, 0.1]
  up_face: "+z"  # standing, as it started
