/* fuzz_current.c — shoal_world_current_load_grid (x y u v text) on any bytes (seed:
 * tests/data/world/current.txt). */
#include "fuzz_common.h"
#include "world/shoal_world.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("current.txt", data, size);
    shoal_world_current *c = NULL;
    shoal_error err;
    if (shoal_world_current_load_grid(path, &c, &err) == SHOAL_OK) shoal_world_current_free(c);
    return 0;
}
