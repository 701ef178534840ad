# Refused: two modules of one name (here the second repeats a name of the file itself).
catalogue: bad_duplicate
source: "shoal test data"
water_density: 1030
modules:
  - name: dup_middle
    kind: middle
    mass: 9.6
    length: 0.3
    d: 0.2
  - kind: middle
    mass: 9.6
    length: 0.3
    name: dup_middle
    d: 0.2
