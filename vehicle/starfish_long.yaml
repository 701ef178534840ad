# A StarFish-style vehicle from modules/catalogue/starfish.yaml: long endurance: two batteries, CTD and side-scan payloads.
# Everything is computed from the modules (vehicle/MODEL.md §3–§9); no measured overrides.
vehicle: starfish_long
description: "long endurance: two batteries, CTD and side-scan payloads"
catalogue: ../modules/catalogue/starfish.yaml
modules: [nose_plain, nav_dvl, battery, battery, ctd_payload, sidescan_payload, tail_finned, prop_starfish]
water_density: 1030      # kg/m^3
k_cf: 10                 # crossflow calibration (vehicle/MODEL.md §5)
