# REMUS 100 as modules, from T. Prestero, "Verification of a six-degree of freedom simulation
# model for the REMUS autonomous underwater vehicle", S.M. thesis, MIT/WHOI, 2001:
# hull Table 2.1, fins Table 2.2 / A.5, propeller sec. 4.6, mass Tables 2.3-2.6.
# Lengths in m, masses in kg, angles in degrees (shoal converts to radians on load).
#
# Stations (distance aft of the nose tip): the CB is 0.611 m aft of the nose, so body x = 0.611 - s.
# The tail's front face is at station (a - a_off) + b = 0.1745 + 0.654 = 0.8285 m; positions on
# the fins below are module-local xi = s - 0.8285 m:
#   fin post, body x -0.638 m -> station 1.249 m -> xi 0.4205 m
#   finned span, body x -0.611 .. -0.685 m -> stations 1.222 .. 1.296 m -> xi 0.3935 .. 0.4675 m
#
# Masses: Prestero measured the whole vehicle only, W = 299 N -> m = 30.48 kg (g = 9.81). The
# split below is an ESTIMATE (plausible for an aluminium nose with electronics, a hull section with
# the battery, a tail cone with fin actuators and a small propeller) that adds up to 30.48 kg. A
# vehicle file should impose the measured mass properties (W, B, CG, inertia) over the sum.
#
# Electrical side: the battery is Hydroid's published figure for the REMUS 100, a 1 kWh
# rechargeable Li-ion pack, taken as usable (usable_fraction 1). The hotel load (15 W for
# computer, navigation, DVL and sensors) and the motor and drive efficiencies (0.85, 0.95) are
# ASSUMPTIONS: neither Prestero nor this file's other sources give them. Prestero's rated torque
# (K_prop = -0.543 N m at 1500 rpm) makes the shaft power 2 pi (25 rev/s)(0.543 N m) = 85 W at
# 1.54 m/s against a thrust power of 3.86 N x 1.54 m/s = 5.9 W (7 % propulsive efficiency): the
# range `shoal model` reports follows from that torque and is not checked against a published
# REMUS 100 endurance.
catalogue: remus100
source: "Prestero 2001 (MIT/WHOI S.M. thesis), Tables 2.1, 2.2, A.1, A.5 and sec. 4.6"
water_density: 1030

fin_sets:
  - name: remus_fins
    count: 4               # two rudders, two stern planes, NACA 0012
    area: 0.00665          # S_fin, one fin, m^2
    span: 0.0857           # m
    taper: 0.654
    chord_mean: 0.0747     # m
    a_fin: 0.131           # fin tip from the centreline, m
    r_mean: 0.1172         # mean fin height, m
    post: 0.4205           # xi of the fin post in the tail, m
    span_start: 0.3935     # xi of the finned span, m
    span_end: 0.4675
    aspect_eff: 2.21       # effective aspect ratio AR_e
    cl_alpha: 3.12         # per rad, Prestero's value (Hoerner with AR_e 2.21 gives 3.117)
    cdf: 0.558             # Prestero's value (0.1 + 0.7 t = 0.5578)
    delta_max_deg: 13.6
    rate_max_deg_s: 30     # ASSUMPTION: Prestero gives no slew rate; 30 deg/s is typical of
                           # small-AUV fin servos

modules:
  - name: remus_nose
    kind: nose
    description: "REMUS 100 nose (Myring, n = 2)"
    mass: 3.5              # estimate, see above
    a: 0.191
    a_off: 0.0165
    n: 2
    d: 0.191

  - name: remus_middle
    kind: middle
    description: "REMUS 100 cylindrical mid-body"
    mass: 18.5             # estimate, see above
    battery:
      chemistry: "Li-ion"
      capacity_wh: 1000    # Hydroid REMUS 100 datasheet: 1 kWh rechargeable Li-ion
      usable_fraction: 1.0 # the published figure taken as usable
    hotel_w: 15.0          # ASSUMPTION: computer, navigation, DVL, sensors
    # REMUS 100's published navigation suite (Hydroid datasheet: Doppler-assisted dead
    # reckoning, GPS at the surface, LBL/USBL; Prestero 2001 section 2 for the sensors of the
    # vehicle modelled): an RDI 1200 kHz Workhorse Navigator DVL (bottom track 0.5-30 m,
    # long-term accuracy +-0.2 % +-1 mm/s -> 0.2 % scale factor, 3 mm/s single-ping noise at
    # 3 Hz; beyond 30 m, water track), a PNI TCM2-class fluxgate compass (heading 1 deg RMS
    # level; ASSUMPTION: a 0.5 deg residual bias, roll/pitch 0.2 deg), a 0.05 %-of-full-scale
    # pressure sensor on 100 m (0.05 m) and a surface GPS (ASSUMPTION: u-blox-class 2.1 m per
    # axis, 26 s to first fix, 1 Hz). The modem's OWTT ranging: 1.5 m (1 ms x 1500 m/s).
    sensors:
      - kind: depth
        sigma_m: 0.05
      - kind: ahrs
        roll_sigma_deg: 0.2
        pitch_sigma_deg: 0.2
        heading_sigma_deg: 1.0
        heading_bias_deg: 0.5
      - kind: dvl
        sigma_m_s: 0.003
        scale_factor: 0.002
        range_min_m: 0.5
        range_max_m: 30
        rate_hz: 3
        beyond: water_track
      - kind: gps
        sigma_m: 2.1
        ttff_s: 26
        rate_hz: 1
      - kind: modem
        range_sigma_m: 1.5
    length: 0.654
    d: 0.191

  - name: remus_tail
    kind: tail
    description: "REMUS 100 tail cone with four NACA 0012 fins"
    mass: 7.9              # estimate, see above
    c: 0.541
    c_off: 0.0368
    theta_t_deg: 24.980959867703895   # 0.436 rad
    d: 0.191
    fins: remus_fins

  - name: remus_prop
    kind: propeller
    description: "REMUS 100 propeller in Prestero's form (constant thrust and torque at 1500 rpm)"
    mass: 0.58             # estimate, see above; Prestero gives no diameter
    x_prop: 3.86           # N at rated_rpm (Prestero sec. 4.6, steady u = 1.54 m/s)
    k_prop: -0.543         # N*m, roll reaction at rated_rpm
    rated_rpm: 1500
    max_rpm: 2000          # ASSUMPTION (not in Prestero)
    tau: 0.1               # s, ASSUMPTION (not in Prestero)
    motor_efficiency: 0.85 # ASSUMPTION
    drive_efficiency: 0.95 # ASSUMPTION
    handedness: 1
