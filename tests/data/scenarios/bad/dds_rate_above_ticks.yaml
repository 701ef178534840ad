scenario: bad
duration_s: 10
guidance_rate_hz: 1
output: {dds: {enabled: true, rate_hz: 10}}
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
