# Leader + one follower for tests/scenarios/test_shard.c: formation_small.yaml with a single
# follower (slot 20 m behind, 20 m to port), so `--shard 0/2` holds the leader and `--shard 1/2`
# the follower, which then hears the leader only through states that came over DDS.
scenario: formation_shard
seed: 3
duration_s: 120
comms: {period_s: 2, range_m: 1000, loss: 0.0}
groups:
  - name: lead
    vehicle: ../../../vehicle/starfish_sonar.yaml
    placement: {at: [0, 0, 10]}
    mission: {type: waypoints, waypoints: [[700, 0]], depth_m: 10}
  - name: wing
    vehicle: ../../../vehicle/starfish_long.yaml
    placement: {at: [-45, -35, 10]}
    mission:
      type: follow
      leader: lead
      offset_m: [[-20, -20, 0]]
      settle_s: 60
