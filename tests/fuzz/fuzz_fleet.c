/* fuzz_fleet.c — shoal_fleet_def_load on any bytes (seeds: fleet/*.yaml). */
#include "fleet/shoal_fleet.h"
#include "fuzz_common.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("fleet.yaml", data, size);
    shoal_fleet_def d;
    shoal_fleet_def_default(&d);
    shoal_error err;
    (void)shoal_fleet_def_load(path, &d, &err);
    shoal_fleet_def_free(&d);
    return 0;
}
