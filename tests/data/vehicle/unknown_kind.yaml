vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules:
  - remus_nose
  - {name: stack, kind: fin_stack, mass: 1.0}
  - remus_tail
