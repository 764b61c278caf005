# Greedy nearest-frontier target selection (Yamauchi-style) instead of the ATSP tour.
planner:
  mode: greedy
