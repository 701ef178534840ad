vehicle: v
catalogue: ../../../modules/catalogue/starfish.yaml
modules:
  - nose_plain
  - {name: fat_section, kind: middle, mass: 20, length: 0.3, d: 0.3}
  - battery
  - tail_finned
  - prop_starfish
