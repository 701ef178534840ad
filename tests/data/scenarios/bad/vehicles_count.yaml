scenario: bad
duration_s: 10
groups:
  - name: a
    vehicles: [../../../../vehicle/starfish_ctd.yaml, ../../../../vehicle/starfish_long.yaml]
    count: 3
