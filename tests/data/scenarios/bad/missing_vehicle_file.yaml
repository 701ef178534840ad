scenario: bad
duration_s: 10
groups:
  - name: a
    vehicle: ../../../../vehicle/no_such.yaml
