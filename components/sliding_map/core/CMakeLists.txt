# core of sliding_map (see components/sliding_map/README.md)
