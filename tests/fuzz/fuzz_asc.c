/* fuzz_asc.c — shoal_world_bathy_load_asc on any bytes (seeds: tests/data/world/*.asc). */
#include "fuzz_common.h"
#include "world/shoal_world.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("grid.asc", data, size);
    shoal_world_bathy b;
    memset(&b, 0, sizeof b);
    shoal_error err;
    if (shoal_world_bathy_load_asc(path, SHOAL_WORLD_DEPTH, &b, &err) == SHOAL_OK)
        shoal_world_bathy_free(&b);
    return 0;
}
