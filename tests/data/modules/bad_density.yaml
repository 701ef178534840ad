catalogue: bad_density
source: "shoal test data: refused, water density in g/cm^3 instead of kg/m^3"
water_density: 1.03
modules:
  - name: dens_middle
    kind: middle
    mass: 9.6
    length: 0.3
    d: 0.2
