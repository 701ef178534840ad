# A benchmark: 1 000 000 mixed StarFish-style AUVs (five configurations, 200 000 of each) in 1000
# parallel lanes 8 m apart, the configurations interleaved lane by lane (each group's grid is
# offset 8 m east on a 40 m spacing), 1000 rows 10 m apart; each vehicle runs 2 km north along
# its lane, steps 15 m east and comes back, at 25 m depth over a coarse bumpy seabed 120 m down.
# --max-vehicles N keeps the first rows of each group (N = 100 000: 100 rows, 1 km).
# Everything a scenario does happens for every vehicle: world queries, guidance, the fleet's
# control and RK4. CI only loads it and runs a few seconds of a smaller count:
#   shoal run scenarios/large_fleet.yaml --max-vehicles 500 --duration 5 --no-plots
# NED metres. Keys: scenarios/README.md.
scenario: large_fleet
description: "1 000 000 mixed AUVs in lanes, for benchmarks"
seed: 1
duration_s: 60
guidance_rate_hz: 1
control_rate_hz: 10        # autopilot at 10 Hz (RK4 at 100 Hz): the control step dominates the cost
world:
  resolution_m: 16.0
  thickness_m: 16.0
  seabed:
    procedural:
      extent_m: [-300, 12500, -300, 8300]
      depth_m: 120
      bumps: {count: 200, height_m: 6, radius_m: 200, seed: 2}
output:
  log_rate_hz: 0.1
  log_vehicles: 200
  plot_vehicles: 20
groups:
  - name: sonar
    vehicle: ../vehicle/starfish_sonar.yaml
    count: 200000
    placement: {grid: {origin_m: [0, 0, 25], spacing_m: [10, 40], columns: 200}}
    mission: {type: waypoints, relative: true, waypoints: [[2000, 0], [2000, 15], [0, 15]], depth_m: 25}
  - name: sidescan
    vehicle: ../vehicle/starfish_sidescan.yaml
    count: 200000
    placement: {grid: {origin_m: [0, 8, 25], spacing_m: [10, 40], columns: 200}}
    mission: {type: waypoints, relative: true, waypoints: [[2000, 0], [2000, 15], [0, 15]], depth_m: 25}
  - name: ctd
    vehicle: ../vehicle/starfish_ctd.yaml
    count: 200000
    placement: {grid: {origin_m: [0, 16, 25], spacing_m: [10, 40], columns: 200}}
    mission: {type: waypoints, relative: true, waypoints: [[2000, 0], [2000, 15], [0, 15]], depth_m: 25}
  - name: long
    vehicle: ../vehicle/starfish_long.yaml
    count: 200000
    placement: {grid: {origin_m: [0, 24, 25], spacing_m: [10, 40], columns: 200}}
    mission: {type: waypoints, relative: true, waypoints: [[2000, 0], [2000, 15], [0, 15]], depth_m: 25}
  - name: modem
    vehicle: ../vehicle/starfish_modem.yaml
    count: 200000
    placement: {grid: {origin_m: [0, 32, 25], spacing_m: [10, 40], columns: 200}}
    mission: {type: waypoints, relative: true, waypoints: [[2000, 0], [2000, 15], [0, 15]], depth_m: 25}
