# viewpoint: viewpoint generation and incremental viewpoint clustering. Every key is optional; values are the defaults.
viewpoint:
  camera:
    range_m: 5.0             # m, (0, 50]: r_camera
    fov_min_deg: -50.0       # deg, [-90, 90)
    fov_max_deg: 50.0        # deg, (-90, 90]
    require_facing: true
  template:
    distances_m: [2.0, 2.8, 3.6, 4.4]          # m, each (0, range_m]
    azimuth_offsets_deg: [0.0, -30.0, 30.0, -60.0, 60.0]
    height_offsets_m: [0.0, -1.0, 1.0]         # m
    min_height_m: 0.7        # m: flight band (0.5 is the ground layer's edge: ground top 0.1 + inflation 0.4; three forest runs touched the ground at z 0.33-0.40 m going for viewpoints there)
    max_height_m: 3.5        # m
    max_gain_samples: 32     # voxels tested per candidate, [1, 1e6] (64 -> 32: Can. 9.2 -> 6.4 ms mean on the recorded forest flight)
    min_gain: 1              # voxels, [1, 1e6]
    viewpoints_per_cluster: 3  # [1, 64]
  clustering:
    mode: incremental        # incremental | recluster
    r_vc_m: 10.0             # m, (0, 100]
    r_nbr_m: 10.0            # m, [0, 100]
    mutual_visibility: true
  threads: 2                 # [1, 8]: threads generating an update's viewpoints (the same clusters with any count)
  update_period_s: 0.5       # s: empty-delta update when the robot moved
  min_move_m: 1.0            # m
