# Guidance: a square of four waypoints 30 m apart at 5 m depth, LOS steering (10 m lookahead,
# 3 m acceptance radius), LQR on every loop.
# Run: shoal control scenarios/control/square_lqr.yaml --plot square.png
name: square_lqr
experiment: square
vehicle: ../../vehicle/starfish_ctd.yaml
scheme: lqr
duration: 300
initial: {u: 1.5, z: 0, psi: 0, rpm: trim}
waypoints:
  lookahead: 10    # m
  accept: 3        # m
  speed: 1.5       # m/s
  timeout: 300     # s
  points:
    - {x: 30, y: 0, depth: 5}
    - {x: 30, y: 30}
    - {x: 0, y: 30}
    - {x: 0, y: 0}
