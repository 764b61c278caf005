# Forest (90x70x4 m): the defaults fit, but for two seen-floor switches (docs/results.md):
# - no floor behind occluders (no roofs here; it holds the floor behind every bush and log at
#   its top + 0.2 m: seeds 1 / 2 / 3 took 681.9 / 656.9 / 790.9 s with it, 622.9 / 629.9 /
#   518.9 s without, session 14);
# - behind a trunk the pose's level is claimed (the robot may pass behind it at the height it
#   looked from, not lower): the first 100 s of seed 1 flown 221.3 -> 276.6 m, seeds 1-5
#   2.58-2.70 -> 2.70-2.77 m/s, 660.9 +- 96.1 -> 652.9 +- 55.3 s, 0 collisions (session 23).
#   Off elsewhere: in the garage (1500 s) seed 1 12/16 targets and 42.0 % coverage against
#   11/16 and 42.4 % without, seed 2 4/16 and 36.4 % against 8/16 and 39.4 %; the campus's
#   roofs were not flown with it.
planner:
  seen_floor: {floor_behind_occluders: false, level_behind_occluders: true}
sim:
  world:
    kind: forest
