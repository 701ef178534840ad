vehicle: v
catalogue: ../../../modules/catalogue/remus100.yaml
k_cf: 10
