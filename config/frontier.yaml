# frontier: history-aware frontier detection (paper Alg. 1). Every key is optional; values are the defaults.
frontier:
  mode: local                # local (F_local) | global (F_global)
  voxel_size_m: 0.2          # m, [0.05, 2]
  max_range_m: 13.0          # m, (0, 100]
  lidar:  {good_range_m: 12.0, min_elevation_deg: -7.0, max_elevation_deg: 52.0}
  camera: {good_range_m: 5.0, min_elevation_deg: -50.0, max_elevation_deg: 50.0, max_incidence_deg: 75.0}
  history: {min_dist_m: 0.2, min_angle_deg: 10.0, max_raycasts: 24, occlusion_backoff_m: 0.25}
  cluster: {lambda1: 1.0, lambda2: 1.0, threshold: -0.35, neighbor_radius_m: 0.35,
            max_normal_dev_deg: 60.0, max_extent_m: 4.0, min_voxels: 5,
            single_update_box: false, grow_in_place: false}
  surface: {max_normal_z: 0.8, min_z_m: 0.2, max_z_m: 1000000.0}   # target-relevant surfaces only (floors/ceilings never frontiers)
  recheck_radius_m: 12.0     # m, [0, 100]
  recheck_nearby_clusters: true
  lowest_view_height_m: 0.7  # m, [-1e4, 1e4]: = viewpoint.template.min_height_m; surfaces the LiDAR cannot observe well from there are the camera's alone
  lidar_reach_m: 0.0         # m, [0, 100]: the distance the rule above counts on the LiDAR to observe a surface from (0 = lidar.good_range_m)
  full_state_period_s: 1.0   # s, [0.1, 600]
  max_pending_scans: 4       # [1, 100]
