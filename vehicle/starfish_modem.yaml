# A StarFish-style vehicle from modules/catalogue/starfish.yaml: communications relay: navigation, acoustic modem, battery.
# Everything is computed from the modules (vehicle/MODEL.md §3–§9); no measured overrides.
vehicle: starfish_modem
description: "communications relay: navigation, acoustic modem, battery"
catalogue: ../modules/catalogue/starfish.yaml
modules: [nose_plain, nav_dvl, acoustic_modem, battery, tail_finned, prop_starfish]
water_density: 1030      # kg/m^3
k_cf: 10                 # crossflow calibration (vehicle/MODEL.md §5)
