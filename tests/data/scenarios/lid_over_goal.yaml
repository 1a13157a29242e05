# One arm moves the cube into a goal region under a lid 8 cm above the table: a gripper from
# above cannot get there. The planner test disables the controllers' barriers against the lid,
# so that plans pass through it, and checks that none of them is reported as a solution.
name: lid_over_goal
robots:
  - name: A
    urdf: ../../../scenarios/robots/iiwa14_gripper.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: tool
    start: [1.5708, 0.3, 0.0, 1.8, 0.0, 1.0416, 0.0]
object:
  size: [0.06, 0.06, 0.06]
  start_pose: {position: [-0.55, 0.5, 0.03]}
  start_support: table
surfaces:
  - name: table
    pose: {position: [0.0, 0.3, 0.0]}
    extent: [1.6, 1.8]
obstacles:
  - name: lid
    pose: {position: [-0.3, 0.5, 0.1]}
    box: {size: [0.3, 0.3, 0.04]}
goal:
  support: table
  position_min: [-0.35, 0.45, 0.0]
  position_max: [-0.25, 0.55, 0.1]
