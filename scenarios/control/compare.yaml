# The published experiments (Chen Yang 2007) on the StarFish-style default vehicle, each
# scheme on every loop: one table, and with --plot one figure per experiment, schemes overlaid.
# The *_lqr_int rows add the optional LQR integrators (not in the published scheme).
# Run: shoal control scenarios/control/compare.yaml --plot out/compare.png
compare:
  - speed_pid.yaml
  - speed_lqr.yaml
  - speed_fl.yaml
  - speed_lqr_int.yaml
  - dive5_pid.yaml
  - dive5_lqr.yaml
  - dive5_fl.yaml
  - dive5_pid_published.yaml
  - dive5_lqr_int.yaml
  - turn30_pid.yaml
  - turn30_lqr.yaml
  - turn30_fl.yaml
  - turn90_pid.yaml
  - turn90_lqr.yaml
  - turn90_fl.yaml
  - turn90_pid_published.yaml
  - turn90_lqr_int.yaml
  - turn180_pid.yaml
  - turn180_lqr.yaml
  - turn180_fl.yaml
