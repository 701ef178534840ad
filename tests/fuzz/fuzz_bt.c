/* fuzz_bt.c — an OctoMap .bt from any bytes (shoal_world_octree_parse_bt, what
 * shoal_world_octree_read_bt does with a file's bytes), then a walk over its leaves (seed: a .bt
 * that `shoal world build` writes). */
#include "fuzz_common.h"
#include "world/octomap_shim.h"

static void leaf(void *ctx, int32_t i, int32_t j, int32_t k, int32_t span) {
    (void)i, (void)j, (void)k;
    *(int64_t *)ctx += span;
}

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    shoal_world_octree *t = NULL;
    shoal_error err;
    if (shoal_world_octree_parse_bt((const char *)data, size, "fuzz.bt", &t, &err) == SHOAL_OK) {
        int64_t n = 0;
        (void)shoal_world_octree_leaves(t, leaf, &n, &err);
        shoal_world_octree_destroy(t);
    }
    return 0;
}
