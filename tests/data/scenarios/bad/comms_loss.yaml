scenario: bad
duration_s: 10
comms: {period_s: 2, loss: 1.5}
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
