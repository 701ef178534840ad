scenario: bad
duration_s: 10
dt_s: 0.01
guidance_rate_hz: 3
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
