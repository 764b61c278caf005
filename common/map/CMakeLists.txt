# slider::map — the sliding-grid index math shared by sliding_map and every replica.
# (owned by the sliding_map work; see components/sliding_map/README.md)
