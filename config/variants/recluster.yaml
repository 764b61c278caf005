# Star-Searcher-style candidate generation: every viewpoint cluster rebuilt at every update
# (the paper's SSearcher vs SSearcher^IVC comparison).
viewpoint:
  clustering:
    mode: recluster
