# A 300 m x 200 m survey over the 200 m x 200 m demo seabed (world/data/demo.yaml: x and y in
# [-100, 100]): the polygon reaches x = 200, so the third of it north of x = 100 has no seabed
# (tests/scenarios/test_off_seabed.c). At 25 m depth: the demo's seamount tops out near 35 m.
# Lanes: swath 100 m, overlap 0.1 -> spacing at most 90 m across 200 m: ceil((200 - 100) / 90)
# + 1 = 3 lanes (plan.c), 300 m plus a 20 m run-in at each end.
scenario: off_seabed_survey
duration_s: 1200
world: ../../../world/data/demo.yaml
groups:
  - name: wide
    vehicle: ../../../vehicle/starfish_ctd.yaml
    count: 2
    placement: {line: {origin_m: [-125, -40, 5], spacing_m: 80, bearing_deg: 90}}
    mission:
      type: survey
      polygon_m: [[-100, -100], [200, -100], [200, 100], [-100, 100]]
      swath_m: 100
      depth_m: 25
