# Campus (140x120x27 m): the paper's 30x30x30 m window and a tall flight band.
sliding_map:
  window_size_m: [30, 30, 30]
viewpoint:
  template:
    max_height_m: 25.0
# Flight band (see config/planner.yaml; the never-deeper escape and the seen floor are on by default): garage seed 1 sank into
# the unseen floor without the band; campus seed 1 had 8 collisions in 120 s without both and
# none in 200 s with them.
planner:
  flight_band: {min_z_m: 0.5, max_z_m: 25.0}
