# A leader that navigates (EKF, ranging to a GPS surface vehicle) and a follower on the truth, for
# tests/scenarios/test_shard_nav.c: as three shards, the follower's shard (2) needs the leader
# (0), and, because the leader's broadcasts carry an estimate that moves with every range it
# fuses, the surface vehicle (1) the leader hears too: without it shard 2's replica of the
# leader would fuse other ranges than the leader does and tell the follower other estimates.
# Open water 70 m deep (beyond the DVL's 50 m: water track), a 0.1 m/s current east.
scenario: shard_nav_follow
seed: 15
duration_s: 200
dt_s: 0.01
guidance_rate_hz: 10
world:
  resolution_m: 2.0
  seabed:
    procedural:
      extent_m: [-200, 600, -200, 500]
      depth_m: 70
  current:
    uniform_m_s: [0.0, 0.1, 0.0]
comms: {period_s: 1, range_m: 2000, loss: 0.0}
groups:
  - name: lead
    vehicle: ../../../vehicle/starfish_modem.yaml
    placement: {at: [0, 0, 10]}
    speed_m_s: 1.5
    navigation: {mode: ekf, aiding: [ranging]}
    mission: {type: waypoints, waypoints: [[400, 0]], depth_m: 10}
  - name: wing
    vehicle: ../../../vehicle/starfish_long.yaml
    placement: {at: [-45, -35, 10]}
    mission:
      type: follow
      leader: lead
      offset_m: [[-20, -20, 0]]
      settle_s: 60
  - name: boat
    kind: surface
    vehicle: ../../../vehicle/starfish_modem.yaml
    placement: {at: [0, 400, 0]}
    speed_m_s: 1.0
    mission:
      type: legs
      legs:
        - {duration_s: 400, speed_m_s: 1.0, depth_m: 0, heading_deg: 0}
