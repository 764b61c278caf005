# Forest (90x70x4 m): the defaults fit, but for the seen floor behind occluders (no roofs here;
# it holds the floor behind every bush and log at its top + 0.2 m: seeds 1 / 2 / 3 took 681.9 /
# 656.9 / 790.9 s with it, 622.9 / 629.9 / 518.9 s without, docs/results.md session 14).
planner:
  seen_floor: {floor_behind_occluders: false}
sim:
  world:
    kind: forest
