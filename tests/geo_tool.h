/* geo_tool.h — GeographicLib's command-line tools (Debian's geographiclib-tools) as the
 * independent reference for shoal's geodesy: the tests feed them text and read their numbers. */
#ifndef SHOAL_GEO_TOOL_H
#define SHOAL_GEO_TOOL_H

#include <stdio.h>
#include <stdlib.h>
#include <unistd.h>

/* Run `cmd` with `input` on its stdin; read the first n numbers it prints. 0 on success. */
static inline int geo_tool(const char *cmd, const char *input, double *out, int n) {
    char tmp[] = "/tmp/shoal-geo-XXXXXX";
    int fd = mkstemp(tmp);
    if (fd < 0) return -1;
    FILE *f = fdopen(fd, "w");
    if (!f) {
        close(fd);
        remove(tmp);
        return -1;
    }
    fputs(input, f);
    fclose(f);
    char full[1024];
    snprintf(full, sizeof full, "%s < %s", cmd, tmp);
    FILE *p = popen(full, "r");
    int got = 0;
    if (p) {
        while (got < n && fscanf(p, "%lf", &out[got]) == 1) got++;
        pclose(p);
    }
    remove(tmp);
    return got == n ? 0 : -1;
}

/* GeographicLib's inverse of the local cartesian frame at (lat0, lon0, h0): NED (m) → latitude,
 * longitude (degrees), height (m). 0 on success. */
static inline int geo_ref_wgs84(double lat0, double lon0, double h0, const double ned[3],
                                double out[3]) {
    char cmd[256], in[128];
    snprintf(cmd, sizeof cmd, "CartConvert -r -p 12 -l %.12f %.12f %.6f", lat0, lon0, h0);
    snprintf(in, sizeof in, "%.6f %.6f %.6f\n", ned[1], ned[0], -ned[2]); /* east, north, up */
    return geo_tool(cmd, in, out, 3);
}

#endif
