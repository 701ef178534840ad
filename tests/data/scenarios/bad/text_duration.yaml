scenario: bad
duration_s: ten
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
