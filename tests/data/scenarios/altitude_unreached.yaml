# A survey commanded at 8 m altitude over the demo seabed (world/data/demo.yaml, 35-62 m deep
# inside the polygon) whose depth reference may move only 0.01 m/s: from 5 m depth the vehicle
# is at most 5 + 0.01 t m deep, so in the run's 400 s its altitude stays above 35 - 9 = 26 m,
# never within 25 % of the 8 m commanded (tests/scenarios/test_off_seabed.c): nothing of the
# area is surveyed at the altitude the swath was planned for. Lanes: swath 100 m across 160 m:
# ceil((160 - 100) / 90) + 1 = 2 (plan.c).
scenario: altitude_unreached
duration_s: 400
world: ../../../world/data/demo.yaml
groups:
  - name: high
    vehicle: ../../../vehicle/starfish_ctd.yaml
    placement: {at: [-90, -40, 5]}
    mission:
      type: survey
      polygon_m: [[-80, -80], [80, -80], [80, 80], [-80, 80]]
      swath_m: 100
      altitude_m: 8
      depth_rate_m_s: 0.01
