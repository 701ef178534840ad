vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules:
  - remus_nose
  - name: short
    kind: middle
    mass: 5
    length: -0.3
    d: 0.191
  - remus_tail
