# Campus (140x120x27 m): the paper's 30x30x30 m window and a tall flight band.
sliding_map:
  window_size_m: [30, 30, 30]
viewpoint:
  template:
    max_height_m: 25.0
planner:
  flight_band:
    max_z_m: 25.0
