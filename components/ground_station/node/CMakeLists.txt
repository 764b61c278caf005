# node of ground_station
