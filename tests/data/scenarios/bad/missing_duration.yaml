scenario: bad
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
