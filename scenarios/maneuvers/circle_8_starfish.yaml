# (d) Turning circle of the StarFish-style survey vehicle (starfish_ctd): 8 deg rudder from
# t = 5 s at 1.5 m/s, propeller trimmed for 1.5 m/s, neutral buoyancy, 70 s.
maneuver: circle_8_starfish
description: "turning circle, 8 deg rudder"
vehicle: ../../vehicle/starfish_ctd.yaml
neutral_buoyancy: true
initial: {u: 1.5, rpm: trim}
inputs:
  - {t: 5, delta_r: 8}
duration: 70
dt: 0.01
output_interval: 0.1
