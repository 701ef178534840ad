/* fleet_log.c — the state log: CSV, one row per logged vehicle per sample, its columns generated
 * from the state table of fleet_internal.h (so a new state column appears in the log by itself).
 *
 * Columns: t_s, lane, config (index), entry, then every scalar state column's components with
 * their units in the names (x_m … t_frozen_s), then the guidance's leg and mission status
 * (0 active, 1 reached, 2 failed, 3 diverged), then the energy table's columns (energy used
 * e_prop_J, e_hotel_J, e_extra_J, and the propellers' power p_prop_W). Read it with any CSV reader:
 *   pandas.read_csv("log.csv")  or  numpy.genfromtxt("log.csv", delimiter=",", names=True)
 */
#include <stdio.h>
#include <string.h>

#include "fleet_internal.h"

static void put_names(FILE *fp, const char *cols) {
    for (const char *p = cols; *p;) {
        while (*p == ' ') p++;
        const char *q = p;
        while (*q && *q != ' ') q++;
        if (q > p) fprintf(fp, ",%.*s", (int)(q - p), p);
        p = q;
    }
}

int shoal_fleet_log_header(FILE *fp, const shoal_fleet *f) {
    (void)f;
    fprintf(fp, "t_s,lane,config,entry");
#define SHOAL_X(name, type, width, unit, frame, reset, cols) put_names(fp, cols);
    SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
    fprintf(fp, ",leg,mission");
#define SHOAL_X(name, unit, what, col, reset) fprintf(fp, "," col);
    SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
    fprintf(fp, "\n");
    return ferror(fp) ? -1 : 0;
}

static void put_value_d(FILE *fp, double v) { fprintf(fp, ",%.10g", v); }
static void put_value_u(FILE *fp, unsigned long long v) { fprintf(fp, ",%llu", v); }
#define SHOAL_PUT(fp, v)                                                                       \
    _Generic((v), double: put_value_d, default: put_value_u)((fp), (v))

int shoal_fleet_log_rows(FILE *fp, const shoal_fleet *f, size_t stride, size_t max_rows) {
    if (stride == 0) stride = 1;
    const size_t cap = f->cap;
    const double t = shoal_fleet_time(f);
    size_t rows = 0;
    for (size_t i = 0; i < f->n && rows < max_rows; i += stride, rows++) {
        fprintf(fp, "%.10g,%zu,%u,%u", t, i, (unsigned)f->ln.config[i], (unsigned)f->ln.entry[i]);
#define SHOAL_X(name, type, width, unit, frame, reset, cols)                                   \
    for (size_t k_ = 0; k_ < (size_t)(width); k_++) SHOAL_PUT(fp, f->st.name[k_ * cap + i]);
        SHOAL_FLEET_STATE_TABLE(SHOAL_X)
#undef SHOAL_X
        fprintf(fp, ",%zu,%d", f->bl.guid[i].leg, f->bl.guid[i].status);
#define SHOAL_X(name, unit, what, col, reset) put_value_d(fp, f->en.name[i]);
        SHOAL_FLEET_ENERGY_TABLE(SHOAL_X)
#undef SHOAL_X
        fprintf(fp, "\n");
    }
    return ferror(fp) ? -1 : 0;
}
