scenario: bad
duration_s: 10
output: {log_rate_hz: 1, dds: {ros2: yes_please}}
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
