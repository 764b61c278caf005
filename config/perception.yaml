# perception: AprilTag detection and target fusion. Every key is optional; values are the defaults.
perception:
  pose_source: odom          # odom | image (image = CameraImage::body_pose_w, sim ground truth)
  publish_period_s: 1.0      # s, [0.05, 3600]: republish period of the full list
  max_pending_frames: 64     # frames, [1, 10000]: images waiting for odom to cover their stamp
  detector:
    family: tag36h11
    tag_size_m: 0.4          # m, black-square edge; must match the sim (sim.camera.tag_edge_m) / printed tags
    quad_decimate: 2.0       # [1, 16]
    quad_sigma: 0.0          # px, [0, 10]
    nthreads: 1              # [1, 64]
    refine_edges: true
    decode_sharpening: 0.25  # [0, 10]
    min_decision_margin: 30  # [0, 1000]
    max_hamming: 1           # bits, [0, 3]
    max_pose_error: 0.01     # m^2, >= 0 (0 = off)
  odometry:
    capacity: 2000           # samples, [2, 1e6]
    max_gap_s: 0.5           # s: longer odom gaps are not interpolated
    end_tolerance_s: 0.0     # s: stamps this close past the newest sample use it
  fuser:
    confirm_sightings: 2     # [1, 1000]
    outlier_distance_m: 1.0  # m, (0, 100]
    max_range_m: 8.0         # m, (0, 1000]
    max_hypotheses_per_id: 4 # [1, 16]
