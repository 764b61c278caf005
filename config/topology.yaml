# topology: sparse topological graph. Every key is optional; values are the defaults.
topology:
  refine:
    rays: 32                 # Fibonacci-sphere rays, [4, 4096]
    range_m: 2.0             # m, (0, 20]
    step_m: 0.1              # m, (0, 1]
  nodes:
    merge_radius_m: 1.5      # m, [0, 20]
    odom_spacing_m: 3.0      # m, (0, 100]
    min_height_m: 0.3        # m: flight band of nodes and A* paths
    max_height_m: 30.0       # m
  edges:
    connect_radius_m: 10.0   # m, (0, 100]
    max_neighbors: 6         # [1, 256]
    k_rate: 1.5              # [1, 10]
    max_edge_length_m: 6.0   # m, (0, 100]
    astar_step_m: 0.3        # m, (0, 2]
    astar_box_margin_m: 3.0  # m, [0, 50]
    astar_max_expansions: 20000
    skip_if_connected: true
  query:
    radius_m: 10.0           # m, (0, 100]
    max_links: 6             # [1, 256]
  update_period_s: 0.2       # s
