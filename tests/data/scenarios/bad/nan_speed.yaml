scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/starfish_ctd.yaml
    mission: {type: waypoints, waypoints: [[10, 0]], speed_m_s: .nan}
