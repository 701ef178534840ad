# Collision for tests/scenarios/test_collision.c: two vehicles at 20 m depth head north over a
# 40 m deep seabed; a Gaussian seamount (height 30 m, sigma 15 m) stands at x = 150 on the first
# one's line (y = 0): its top reaches 10 m depth, so the first runs into its flank; the second, on
# y = 100, passes 6.7 sigma away where the seamount adds less than 1e-9 m.
scenario: collision_small
duration_s: 200
guidance_rate_hz: 10
world:
  resolution_m: 1.0
  seabed:
    procedural:
      extent_m: [-50, 350, -50, 150]
      depth_m: 40
      seamounts:
        - {x_m: 150, y_m: 0, height_m: 30, radius_m: 15}
groups:
  - name: into
    vehicle: ../../../vehicle/starfish_ctd.yaml
    placement: {at: [0, 0, 20]}
    mission: {type: waypoints, waypoints: [[300, 0]], depth_m: 20}
  - name: past
    vehicle: ../../../vehicle/starfish_ctd.yaml
    placement: {at: [0, 100, 20]}
    mission: {type: waypoints, waypoints: [[300, 100]], depth_m: 20}
