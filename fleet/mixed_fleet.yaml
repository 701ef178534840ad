# A mixed fleet of the five StarFish-style configurations (vehicle/starfish_*.yaml): every key a
# fleet file may hold, with its unit and default. Run it with
#   shoal fleet fleet/mixed_fleet.yaml [--duration S] [--threads N] [-o log.csv]
# Angles are degrees here, radians inside; every key says its unit, positions are NED (north
# first). Paths are relative to this file.
fleet: mixed_fleet
description: "five StarFish configurations, three control schemes, schedules and waypoints"
dt_s: 0.01            # s, RK4 step (default 0.01)
duration_s: 120       # s, how long `shoal fleet` runs (default 60)
control_every: 1      # guidance and control every k steps, commands held in between (default 1)
threads: 0            # OpenMP threads; 0 = OMP_NUM_THREADS or all cores (default 0)
block: 64             # vehicles per block, a multiple of 8 (default 64)
isa: auto             # auto | sse2 | avx2 | avx512: the dynamics kernel (default auto)
log:
  every_s: 1.0        # s between state-log rows (default 1; 0 = no log)
  vehicles: 50        # at most this many vehicles logged, evenly spaced (default 100)

entries:
  # Each entry: `count` vehicles of one vehicle file, placed by the start rule, one control
  # design (a scheme per loop: lqr, pid, fl, off; gains and weights are the published ones,
  # vehicle/MODEL.md §10), one mission: a `schedule` of setpoints by time or `waypoints` (line-of-sight
  # guidance). Without either, a vehicle holds its start speed, depth and heading.
  # `navigation:` (default truth) is what guidance steers by: truth, dead_reckoning or ekf, or
  # {mode: ekf, aiding: [gps, lbl, usbl, ranging]} (fleet/fleet_nav.c; default every aiding);
  # anything but truth needs an ahrs and a dvl or speed sensor in the vehicle's modules.
  # `kind:` auv (default) or surface: a surface vehicle, held at z = 0 and level (its start
  # depth 0 whatever origin_m says), its depth loop off (vehicle/MODEL.md §9). A vehicle file
  # may say `kind: surface` itself (then so is every entry of it; `kind: auv` here is refused).
  - vehicle: ../vehicle/starfish_ctd.yaml
    count: 40
    start:
      origin_m: [0, 0, 2]   # m, NED (north, east, depth) of vehicle 0
      spacing_m: [10, 10]   # m between rows (north) and columns (east) (default [10, 10])
      columns: 8            # vehicles per row; 0 = all in one row (default 8)
      heading_deg: 0        # deg (default 0)
      speed_m_s: 1.5        # m/s surge at t = 0, propeller at its trim rate (default 1.5)
    control: lqr            # every loop LQR designed at 1.5 m/s (the default)
    schedule:               # t_s first 0 and increasing; every field given
      - {t_s: 0, speed_m_s: 1.5, depth_m: 5, heading_deg: 0}
      - {t_s: 30, speed_m_s: 1.5, depth_m: 5, heading_deg: 90}
      - {t_s: 60, speed_m_s: 1.2, depth_m: 8, heading_deg: 90}

  - vehicle: ../vehicle/starfish_sidescan.yaml
    count: 30
    start: {origin_m: [0, 200, 3], heading_deg: 90, speed_m_s: 1.5}
    control: {speed: lqr, depth: lqr, heading: pid, design_speed_m_s: 1.5}  # a scheme per loop
    # Reference shaping of depth and heading steps (vehicle/control), on by default with
    # {depth_rate_m_s: 0.4, pitch_max_deg: 20, turn_rate_deg_s: 8}; `shaping: false` = raw
    # steps, e.g. control: {speed: lqr, shaping: {turn_rate_deg_s: 5}}
    waypoints:
      relative: true        # points relative to each vehicle's start (default false: absolute)
      speed_m_s: 1.5        # m/s on every leg unless a point says otherwise (default 1.5)
      lookahead_m: 10       # m, line-of-sight lookahead (default 10)
      accept_m: 3           # m, acceptance radius (default 3)
      timeout_s: 0          # s, mission time limit, 0 = none (default 0)
      diverge_m: 50         # m, cross-track beyond which the mission is diverged (default 50)
      points:               # [north, east, depth] m, or {x_m, y_m, depth_m | altitude_m, speed_m_s}
        - [60, 0, 5]
        - [60, 60, 5]
        - {x_m: 0, y_m: 60, depth_m: 8, speed_m_s: 1.2}
        - [0, 0, 5]

  - vehicle: ../vehicle/starfish_sonar.yaml
    count: 20
    start: {origin_m: [300, 0, 2], heading_deg: 0, speed_m_s: 1.5}
    control: fl             # feedback linearisation on every loop
    schedule:
      - {t_s: 0, speed_m_s: 1.5, depth_m: 5, heading_deg: 0}
      - {t_s: 40, speed_m_s: 1.5, depth_m: 5, heading_deg: -90}

  - vehicle: ../vehicle/starfish_long.yaml
    count: 20
    start: {origin_m: [300, 200, 2], heading_deg: 45, speed_m_s: 1.5}
    control: pid
    schedule:
      - {t_s: 0, speed_m_s: 1.5, depth_m: 6, heading_deg: 45}

  - vehicle: ../vehicle/starfish_modem.yaml
    count: 18
    start: {origin_m: [600, 0, 2], heading_deg: 180, speed_m_s: 1.5}
    control: lqr
    waypoints:
      relative: true
      points: [[-50, 0, 4], [-50, 50, 4], [0, 50, 4]]
