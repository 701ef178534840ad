scenario: bad
duration_s: -3
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
