scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
  - name: b
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    count: 2
    placement: {line: {origin_m: [0, 0, 5], spacing_m: 10}}
    mission: {type: follow, leader: a, offset_m: [-10, 0, 0]}
