/* assemble.c — a vehicle model from its ordered module list (vehicle/MODEL.md §3, §5–§9).
 *
 * Everything here runs once per (re)assembly, never in a step: the module sums of the strip
 * integrals, the added-mass and lift coefficients, the calibration, the overrides, and the 6×6
 * mass matrix and its inverse.
 */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "shoal_vehicle.h"
#include "shoal_math.h"

/* ---- the coefficient table ---- */

static const char *const coeff_names[SHOAL_NCOEFF] = {
#define X(name, unit, desc) #name,
    SHOAL_COEFF_TABLE(X)
#undef X
};
static const char *const coeff_units[SHOAL_NCOEFF] = {
#define X(name, unit, desc) unit,
    SHOAL_COEFF_TABLE(X)
#undef X
};
static const char *const coeff_descs[SHOAL_NCOEFF] = {
#define X(name, unit, desc) desc,
    SHOAL_COEFF_TABLE(X)
#undef X
};

const char *shoal_coeff_name(int i) { return (i >= 0 && i < SHOAL_NCOEFF) ? coeff_names[i] : "?"; }
const char *shoal_coeff_unit(int i) { return (i >= 0 && i < SHOAL_NCOEFF) ? coeff_units[i] : "?"; }
const char *shoal_coeff_desc(int i) { return (i >= 0 && i < SHOAL_NCOEFF) ? coeff_descs[i] : "?"; }
int shoal_coeff_index(const char *name) {
    for (int i = 0; i < SHOAL_NCOEFF; i++)
        if (!strcmp(coeff_names[i], name)) return i;
    return -1;
}

/* ---- definitions ---- */

void shoal_vehicle_def_default(shoal_vehicle_def *def) {
    memset(def, 0, sizeof *def);
    def->rho_kg_m3 = 1030.0; /* sea water, as Prestero 2001 */
    def->g_m_s2 = 9.81;
    def->k_cf = 10.0;          /* vehicle/MODEL.md §5: Prestero's sea-trial factor */
    def->c_dc = 1.1;           /* 2-D cylinder crossflow drag (Hoerner), vehicle/MODEL.md §5 */
    def->c_yb_per_deg = 0.003; /* body lift slope per degree (5.46) */
    def->cd_axial = 0.0;       /* estimate from (5.22–5.25) */
}

shoal_status shoal_vehicle_def_replace(shoal_vehicle_def *def, size_t index, const shoal_module *m,
                                       shoal_error *err) {
    if (index >= def->nmod)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "replace: module index %zu out of range (vehicle has %zu)", index,
                               def->nmod);
    def->mods[index] = *m;
    return SHOAL_OK;
}

shoal_status shoal_vehicle_def_insert(shoal_vehicle_def *def, size_t index, const shoal_module *m,
                                      shoal_error *err) {
    if (def->nmod >= SHOAL_MAX_MODULES)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "insert: a vehicle holds at most %d modules", SHOAL_MAX_MODULES);
    if (index > def->nmod)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "insert: position %zu out of range (vehicle has %zu)", index,
                               def->nmod);
    memmove(&def->mods[index + 1], &def->mods[index], (def->nmod - index) * sizeof def->mods[0]);
    def->mods[index] = *m;
    def->nmod++;
    return SHOAL_OK;
}

shoal_status shoal_vehicle_def_remove(shoal_vehicle_def *def, size_t index, shoal_error *err) {
    if (index >= def->nmod)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "remove: module index %zu out of range (vehicle has %zu)", index,
                               def->nmod);
    memmove(&def->mods[index], &def->mods[index + 1],
            (def->nmod - index - 1) * sizeof def->mods[0]);
    def->nmod--;
    return SHOAL_OK;
}

/* ---- pieces of the assembly ---- */

/* Axial added-mass factor α of Table 5.1 (vehicle/MODEL.md §6), linear in l/d; above l/d = 7 Lamb's
 * k1
 * of the prolate spheroid of that fineness (it reproduces the table's 0.03585 at 7). */
static double axial_alpha(double fineness, int *extrapolated) {
    static const double ld[12] = {0.1, 0.2, 0.4, 0.6, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 5.0, 7.0};
    static const double al[12] = {6.148,  3.008, 1.428,  0.9078, 0.6514,  0.5,
                                  0.3038, 0.21,  0.1563, 0.122,  0.05912, 0.03585};
    *extrapolated = 0;
    if (fineness <= ld[0]) return al[0];
    for (int i = 0; i < 11; i++)
        if (fineness <= ld[i + 1])
            return al[i] + (al[i + 1] - al[i]) * (fineness - ld[i]) / (ld[i + 1] - ld[i]);
    /* Prolate spheroid, semi-axes a = l/2 > b = d/2, e² = 1 − (b/a)²:
     * α0 = 2(1 − e²)/e³ (½ ln((1 + e)/(1 − e)) − e), k1 = α0/(2 − α0) (Lamb). */
    *extrapolated = 1;
    double e = sqrt(1.0 - 1.0 / (fineness * fineness));
    double a0 = 2.0 * (1.0 - e * e) / (e * e * e) * (0.5 * log((1.0 + e) / (1.0 - e)) - e);
    return a0 / (2.0 - a0);
}

/* Antiderivatives of x|x| and x²|x|, for the closed-form cylinder strips. */
static double prim_x_absx(double x) { return x * x * fabs(x) / 3.0; }
static double prim_x2_absx(double x) { return x * x * x * fabs(x) / 4.0; }

/* ∫x|x|R dx and ∫x²|x|R dx over one module whose front face is at body x0 (x = x0 − ξ). A module
 * entirely on one side of the origin uses its S1..S4 (vehicle/MODEL.md §5); one the origin cuts is
  * split
 * at x = 0: closed form for a cylinder, quadrature of the profile otherwise (a tapered middle
 * too). */
static shoal_status module_abs_strips(const shoal_module *m, double x0, double *i1, double *i2,
                                      shoal_error *err) {
    const double *S = m->S;
    double xe = x0 - m->length_m; /* body x of the aft face */
    if (xe >= 0.0 || x0 <= 0.0) {
        double sgn = (xe >= 0.0) ? 1.0 : -1.0;
        *i1 = sgn * (x0 * x0 * S[0] - 2.0 * x0 * S[1] + S[2]);
        *i2 = sgn * (x0 * x0 * x0 * S[0] - 3.0 * x0 * x0 * S[1] + 3.0 * x0 * S[2] - S[3]);
        return SHOAL_OK;
    }
    if (m->kind == SHOAL_MODULE_MIDDLE && !(m->profile.d_aft_m > 0.0)) {
        double R = 0.5 * m->profile.d_m;
        *i1 = R * (prim_x_absx(x0) - prim_x_absx(xe));
        *i2 = R * (prim_x2_absx(x0) - prim_x2_absx(xe));
        return SHOAL_OK;
    }
    shoal_status st = shoal_module_integrate_x(m, x0, 1, 1, i1, err);
    if (st) return st;
    return shoal_module_integrate_x(m, x0, 2, 1, i2, err);
}

static int is_hull(const shoal_module *m) { return m->kind != SHOAL_MODULE_PROPELLER; }

/* Order: one nose first, middles, one tail, then propellers. */
static shoal_status check_order(const shoal_vehicle_def *def, shoal_error *err) {
    const char *f = def->source[0] ? def->source : NULL;
    if (def->nmod == 0)
        return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0, "vehicle '%s' has no modules",
                               def->name);
    if (def->mods[0].kind != SHOAL_MODULE_NOSE)
        return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                               "vehicle '%s': the first module must be a nose (got %s '%s')",
                               def->name, shoal_module_kind_name(def->mods[0].kind),
                               def->mods[0].name);
    size_t tail = 0, nprop = 0;
    for (size_t i = 1; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        switch (m->kind) {
        case SHOAL_MODULE_NOSE:
            return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                   "vehicle '%s': a second nose '%s' at position %zu", def->name,
                                   m->name, i + 1);
        case SHOAL_MODULE_MIDDLE:
            if (tail)
                return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                       "vehicle '%s': middle module '%s' behind the tail",
                                       def->name, m->name);
            break;
        case SHOAL_MODULE_TAIL:
            if (tail)
                return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                       "vehicle '%s': a second tail '%s'", def->name, m->name);
            if (!m->has_fins)
                return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                       "vehicle '%s': tail '%s' has no fins", def->name, m->name);
            tail = i;
            break;
        case SHOAL_MODULE_PROPELLER:
            if (!tail)
                return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                       "vehicle '%s': propeller '%s' must come after the tail",
                                       def->name, m->name);
            if (++nprop > 2)
                return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                       "vehicle '%s': at most 2 propellers", def->name);
            break;
        default:
            return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                                   "vehicle '%s': module '%s' has no kind", def->name, m->name);
        }
    }
    if (!tail)
        return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0, "vehicle '%s' has no tail",
                               def->name);
    return SHOAL_OK;
}

/* Adjacent hull modules meet at one diameter: the aft diameter of each (a nose's d, a middle's
 * d or d_aft) equals the front diameter of the next (a middle's or a tail's d) within
 * SHOAL_JOINT_TOL_M. A step in the hull is no vehicle the strip theory describes (and none that
 * could be built without an adapter); a change of diameter is a tapered middle (d_aft). */
shoal_status shoal_vehicle_def_check_joints(const shoal_vehicle_def *def, size_t *at,
                                            shoal_error *err) {
    const char *f = def->source[0] ? def->source : NULL;
    for (size_t i = 0; i + 1 < def->nmod; i++) {
        const shoal_module *a = &def->mods[i], *b = &def->mods[i + 1];
        if (!is_hull(a) || !is_hull(b)) continue;
        const double da = shoal_module_aft_diameter(a), db = shoal_module_front_diameter(b);
        if (fabs(da - db) <= SHOAL_JOINT_TOL_M) continue;
        if (at) *at = i + 1;
        return shoal_error_set(err, SHOAL_ERR_INVALID, f, 0, 0,
                               "vehicle '%s': %s '%s' (position %zu) ends at diameter %.4g m but "
                               "%s '%s' (position %zu) begins at %.4g m: adjacent modules must "
                               "meet within %.0f mm (declare a taper with d_aft on a middle "
                               "module)",
                               def->name, shoal_module_kind_name(a->kind), a->name, i + 1, da,
                               shoal_module_kind_name(b->kind), b->name, i + 2, db,
                               SHOAL_JOINT_TOL_M * 1e3);
    }
    return SHOAL_OK;
}

static void note(shoal_vehicle *v, const char *text) {
    size_t n = strlen(v->warnings);
    snprintf(v->warnings + n, sizeof v->warnings - n, "%s%s", n ? "; " : "", text);
}

/* ---- assembly, one stage per section of vehicle/MODEL.md ---- */

/* The hull's sums over its modules: total mass, volume, first moments (stations, y, z). */
typedef struct assemble_sums {
    double m_sum, V, ms, vs, my, mz;
} assemble_sums;

/* The strip integrals over the hull (vehicle/MODEL.md §5, §6): ∫R, ∫xR, ∫x|x|R, ∫x²|x|R of the
 * radius and ∫M, ∫xM, ∫x²M of the strip added mass, about the CB station. */
typedef struct assemble_strips {
    double iR, ixR, ixaR, ix2aR, iM, ixM, ix2M;
} assemble_strips;

/* Stations of the front faces (5.1): the sum of the hull lengths in front; the hull's length,
 * largest diameter and areas; the sums the mass properties are made of. */
static void assemble_stations(const shoal_vehicle_def *def, shoal_vehicle *v, assemble_sums *t) {
    double s = 0.0, m_sum = 0.0, V = 0.0, ms = 0.0, vs = 0.0, my = 0.0, mz = 0.0;
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        v->s0_m[i] = s;
        if (is_hull(m)) s += m->length_m;
        m_sum += m->mass_kg;
        V += m->volume_m3;
        ms += m->mass_kg * (v->s0_m[i] + m->cg_m[0]);
        vs += m->volume_m3 * (v->s0_m[i] + m->xi_b_m);
        my += m->mass_kg * m->cg_m[1];
        mz += m->mass_kg * m->cg_m[2];
        if (is_hull(m)) {
            v->length_m += m->length_m;
            if (m->diameter_m > v->diameter_m) v->diameter_m = m->diameter_m;
            v->ap_m2 += m->ap_m2;
            if (m->af_m2 > v->af_m2) v->af_m2 = m->af_m2;
        }
    }
    *t = (assemble_sums){m_sum, V, ms, vs, my, mz};
}

/* Mass properties (5.1–5.4, 5.11), then measured values over them (vehicle/MODEL.md §3). */
static void assemble_mass(const shoal_vehicle_def *def, const assemble_sums *t, shoal_vehicle *v) {
    const double rho = def->rho_kg_m3;
    const shoal_mass_override *mo = &def->mass;
    v->mass_override = *mo;
    v->mass_kg = mo->has_weight ? mo->weight_N / def->g_m_s2 : t->m_sum;
    v->volume_m3 = t->V;
    v->weight_N = v->mass_kg * def->g_m_s2;
    v->buoyancy_N = mo->has_buoyancy ? mo->buoyancy_N : rho * def->g_m_s2 * t->V;
    v->cg_station_m = t->ms / t->m_sum;
    v->cb_station_m = mo->has_cb_station ? mo->cb_station_m : t->vs / t->V;
    const double sB = v->cb_station_m;
    if (mo->has_rg) {
        memcpy(v->rg_m, mo->rg_m, sizeof v->rg_m);
    } else {
        v->rg_m[0] = sB - v->cg_station_m;
        v->rg_m[1] = t->my / t->m_sum;
        v->rg_m[2] = t->mz / t->m_sum;
    }
}

/* Inertia about the body origin: I_o = Σ [I_i + m_i((ρ·ρ)𝟙 − ρρᵀ)] (parallel axes), and the
 * published method's diagonal about the vehicle CG (5.8–5.10) for the report (vehicle/MODEL.md
 * §3). */
static void assemble_inertia(const shoal_vehicle_def *def, shoal_vehicle *v) {
    const double sB = v->cb_station_m;
    double Io[9] = {0};
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        double r[3] = {sB - (v->s0_m[i] + m->cg_m[0]), m->cg_m[1], m->cg_m[2]};
        double rr = r[0] * r[0] + r[1] * r[1] + r[2] * r[2];
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++)
                Io[3 * a + b] += m->inertia_kgm2[3 * a + b] +
                                 m->mass_kg * ((a == b ? rr : 0.0) - r[a] * r[b]);
        double rc[3] = {r[0] - v->rg_m[0], r[1] - v->rg_m[1], r[2] - v->rg_m[2]};
        v->inertia_diag_cg_kgm2[0] += m->inertia_kgm2[0] +
                                      m->mass_kg * (rc[1] * rc[1] + rc[2] * rc[2]);
        v->inertia_diag_cg_kgm2[1] += m->inertia_kgm2[4] +
                                      m->mass_kg * (rc[0] * rc[0] + rc[2] * rc[2]);
        v->inertia_diag_cg_kgm2[2] += m->inertia_kgm2[8] +
                                      m->mass_kg * (rc[0] * rc[0] + rc[1] * rc[1]);
    }
    if (def->mass.has_inertia) memcpy(Io, def->mass.inertia_kgm2, sizeof Io);
    memcpy(v->inertia_kgm2, Io, sizeof Io);
}

/* Strip integrals over the hull, as module sums with x = x0 − ξ (vehicle/MODEL.md §5, §6).
 * S5..S7 are proportional to ρ: rescale from the density the module was computed for. */
static shoal_status assemble_strip_integrals(const shoal_vehicle_def *def, const shoal_vehicle *v,
                                             assemble_strips *out, shoal_error *err) {
    const double rho = def->rho_kg_m3, sB = v->cb_station_m;
    double iR = 0, ixR = 0, ixaR = 0, ix2aR = 0, iM = 0, ixM = 0, ix2M = 0;
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        if (!is_hull(m)) continue;
        const double *S = m->S, x0 = sB - v->s0_m[i];
        double k = m->rho_kg_m3 > 0 ? rho / m->rho_kg_m3 : 1.0;
        iR += S[0];
        ixR += x0 * S[0] - S[1];
        double a1, a2;
        shoal_status st = module_abs_strips(m, x0, &a1, &a2, err);
        if (st) return st;
        ixaR += a1;
        ix2aR += a2;
        iM += k * S[4];
        ixM += k * (x0 * S[4] - S[5]);
        ix2M += k * (x0 * x0 * S[4] - 2.0 * x0 * S[5] + S[6]);
    }
    *out = (assemble_strips){iR, ixR, ixaR, ix2aR, iM, ixM, ix2M};
    return SHOAL_OK;
}

/* Fins: the tail's set; post at body x_fin (vehicle/MODEL.md §5, §7). */
static void assemble_fins(const shoal_vehicle_def *def, const shoal_module *tail,
                          shoal_vehicle *v) {
    const shoal_fin_set *fin = &tail->fins;
    size_t it = (size_t)(tail - def->mods);
    v->has_fins = 1;
    v->x_fin_m = v->cb_station_m - (v->s0_m[it] + fin->xi_post_m);
    v->delta_max_rad = fin->delta_max_rad;
    v->rate_max_rad_s = fin->rate_max_rad_s;
}

/* Drag (vehicle/MODEL.md §5): axial, crossflow over the hull strips and the fins, fin roll. */
static void assemble_drag(const shoal_vehicle_def *def, const shoal_fin_set *fin,
                          const assemble_strips *t, shoal_vehicle *v, shoal_coeffs *c) {
    const double rho = def->rho_kg_m3;
    const double Sf = fin->area_m2, cdf = fin->cdf, xf = v->x_fin_m;
    /* Axial drag (5.22–5.25). */
    const double l = v->length_m, d = v->diameter_m;
    if (def->cd_axial > 0) {
        v->cd_axial = def->cd_axial;
    } else {
        const double c_ss = 3.397e-3; /* Schoenherr flat-plate value */
        v->cd_axial = c_ss * SHOAL_PI * v->ap_m2 / v->af_m2 *
                      (1.0 + 60.0 * pow(d / l, 3) + 0.0025 * (l / d));
    }
    c->Xuu = -0.5 * rho * v->cd_axial * v->af_m2;

    /* Crossflow drag (5.26, with x|x| and x²|x|): hull strips plus two fins per plane. */
    c->Yvv = c->Zww = -rho * def->c_dc * t->iR - rho * Sf * cdf;
    c->Mww = rho * def->c_dc * t->ixR + rho * Sf * cdf * xf;
    c->Nvv = -c->Mww;
    c->Yrr = -rho * def->c_dc * t->ixaR - rho * Sf * cdf * xf * fabs(xf);
    c->Zqq = -c->Yrr;
    c->Mqq = c->Nrr = -rho * def->c_dc * t->ix2aR - rho * Sf * cdf * xf * xf * fabs(xf);
    /* Roll drag of the fins at their mean height (5.27–5.28, as a drag). */
    c->Kpp = -rho * Sf * cdf * pow(fin->r_mean_m, 3);
}

/* Added mass (5.38–5.43) and its couplings (5.44, 5.45) (vehicle/MODEL.md §6). */
static void assemble_added_mass(const shoal_vehicle_def *def, const shoal_fin_set *fin,
                                const assemble_strips *t, shoal_vehicle *v, shoal_coeffs *c,
                                shoal_coeff_parts *p) {
    const double rho = def->rho_kg_m3, l = v->length_m, d = v->diameter_m;
    int extrap = 0;
    double alpha = axial_alpha(l / d, &extrap);
    if (extrap) {
        char buf[160];
        snprintf(buf, sizeof buf,
                 "l/d = %.3g above Table 5.1: axial added-mass alpha = %.5g from the prolate "
                 "spheroid",
                 l / d, alpha);
        note(v, buf);
    }
    c->Xudot = -(4.0 * alpha * rho * SHOAL_PI / 3.0) * (l / 2.0) * (d / 2.0) * (d / 2.0);
    c->Yvdot = c->Zwdot = -t->iM;
    c->Mwdot = c->Zqdot = t->ixM;
    c->Nvdot = c->Yrdot = -t->ixM;
    c->Mqdot = c->Nrdot = -t->ix2M;
    {
        double span = fin->xi_f2_m - fin->xi_f1_m, a4 = pow(fin->a_fin_m, 4);
        c->Kpdot = -(2.0 * rho * a4 / SHOAL_PI) * span;
    }
    /* Added-mass couplings (5.44, 5.45). */
    c->Xwq = c->Zwdot;
    c->Xqq = c->Zqdot;
    c->Xvr = -c->Yvdot;
    c->Xrr = -c->Yrdot;
    p->Yura = c->Xudot;
    c->Ywp = -c->Zwdot;
    c->Ypq = -c->Zqdot;
    p->Zuqa = -c->Xudot;
    c->Zvp = c->Yvdot;
    c->Zrp = c->Yrdot;
    p->Muwa = -(c->Zwdot - c->Xudot);
    c->Mvp = -c->Yrdot;
    c->Mrp = c->Kpdot - c->Nrdot;
    p->Muqa = -c->Zqdot;
    p->Nuva = -(c->Xudot - c->Yvdot);
    c->Nwp = c->Zqdot;
    c->Npq = -(c->Kpdot - c->Mqdot);
    p->Nura = c->Yrdot;
}

/* Lift (vehicle/MODEL.md §7): the body's and the fins'. */
static void assemble_lift(const shoal_vehicle_def *def, const shoal_fin_set *fin, shoal_vehicle *v,
                          shoal_coeffs *c, shoal_coeff_parts *p) {
    const double rho = def->rho_kg_m3, sB = v->cb_station_m, l = v->length_m, d = v->diameter_m;
    const double Sf = fin->area_m2, xf = v->x_fin_m;
    /* Body lift (5.46–5.52) at x_cp = s_B − 0.65 l. */
    double fineness = l / d;
    if (fineness < 6.7 || fineness > 10.0) {
        char buf[128];
        snprintf(buf, sizeof buf, "l/d = %.3g outside 6.7..10, where the body-lift slope holds",
                 fineness);
        note(v, buf);
    }
    double cydb = def->c_yb_per_deg * SHOAL_RAD_TO_DEG * fineness; /* per rad */
    v->x_cp_m = sB - 0.65 * l;
    p->Yuvl = p->Zuwl = -0.5 * rho * d * d * cydb;
    p->Muwl = -v->x_cp_m * p->Zuwl;
    p->Nuvl = v->x_cp_m * p->Yuvl;

    /* Fin lift (5.53–5.60), a fin pair ½ρC_LαS_fin u²δ_e, δ_e from (5.56, 5.57). */
    double L = 0.5 * rho * fin->cl_alpha_per_rad * Sf;
    c->Yuudr = L;
    p->Yuvf = -L;
    p->Yurf = -L * xf;
    c->Zuuds = -L;
    p->Zuwf = -L;
    p->Zuqf = L * xf;
    c->Muuds = -xf * c->Zuuds;
    p->Muwf = -xf * p->Zuwf;
    p->Muqf = -xf * p->Zuqf;
    c->Nuudr = xf * c->Yuudr;
    p->Nuvf = xf * p->Yuvf;
    p->Nurf = xf * p->Yurf;
}

/* The whole model's coefficients (vehicle/MODEL.md §9): the combined u-products (5.66), kept
 // clang-format off
 * raw with their parts; the crossflow calibration (§5); single-coefficient overrides, last,
 // clang-format on
 * flagged for the report. */
static shoal_status assemble_combine(const shoal_vehicle_def *def, shoal_coeffs c,
                                     const shoal_coeff_parts *p, shoal_vehicle *v,
                                     shoal_error *err) {
    c.Yuv = p->Yuvl + p->Yuvf;
    c.Yur = p->Yura + p->Yurf;
    c.Zuw = p->Zuwl + p->Zuwf;
    c.Zuq = p->Zuqa + p->Zuqf;
    c.Muw = p->Muwa + p->Muwl + p->Muwf;
    c.Muq = p->Muqa + p->Muqf;
    c.Nuv = p->Nuva + p->Nuvl + p->Nuvf;
    c.Nur = p->Nura + p->Nurf;

    v->raw = c;
    v->parts = *p;

    /* Calibration of the eight quadratic crossflow coefficients (vehicle/MODEL.md §5). */
#define CAL(name) c.name *= def->k_cf;
    SHOAL_CROSSFLOW_TABLE(CAL)
#undef CAL

    for (int i = 0; i < def->n_override; i++) {
        int k = def->override_idx[i];
        if (k < 0 || k >= SHOAL_NCOEFF || !isfinite(def->override_val[i]))
            return shoal_error_set(err, SHOAL_ERR_RANGE, def->source, 0, 0,
                                   "vehicle '%s': bad coefficient override #%d", def->name, i);
        *shoal_coeff_ptr(&c, k) = def->override_val[i];
        v->overridden[k] = 1;
    }
    v->c = c;
    return SHOAL_OK;
}

/* Propellers at their discs (vehicle/MODEL.md §8). */
static void assemble_propellers(const shoal_vehicle_def *def, shoal_vehicle *v) {
    const double sB = v->cb_station_m;
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        if (m->kind != SHOAL_MODULE_PROPELLER) continue;
        v->prop[v->nprop] = m->prop;
        v->x_prop_m[v->nprop] = sB - (v->s0_m[i] + m->prop.xi_m);
        v->nprop++;
    }
}

/* Energy: the batteries' usable energy and every module's hotel load (vehicle/MODEL.md §2). */
static void assemble_energy(const shoal_vehicle_def *def, shoal_vehicle *v) {
    for (size_t i = 0; i < def->nmod; i++) {
        const shoal_module *m = &def->mods[i];
        v->energy_J += shoal_module_energy_J(m);
        v->hotel_W += shoal_module_hotel_W(m);
        v->tx_J += m->elec.tx_J;
        v->nbattery += m->elec.has_battery;
        shoal_sensor_suite_merge(&v->sensors, &m->sensors);
    }
}

shoal_status shoal_vehicle_assemble(const shoal_vehicle_def *def, shoal_vehicle *out,
                                    shoal_error *err) {
    shoal_status st = check_order(def, err);
    if (!st) st = shoal_vehicle_def_check_joints(def, NULL, err);
    if (st) return st;
    if (!(def->rho_kg_m3 > 0) || !(def->g_m_s2 > 0) || !(def->k_cf > 0) || !(def->c_dc >= 0))
        return shoal_error_set(err, SHOAL_ERR_RANGE, def->source, 0, 0,
                               "vehicle '%s': density, gravity and k_cf must be > 0", def->name);

    /* Built in a local copy: out is untouched on failure (CONTRIBUTING.md §6). */
    static const shoal_vehicle zero;
    shoal_vehicle v = zero;
    snprintf(v.name, sizeof v.name, "%s", def->name);
    v.rho_kg_m3 = def->rho_kg_m3;
    v.g_m_s2 = def->g_m_s2;
    v.k_cf = def->k_cf;
    v.nmod = def->nmod;
    v.surface = def->surface != 0;

    const shoal_module *tail = NULL;
    for (size_t i = 0; i < def->nmod; i++)
        if (def->mods[i].kind == SHOAL_MODULE_TAIL) tail = &def->mods[i];
    assemble_sums sums;
    assemble_stations(def, &v, &sums);
    if (!(sums.m_sum > 0) || !(sums.V > 0))
        return shoal_error_set(err, SHOAL_ERR_INVALID, def->source, 0, 0,
                               "vehicle '%s': total mass and volume must be > 0", def->name);
    assemble_mass(def, &sums, &v);
    assemble_inertia(def, &v);
    assemble_strips strips;
    if ((st = assemble_strip_integrals(def, &v, &strips, err))) return st;
    assemble_fins(def, tail, &v);

    shoal_coeffs c = {0};
    shoal_coeff_parts p = {0};
    assemble_drag(def, &tail->fins, &strips, &v, &c);
    assemble_added_mass(def, &tail->fins, &strips, &v, &c, &p);
    assemble_lift(def, &tail->fins, &v, &c, &p);
    if ((st = assemble_combine(def, c, &p, &v, err))) return st;
    assemble_propellers(def, &v);
    assemble_energy(def, &v);

    st = shoal_vehicle_mass_matrix(&v, err);
    if (st) return st;
    *out = v;
    return SHOAL_OK;
}
