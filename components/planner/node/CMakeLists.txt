# node of planner
