/* vehicle_io.c — a vehicle definition from YAML: its modules (by catalogue name or inline), the
 * measured mass properties and single coefficients it imposes, and the model constants.
 *
 *   vehicle: remus100                      # name
 *   description: text                      # optional
 *   catalogue: ../modules/catalogue/x.yaml # or a list; relative to this file
 *   modules: [nose_a, {name: ..., kind: middle, ...}, {file: saved/tail_b.yaml}, prop_c]
 *                                          # nose to tail: a catalogue name, an inline module,
 *                                          # or a module file written by --save-modules
 *   water_density: 1030                    # kg/m³
 *   gravity: 9.81                          # m/s²
 *   k_cf: 10                               # crossflow calibration (vehicle/MODEL.md §5)
 *   c_dc: 1.1                              # hull crossflow drag coefficient
 *   cd_axial: 0.11                         # optional explicit axial c_d
 *   body_lift_slope_per_deg: 0.003         # c_yβ
 *   mass_properties: {weight: N, buoyancy: N, cb_station: m, cg: [x,y,z] m, inertia: [..] kg·m²}
 *   coefficients: {Xuu: -1.62, ...}        # SNAME ASCII names, SI per rad
 *   kind: auv                              # or surface: a surface craft (vehicle/MODEL.md §9)
 */
#include <libgen.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "shoal_vehicle.h"

static shoal_status load_catalogues(const shoal_doc *doc, const shoal_node *cn,
                                    const char *base_dir, shoal_catalogue *cat, shoal_error *err) {
    char path[1024];
    if (shoal_node_kind(cn) == SHOAL_NODE_SCALAR) {
        shoal_status st = shoal_path_join(doc, cn, base_dir, shoal_node_text(cn), path, sizeof path,
                                          err);
        return st ? st : shoal_catalogue_load(cat, path, err);
    }
    shoal_status st = shoal_doc_expect(doc, cn, SHOAL_NODE_SEQ, "catalogue", err);
    if (st) return st;
    for (size_t i = 0; i < shoal_node_size(cn); i++) {
        const shoal_node *it = shoal_node_at(cn, i);
        st = shoal_doc_expect(doc, it, SHOAL_NODE_SCALAR, "catalogue entry", err);
        if (st) return st;
        st = shoal_path_join(doc, it, base_dir, shoal_node_text(it), path, sizeof path, err);
        if (!st) st = shoal_catalogue_load(cat, path, err);
        if (st) return st;
    }
    return SHOAL_OK;
}

static shoal_status load_mass_properties(const shoal_doc *doc, const shoal_node *mp,
                                         shoal_mass_override *mo, shoal_error *err) {
    static const char *const keys[] = {"weight", "buoyancy", "cb_station", "cg", "inertia", NULL};
    shoal_status st = shoal_doc_expect(doc, mp, SHOAL_NODE_MAP, "mass_properties", err);
    if (!st) st = shoal_doc_check_keys(doc, mp, keys, err);
    if (!st)
        st = shoal_doc_num(doc, mp, "weight", 0, 0, SHOAL_POSITIVE, 0, 0, &mo->weight_N,
                           &mo->has_weight, err);
    if (!st)
        st = shoal_doc_num(doc, mp, "buoyancy", 0, 0, SHOAL_POSITIVE, 0, 0, &mo->buoyancy_N,
                           &mo->has_buoyancy, err);
    if (!st)
        st = shoal_doc_num(doc, mp, "cb_station", 0, 0, SHOAL_POSITIVE, 0, 0, &mo->cb_station_m,
                           &mo->has_cb_station, err);
    if (st) return st;
    if (shoal_node_get(mp, "cg")) {
        st = shoal_doc_num_list(doc, mp, "cg", 1, 3, 3, mo->rg_m, NULL, err);
        if (st) return st;
        mo->has_rg = 1;
    }
    const shoal_node *in = shoal_node_get(mp, "inertia");
    if (in) {
        double vals[9] = {0};
        size_t got = 0;
        st = shoal_doc_num_list(doc, mp, "inertia", 1, 0, 9, vals, &got, err);
        if (st) return st;
        memset(mo->inertia_kgm2, 0, sizeof mo->inertia_kgm2);
        if (got == 3) {
            for (int k = 0; k < 3; k++) mo->inertia_kgm2[4 * k] = vals[k];
        } else if (got == 9) {
            memcpy(mo->inertia_kgm2, vals, sizeof vals);
        } else {
            return shoal_doc_error(doc, in, err, SHOAL_ERR_TYPE,
                                   "field 'inertia': expected 3 (diagonal) or 9 numbers (got %zu)",
                                   got);
        }
        for (int k = 0; k < 3; k++)
            if (!(mo->inertia_kgm2[4 * k] > 0))
                return shoal_doc_error(doc, in, err, SHOAL_ERR_RANGE,
                                       "field 'inertia': diagonal must be > 0 (got %g)",
                                       mo->inertia_kgm2[4 * k]);
        mo->has_inertia = 1;
    }
    return SHOAL_OK;
}

static shoal_status load_coefficients(const shoal_doc *doc, const shoal_node *cn,
                                      shoal_vehicle_def *def, shoal_error *err) {
    shoal_status st = shoal_doc_expect(doc, cn, SHOAL_NODE_MAP, "coefficients", err);
    if (st) return st;
    def->n_override = 0;
    for (size_t i = 0; i < shoal_node_size(cn); i++) {
        const char *key = shoal_node_key_at(cn, i);
        int k = shoal_coeff_index(key);
        if (k < 0)
            return shoal_doc_error(doc, shoal_node_key_node_at(cn, i), err, SHOAL_ERR_UNKNOWN,
                                   "field 'coefficients': unknown coefficient '%s' (SNAME ASCII "
                                   "names such as Xuu, Yvdot, Nuudr)",
                                   key);
        double val;
        char what[96];
        snprintf(what, sizeof what, "coefficients.%s", key);
        st = shoal_doc_number(doc, shoal_node_at(cn, i), what, &val, err);
        if (st) return st;
        def->override_idx[def->n_override] = k;
        def->override_val[def->n_override] = val;
        def->n_override++;
    }
    return SHOAL_OK;
}

shoal_status shoal_vehicle_kind_from_node(const shoal_doc *doc, const shoal_node *n, int *surface,
                                          shoal_error *err) {
    const char *t = shoal_node_text(n);
    if (!t)
        return shoal_doc_error(doc, n, err, SHOAL_ERR_INVALID,
                               "field 'kind': expected a word (auv or surface)");
    if (strcmp(t, "auv") && strcmp(t, "surface"))
        return shoal_doc_error(doc, n, err, SHOAL_ERR_UNKNOWN,
                               "field 'kind': '%s' (auv or surface)", t);
    *surface = !strcmp(t, "surface");
    return SHOAL_OK;
}

shoal_status shoal_vehicle_def_from_node(const shoal_doc *doc, const shoal_node *map,
                                         const char *base_dir, shoal_vehicle_def *out,
                                         shoal_error *err) {
    static const char *const keys[] =
        {"vehicle",         "description",  "catalogue", "modules",  "water_density",
         "gravity",         "k_cf",         "c_dc",      "cd_axial", "body_lift_slope_per_deg",
         "mass_properties", "coefficients", "kind",      NULL};
    shoal_vehicle_def *def = malloc(sizeof *def);
    if (!def)
        return shoal_error_set(err, SHOAL_ERR_NOMEM, shoal_doc_name(doc), 0, 0, "out of memory");
    shoal_vehicle_def_default(def);
    snprintf(def->source, sizeof def->source, "%s", shoal_doc_name(doc));
    shoal_catalogue cat;
    shoal_catalogue_init(&cat);

    shoal_status st = shoal_doc_expect(doc, map, SHOAL_NODE_MAP, "vehicle file", err);
    if (!st) st = shoal_doc_check_keys(doc, map, keys, err);
    if (!st) st = shoal_doc_str(doc, map, "vehicle", 1, NULL, def->name, sizeof def->name, err);
    if (!st)
        st = shoal_doc_num(doc, map, "water_density", 0, 1030.0, SHOAL_INTERVAL, 900.0, 1100.0,
                           &def->rho_kg_m3, NULL, err);
    if (!st)
        st = shoal_doc_num(doc, map, "gravity", 0, 9.81, SHOAL_INTERVAL, 9.7, 9.9, &def->g_m_s2,
                           NULL, err);
    if (!st)
        st = shoal_doc_num(doc, map, "k_cf", 0, 10.0, SHOAL_INTERVAL, 0.01, 100.0, &def->k_cf, NULL,
                           err);
    if (!st)
        st = shoal_doc_num(doc, map, "c_dc", 0, 1.1, SHOAL_INTERVAL, 0.0, 3.0, &def->c_dc, NULL,
                           err);
    if (!st)
        st = shoal_doc_num(doc, map, "cd_axial", 0, 0.0, SHOAL_INTERVAL, 0.0, 2.0, &def->cd_axial,
                           NULL, err);
    if (!st)
        st = shoal_doc_num(doc, map, "body_lift_slope_per_deg", 0, 0.003, SHOAL_NONNEG, 0, 0,
                           &def->c_yb_per_deg, NULL, err);
    if (!st && shoal_node_get(map, "kind"))
        st = shoal_vehicle_kind_from_node(doc, shoal_node_get(map, "kind"), &def->surface, err);
    if (st) goto fail;

    const shoal_node *cn = shoal_node_get(map, "catalogue");
    if (cn) {
        st = load_catalogues(doc, cn, base_dir, &cat, err);
        if (st) goto fail;
    }
    const shoal_node *mods = shoal_node_get(map, "modules");
    if (!mods) {
        st = shoal_doc_error(doc, map, err, SHOAL_ERR_MISSING, "missing required field 'modules'");
        goto fail;
    }
    st = shoal_doc_expect(doc, mods, SHOAL_NODE_SEQ, "modules", err);
    if (st) goto fail;
    if (shoal_node_size(mods) > SHOAL_MAX_MODULES) {
        st = shoal_doc_error(doc, mods, err, SHOAL_ERR_RANGE,
                             "field 'modules': at most %d modules (got %zu)", SHOAL_MAX_MODULES,
                             shoal_node_size(mods));
        goto fail;
    }
    for (size_t i = 0; i < shoal_node_size(mods); i++) {
        const shoal_node *it = shoal_node_at(mods, i);
        shoal_module *m = &def->mods[def->nmod];
        if (shoal_node_kind(it) == SHOAL_NODE_SCALAR) {
            const shoal_module *found = shoal_catalogue_find(&cat, shoal_node_text(it));
            if (!found) {
                st = shoal_doc_error(doc, it, err, SHOAL_ERR_UNKNOWN,
                                     "field 'modules': unknown module '%s'%s", shoal_node_text(it),
                                     cn ? " (not in the catalogue)" : " (no catalogue given)");
                goto fail;
            }
            *m = *found;
        } else if (shoal_node_kind(it) == SHOAL_NODE_MAP && shoal_node_get(it, "file")) {
            /* A saved module: its essential data are loaded, not recomputed. */
            static const char *const fkeys[] = {"file", NULL};
            char rel[512], path[1024];
            st = shoal_doc_check_keys(doc, it, fkeys, err);
            if (!st) st = shoal_doc_str(doc, it, "file", 1, NULL, rel, sizeof rel, err);
            if (st) goto fail;
            st = shoal_path_join(doc, shoal_node_get(it, "file"), base_dir, rel, path, sizeof path,
                                 err);
            if (!st) st = shoal_module_load(path, m, err);
            if (st) goto fail;
        } else if (shoal_node_kind(it) == SHOAL_NODE_MAP) {
            st = shoal_module_from_node(doc, it, &cat, m, err);
            if (st) goto fail;
        } else {
            st = shoal_doc_error(doc, it, err, SHOAL_ERR_TYPE,
                                 "field 'modules': each entry is a module name or a module map");
            goto fail;
        }
        def->nmod++;
    }

    const shoal_node *mp = shoal_node_get(map, "mass_properties");
    if (mp) {
        st = load_mass_properties(doc, mp, &def->mass, err);
        if (st) goto fail;
    }
    const shoal_node *co = shoal_node_get(map, "coefficients");
    if (co) {
        st = load_coefficients(doc, co, def, err);
        if (st) goto fail;
    }

    /* The order checks of assembly, reported at the modules list. */
    {
        shoal_vehicle *probe = malloc(sizeof *probe);
        if (!probe) {
            st = shoal_error_set(err, SHOAL_ERR_NOMEM, shoal_doc_name(doc), 0, 0, "out of memory");
            goto fail;
        }
        shoal_error e2;
        st = shoal_vehicle_assemble(def, probe, &e2);
        free(probe);
        if (st) {
            /* A joint that does not meet is reported at the later module's entry; the order
             * checks (which assembly makes first) at the modules list. */
            size_t at = 0;
            shoal_error e3;
            const shoal_node *where = mods;
            if (shoal_vehicle_def_check_joints(def, &at, &e3) && !strcmp(e3.msg, e2.msg) &&
                at < shoal_node_size(mods))
                where = shoal_node_at(mods, at);
            shoal_doc_error(doc, where, err, st, "%s", e2.msg);
            goto fail;
        }
    }
    *out = *def;
    shoal_catalogue_free(&cat);
    free(def);
    return SHOAL_OK;
fail:
    shoal_catalogue_free(&cat);
    free(def);
    return st;
}

shoal_status shoal_vehicle_def_load(const char *path, shoal_vehicle_def *def, shoal_error *err) {
    shoal_doc *doc = NULL;
    shoal_status st = shoal_doc_load(path, &doc, err);
    if (st) return st;
    char dir[1024];
    st = shoal_path_dir(path, dir, sizeof dir, err);
    if (!st) st = shoal_vehicle_def_from_node(doc, shoal_doc_root(doc), dir, def, err);
    shoal_doc_free(doc);
    return st;
}
