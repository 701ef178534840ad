# REMUS 100 assembled from its modules' geometry (modules/catalogue/remus100.yaml), with the mass
# properties Prestero measured (T. Prestero, MIT/WHOI 2001, Tables 2.3-2.6) imposed over the module
# sums. Every coefficient is computed by the modular method (vehicle/MODEL.md §5–§9); compare with
# remus100_prestero.yaml, which runs Prestero's printed coefficients.
vehicle: remus100
description: "REMUS 100 from geometry (modular method), measured mass properties"
catalogue: ../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle, remus_tail, remus_prop]
water_density: 1030      # kg/m^3
k_cf: 10                 # crossflow calibration (vehicle/MODEL.md §5; Prestero's sea-trial factor)
mass_properties:
  weight: 299            # N, measured
  buoyancy: 306          # N, measured (Table A.1 prints 308)
  cb_station: 0.611      # m aft of the nose, measured
  cg: [0, 0, 0.0196]     # m relative to the CB, measured
  inertia: [0.177, 3.45, 3.45]   # kg m^2 about the CB, measured
