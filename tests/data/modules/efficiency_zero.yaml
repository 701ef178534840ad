# Refused: an efficiency of 0 would make the electrical power P_shaft / 0.
catalogue: bad_efficiency_zero
source: "shoal test data"
modules:
  - name: prop_bad
    kind: propeller
    mass: 0.45
    diameter: 0.15
    wake_fraction: 0.2
    kt: [0.4, -0.3, -0.1]
    kq: [0.06, -0.04, -0.01]
    max_rpm: 1500
    tau: 0.2
    drive_efficiency: 0
