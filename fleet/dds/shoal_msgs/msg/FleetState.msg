# A snapshot of the whole fleet, one message (topic /shoal/state): states in vehicle-id order.
builtin_interfaces/Time stamp   # simulated time of the snapshot
uint32 source                   # publisher id
uint64 snapshot                 # snapshot counter of this publisher, from 1
VehicleState[] states
