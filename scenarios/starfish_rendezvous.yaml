# Rendezvous: five StarFish-style AUVs, scattered over 1 km x 1 km after their missions, meet at
# a recovery point by t = 900 s, each adjusting its speed to arrive on time (speed = distance /
# time left, between 0.5 and 2.5 m/s), stacked 2 m apart in depth. NED metres. Keys:
# scenarios/README.md.
scenario: starfish_rendezvous
description: "five AUVs meet at a recovery point by 900 s, each pacing itself"
seed: 12
duration_s: 1000
world:
  resolution_m: 2.0
  seabed:
    procedural:
      extent_m: [-600, 600, -600, 600]
      depth_m: 70
      bumps: {count: 40, height_m: 4, radius_m: 40, seed: 4}
groups:
  - name: team
    vehicles: [../vehicle/starfish_sonar.yaml, ../vehicle/starfish_sidescan.yaml,
               ../vehicle/starfish_ctd.yaml, ../vehicle/starfish_long.yaml,
               ../vehicle/starfish_modem.yaml]
    placement: {random: {box_m: [-500, 500, -500, 500], depth_m: 15, min_separation_m: 150, seed: 21}}
    mission:
      type: rendezvous
      point_m: [40, -30]
      time_s: 900
      depth_m: 10
      depth_step_m: 2
      accept_m: 3
      speed_min_m_s: 0.5
      speed_max_m_s: 2.5
