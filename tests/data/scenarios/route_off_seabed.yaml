# A route from (0, 0) to (150, 0) over the demo seabed (world/data/demo.yaml: x in [-100, 100]):
# its last 50 m of 150 m, a third, have no seabed (tests/scenarios/test_off_seabed.c).
scenario: route_off_seabed
duration_s: 120
world: ../../../world/data/demo.yaml
groups:
  - name: out
    vehicle: ../../../vehicle/starfish_ctd.yaml
    placement: {at: [0, 0, 20]}
    mission: {type: waypoints, waypoints: [[150, 0]], depth_m: 20}
