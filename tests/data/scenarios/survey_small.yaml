# Two StarFish survey a 200 m x 120 m rectangle over a coarse (2 m) procedural seabed: the survey
# test's scenario. Lanes: swath 30 m, overlap 0.1 -> spacing at most 27 m; the polygon is 120 m
# across, so ceil((120 - 30) / 27) + 1 = 5 lanes at 22.5 m (plan.c), split 2 + 3 by length.
scenario: survey_small
description: "two vehicles survey 200 m x 120 m (tests/scenarios/test_survey.c)"
seed: 7
duration_s: 900
guidance_rate_hz: 5
world:
  resolution_m: 2.0
  seabed:
    procedural:
      extent_m: [-100, 300, -100, 250]
      depth_m: 40
      bumps: {count: 10, height_m: 2, radius_m: 15, seed: 3}
groups:
  - name: lawn
    vehicle: ../../../vehicle/starfish_ctd.yaml
    count: 2
    placement: {line: {origin_m: [-30, 0, 5], spacing_m: 30, bearing_deg: 90}}
    mission:
      type: survey
      polygon_m: [[0, 0], [200, 0], [200, 120], [0, 120]]
      swath_m: 30
      depth_m: 10
