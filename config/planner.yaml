# planner: hierarchical target selection + local trajectory planning. Every key is optional; values are the defaults.
planner:
  mode: tour                    # tour (ATSP over VCs, SLIDER) | greedy (nearest viewpoint)
  replan_period_s: 0.1          # s, [0.01, 10]: replan period (>= 10 Hz)
  replan_deviation_m: 0.5       # m, [0.01, 10]: farther from the trajectory -> start from odometry
  max_stuck_replans: 10         # replans, [1, 1000]: consecutive stuck replans before a goal is abandoned
  progress_timeout_s: 8.0       # s, [0, 600]: no approach by progress_min_m for this long -> goal abandoned (0 = off)
  progress_min_m: 0.5           # m, [0.01, 10]
  fly_through: false            # true: reference goes on past the goal to what the tour visits next, the goal is passed through (the local via); forest seeds 1-4, session 9 (the via alone): 1069.2 +- 112.9 s vs 1099.2 +- 73.1 s without, within the seeds spread; with the next-point change seed 1 took 1295.9 s; session 10 with the optimisation, seeds 1-2: 817.9 / 956.9 s vs 839.9 / 881.9 s (docs/results.md): off
  flight_band:                  # robot-centre height band (m, world z): the planner treats space outside it as obstacle
    min_z_m: -10000.0           # m, [-1e4, 1e4]: off by default; garage and campus scenarios set 0.5 (the LiDAR, -7 deg, does not see the floor under the robot: garage seed 1 sank to z 0.18 m without it)
    max_z_m: 10000.0            # m, > min_z_m
  seen_floor:                   # per column the span of heights the LiDAR beams swept (lowest to highest beam): a robot whose bottom (centre - clearance_m) lies outside it is obstacle (no descent into space no beam reached)
    enabled: true
    column_m: 0.5               # m, (0.05, 5]
    range_m: 13.0               # m: the LiDAR's range (sim.lidar.max_range_m)
    min_elevation_deg: -7.0     # deg, [-89, 0]: the LiDAR's lowest beam (sim.lidar.fov_min_deg)
    max_elevation_deg: 52.0     # deg, (0, 89]: the LiDAR's highest beam (sim.lidar.fov_max_deg): a claim holds up to it
    clearance_m: 0.3            # m, [-10, 10]: the robot centre stays this far above the floor of every column its disc of this radius touches (the robot radius: its bottom in swept space, and not into a wall's column)
    sweep_period_s: 0.1         # s, [0, 10]: odometry poses swept at most this often (the scan period)
    sweep_delay_s: 1.0          # s, [0, 10]: a pose's beams are swept this late (SeenFloor::addPose) (the body at once), when the map holds what its scan hit (campus seed 1, 89 s: swept at once, the claims went under a roof first seen that instant)
    floor_behind_occluders: true  # behind an occupied cell a beam passed over (down to where the beam can still descend), no claim under its top + occluder_margin_m: a roof is met at the -7 deg beam's grazing incidence and is seldom in the map, its wall is (campus seed 1, 1364 / 1456 s: claims 0.5 m into roofs whose walls the map held; 2 collisions -> 0 in 1500 s). The forest scenario turns it off (no roofs; seeds 1-3 slower with it, docs/results.md session 14)
    occluder_margin_m: 0.2      # m, [0, 5]
    floor_at_lowest_surface: true  # no claim under the top of the lowest occupied cell the sweep met under the sensor: a ground met at grazing incidence is only here and there in the map, and the beams went on under it where it was not (forest seed 1, 466.9 s: claims at -0.68 m, the robot hit the ground at 4.5 m/s)
    level_behind_occluders: false  # true: behind an occupied cell at the sensor's height (a trunk, a wall) a ray claims the pose's level, [z - clearance_m, z] (the robot may pass behind it at the height it looked from, not lower); false: nothing behind it is claimed by that pose. Forest seed 1, first 100 s: 221.3 -> 276.6 m flown; forest seeds 1-5 652.9 +- 55.3 vs 660.9 +- 96.1 s, but seed 6 trapped at 800 s (15/16 in 1500 s); garage seeds 1 / 2 in 1500 s 12 / 4 of 16 targets with it, 11 / 8 without (docs/results.md session 23): off
    occluded_by_map: true       # the map's occupied cells occlude the sweep (ground, bushes, trunks); false: the bare cone
    azimuth_rays: 720           # [8, 7200]: rays per swept pose (0.5 deg)
    threads: 2                  # [1, 8]: threads of the sweep (the spans are the same with any count); in lockstep the next stage waits for it: forest seed 1, first 100 s, wall 55.7 -> 50.3 s (medians of 3 interleaved runs, session 20), the stage 8.9 -> 6.8 ms wall
    forget_outside_window: false  # true: forget the columns outside the map window. The occluded floor's claims already hold the tops of the obstacles the beams passed, so they are kept (forest seed 1 with it on and the old cone floor: 49 goals abandoned, session 6)
  home_file: ""                 # RETURN_HOME target kept here across restarts (run_sim.sh / companion.sh: <run>/state/planner.home); "" = memory only
  limits:
    v_max: 5.0                  # m/s, [0.1, 20]
    a_max: 5.0                  # m/s^2, [0.1, 30]
    yaw_rate_max: 1.5           # rad/s, [0.1, 10]
  selection:
    w_yaw: 0.0                  # [0, 10]: weight of the yaw time in the transition cost (0: the 360° camera and LiDAR see all around, yaw does not matter)
    w_direction: 1.5            # s/rad, [0, 10]: penalty for turning away from the current velocity (0.5 -> 1.5, forest 200 s seeds 1/2: coverage 21/17 % -> 32/31 %, 1.96/1.77 -> 2.10/2.03 m/s)
    hysteresis_ratio: 0.8       # [0.01, 1]: switch goal only when the new tour costs < ratio * keep cost
    follow_previous_tour: false # tour mode, goal reached / gone / abandoned: the same hysteresis keeps the previous tour's next VC (garage seed 1, 200 s: coverage 3.9 % off vs 2.2 % on; forest: no clean comparison; off)
    warm_start_tour: false      # tour mode: the ATSP starts from the previous replan's tour (its VCs still present, new ones inserted where they cost least) instead of two fresh constructions
    local_first_radius_m: 0.0   # m, [0, 1000]: tour mode: the VCs within this path length of the robot come first in the tour (0 = off). 15 m, session 19: garage seed 1 at 1500 s 11/16, cov. 41.8 % vs 11/16, 41.4 % (ahead by 1.5-3 points from 100 to 1200 s), forest seed 1 661.9 s vs 665.9 s, garage seed 2 7/16 vs 9/16: off
    goal_reached_dist_m: 0.6    # m, [0.01, 10]
    goal_reached_yaw_rad: 3.14159  # rad, [0.01, pi] (pi: any yaw, omnidirectional sensors)
    graph_attach_radius_m: 8.0  # m, [0.1, 1000]: query points connect to graph nodes within this
  local:
    horizon_m: 12.0             # m, [0.5, 200]: reference path kept this far
    window_margin_m: 1.0        # m, [0, 20]: local goal this far inside the map window
    astar_resolution_m: 0.2     # m, [0.05, 2]: guide path A* cell size
    corridor_max_grow_m: 2.0    # m, [0.1, 20]: box growth beyond its seed per side
    yaw_view_dist_m: 3.0        # m, [0, 100]: turn to the goal yaw within this distance
    keep_previous_min_s: 0.5    # s, [0, 10]: a failed plan keeps flying the previous trajectory when the robot is on it, this much is left and it is still free (it ends at rest); 0 = every failure brakes
    cruise_speed_ratio: 0.8     # [0.01, 1]: the time allocation's cruise speed / v_max (pieces over the limits are stretched after)
    alloc_accel_ratio: 0.5      # [0.01, 1]: the time allocation's acceleration / a_max
    relax_corridor: false       # true: no trajectory inside the corridor within the limits -> the unsplit waypoints refined for the limits only, the dense map check decides
    optimize: true              # true: trajectory optimisation first (waypoints free in their boxes, durations against jerk), used when exactly inside the corridor and the limits, else the fixed-waypoint refinement (closed-loop bench, forest seed 1: 2.52/2.65 -> 2.94/3.38 m/s stop/through)
    opt_time_weight: 2000.0     # [1, 1e6]: rho, jerk integral per second of flight
    opt_limit_ratio: 0.93       # [0.5, 1]: the penalties hold speed / acceleration under this fraction of the limits
    opt_max_iterations: 60      # [1, 1000]: L-BFGS iterations
    escape_never_deeper: true   # true: escaping an inflated start never goes deeper into the layer (forest seed 1 with the seen floor and this off: sank from 0.62 to 0.39 m onto the ground at 589 s)
