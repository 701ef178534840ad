vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle, remus_tail, remus_prop]
mass_properties:
  inertia: [0.1, -3.4, 3.4]
