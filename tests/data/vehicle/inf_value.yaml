vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules:
  - remus_nose
  - {name: wide, kind: middle, mass: 5, length: 0.3, d: .inf}
  - remus_tail
