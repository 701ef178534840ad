# Refused: a battery section without its capacity.
catalogue: bad_battery
source: "shoal test data"
modules:
  - name: battery_empty
    kind: middle
    mass: 12.85
    length: 0.40
    d: 0.2
    battery:
      usable_fraction: 0.8
