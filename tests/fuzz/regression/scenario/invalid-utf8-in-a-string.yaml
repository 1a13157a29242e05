# A minimal valid scenario; each file of this folder breaks it in one way.
name: corpus
robots:
  - name: A
    urdf: broken.urdf
    base_pose: {position: [-0.55, 0.0, 0.0]}
    tool_link: toolä    start:≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤≤60, 0.60&a .10]
