# Example config of slider_viewpoint (copy to config/viewpoint.yaml). Units and ranges: README.md.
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
    min_height_m: 0.5        # m: flight band
    max_height_m: 3.5        # m
    max_gain_samples: 64     # voxels tested per candidate, [1, 1e6]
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
