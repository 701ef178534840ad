/* fuzz_scenario.c — shoal_scn_load on any bytes (seeds: scenarios/*.yaml). */
#include "fuzz_common.h"
#include "scenarios/shoal_scenario.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("scenario.yaml", data, size);
    shoal_scn_def d;
    shoal_error err;
    if (shoal_scn_load(path, &d, &err) == SHOAL_OK) shoal_scn_free(&d);
    return 0;
}
