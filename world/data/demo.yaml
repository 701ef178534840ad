# A small demonstration seabed for `shoal world build world/data/demo.yaml -o demo.bt`:
# 200 m x 200 m at 1 m, a gentle slope with seeded bumps, a seamount, a trench, and on top a
# wreck-like box, a pipeline and an arch a vehicle can pass under. NED: x north, y east, z down.
resolution_m: 1.0
thickness_m: 2.0          # seabed filled this far below its surface
altitude_margin_m: 3.0    # as a .bt: nearer the seabed than this, altitude comes from the ray
seabed:
  procedural:
    extent_m: [-100, 100, -100, 100]   # x_min, x_max, y_min, y_max
    depth_m: 60                        # at the origin
    slope: [0.02, -0.01]               # d depth / dx, d depth / dy
    bumps: {count: 40, height_m: 1.5, radius_m: 10, seed: 2024}
    seamounts:
      - {x_m: 40, y_m: -30, height_m: 25, radius_m: 15}
    trenches:
      - {from_m: [-90, 50], to_m: [90, 70], depth_m: 8, width_m: 6}
obstacles:
  - box: {center_m: [-40, -40, 57], size_m: [30, 8, 6], yaw_deg: 35}       # a wreck
  - cylinder: {from_m: [-100, 0, 59], to_m: [100, 10, 61], radius_m: 0.6}  # a pipeline
  - arch: {center_m: [0, -60, 54], size_m: [12, 16, 14], hole_m: [8, 9], yaw_deg: 0}
current:
  layers:
    - {depth_m: 0, velocity_m_s: [0.4, 0.1, 0.0]}
    - {depth_m: 30, velocity_m_s: [0.2, 0.05, 0.0]}
    - {depth_m: 70, velocity_m_s: [0.05, 0.0, 0.0]}
