# Refused: NaN is no length.
catalogue: bad_nan
source: "shoal test data"
modules:
  - name: nan_middle
    kind: middle
    mass: 9.6
    d: 0.2
    length: .nan
