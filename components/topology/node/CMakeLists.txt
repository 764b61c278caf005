# node of topology
