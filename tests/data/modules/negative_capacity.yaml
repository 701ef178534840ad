# Refused: a battery's capacity must be > 0 Wh.
catalogue: bad_capacity
source: "shoal test data"
modules:
  - name: battery_neg
    kind: middle
    mass: 12.85
    length: 0.40
    d: 0.2
    battery:
      capacity_wh: -1000
      usable_fraction: 0.8
