scenario: bad
duration_s: 10
output: {log_rate_hz: 1, dds: {ros2_max_vehicles: 2.5}}
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
