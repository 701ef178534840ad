vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle]
