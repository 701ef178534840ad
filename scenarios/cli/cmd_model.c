/* cmd_model.c — `shoal model VEHICLE.yaml [--json] [--save-modules DIR]`: the model report.
 *
 * The report is what a designer reads after changing a module: each module's essential data,
 * the assembled mass properties, and every coefficient with its SNAME name and unit (like
 * Prestero's Appendix B), overridden values marked and the calibration named.
 */
#include <errno.h>
#include <jansson.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../../vehicle/shoal_vehicle.h"
#include "shoal_cli.h"

static const char *const crossflow_names[8] = {
#define NAME(n) #n,
    SHOAL_CROSSFLOW_TABLE(NAME)
#undef NAME
};

static void print_report(const shoal_vehicle_def *def, const shoal_vehicle *v) {
    printf("shoal model: %s (%s)\n\n", v->name, def->source);
    printf("Modules (essential data, module-local xi aft of each front face)\n");
    printf("  %-3s %-18s %-9s %8s %8s %7s %10s %8s %8s %9s %9s\n", "#", "name", "kind", "s0 m",
           "mass kg", "l m", "V m^3", "xi_G m", "xi_B m", "Ap m^2", "S1 m^2");
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        printf("  %-3zu %-18s %-9s %8.4f %8.3f %7.4f %10.6f %8.4f %8.4f %9.5f %9.5f\n", i + 1,
               m->name, shoal_module_kind_name(m->kind), v->s0_m[i], m->mass_kg, m->length_m,
               m->volume_m3, m->cg_m[0], m->xi_b_m, m->ap_m2, m->S[0]);
    }
    printf("  integrals S2..S4 (m^3..m^5), S5..S7 (kg, kg m, kg m^2):\n");
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        if (m->kind == SHOAL_MODULE_PROPELLER) continue;
        printf("  %-3zu %-18s", i + 1, m->name);
        for (int k = 1; k < 7; k++) printf(" %11.5g", m->S[k]);
        printf("\n");
    }

    const shoal_mass_override *mo = &v->mass_override;
    printf("\nMass properties (body origin at the CB)\n");
    printf("  m     %10.4f kg        W %9.3f N%s   B %9.3f N%s   (B - W = %+.3f N)\n",
           v->mass_kg, v->weight_N, mo->has_weight ? " [measured]" : "", v->buoyancy_N,
           mo->has_buoyancy ? " [measured]" : "", v->buoyancy_N - v->weight_N);
    printf("  V     %10.6f m^3       rho %.1f kg/m^3   g %.3f m/s^2\n", v->volume_m3,
           v->rho_kg_m3, v->g_m_s2);
    printf("  s_B   %10.4f m aft of the nose%s;  s_G %.4f m (from modules)\n", v->cb_station_m,
           mo->has_cb_station ? " [measured]" : "", v->cg_station_m);
    printf("  r_G   (%.5f, %.5f, %.5f) m%s\n", v->rg_m[0], v->rg_m[1], v->rg_m[2],
           mo->has_rg ? " [measured]" : "");
    printf("  I_o   [%9.5f %9.5f %9.5f; %9.5f %9.5f %9.5f; %9.5f %9.5f %9.5f] kg m^2%s\n",
           v->inertia_kgm2[0], v->inertia_kgm2[1], v->inertia_kgm2[2], v->inertia_kgm2[3],
           v->inertia_kgm2[4], v->inertia_kgm2[5], v->inertia_kgm2[6], v->inertia_kgm2[7],
           v->inertia_kgm2[8], mo->has_inertia ? " [measured]" : "");
    printf("        (the published diagonal about the CG, 5.8-5.10: %.5f %.5f %.5f)\n",
           v->inertia_diag_cg_kgm2[0], v->inertia_diag_cg_kgm2[1], v->inertia_diag_cg_kgm2[2]);
    printf("\nGeometry\n  l %.4f m   d %.4f m   l/d %.3f   A_p %.5f m^2   A_f %.5f m^2   c_d %.4f%s\n",
           v->length_m, v->diameter_m, v->length_m / v->diameter_m, v->ap_m2, v->af_m2,
           v->cd_axial, def->cd_axial > 0 ? " [given]" : "");
    printf("  x_fin %.4f m   x_cp %.4f m   delta_max %.2f deg", v->x_fin_m, v->x_cp_m,
           v->delta_max_rad * 180.0 / 3.14159265358979323846);
    for (int i = 0; i < v->nprop; i++) printf("   x_prop %.4f m", v->x_prop_m[i]);
    printf("\n");

    printf("\nCalibration: k_cf = %g multiplies the eight quadratic crossflow coefficients "
           "(MODEL.md 5; k_cf = 1 is the published method unchanged)\n",
           v->k_cf);
    printf("\nCoefficients (SI, per radian; * = overridden by the vehicle file)\n");
    for (int i = 0; i < SHOAL_NCOEFF; i++) {
        double val = shoal_coeff_get(&v->c, i), raw = shoal_coeff_get(&v->raw, i);
        printf("  %-6s %c %13.5g %-8s  %-36s", shoal_coeff_name(i), v->overridden[i] ? '*' : ' ',
               val, shoal_coeff_unit(i), shoal_coeff_desc(i));
        if (v->overridden[i] || raw != val) printf("  (computed %.5g)", raw);
        printf("\n");
    }
    printf("\nComponents of the combined coefficients\n");
#define PART(name, unit, desc) printf("  %-6s   %13.5g %-8s  %s\n", #name, v->parts.name, unit, desc);
    SHOAL_PART_TABLE(PART)
#undef PART
    for (int i = 0; i < v->nprop; i++) {
        const shoal_propeller *p = &v->prop[i];
        if (p->rated)
            printf("\nPropeller %d: X_prop %.4g N, K_prop %.4g N m at %.0f rpm (rated form)\n", i + 1,
                   p->x_prop_N, p->k_prop_Nm, p->rated_rpm);
        else
            printf("\nPropeller %d: D %.3f m, w_t %.2f, K_T(J), K_Q(J) polynomials of degree %d, %d\n",
                   i + 1, p->diameter_m, p->wake_fraction, p->nkt - 1, p->nkq - 1);
    }
    if (v->warnings[0]) printf("\nNotes: %s\n", v->warnings);
}

static int print_json(const shoal_vehicle *v) {
    json_t *root = json_object();
    json_object_set_new(root, "vehicle", json_string(v->name));
    json_t *mass = json_object();
    json_object_set_new(mass, "m", json_real(v->mass_kg));
    json_object_set_new(mass, "W", json_real(v->weight_N));
    json_object_set_new(mass, "B", json_real(v->buoyancy_N));
    json_object_set_new(mass, "xG", json_real(v->rg_m[0]));
    json_object_set_new(mass, "yG", json_real(v->rg_m[1]));
    json_object_set_new(mass, "zG", json_real(v->rg_m[2]));
    json_object_set_new(mass, "Ixx", json_real(v->inertia_kgm2[0]));
    json_object_set_new(mass, "Iyy", json_real(v->inertia_kgm2[4]));
    json_object_set_new(mass, "Izz", json_real(v->inertia_kgm2[8]));
    json_object_set_new(mass, "Ixy", json_real(v->inertia_kgm2[1]));
    json_object_set_new(mass, "Ixz", json_real(v->inertia_kgm2[2]));
    json_object_set_new(mass, "Iyz", json_real(v->inertia_kgm2[5]));
    json_object_set_new(root, "mass", mass);
    json_t *geo = json_object();
    json_object_set_new(geo, "length", json_real(v->length_m));
    json_object_set_new(geo, "diameter", json_real(v->diameter_m));
    json_object_set_new(geo, "volume", json_real(v->volume_m3));
    json_object_set_new(geo, "Ap", json_real(v->ap_m2));
    json_object_set_new(geo, "Af", json_real(v->af_m2));
    json_object_set_new(geo, "sB", json_real(v->cb_station_m));
    json_object_set_new(root, "geometry", geo);
    json_t *co = json_object();
    for (int i = 0; i < SHOAL_NCOEFF; i++)
        json_object_set_new(co, shoal_coeff_name(i), json_real(shoal_coeff_get(&v->c, i)));
    json_object_set_new(root, "coefficients", co);
    json_t *cal = json_object();
    json_object_set_new(cal, "k_cf", json_real(v->k_cf));
    json_object_set_new(root, "calibration", cal);
    json_t *raw = json_object();
    for (int i = 0; i < 8; i++) {
        int k = shoal_coeff_index(crossflow_names[i]);
        json_object_set_new(raw, crossflow_names[i], json_real(shoal_coeff_get(&v->raw, k)));
    }
    json_object_set_new(root, "coefficients_raw", raw);
    json_t *ov = json_array();
    for (int i = 0; i < SHOAL_NCOEFF; i++)
        if (v->overridden[i]) json_array_append_new(ov, json_string(shoal_coeff_name(i)));
    json_object_set_new(root, "overridden", ov);
    char *text = json_dumps(root, JSON_INDENT(2) | JSON_REAL_PRECISION(17));
    json_decref(root);
    if (!text) {
        fprintf(stderr, "shoal model: could not encode JSON\n");
        return 1;
    }
    puts(text);
    free(text);
    return 0;
}

static int save_modules(const shoal_vehicle_def *def, const char *dir) {
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "shoal model: --save-modules %s: %s\n", dir, strerror(errno));
        return 1;
    }
    for (size_t i = 0; i < def->nmod; i++) {
        char path[1024];
        const int w = snprintf(path, sizeof path, "%s/%s.yaml", dir, def->mods[i].name);
        if (w < 0 || (size_t)w >= sizeof path) {
            fprintf(stderr, "shoal model: --save-modules %s: the path of '%s' is over %zu "
                    "characters\n", dir, def->mods[i].name, sizeof path - 1);
            return 1;
        }
        shoal_error err;
        if (shoal_module_save(&def->mods[i], path, &err)) {
            shoal_cli_error(&err);
            return 1;
        }
        fprintf(stderr, "shoal model: wrote %s\n", path);
    }
    return 0;
}

static void usage(FILE *f) {
    fprintf(f, "usage: shoal model VEHICLE.yaml [--json] [--save-modules DIR]\n"
               "  Assemble the vehicle from its modules and print the model report.\n"
               "  --json               one JSON object instead of the report\n"
               "  --save-modules DIR   also write each module's essential data to DIR/NAME.yaml\n");
}

int shoal_cmd_model(int argc, char **argv) {
    const char *path = NULL, *save_dir = NULL;
    int json = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--json")) {
            json = 1;
        } else if (!strcmp(argv[i], "--save-modules")) {
            if (i + 1 >= argc) {
                fprintf(stderr, "shoal model: --save-modules needs a directory\n");
                return 2;
            }
            save_dir = argv[++i];
        } else if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
            usage(stdout);
            return 0;
        } else if (argv[i][0] == '-') {
            fprintf(stderr, "shoal model: unknown option '%s'\n", argv[i]);
            usage(stderr);
            return 2;
        } else if (!path) {
            path = argv[i];
        } else {
            fprintf(stderr, "shoal model: one vehicle file only (got '%s' too)\n", argv[i]);
            return 2;
        }
    }
    if (!path) {
        usage(stderr);
        return 2;
    }
    int rc = 1;
    shoal_vehicle_def *def = malloc(sizeof *def);
    shoal_vehicle *v = malloc(sizeof *v);
    shoal_error err;
    if (!def || !v) {
        fprintf(stderr, "shoal model: out of memory\n");
        goto done;
    }
    if (shoal_vehicle_def_load(path, def, &err) || shoal_vehicle_assemble(def, v, &err)) {
        shoal_cli_error(&err);
        goto done;
    }
    rc = json ? print_json(v) : (print_report(def, v), 0);
    if (rc == 0 && save_dir) rc = save_modules(def, save_dir);
done:
    free(def);
    free(v);
    return rc;
}
