scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
events:
  - {time_s: 5, vehicle: a, drop: ctd_payload}
  - {time_s: 6, vehicle: a, drop: ctd_payload}
