# core of topology (see components/topology/README.md)
