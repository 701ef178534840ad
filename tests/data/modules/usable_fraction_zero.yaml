# Refused: a usable fraction is in (0, 1].
catalogue: bad_fraction
source: "shoal test data"
modules:
  - name: battery_none_usable
    kind: middle
    mass: 12.85
    length: 0.40
    d: 0.2
    battery: {capacity_wh: 1000, usable_fraction: 0}
