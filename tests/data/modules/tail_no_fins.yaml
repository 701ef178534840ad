# Refused: a tail without fins makes no vehicle.
catalogue: bad_tail
source: "shoal test data"
modules:
  - name: bare_tail
    kind: tail
    mass: 7
    c: 0.45
    c_off: 0.045
    theta_t_deg: 20
    d: 0.2
