# A 300 m leg north and back south at 10 m in a uniform 0.4 m/s current toward the north, LQR on
# every loop. The speed setpoint is through the water: 1.5 m/s through the water both ways, so
# 1.9 m/s over ground going north and 1.1 m/s coming back, at the still-water thrust (3.9 N).
# Run: shoal control scenarios/control/current_lqr.yaml -o run.csv   (u in the CSV is over
# ground; the speed metrics are through the water)
name: current_lqr
experiment: current
vehicle: ../../vehicle/starfish_ctd.yaml
scheme: lqr
duration: 900
current: [0.4, 0, 0]     # m/s north, east, down
initial: {u: 1.9, z: 10, psi: 0, rpm: trim}   # 1.9 m/s over ground = 1.5 through the water
waypoints:
  lookahead: 10    # m
  accept: 5        # m
  speed: 1.5       # m/s through the water
  timeout: 900     # s
  points:
    - {x: 300, y: 0, depth: 10}
    - {x: 0, y: 0}
