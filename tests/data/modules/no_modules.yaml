# Refused: a catalogue without a modules list.
catalogue: bad_empty
source: "shoal test data"
water_density: 1030
