# node of sliding_map
