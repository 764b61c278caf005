# Garage (192x156x4 m): the defaults (30x30x8 m window, 4 m flight band) fit.
sim:
  world:
    kind: garage
