# Cooperative navigation (`shoal run scenarios/starfish_coop_nav.yaml`): three teams of two
# modem-section StarFish AUVs each survey 400 m x 160 m at 10 m depth over a 70 m deep seabed,
# 60 m above it: beyond their DVL's 50 m bottom-lock range, so they dead-reckon on its water
# track while a 0.1 m/s current sets them east, which water track cannot see. A surface vehicle
# (kind: surface: a StarFish held at z = 0 and level, GPS always) runs north and south between the
# first two areas and broadcasts its estimate and covariance every 5 s.
#   survey       fuses the one-way-travel-time range of each broadcast on arrival
#                (navigation: ekf, aiding: [gps, ranging]) and so learns the current;
#   survey_usbl  is measured by the surface vehicle's USBL head in each of its slots and fuses
#                the fix relayed to it over the same acoustic channel (aiding: [gps, usbl]);
#   survey_dr    has neither (aiding: [gps]; the GPS never fixes at 10 m): its lanes drift
#                0.1 m/s x the time on them east of where they were planned and the true track
#                leaves holes.
# One run shows all three side by side: tracks.png draws each true track solid and its
# estimate dashed; summary.json gives coverage_pct (true tracks) beside coverage_estimated_pct
# (what the vehicles believe they covered) per team, and each vehicle's navigation error, range
# and USBL fixes. ~2 s of wall time.
# NED: x north, y east, z down (depth), metres; angles in degrees. Keys: scenarios/README.md.
scenario: starfish_coop_nav
description: "three AUV teams on water track in a cross current: ranging to a GPS surface vehicle, its USBL fixes, neither"
seed: 15
duration_s: 1100
dt_s: 0.01
guidance_rate_hz: 10
world:
  resolution_m: 2.0
  seabed:
    procedural:
      extent_m: [-200, 600, -500, 600]
      depth_m: 70
  current:
    uniform_m_s: [0.0, 0.1, 0.0]     # 0.1 m/s east, across the north-south lanes
comms:
  period_s: 5
  range_m: 2000
  loss: 0
output:
  log_rate_hz: 1
groups:
  - name: survey
    vehicle: ../vehicle/starfish_modem.yaml
    count: 2
    placement: {line: {origin_m: [-30, 10, 5], spacing_m: 80, bearing_deg: 90}}
    speed_m_s: 1.5
    control: {scheme: lqr}
    navigation: {mode: ekf, aiding: [gps, ranging]}
    mission:
      type: survey
      polygon_m: [[0, 0], [400, 0], [400, 160], [0, 160]]
      swath_m: 40
      overlap: 0.1
      depth_m: 10
      run_in_m: 20
  - name: survey_usbl
    vehicle: ../vehicle/starfish_modem.yaml
    count: 2
    placement: {line: {origin_m: [-30, 290, 5], spacing_m: 80, bearing_deg: 90}}
    speed_m_s: 1.5
    control: {scheme: lqr}
    navigation: {mode: ekf, aiding: [gps, usbl]}
    mission:
      type: survey
      polygon_m: [[0, 280], [400, 280], [400, 440], [0, 440]]
      swath_m: 40
      overlap: 0.1
      depth_m: 10
      run_in_m: 20
  - name: survey_dr
    vehicle: ../vehicle/starfish_modem.yaml
    count: 2
    placement: {line: {origin_m: [-30, -390, 5], spacing_m: 80, bearing_deg: 90}}
    speed_m_s: 1.5
    control: {scheme: lqr}
    navigation: {mode: ekf, aiding: [gps]}
    mission:
      type: survey
      polygon_m: [[0, -400], [400, -400], [400, -240], [0, -240]]
      swath_m: 40
      overlap: 0.1
      depth_m: 10
      run_in_m: 20
  - name: boat
    kind: surface
    vehicle: ../vehicle/starfish_modem.yaml
    placement: {at: [0, 220, 0]}
    speed_m_s: 1.0
    mission:
      type: legs
      legs:
        - {duration_s: 300, speed_m_s: 1.0, depth_m: 0, heading_deg: 0}
        - {duration_s: 300, speed_m_s: 1.0, depth_m: 0, heading_deg: 180}
        - {duration_s: 300, speed_m_s: 1.0, depth_m: 0, heading_deg: 0}
        - {duration_s: 200, speed_m_s: 1.0, depth_m: 0, heading_deg: 180}
