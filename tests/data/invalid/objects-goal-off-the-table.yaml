# A minimal valid scenario; each file of this folder breaks it in one way.
name: corpus
robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
objects:
  - name: red
    size: [0.06, 0.06, 0.06]
    start_pose: {position: [-0.55, 0.55, 0.03]}
    start_support: table
    goal: {position_min: [0.50, 0.50, 0.0], position_max: [0.60, 0.60, 0.10]}
  - name: blue
    size: [0.06, 0.06, 0.06]
    start_pose: {position: [-0.55, 0.25, 0.03]}
    start_support: table
    goal: {position_min: [2.50, 0.30, 0.0], position_max: [2.60, 0.40, 0.10]}
