# A vehicle placed 70 m deep under the 60 m demo seabed (world/data/demo.yaml), told to survey at
# 8 m altitude (tests/scenarios/test_start_inside.c): the start is refused at load. A variant
# puts it inside the wreck (the demo's box at (-40, -40, 57)); another above the sea surface.
scenario: start_in_seabed
duration_s: 600
world: ../../../world/data/demo.yaml
groups:
  - name: inside
    vehicle: ../../../vehicle/starfish_ctd.yaml
    placement: {at: [0, 20, 70]}
    mission:
      type: survey
      polygon_m: [[-80, -80], [80, -80], [80, 80], [-80, 80]]
      swath_m: 40
      altitude_m: 8
