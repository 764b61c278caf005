# node of frontier
