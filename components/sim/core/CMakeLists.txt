# core of sim (see components/sim/README.md)
