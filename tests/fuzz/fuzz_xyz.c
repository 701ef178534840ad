/* fuzz_xyz.c — shoal_world_bathy_load_xyz on any bytes (seeds: tests/data/world/*.xyz). */
#include "fuzz_common.h"
#include "world/shoal_world.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("grid.xyz", data, size);
    shoal_world_bathy b;
    memset(&b, 0, sizeof b);
    shoal_error err;
    if (shoal_world_bathy_load_xyz(path, SHOAL_WORLD_DEPTH, &b, &err) == SHOAL_OK)
        shoal_world_bathy_free(&b);
    return 0;
}
