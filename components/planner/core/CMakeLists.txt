# core of planner (see components/planner/README.md)
