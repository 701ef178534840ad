# Rendezvous for tests/scenarios/test_rendezvous.c: three vehicles 100-260 m from the point meet
# there by t = 240 s, each pacing itself (speed = distance / time left, 0.5-2.5 m/s), stacked 2 m
# apart in depth; arrival inside 3 m of the point.
scenario: rendezvous_small
seed: 11
duration_s: 300
groups:
  - name: team
    vehicles: [../../../vehicle/starfish_ctd.yaml, ../../../vehicle/starfish_long.yaml,
               ../../../vehicle/starfish_modem.yaml]
    placement: {random: {box_m: [-200, 200, -200, 200], depth_m: 8, min_separation_m: 80, seed: 11}}
    mission: {type: rendezvous, point_m: [50, 50], time_s: 240, depth_m: 10, depth_step_m: 2,
              accept_m: 3}
