# Two shards of more than 1 024 vehicles each for tests/scenarios/test_shard_batch.c: as
# `--shard 0/2` the leader and 1 099 idle vehicles (lanes 0-1099), as `--shard 1/2` a follower
# of that leader and 1 099 more idle vehicles (lanes 1100-2199). Shard 0 sends its states in batch
# mode (VehicleStateArrays chunks: more than 1 024 lanes) and needs nothing of shard 1, so it runs
# ahead of shard 1 as far as the exchange lets it.
scenario: shard_batch
seed: 5
duration_s: 40
comms: {period_s: 2, range_m: 5000, loss: 0.0}
groups:
  - name: lead
    vehicle: ../../../vehicle/starfish_sonar.yaml
    placement: {at: [0, 0, 10]}
    mission: {type: waypoints, waypoints: [[700, 0]], depth_m: 10}
  - name: idle
    vehicle: ../../../vehicle/starfish_ctd.yaml
    count: 1099
    placement: {grid: {origin_m: [-500, 100, 20], spacing_m: [10, 10], columns: 40}}
  - name: wing
    vehicle: ../../../vehicle/starfish_long.yaml
    placement: {at: [-45, -35, 10]}
    mission: {type: follow, leader: lead, offset_m: [[-20, -20, 0]], settle_s: 20}
  - name: idle2
    vehicle: ../../../vehicle/starfish_ctd.yaml
    count: 1099
    placement: {grid: {origin_m: [-500, -600, 20], spacing_m: [10, 10], columns: 40}}
