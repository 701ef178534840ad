# The default scenario (`shoal run scenarios/starfish_survey.yaml`): five differently configured
# StarFish-style AUVs (vehicle/starfish_*.yaml: different payload sections, so different masses,
# lengths and dynamics) survey a 500 m x 300 m area over a bumpy seabed with a wreck on it.
#   survey     side-scan and CTD vehicles share the west 180 m in lanes, following the seabed
#              at 8 m altitude (they climb over the wreck)
#   formation  the sonar-nose leader sweeps the east 120 m in one pass at 20 m depth with the
#              long-endurance and modem vehicles in formation behind it, one on each side; the
#              three swaths together cover the band (the followers know the leader only from its
#              acoustic broadcasts)
# NED: x north, y east, z down (depth), metres; angles in degrees. Keys: scenarios/README.md.
scenario: starfish_survey
description: "five StarFish-style AUVs survey 500 m x 300 m: two share lanes, three fly a formation"
seed: 2024
duration_s: 1500
dt_s: 0.01
guidance_rate_hz: 10
origin: {lat_deg: 1.2, lon_deg: 103.8, alt_m: 0}   # NED (0, 0) on the globe: the Singapore Strait
world:
  resolution_m: 1.0
  seabed:
    procedural:
      extent_m: [-150, 650, -150, 450]
      depth_m: 42
      slope: [0.01, 0.006]                  # deepening to the north-east
      bumps: {count: 60, height_m: 2.5, radius_m: 18, seed: 11}
  obstacles:
    - box: {center_m: [260, 95, 43], size_m: [36, 9, 6], yaw_deg: 30}   # a wreck, 6 m tall
  current:
    uniform_m_s: [0.05, 0.03, 0.0]
comms:
  period_s: 2
  range_m: 1500
  loss: 0.1
output:
  log_rate_hz: 1
groups:
  - name: survey
    vehicles: [../vehicle/starfish_sidescan.yaml, ../vehicle/starfish_ctd.yaml]
    placement: {line: {origin_m: [-60, 20, 3], spacing_m: 80, bearing_deg: 90}}
    speed_m_s: 1.5
    control: {scheme: lqr}
    mission:
      type: survey
      polygon_m: [[0, 0], [500, 0], [500, 180], [0, 180]]
      swath_m: 40
      overlap: 0.1
      altitude_m: 8
      run_in_m: 25
  - name: lead
    vehicle: ../vehicle/starfish_sonar.yaml
    placement: {at: [-70, 240, 20]}
    mission:
      type: survey
      polygon_m: [[0, 180], [500, 180], [500, 300], [0, 300]]
      swath_m: 120          # the formation's pass: one lane down the middle of the band
      sensor_swath_m: 44    # what the leader's own sonar covers
      depth_m: 20
      run_in_m: 45          # the followers trail 25 m: the leader runs on until they are through
  - name: port
    vehicle: ../vehicle/starfish_long.yaml
    placement: {at: [-95, 202, 20]}
    mission:
      type: follow
      leader: lead
      offset_m: [-25, -38, 0]   # 25 m behind, 38 m to port of the leader
      swath_m: 44
      settle_s: 60
  - name: starboard
    vehicle: ../vehicle/starfish_modem.yaml
    placement: {at: [-95, 278, 20]}
    mission:
      type: follow
      leader: lead
      offset_m: [-25, 38, 0]
      swath_m: 44
      settle_s: 60
