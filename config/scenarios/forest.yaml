# Forest (90x70x4 m): the defaults fit.
sim:
  world:
    kind: forest
