# EPIC-like: a global observation map (never pruned to the window) and a local point store
# kept for the whole flight. The sliding grid stays (the local planner needs it).
frontier:
  mode: global
