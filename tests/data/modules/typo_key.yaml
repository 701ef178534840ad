# Refused: a middle has no 'diameter' (its key is 'd'); typos must not pass silently.
catalogue: bad_typo
source: "shoal test data"
modules:
  - name: typo_middle
    kind: middle
    mass: 9.6
    length: 0.3
    diameter: 0.2
