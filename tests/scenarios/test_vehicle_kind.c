/* test_vehicle_kind.c — a surface craft from its vehicle file: `kind: surface` in the file
 * (vehicle/vehicle_io.c) makes the group's vehicle one without a `kind:` in the group, as the
 * group's own key does (the fleet's rule, shoal_fleet_kind_of):
 *   1. a group of DIR/boat.yaml (the modem StarFish, kind: surface on the file's line 4) placed
 *      at 3 m depth runs held at z = 0 (every state.csv row of it) and navigates on the EKF (a
 *      surface vehicle's default navigation), as with kind: surface on the group;
 *   2. refused, nothing written: the group's kind: auv contradicting the file (at the group's
 *      key); a vehicles: list mixing the surface file and an AUV's (at the second member); an
 *      unknown kind in the vehicle file (at the file's own line 4, column 7); a bottom-following
 *      mission for the surface file's vehicle (at the group's vehicle key).
 */
#include "scn_fixture.h"

/* DIR/NAME.yaml: vehicle NAME of the StarFish catalogue, modules mods, `kind: kind` on line 4. */
static void write_vehicle(const char *dir, const char *name, const char *mods, const char *kind,
                          char *path, size_t n) {
    char cwd[1024];
    REQUIRE(getcwd(cwd, sizeof cwd), "cwd");
    snprintf(path, n, "%s/%s.yaml", dir, name);
    FILE *f = fopen(path, "w");
    REQUIRE(f, "vehicle file");
    fprintf(f,
            "vehicle: %s\ncatalogue: %s/modules/catalogue/starfish.yaml\nmodules: [%s]\n"
            "kind: %s\nwater_density: 1030\nk_cf: 10\n",
            name, cwd, mods, kind);
    fclose(f);
}

static const char
    *const BOAT = "nose_plain, nav_dvl, acoustic_modem, battery, tail_finned, prop_starfish";

/* DIR/NAME: a 20 s scenario of one group of `group` (its keys after the name), at 3 m depth: one
 * vehicle at the origin, several on a line. */
static void write_scenario(const char *dir, const char *name, const char *group, char *path,
                           size_t n) {
    const int many = strstr(group, "vehicles:") != NULL;
    snprintf(path, n, "%s/%s", dir, name);
    FILE *f = fopen(path, "w");
    REQUIRE(f, "scenario file");
    fprintf(f,
            "scenario: vkind\nseed: 1\nduration_s: 20\ngroups:\n  - name: boat\n%s"
            "    placement: %s\n"
            "    mission: {type: waypoints, waypoints: [[100, 0]], speed_m_s: 1.0}\n",
            group, many ? "{line: {origin_m: [0, 0, 3], spacing_m: 10}}" : "{at: [0, 0, 3]}");
    fclose(f);
}

static void test_runs(const char *dir, const char *boat) {
    char scn[1400], line[1600], out[400];
    for (int k = 0; k < 2; k++) {
        snprintf(line, sizeof line, "    vehicle: %s\n%s", boat, k ? "    kind: surface\n" : "");
        write_scenario(dir, k ? "group_kind.yaml" : "file_kind.yaml", line, scn, sizeof scn);
        snprintf(out, sizeof out, "%s/out%d", dir, k);
        const char *args[] = {"run", scn, "-o", out, "--no-plots", NULL};
        const int rc = scn_run(dir, "run", args);
        if (rc) scn_show(dir, "run");
        REQUIRE(rc == 0, k ? "kind: surface on the group too" : "the file's kind: surface alone");
        /* every row of vehicle 0 at z = 0 (state.csv's z_m, column 4), though placed at 3 m */
        char p[1400];
        snprintf(p, sizeof p, "%s/state.csv", out);
        FILE *f = fopen(p, "r");
        REQUIRE(f, "state.csv");
        int rows = 0, deep = 0;
        char row[1024];
        if (!fgets(row, sizeof row, f)) row[0] = 0;
        while (fgets(row, sizeof row, f)) {
            double col[5];
            char *q = row;
            for (int c = 0; c < 5 && q; c++) {
                col[c] = strtod(q, NULL);
                q = strchr(q, ',');
                if (q) q++;
            }
            rows++;
            deep += col[4] != 0.0;
        }
        fclose(f);
        CHECK(rows == 21 && deep == 0, "held at z = 0 at every logged second (21 rows)");
        json_t *j = scn_summary(out);
        REQUIRE(j, "summary.json");
        json_t *v = scn_find(j, "vehicles", "name", "boat");
        const char *mode = scn_str(json_object_get(v, "navigation"), "mode");
        CHECK(mode && !strcmp(mode, "ekf"), "a surface vehicle's default navigation: the EKF");
        json_decref(j);
    }
}

static void test_refusals(const char *dir, const char *boat) {
    char scn[1400], line[1600], auv[600], says[1800];
    /* the group's kind: auv against the file: at the group's kind (line 7, column 11) */
    snprintf(line, sizeof line, "    vehicle: %s\n    kind: auv\n", boat);
    write_scenario(dir, "contra.yaml", line, scn, sizeof scn);
    snprintf(says, sizeof says,
             "field 'kind': auv, but vehicle 'boat' is a surface craft (%s says kind: surface); "
             "leave the key out or say surface",
             boat);
    scn_refused(dir, scn, NULL, 7, 11, says);
    /* a group of one kind: the second member an AUV's file (line 6, column 28 + the path) */
    write_vehicle(dir, "sub", BOAT, "auv", auv, sizeof auv);
    snprintf(line, sizeof line, "    vehicles: [%s, %s]\n", boat, auv);
    write_scenario(dir, "mixed.yaml", line, scn, sizeof scn);
    scn_refused(dir, scn, NULL, 6, (int)(strlen("    vehicles: [") + strlen(boat) + 3),
                "field 'vehicles': 'boat' is a surface craft but 'sub' is an auv (their files' "
                "kind:)");
    /* an unknown kind in the vehicle file: at its own line 4, column 7 */
    char odd[600];
    write_vehicle(dir, "odd", BOAT, "boat", odd, sizeof odd);
    snprintf(line, sizeof line, "    vehicle: %s\n", odd);
    write_scenario(dir, "odd_scn.yaml", line, scn, sizeof scn);
    scn_refused(dir, scn, odd, 4, 7, "field 'kind': 'boat' (auv or surface)");
    /* a surface craft cannot follow the seabed: at the group's vehicle key (line 6, column 14),
     * the message saying where the kind came from */
    snprintf(line, sizeof line,
             "    vehicle: %s\n    mission: {type: idle, altitude_m: 5}\n    "
             "placement: {at: [0, 0, 3]}\n",
             boat);
    snprintf(scn, sizeof scn, "%s/alt.yaml", dir);
    FILE *f = fopen(scn, "w");
    REQUIRE(f, "scenario file");
    fprintf(f, "scenario: vkind\nseed: 1\nduration_s: 20\ngroups:\n  - name: boat\n%s", line);
    fclose(f);
    scn_refused(dir, scn, NULL, 6, 14,
                "field 'vehicle': a surface vehicle (its file says kind: surface) cannot follow "
                "the "
                "seabed (altitude_m)");
}

int main(void) {
    char dir[256], boat[600];
    scn_tmpdir(dir, sizeof dir, "vkind");
    write_vehicle(dir, "boat", BOAT, "surface", boat, sizeof boat);
    test_runs(dir, boat);
    test_refusals(dir, boat);
    scn_rmtree(dir);
    return shoal_test_finish("scenarios_test_vehicle_kind");
}
