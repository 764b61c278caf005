# sliding_map: the robot-centred ROG-Map-style grid. Every key is optional; values are the defaults.
sliding_map:
  resolution_m: 0.1            # m, (0, 1]: cell edge
  window_size_m: [30, 30, 8]   # m per axis, >= resolution; odd cell count 2*round(s/(2*res))+1
  inflation_radius_m: 0.4      # m, [0, 2.4] and <= 25 cells: robot radius 0.3 + one cell (cell centres are inflated, the robot sphere touches voxel boxes: with 0.3 a centre 0.40 m over the ground, top 0.1, counts free and collides; forest seed 1 at 431 s)
  slide_threshold_m: 1.0       # m, (0, half the smallest window edge]: re-centre distance
  hits_to_occupy: 2            # scans, [1, 15]: hits before a cell is occupied (1 measured on seed 1: forest 200 s coverage 29 -> 37 %, but campus 4 collisions in 67 s vs 0 in 200 s with 2: kept at 2)
  misses_to_clear: 0           # scans, [0, 16]: 0 = no raycasting (cells leave only by sliding)
  min_range_m: 0.2             # m, [0, max_range_m): closer returns are dropped
  max_range_m: 13.0            # m, (0, 200]: farther returns are dropped
  keyframe_period_s: 1.0       # s, [0, 3600] of scan time between keyframes (0: every scan)
  slide_on_odom: false         # also slide on odom between scans (order-dependent)
  point_store:
    enabled: true
    global: false              # true: keep points outside the window (EPIC-like global store)
    leaf_m: 0.1                # m, (0, 10]: downsampling voxel
    backend: nanoflann         # nanoflann | brute_force
