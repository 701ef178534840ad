vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle, remus_tail, remus_prop]
coefficients:
  Xuu: -1.6
  Yvvv: -100
