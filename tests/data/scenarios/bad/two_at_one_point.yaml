scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    count: 2
    placement: {at: [0, 0, 5]}
