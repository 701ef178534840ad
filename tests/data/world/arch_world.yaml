# test_world_file: a flat seabed at 50 m with an arch on it (the arch of test_obstacles.c) and a
# uniform 0.5 m/s current toward the north.
resolution_m: 1
thickness_m: 2
seabed:
  procedural:
    extent_m: [-30, 30, -30, 30]
    depth_m: 50
obstacles:
  - arch: {center_m: [0, 0, 44], size_m: [10, 10, 12], hole_m: [4, 8]}
  - sphere: {center_m: [-15, 15, 44], radius_m: 3}
current:
  uniform_m_s: [0.5, 0, 0]
