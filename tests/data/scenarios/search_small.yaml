# Area search for tests/scenarios/test_search.c: three vehicles sweep a 300 m x 300 m area in
# lanes 54 m apart (2 x 30 m range, 10 % overlap) until one has the target within 30 m, then
# report it in their broadcasts (every 5 s, no loss). The target sits under the third lane.
scenario: search_small
seed: 4
duration_s: 900
guidance_rate_hz: 5
comms: {period_s: 5, range_m: 1500, loss: 0.0}
groups:
  - name: team
    vehicle: ../../../vehicle/starfish_sidescan.yaml
    count: 3
    placement: {line: {origin_m: [-20, 0, 5], spacing_m: 100, bearing_deg: 90}}
    mission: {type: search, polygon_m: [[0, 0], [300, 0], [300, 300], [0, 300]],
              target_m: [220, 170, 25], sensor_range_m: 30, depth_m: 15}
