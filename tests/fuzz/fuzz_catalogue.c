/* fuzz_catalogue.c — shoal_catalogue_load on any bytes (seeds: modules/catalogue/*.yaml). */
#include "fuzz_common.h"
#include "modules/shoal_modules.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    const char *path = fuzz_file("catalogue.yaml", data, size);
    shoal_catalogue c;
    shoal_catalogue_init(&c);
    shoal_error err;
    (void)shoal_catalogue_load(&c, path, &err);
    shoal_catalogue_free(&c);
    return 0;
}
