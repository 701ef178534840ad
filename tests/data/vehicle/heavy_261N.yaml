# starfish_ctd weighed 261 N more than it displaces (B - W = -261 N): a vehicle that cannot
# float, which every command that flies it must warn about.
vehicle: heavy_261N
catalogue: ../../../modules/catalogue/starfish.yaml
modules: [nose_plain, nav_dvl, battery, ctd_payload, tail_finned, prop_starfish]
mass_properties:
  weight: 678            # N
  buoyancy: 417          # N
