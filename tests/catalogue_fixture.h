/* catalogue_fixture.h — StarFish vehicles short of sensors (no navigation section; a catalogue
 * with its velocity sensors taken out), for the tests of what a navigating vehicle needs
 * (tests/fleet and tests/scenarios). */
#ifndef SHOAL_CATALOGUE_FIXTURE_H
#define SHOAL_CATALOGUE_FIXTURE_H

#include <stdio.h>
#include <string.h>

/* DIR/novel.yaml: ROOT/modules/catalogue/starfish.yaml with the tail's speed sensor made a depth
 * sensor (a module keeps a sensors: list) and, with dvl_too, its DVL taken out of the navigation
 * section; and DIR/novel_vehicle.yaml (its path in veh), a CTD vehicle of it: an AHRS, and
 * nothing that measures velocity (dvl_too) or only the navigation section's DVL. 0, or -1 if a
 * file could not be read or written. */
static inline int shoal_test_catalogue_without(const char *root, const char *dir, int dvl_too,
                                               char *veh, size_t n) {
    char src[1024], cat[600], line[1024];
    snprintf(src, sizeof src, "%s/modules/catalogue/starfish.yaml", root);
    snprintf(cat, sizeof cat, "%s/novel.yaml", dir);
    FILE *in = fopen(src, "r");
    FILE *f = in ? fopen(cat, "w") : NULL;
    if (!f) {
        if (in) fclose(in);
        return -1;
    }
    int skip = 0;
    while (fgets(line, sizeof line, in)) {
        if (skip && !strncmp(line, "        ", 8)) continue; /* the removed item's keys */
        skip = 0;
        if (dvl_too && !strcmp(line, "      - kind: dvl\n")) {
            skip = 1;
            continue;
        }
        if (!strcmp(line, "      - kind: speed\n")) {
            skip = 1;
            fputs("      - kind: depth\n        sigma_m: 0.05\n", f);
            continue;
        }
        fputs(line, f);
    }
    fclose(in);
    if (fclose(f)) return -1;
    snprintf(veh, n, "%s/novel_vehicle.yaml", dir);
    f = fopen(veh, "w");
    if (!f) return -1;
    fprintf(f,
            "vehicle: novel\ncatalogue: %s\n"
            "modules: [nose_plain, nav_dvl, battery, ctd_payload, tail_finned, prop_starfish]\n"
            "water_density: 1030\nk_cf: 10\n",
            cat);
    return fclose(f);
}

/* The vehicle file path: a CTD vehicle of ROOT's StarFish catalogue without its navigation
 * section, so no module declares an AHRS. 0, or -1 if it could not be written. */
static inline int shoal_test_blind_vehicle(const char *root, const char *path) {
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f,
            "vehicle: blind\ncatalogue: %s/modules/catalogue/starfish.yaml\n"
            "modules: [nose_plain, battery, ctd_payload, tail_finned, prop_starfish]\n"
            "water_density: 1030\nk_cf: 10\n",
            root);
    return fclose(f);
}

#endif
