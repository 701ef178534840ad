vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle, remus_tail, remus_prop]
k_cff: 10
