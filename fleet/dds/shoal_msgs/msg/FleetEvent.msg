# Something that happened in the fleet (topic /shoal/events).
uint8 COLLISION=0          # id collided with other_id (or the seabed: other_id = NONE)
uint8 DIVERGED=1           # id's state went non-finite or out of envelope: frozen
uint8 WAYPOINT_REACHED=2   # id reached waypoint number code
uint8 RECONFIGURED=3       # id changed configuration (text = new name)
uint8 COMMAND_REJECTED=4   # a command for id was refused; code = reason, text = why
uint32 NONE=4294967295     # "no vehicle" in other_id

builtin_interfaces/Time stamp  # simulated time
uint32 source              # publisher id
uint64 seq                 # event counter of this publisher on /shoal/events, from 1
float64 time_s             # simulated time, s
uint8 kind
uint32 id                  # the vehicle concerned
uint32 other_id            # the other vehicle (collision) or NONE
int32 code                 # waypoint number, or the rejection reason (1 unknown id, 2 non-finite,
                           # 3 depth, 4 altitude, 5 speed, 6 waypoint count, 7 waypoint, 8 fields)
float64 value              # the offending value of a rejected command, or 0
string text                # one line for people
