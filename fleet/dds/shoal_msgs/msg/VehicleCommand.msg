# A setpoint change for one vehicle (topic /shoal/command). Only the fields named in `fields` are
# applied; the fleet checks every value as it checks `shoal command`'s and answers a refusal with
# a FleetEvent of kind COMMAND_REJECTED on /shoal/events.
uint32 FIELD_SPEED=1       # speed_m_s is set
uint32 FIELD_DEPTH=2       # depth_m is set (exclusive with FIELD_ALTITUDE)
uint32 FIELD_ALTITUDE=4    # altitude_m is set
uint32 FIELD_HEADING=8     # heading_rad is set
uint32 FIELD_WAYPOINTS=16  # waypoints replace the mission's list
uint32 FIELD_ABORT=32      # abort the mission (surface); alone
uint32 FIELD_RESUME=64     # back to the mission the commands replaced; alone

uint32 id                  # the vehicle
uint32 seq                 # sender's sequence number, echoed in rejection events
uint32 fields              # FIELD_* bits
float64 speed_m_s          # surge speed setpoint, m/s, [0, 5]
float64 depth_m            # depth setpoint, m, [0, 1000]
float64 altitude_m         # altitude-above-seabed setpoint, m, [0, 1000]
float64 heading_rad        # heading setpoint, rad, clockwise from north (NED)
Waypoint[<=128] waypoints  # at most 64 accepted
bool abort                 # with FIELD_ABORT: true aborts the mission
