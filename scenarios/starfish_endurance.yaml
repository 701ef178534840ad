# An energy-limited reconfiguration decision: which StarFish-style configuration can fly this
# side-scan survey on its battery? The same 3 km x 1.7 km area (32 lanes of 60 m swath, 10 %
# overlap: 97 km of lanes, 99 km with the turns) is flown, side by side, by
#   single   vehicle/starfish_sidescan.yaml: one battery (800 Wh usable), hotel 33.5 W
#   double   vehicle/starfish_long.yaml: two batteries (1600 Wh), CTD + side-scan, hotel 37 W
# both at 1.5 m/s with a 15 % energy reserve and a recovery point at their start. From
# `shoal model` (vehicle/range_speed.png): 95 km of range at 1.5 m/s for the single-battery
# configuration, 81 km to its reserve, short of the survey; 164 km (139 km to the reserve) for the
# double. So the single-battery vehicle reaches its reserve part way, leaves the survey
# incomplete and returns to the recovery point at the surface; the double completes it. The
# summary gives each vehicle's energy (propulsion, hotel, left) and each survey's coverage.
# A run (shoal run scenarios/starfish_endurance.yaml, 24 s of wall time on one core):
#   single  reserve at 54 001 s (120 of 800 Wh left), back at the recovery point at 54 912 s after
#           81.8 km, 691 Wh used; coverage 81.2 %  -> result reserve, the survey incomplete
#   double  complete at 67 025 s after 99.6 km, 976 Wh used, 39 % left; coverage 100 %
# (mean draw 45.3 W and 52.4 W, as `shoal model`'s trim at 1.5 m/s gives: 45.4 W and 52.6 W).
# Keys: scenarios/README.md.
scenario: starfish_endurance
description: "one battery or two for a 99 km side-scan survey: the energy decides"
seed: 16
duration_s: 80000
dt_s: 0.01
guidance_rate_hz: 5
output:
  log_rate_hz: 0.02
groups:
  - name: single
    vehicle: ../vehicle/starfish_sidescan.yaml
    placement: {at: [-40, 0, 2]}
    speed_m_s: 1.5
    mission:
      type: survey
      polygon_m: [[0, 0], [3000, 0], [3000, 1700], [0, 1700]]
      swath_m: 60
      overlap: 0.1
      depth_m: 15
      energy_reserve_frac: 0.15
      recovery_m: [-40, 0]
  - name: double
    vehicle: ../vehicle/starfish_long.yaml
    placement: {at: [-40, 2500, 2]}
    speed_m_s: 1.5
    mission:
      type: survey
      polygon_m: [[0, 2500], [3000, 2500], [3000, 4200], [0, 4200]]
      swath_m: 60
      overlap: 0.1
      depth_m: 15
      energy_reserve_frac: 0.15
      recovery_m: [-40, 2500]
