# starfish_ctd without its propeller: it assembles (a glide or drop test is a real study) but
# cannot make way.
vehicle: no_propeller
catalogue: ../../../modules/catalogue/starfish.yaml
modules: [nose_plain, nav_dvl, battery, ctd_payload, tail_finned]
