vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_middle, remus_tail, remus_prop]
