# A commanded waypoint, shoal's NED frame.
float64 north_m
float64 east_m
float64 down_m             # depth of the waypoint, m, [0, 1000]
