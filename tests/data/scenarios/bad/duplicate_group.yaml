scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
