# core of ground_station (see components/ground_station/README.md)
