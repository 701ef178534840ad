scenario: bad
duration_s: 10
world: {resolution_m: 0}
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
