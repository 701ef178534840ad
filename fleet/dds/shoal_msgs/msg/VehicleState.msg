# One vehicle's state at one instant, in shoal's own frames (its NED earth frame about the
# scenario's origin, FRD body). The standard messages (/shoal/poses, /shoal/<name>/odom, /tf)
# carry the same state in ENU / FLU.
uint32 id                  # vehicle id (lane), 0 .. n-1
string name                # the vehicle's name made a ROS 2 name (survey.0 -> survey_0)
float64 time_s             # simulated time, s
float64[3] position_m      # x north, y east, z down (NED), m
float64[4] quaternion      # (w, x, y, z), body (FRD) to NED
float64[3] euler_rad       # roll, pitch, yaw, rad
float64[6] nu              # u v w (m/s), p q r (rad/s), body frame (FRD)
float64[2] fin_rad         # rudder, stern plane, rad
float64 propeller_rps      # propeller rate, rev/s
float64 altitude_m         # above the seabed, m; negative = unknown

uint8 MISSION_IDLE=0
uint8 MISSION_RUNNING=1
uint8 MISSION_COMPLETE=2
uint8 MISSION_ABORTED=3
uint8 MISSION_FAILED=4
uint8 mission_status
uint8 mission_result       # shoal run's result codes (fleet/dds/shoal.idl): 0 running, 1 complete, ...

uint32 HEALTH_NONFINITE=1
uint32 HEALTH_ENVELOPE=2
uint32 HEALTH_COLLIDED=4
uint32 health              # HEALTH_* bits, 0 = healthy
string configuration       # the vehicle's configuration (vehicle file name)
