# test_world_file: small.xyz states its own convention (# values: depth); a gridded current.
resolution_m: 0.5
seabed:
  grid: small.xyz
current:
  grid: current.txt
