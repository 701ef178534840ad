scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    placement: {at: [0, 0, 5], line: {origin_m: [0, 0, 5], spacing_m: 10}}
