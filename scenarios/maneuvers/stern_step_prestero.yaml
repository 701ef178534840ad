# (a) Prestero's stern-plane step (MIT/WHOI 2001, ch. 8): -4 deg (trailing edge up, nose up) at
# t = 2 s from u0 = 1.54 m/s on his printed REMUS with W - B = +2.26 N as in the thesis
# (W = 299 N, so B = 296.74 N). Published (read off his figure, approximate): pitch change about
# 1.0, 6.0, 15.5, 24.5 deg at 1, 2, 3, 3.8 s after the step; depth change about 0.5 m.
maneuver: stern_step_prestero
description: "Prestero's -4 deg stern-plane step at 1.54 m/s, W - B = +2.26 N"
vehicle: ../../vehicle/remus100_prestero.yaml
buoyancy: 296.74         # N
initial: {u: 1.54, phi: -5, rpm: 1500}
inputs:
  - {t: 2, delta_s: -4}
duration: 8
dt: 0.01
output_interval: 0.05
