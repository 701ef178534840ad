# A 0.3 m section between the 0.2 m StarFish modules, joined by two tapered middles (d_aft):
# every joint meets, so it assembles.
vehicle: tapered
catalogue: ../../../modules/catalogue/starfish.yaml
modules:
  - nose_plain
  - {name: cone_out, kind: middle, mass: 5.05, length: 0.1, d: 0.2, d_aft: 0.3}
  - {name: fat_section, kind: middle, mass: 21.65, length: 0.3, d: 0.3}
  - {name: cone_in, kind: middle, mass: 5.05, length: 0.1, d: 0.3, d_aft: 0.2}
  - battery
  - tail_finned
  - prop_starfish
