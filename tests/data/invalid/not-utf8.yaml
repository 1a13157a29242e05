name: caf√© ok
robots:
  - name: A
    tool_link: toäol
