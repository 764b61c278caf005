# node of sim
