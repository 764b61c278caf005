# Garage (192x156x4 m): the default 30x30x8 m window and flight band fit.
sim:
  world:
    kind: garage
# Viewpoints above the parked cars (roofs <= 1.7 m + 0.3 m robot radius): the LiDAR sees
# nothing below -7 deg, so descending to a lower viewpoint dropped the robot onto roofs it
# had never seen (seed 1: collisions at 74 s and 155 s with 0.5 m; none in the first 300 s
# with 2.1 m, 689 m flown). The camera (+-50 deg) still sees tags down to 0.6 m from there.
viewpoint:
  template:
    min_height_m: 2.1
# From 2.1 m the LiDAR observes nothing under 0.64 m within its good range (the -7 deg beam):
# a wall's or a car's foot is the camera's alone (components/frontier/README.md).
frontier:
  lowest_view_height_m: 2.1
# The viewpoints look at their surface from <= 4.4 m (viewpoint.template.distances_m): from
# 2.1 m the LiDAR meets a surface there only above 2.1 - 4.4 sin 7 deg = 1.56 m, so a car's or
# a wall's side below that is the camera's alone (a LiDAR frontier there drew the robot to
# viewpoints it could not resolve from). Seeds 1-5, 1500 s: coverage 41.2 +- 1.3 -> 46.4 +- 2.7 %,
# targets 46 -> 52 of 80 (docs/results.md session 24).
  lidar_reach_m: 4.4
# Flight band (see config/planner.yaml; the never-deeper escape and the seen floor are on by default): garage seed 1 sank into
# the unseen floor without the band; campus seed 1 had 8 collisions in 120 s without both and
# none in 200 s with them.
planner:
  flight_band: {min_z_m: 0.5, max_z_m: 3.5}
