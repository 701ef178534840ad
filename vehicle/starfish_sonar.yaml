# A StarFish-style vehicle from modules/catalogue/starfish.yaml: obstacle-aware leader: sonar nose, navigation, battery, acoustic modem.
# Everything is computed from the modules (vehicle/MODEL.md §3–§9); no measured overrides.
vehicle: starfish_sonar
description: "obstacle-aware leader: sonar nose, navigation, battery, acoustic modem"
catalogue: ../modules/catalogue/starfish.yaml
modules: [nose_sonar, nav_dvl, battery, acoustic_modem, tail_finned, prop_starfish]
water_density: 1030      # kg/m^3
k_cf: 10                 # crossflow calibration (vehicle/MODEL.md §5)
