# ground_station: mission control, health, metrics and run reports. Every key is optional;
# values are the defaults.
ground_station:
  run_dir: runs/manual        # report directory; its last part is the run id
  run_label: SLIDER           # method label in the report tables
  scene: ""                   # world name shown in the report
  git_commit: ""              # "" = $SLIDER_GIT_COMMIT
  command: ""                 # start | pause | resume | return_home | abort | end: send it and exit
  command_reason: ""
  command_linger_s: 1.5       # s, [0.1, 30]: how long a one-shot command stays up
  status_period_s: 1.0        # s, [0, 3600]: live status line period (0 = none)
  write_report: true
  mission:
    time_limit_s: 0.0         # s of mission time, [0, 1e7] (0 = none)
    end_on_planner_finished: true
    planner_finished_hold_s: 1.0   # s, [0, 600]: planner must stay finished this long
    min_mission_time_s: 2.0   # s, [0, 600]: no end before this
    end_on_all_targets_found: false
    target_source: geometric  # geometric | perception | either (for end_on_all_targets_found)
    match_tolerance_m: 0.5    # m: perceived target vs truth position
    expected_targets: 0       # 0 = as many as sim/truth reports
    auto_start: true          # start the mission when the clock starts
    abort_on_lost: []         # components whose loss (see health) aborts the mission (exit 3)
  health:
    lost_timeout_s: 2.0       # s: stats silent this long -> component flagged lost
    expected_components: []   # flagged lost if never seen
  metrics:
    max_plausible_speed_mps: 50.0   # m/s: odometry jumps above are not counted as distance
    trajectory_sample_s: 0.1  # s: the trajectory keeps the first odometry sample of each bin of this much sim time (bins from time 0)
    series_sample_s: 0.5      # s: time-series sampling
  report:
    plot_width_px: 1200
    plot_height_px: 800
    histogram_bins: 30
    plots: true
