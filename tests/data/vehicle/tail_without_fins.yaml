vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules:
  - remus_nose
  - remus_middle
  - {name: bare_tail, kind: tail, mass: 7, c: 0.541, c_off: 0.0368, theta_t_deg: 25, d: 0.191}
