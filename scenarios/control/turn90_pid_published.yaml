# turn90, pid_published: 90 deg turn at 1.5 m/s and 5 m (published FL: 90 deg in 30 s, smooth).
# Run: shoal control scenarios/control/turn90_pid_published.yaml [-o run.csv] [--plot resp.png]
name: turn90_pid_published
experiment: turn90
vehicle: ../../vehicle/starfish_ctd.yaml
scheme: pid             # every loop: speed, depth and heading
operating_speed: 1.5     # m/s, where the LQR design is linearised
duration: 60             # s
dt: 0.01                 # s
initial: {u: 1.5, z: 5, psi: 0, rpm: trim}   # m, m/s, deg; rpm trim = the rate that holds u
setpoints:
  - {t: 0, speed: 1.5, depth: 5, heading: 90}   # m/s, m, deg
step: heading
# The published PID gains, unchanged (vehicle/MODEL.md §10): unstable integral action on this vehicle.
pid: {speed_kp: 50, speed_ki: 0, depth_kp1: -0.1, depth_kp2: 1, depth_ki2: 2, depth_kd2: 0,
      heading_kp: 1, heading_ki: 20, heading_kd: 0}
