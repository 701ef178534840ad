scenario: bad
duration_s: 10
duraton_s: 5
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
