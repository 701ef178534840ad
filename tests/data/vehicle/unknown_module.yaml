vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_midle, remus_tail, remus_prop]
