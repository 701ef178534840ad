scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    mission: {type: survey, swath_m: 30, polygon_m: [[0, 0], [100, 0], [100, 100]
