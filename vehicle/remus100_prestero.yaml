# REMUS 100 as Prestero's simulator ran it: his printed coefficient set, exactly the table of
# Appendix B (T. Prestero, "Verification of a six-degree of freedom simulation model for the REMUS
# autonomous underwater vehicle", S.M. thesis, MIT/WHOI, 2001), and his measured mass properties.
# The modules give only the geometry (fin post, limits) and the propeller (X_prop, K_prop at
# 1500 rpm); every coefficient below overrides the computed one and is marked in the report.
# The printed set is not self-consistent (hand adjustments; see vehicle/MODEL.md §5 and the README's REMUS table): that is
# the point of running it as printed.
vehicle: remus100_prestero
description: "REMUS 100 with Prestero's printed coefficients (Appendix B)"
catalogue: ../modules/catalogue/remus100.yaml
modules: [remus_nose, remus_middle, remus_tail, remus_prop]
water_density: 1030
mass_properties:
  weight: 299            # N
  buoyancy: 306          # N
  cb_station: 0.611      # m aft of the nose
  cg: [0, 0, 0.0196]     # m
  inertia: [0.177, 3.45, 3.45]   # kg m^2
coefficients:            # SI, per radian
  Xuu: -1.62             # kg/m
  Xudot: -0.930          # kg
  Xwq: -35.5             # kg
  Xqq: -1.93             # kg m
  Xvr: 35.5              # kg
  Xrr: -1.93             # kg m
  Yvv: -1310             # kg/m
  Yrr: 0.632             # kg m
  Yuv: -28.6             # kg/m
  Yvdot: -35.5           # kg
  Yrdot: 1.93            # kg m
  Yur: 5.22              # kg
  Ywp: 35.5              # kg
  Ypq: 1.93              # kg m
  Yuudr: 9.64            # kg/m
  Zww: -131              # kg/m
  Zqq: -0.632            # kg m
  Zuw: -28.6             # kg/m
  Zwdot: -35.5           # kg
  Zqdot: -1.93           # kg m
  Zuq: -5.22             # kg
  Zvp: -35.5             # kg
  Zrp: 1.93              # kg m
  Zuuds: -9.64           # kg/m
  Kpp: -0.130            # kg m^2
  Kpdot: -0.0704         # kg m^2
  Mww: 3.18              # kg
  Mqq: -188              # kg m^2
  Muw: 24.0              # kg
  Mwdot: -1.93           # kg m
  Mqdot: -4.88           # kg m^2
  Muq: -2.00             # kg m
  Mvp: -1.93             # kg m
  Mrp: 4.86              # kg m^2
  Muuds: -6.15           # kg
  Nvv: -3.18             # kg
  Nrr: -94.0             # kg m^2
  Nuv: -24.0             # kg
  Nvdot: 1.93            # kg m
  Nrdot: -4.88           # kg m^2
  Nur: -2.00             # kg m
  Nwp: -1.93             # kg m
  Npq: -4.86             # kg m^2
  Nuudr: -6.15           # kg
