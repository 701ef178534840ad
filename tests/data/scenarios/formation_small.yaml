# Leader-follower formation for tests/scenarios/test_formation.c: a leader on a straight 700 m
# route at 10 m depth, two followers starting 25-30 m off their slots (slot: 20 m behind, 20 m to
# port / starboard in the leader's frame), steering only by the leader's broadcasts every 2 s.
# The test runs this file and variants of its comms line (loss 0.5; range 20 m, less than the
# team's spacing).
scenario: formation_small
seed: 3
duration_s: 300
comms: {period_s: 2, range_m: 1000, loss: 0.0}
groups:
  - name: lead
    vehicle: ../../../vehicle/starfish_sonar.yaml
    placement: {at: [0, 0, 10]}
    mission: {type: waypoints, waypoints: [[700, 0]], depth_m: 10}
  - name: wing
    vehicle: ../../../vehicle/starfish_long.yaml
    count: 2
    placement: {line: {origin_m: [-45, -35, 10], spacing_m: 60, bearing_deg: 90}}
    mission:
      type: follow
      leader: lead
      offset_m: [[-20, -20, 0], [-20, 20, 0]]
      settle_s: 60
