# test_world_file: the bathymetry of small.asc (depths) at 0.5 m, a layered current.
resolution_m: 0.5
seabed:
  grid: small.asc
  values: depth
current:
  layers:
    - {depth_m: 0, velocity_m_s: [0.6, 0, 0]}
    - {depth_m: 20, velocity_m_s: [0.2, 0.1, 0]}
