# turn30, lqr: 30 deg turn at 1.5 m/s and 5 m (published PI: 13 deg in 5 s, ends at 26 deg; rudder <= 10 deg).
# Run: shoal control scenarios/control/turn30_lqr.yaml [-o run.csv] [--plot resp.png]
name: turn30_lqr
experiment: turn30
vehicle: ../../vehicle/starfish_ctd.yaml
scheme: lqr             # every loop: speed, depth and heading
operating_speed: 1.5     # m/s, where the LQR design is linearised
duration: 60             # s
dt: 0.01                 # s
initial: {u: 1.5, z: 5, psi: 0, rpm: trim}   # m, m/s, deg; rpm trim = the rate that holds u
setpoints:
  - {t: 0, speed: 1.5, depth: 5, heading: 30}   # m/s, m, deg
step: heading
# Published weights (vehicle/MODEL.md §10): speed Q = 10, R = 1; depth Q = I3, R = 1; heading Q = I2, R = 1.
lqr: {speed_q: 10, speed_r: 1, depth_q: [1, 1, 1], depth_r: 1, heading_q: [1, 1], heading_r: 1}
