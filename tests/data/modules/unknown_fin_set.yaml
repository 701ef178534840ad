# Refused: the tail names a fin set that no loaded catalogue defines (a typo of remus_fins).
catalogue: bad_unknown_fin_set
source: "shoal test data"
water_density: 1030
modules:
  - name: t_nose
    kind: nose
    mass: 3.5
    a: 0.191
    a_off: 0.0165
    n: 2
    d: 0.191
  - name: t_middle
    kind: middle
    mass: 18.5
    length: 0.654
    d: 0.191
  - name: t_tail
    kind: tail
    mass: 7.9
    c: 0.541
    c_off: 0.0368
    theta_t_deg: 24.98
    d: 0.191
    fins: remus_finz
