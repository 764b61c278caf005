# slider_sim: world, targets, sensors, vehicle and clock. Units in key names or comments.
sim:
  world:
    kind: forest             # forest (90x70x4 m) | garage (192x156x4 m) | campus (140x120x27 m) | file
    seed: 1                  # same seed -> same world
    resolution_m: 0.1        # m, [0.01, 1]
    density: 1.0             # obstacle-count scale, [0.1, 3]
    map_path: ""             # kind=file: .pcd (ascii/binary) or .ply (ascii/binary_little_endian)
    # map_bounds: [xmin, ymin, zmin, xmax, ymax, zmax]   # m; default: data AABB + padding
    map_padding_m: 1.0       # m, [0, 50]
    map_add_ground: false
    # start: [x, y, z, yaw]  # m, m, m, rad; default: the world's free start
  targets:
    count: 16                # [0, 587]
    seed: 7
    first_tag_id: 0          # tag36h11 ids first..first+count-1
    min_height_m: 0.6        # tag centre height band (m)
    max_height_m: 25.0
    min_separation_m: 6.0    # m
    max_normal_z: 0.5        # tags on (near-)vertical surfaces
  lidar:                     # Livox MID360-like
    points_per_scan: 20000   # [1, 1e6]  (200k points/s at 10 Hz)
    rate_hz: 10.0            # Hz
    fov_min_deg: -7.0        # vertical FoV, sensor frame (deg)
    fov_max_deg: 52.0
    max_range_m: 13.0        # m: no returns beyond
    range_noise_std_m: 0.02  # m, Gaussian
    seed: 11
    threads: 2               # worker threads per scan, [1, 16]; the scan is the same with any count. In lockstep the other stages wait for it: forest seed 1, first 100 s, 58.0 -> 53.5 s of wall time (medians of 3 interleaved runs each, session 20), CPU the same
  camera:                    # omnidirectional camera as pinhole faces
    enabled: true            # false: no images (geometric observation model only)
    faces: 4                 # hfov = 360/faces deg
    width: 640               # px per face
    height: 1080             # px per face (vertical FoV [-50, 50] deg needs height ~ 1.19 x width... see sim README)
    rate_hz: 2.0             # Hz
    tag_edge_m: 0.4          # m, black-square edge of the tags
    threads: 2               # [1, 16]; the image is the same with any count. Forest seed 1 with the camera, first 40 s: 57.6 -> 42.5 s of wall time (medians of 3 interleaved runs each, session 20)
    shading_step: 2          # surfaces ray cast every N px (tags always per pixel), [1, 8]
  observation:               # the paper's geometric model (ground truth)
    r_good_m: 5.0            # m: target detection range
    r_camera_m: 5.0          # m: coverage range
    max_view_angle_deg: 75.0 # deg: normal vs direction to camera
  vehicle:
    robot_radius_m: 0.3      # m: collision sphere
    v_max_mps: 5.0           # m/s: limit checked (violations counted)
    a_max_mps2: 5.0          # m/s^2
    limit_tolerance: 0.05    # relative slack before a violation is flagged
  coverage_period_s: 0.5     # s: coverage update period (sim time)
  clock:
    mode: realtime           # realtime | scaled | lockstep (lockstep needs --lockstep)
    rate: 1.0                # real-time factor in scaled mode
    step_s: 0.02             # s: simulation step (odometry at most this often)
    odom_rate_hz: 50.0       # Hz
    truth_rate_hz: 1.0       # Hz: sim/truth
    max_sim_time_s: 0.0      # s: stop after this much sim time (0 = never)
  lockstep:
    participants: []         # components whose acks the simulator waits for
    step_timeout_s: 10.0     # s (wall): a participant silent this long is dropped until it acks again
    join_timeout_s: 30.0     # s (wall): wait for participants at start
    settle_s: 1.0            # s (wall): discovery settling after every participant joined
