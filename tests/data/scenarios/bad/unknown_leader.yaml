scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
  - name: b
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    mission: {type: follow, leader: c, offset_m: [-10, 0, 0]}
