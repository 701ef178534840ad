# Area search: four StarFish-style AUVs spread over a 600 m x 400 m area and sweep it in parallel
# lanes until one of them has a lost instrument (a point on the seabed) within its forward-looking
# sonar's range; it reports it in its next acoustic broadcast and the others, on hearing it, end
# their sweeps. NED metres, degrees. Keys: scenarios/README.md.
scenario: starfish_search
description: "four AUVs sweep 600 m x 400 m for a lost instrument and share the find acoustically"
seed: 5
duration_s: 1800
world:
  resolution_m: 1.0
  seabed:
    procedural:
      extent_m: [-150, 750, -150, 550]
      depth_m: 55
      slope: [0.0, -0.01]
      bumps: {count: 50, height_m: 3, radius_m: 25, seed: 77}
      seamounts:
        - {x_m: 150, y_m: 300, height_m: 18, radius_m: 30}
comms:
  period_s: 4
  range_m: 1200
  loss: 0.2
groups:
  - name: searchers
    vehicles: [../vehicle/starfish_sonar.yaml, ../vehicle/starfish_sidescan.yaml,
               ../vehicle/starfish_ctd.yaml, ../vehicle/starfish_modem.yaml]
    placement: {random: {box_m: [-120, -40, 0, 400], depth_m: 5, min_separation_m: 60, seed: 9}}
    mission:
      type: search
      polygon_m: [[0, 0], [600, 0], [600, 400], [0, 400]]
      target_m: [430, 310, 54]      # on the seabed
      sensor_range_m: 45            # forward-looking sonar reach (3-D distance to the target)
      altitude_m: 12
      overlap: 0.1
