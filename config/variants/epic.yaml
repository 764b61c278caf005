# EPIC-like: a global observation map (never pruned to the window) and a global point store
# (every point of the flight, never pruned when the window slides). The sliding grid stays (the
# local planner needs it).
frontier:
  mode: global
sliding_map:
  point_store:
    global: true
