/* shoal_vehicle.h — the face of vehicle/: assembly of a vehicle model from modules
 * (vehicle/MODEL.md
 * §3–§9), its 6-DOF nonlinear dynamics, and actuators.
 *
 * Conventions (CONTRIBUTING.md §5, vehicle/MODEL.md §0)
 *   SI units; radians inside (degrees only in files people write and in printouts).
 *   Earth frame NED (x north, y east, z down). Body frame x forward, y starboard, z down.
 *   Body origin at the centre of buoyancy (CB). Station s = distance aft of the nose tip;
 *   body x = s_B − s.
 *   η = [x y z φ θ ψ], ν = [u v w p q r], τ = [X Y Z K M N] (SNAME order).
 *   Quaternion order (w, x, y, z), rotating body to earth.
 *   State vector (13): [x y z | qw qx qy qz | u v w p q r].
 *   δs > 0 trailing edge down (nose down); δr > 0 trailing edge to port (nose to port).
 *
 * Model / state / scratch (CONTRIBUTING.md §2): shoal_vehicle is built once by
  * shoal_vehicle_assemble
 * and is const in every step; the state is a double[13] plus shoal_actuators.
 */
#ifndef SHOAL_VEHICLE_H
#define SHOAL_VEHICLE_H

#include <stddef.h>

#include "../modules/shoal_modules.h"

#ifdef __cplusplus
extern "C" {
#endif

#define SHOAL_MAX_MODULES 16
#define SHOAL_NSTATE 13

/* Every coefficient of the model: X(field, SNAME-ASCII key, unit, description).
 * The field names are the JSON keys of `shoal model --json`. Values are SI, per radian. */
#define SHOAL_COEFF_TABLE(X)                          \
    X(Xuu, "kg/m", "axial drag X_u|u|")               \
    X(Xudot, "kg", "axial added mass X_udot")         \
    X(Xwq, "kg", "added-mass coupling X_wq")          \
    X(Xqq, "kg*m", "added-mass coupling X_qq")        \
    X(Xvr, "kg", "added-mass coupling X_vr")          \
    X(Xrr, "kg*m", "added-mass coupling X_rr")        \
    X(Yvv, "kg/m", "crossflow drag Y_v|v|")           \
    X(Yrr, "kg*m", "crossflow drag Y_r|r|")           \
    X(Yuv, "kg/m", "body + fin lift Y_uv")            \
    X(Yvdot, "kg", "added mass Y_vdot")               \
    X(Yrdot, "kg*m", "added mass Y_rdot")             \
    X(Yur, "kg", "added mass + fin lift Y_ur")        \
    X(Ywp, "kg", "added-mass coupling Y_wp")          \
    X(Ypq, "kg*m", "added-mass coupling Y_pq")        \
    X(Yuudr, "kg/m", "rudder lift Y_uu_dr")           \
    X(Zww, "kg/m", "crossflow drag Z_w|w|")           \
    X(Zqq, "kg*m", "crossflow drag Z_q|q|")           \
    X(Zuw, "kg/m", "body + fin lift Z_uw")            \
    X(Zwdot, "kg", "added mass Z_wdot")               \
    X(Zqdot, "kg*m", "added mass Z_qdot")             \
    X(Zuq, "kg", "added mass + fin lift Z_uq")        \
    X(Zvp, "kg", "added-mass coupling Z_vp")          \
    X(Zrp, "kg*m", "added-mass coupling Z_rp")        \
    X(Zuuds, "kg/m", "stern-plane lift Z_uu_ds")      \
    X(Kpp, "kg*m^2", "roll drag K_p|p|")              \
    X(Kpdot, "kg*m^2", "roll added mass K_pdot")      \
    X(Mww, "kg", "crossflow drag M_w|w|")             \
    X(Mqq, "kg*m^2", "crossflow drag M_q|q|")         \
    X(Muw, "kg", "added mass + body + fin lift M_uw") \
    X(Mwdot, "kg*m", "added mass M_wdot")             \
    X(Mqdot, "kg*m^2", "added mass M_qdot")           \
    X(Muq, "kg*m", "added mass + fin lift M_uq")      \
    X(Mvp, "kg*m", "added-mass coupling M_vp")        \
    X(Mrp, "kg*m^2", "added-mass coupling M_rp")      \
    X(Muuds, "kg", "stern-plane moment M_uu_ds")      \
    X(Nvv, "kg", "crossflow drag N_v|v|")             \
    X(Nrr, "kg*m^2", "crossflow drag N_r|r|")         \
    X(Nuv, "kg", "added mass + body + fin lift N_uv") \
    X(Nvdot, "kg*m", "added mass N_vdot")             \
    X(Nrdot, "kg*m^2", "added mass N_rdot")           \
    X(Nur, "kg*m", "added mass + fin lift N_ur")      \
    X(Nwp, "kg*m", "added-mass coupling N_wp")        \
    X(Npq, "kg*m^2", "added-mass coupling N_pq")      \
    X(Nuudr, "kg", "rudder moment N_uu_dr")

/* The components the combined coefficients are made of (vehicle/MODEL.md §6, §7, §9), for the
 * report. */
#define SHOAL_PART_TABLE(X)             \
    X(Yura, "kg", "added mass Y_ura")   \
    X(Zuqa, "kg", "added mass Z_uqa")   \
    X(Muwa, "kg", "added mass M_uwa")   \
    X(Muqa, "kg*m", "added mass M_uqa") \
    X(Nuva, "kg", "added mass N_uva")   \
    X(Nura, "kg*m", "added mass N_ura") \
    X(Yuvl, "kg/m", "body lift Y_uvl")  \
    X(Zuwl, "kg/m", "body lift Z_uwl")  \
    X(Muwl, "kg", "body lift M_uwl")    \
    X(Nuvl, "kg", "body lift N_uvl")    \
    X(Yuvf, "kg/m", "fin lift Y_uvf")   \
    X(Yurf, "kg", "fin lift Y_urf")     \
    X(Zuwf, "kg/m", "fin lift Z_uwf")   \
    X(Zuqf, "kg", "fin lift Z_uqf")     \
    X(Muwf, "kg", "fin lift M_uwf")     \
    X(Muqf, "kg*m", "fin lift M_uqf")   \
    X(Nuvf, "kg", "fin lift N_uvf")     \
    X(Nurf, "kg*m", "fin lift N_urf")

/* The eight quadratic crossflow coefficients that k_cf multiplies (vehicle/MODEL.md §5). */
#define SHOAL_CROSSFLOW_TABLE(X) X(Yvv) X(Zww) X(Yrr) X(Zqq) X(Mww) X(Nvv) X(Mqq) X(Nrr)

typedef struct shoal_coeffs {
#define SHOAL_X_FIELD(name, unit, desc) double name;
    SHOAL_COEFF_TABLE(SHOAL_X_FIELD)
#undef SHOAL_X_FIELD
} shoal_coeffs;

typedef struct shoal_coeff_parts {
#define SHOAL_X_FIELD(name, unit, desc) double name;
    SHOAL_PART_TABLE(SHOAL_X_FIELD)
#undef SHOAL_X_FIELD
} shoal_coeff_parts;

enum {
#define SHOAL_X_ENUM(name, unit, desc) SHOAL_C_##name,
    SHOAL_COEFF_TABLE(SHOAL_X_ENUM)
#undef SHOAL_X_ENUM
        SHOAL_NCOEFF
};

/* Table access by index, in table order. */
const char *shoal_coeff_name(int i);
const char *shoal_coeff_unit(int i);
const char *shoal_coeff_desc(int i);
int shoal_coeff_index(const char *name); /* -1 if unknown */
static inline double *shoal_coeff_ptr(shoal_coeffs *c, int i) { return (double *)c + i; }
static inline double shoal_coeff_get(const shoal_coeffs *c, int i) {
    return ((const double *)c)[i];
}

/* Measured mass properties a vehicle file may impose over the assembled ones (vehicle/MODEL.md §3).
 * */
typedef struct shoal_mass_override {
    int has_weight, has_buoyancy, has_cb_station, has_rg, has_inertia, has_mass_matrix_diag;
    double weight_N, buoyancy_N, cb_station_m;
    double rg_m[3];
    double inertia_kgm2[9]; /* about the body origin (CB) */
} shoal_mass_override;

/* What a vehicle is made of: the definition the model is assembled from. */
typedef struct shoal_vehicle_def {
    char name[SHOAL_NAME_MAX];
    char source[256]; /* file it came from, for reports */
    size_t nmod;
    shoal_module mods[SHOAL_MAX_MODULES]; /* nose to tail (propellers after the tail) */
    double rho_kg_m3;                     /* water density, default 1030 */
    double g_m_s2;                        /* default 9.81 */
    double k_cf;         /* crossflow calibration, default 10 (vehicle/MODEL.md §5) */
    double c_dc;         /* hull crossflow drag coefficient, default 1.1 */
    double c_yb_per_deg; /* body-lift slope c_yβ, default 0.003 /deg */
    double cd_axial;     /* explicit axial c_d; 0 = estimate (5.22–5.25) */
    shoal_mass_override mass;
    int n_override; /* coefficient overrides, applied last */
    int override_idx[SHOAL_NCOEFF];
    double override_val[SHOAL_NCOEFF];
    int surface; /* 1: a surface craft, held at z = 0 and level (vehicle/MODEL.md §9); 0 (default)
                    a free 6-DOF vehicle. Set by a vehicle file's `kind: surface` or a fleet or
                    scenario entry's, kept by every reconfiguration of the definition. */
} shoal_vehicle_def;

void shoal_vehicle_def_default(shoal_vehicle_def *def);

/* Reconfiguration on a definition (then re-assemble). Index 0 = nose. */
shoal_status shoal_vehicle_def_replace(shoal_vehicle_def *def, size_t index, const shoal_module *m,
                                       shoal_error *err);
shoal_status shoal_vehicle_def_insert(shoal_vehicle_def *def, size_t index, const shoal_module *m,
                                      shoal_error *err);
shoal_status shoal_vehicle_def_remove(shoal_vehicle_def *def, size_t index, shoal_error *err);

/* Largest step in diameter two adjacent hull modules may meet with, m. */
#define SHOAL_JOINT_TOL_M 1e-3

/* Every joint of the hull: the aft diameter of each module equals the front diameter of the next
 * (shoal_module_aft_diameter / shoal_module_front_diameter) within SHOAL_JOINT_TOL_M; a change of
 * diameter is declared by a tapered middle (d_aft). On a mismatch, *at (may be NULL) is the
 * index of the later module of the pair and the message names both. Assembly calls it. */
shoal_status shoal_vehicle_def_check_joints(const shoal_vehicle_def *def, size_t *at,
                                            shoal_error *err);

/* The kind: key of a vehicle file, a fleet entry or a scenario group, one reader for all: auv (a
 * free 6-DOF vehicle, *surface = 0) or surface (*surface = 1). Anything else is refused at the
 * node's file:line:column. */
shoal_status shoal_vehicle_kind_from_node(const shoal_doc *doc, const shoal_node *n, int *surface,
                                          shoal_error *err);
/* Load a vehicle YAML file: modules by catalogue name or inline, overrides, its kind. */
shoal_status shoal_vehicle_def_load(const char *path, shoal_vehicle_def *def, shoal_error *err);
/* Same from an already parsed map node (scenario files embed vehicles). base_dir resolves
 * relative catalogue paths. */
shoal_status shoal_vehicle_def_from_node(const shoal_doc *doc, const shoal_node *map,
                                         const char *base_dir, shoal_vehicle_def *def,
                                         shoal_error *err);

/* The assembled model: const during every step. */
typedef struct shoal_vehicle {
    char name[SHOAL_NAME_MAX];
    double rho_kg_m3, g_m_s2;
    double mass_kg, volume_m3;
    double weight_N, buoyancy_N;       /* W = m g, B = ρ g V (or measured) */
    double rg_m[3];                    /* CG in body frame */
    double inertia_kgm2[9];            /* about the body origin, row-major */
    double length_m, diameter_m;       /* l = Σ l_i, d = max d_i */
    double ap_m2, af_m2;               /* Σ A_p,i, max A_f,i */
    double cb_station_m, cg_station_m; /* s_B, s_G from the nose tip */
    double cd_axial;                   /* c_d used for X_u|u| */
    double x_cp_m;                     /* body-lift centre of pressure, body x */
    double k_cf;
    shoal_coeffs c;   /* calibrated, combined, overrides applied */
    shoal_coeffs raw; /* before k_cf and overrides (parts as computed) */
    shoal_coeff_parts parts;
    unsigned char overridden[SHOAL_NCOEFF];
    shoal_mass_override mass_override; /* what was imposed, for the report */
    double inertia_diag_cg_kgm2[3]; /* the published method's diagonal about the CG (5.8–5.10) */

    /* fins (first finned tail) */
    int has_fins;
    double x_fin_m; /* fin post, body x */
    double delta_max_rad, rate_max_rad_s;
    /* propellers */
    int nprop;
    shoal_propeller prop[2];
    double x_prop_m[2]; /* body x of each disc */
    /* energy: sums over the modules (shoal_module_energy_J, shoal_module_hotel_W) */
    double energy_J;            /* usable battery energy, J (0: no battery, no energy model) */
    double hotel_W;             /* hotel load, W */
    double tx_J;                /* energy per message sent (the modems'), J */
    int nbattery;               /* battery modules */
    shoal_sensor_suite sensors; /* the union of the modules' sensors (first of a kind) */

    double mass_matrix[36];  /* M_RB + M_A, row-major, ν order */
    double mass_inverse[36]; /* its inverse, computed once here; for a surface craft the
                                planar constraint's: the inverse of the (u, v, r) block of M in
                                those rows and columns, zeros elsewhere (vehicle/MODEL.md §9) */
    int surface;             /* the definition's: a planar surface craft (vehicle/MODEL.md §9) */

    size_t nmod;
    double s0_m[SHOAL_MAX_MODULES]; /* station of each module's front face */
    char warnings[512];             /* e.g. l/d outside the body-lift range, α extrapolated */
} shoal_vehicle;

/* Assemble the model from its definition (vehicle/MODEL.md §3–§9). out is untouched on failure. */
shoal_status shoal_vehicle_assemble(const shoal_vehicle_def *def, shoal_vehicle *out,
                                    shoal_error *err);

/* Fill v->mass_matrix = M_RB + M_A from mass_kg, rg_m, inertia_kgm2 and the acceleration
 * coefficients in v->c (X_udot, Y_vdot, Z_wdot, K_pdot, M_qdot, N_rdot, Y_rdot, Z_qdot, M_wdot,
 * N_vdot), and v->mass_inverse = its inverse (LAPACK), or for v->surface the planar
 * constraint's inverse (the (u, v, r) block's). Called by assembly and after overrides. */
shoal_status shoal_vehicle_mass_matrix(shoal_vehicle *v, shoal_error *err);

/* ---- dynamics (vehicle/MODEL.md §9) ---- */

/* Actuator state and commands: fin angles (rad) and propeller rate (rev/s). */
typedef struct shoal_actuators {
    double delta_r_rad;
    double delta_s_rad;
    double n_rps;
} shoal_actuators;

/* Force terms that can be switched off for property tests (all on by default). */
enum {
    SHOAL_TERM_RESTORING = 1u << 0,
    SHOAL_TERM_DRAG = 1u << 1, /* axial, crossflow and roll drag */
    SHOAL_TERM_LIFT = 1u << 2, /* body and fin lift, control surfaces */
    SHOAL_TERM_THRUST = 1u << 3,
    SHOAL_TERM_ADDED_MASS_VEL = 1u << 4, /* added-mass velocity-product terms */
    SHOAL_TERM_RIGID_BODY = 1u << 5,     /* rigid-body Coriolis/centripetal */
    SHOAL_TERM_ALL = 0x3Fu
};

/* ν̇ and η̇ for state x under actuators a and body-frame current nu_c (6, may be NULL). */
void shoal_vehicle_deriv(const shoal_vehicle *v, const double x[SHOAL_NSTATE],
                         const shoal_actuators *a, const double nu_c[6], unsigned terms,
                         double xdot[SHOAL_NSTATE]);

/* The planar constraint of a surface craft (vehicle/MODEL.md §9), as a projection of the state
 * after an integration step: with on = 1, z = 0, heave w = 0, roll and pitch rates p = q = 0 and
 * the quaternion's x and y parts 0 (the renormalisation that follows makes it the nearest unit
 * quaternion of yaw alone, so roll and pitch are 0); with on = 0 nothing changes. Written as
 * selects without a branch, so the fleet's vector loop evaluates the same function per lane. */
static inline void shoal_vehicle_surface_project(int on, double x[SHOAL_NSTATE]) {
    x[2] = on ? 0.0 : x[2];
    x[4] = on ? 0.0 : x[4];
    x[5] = on ? 0.0 : x[5];
    x[9] = on ? 0.0 : x[9];
    x[10] = on ? 0.0 : x[10];
    x[11] = on ? 0.0 : x[11];
}

/* One RK4 step of dt_s with actuators held; a surface craft's state projected onto its
 * constraint (shoal_vehicle_surface_project); renormalises the quaternion. */
void shoal_vehicle_rk4(const shoal_vehicle *v, double x[SHOAL_NSTATE], const shoal_actuators *a,
                       const double nu_c[6], unsigned terms, double dt_s);

/* Move actuators toward their commands over dt_s: fins saturate at ±δ_max and slew at most
 * rate_max; the propeller follows with a first-order lag and saturates at max rpm. */
void shoal_actuators_step(const shoal_vehicle *v, shoal_actuators *state,
                          const shoal_actuators *cmd, double dt_s);
/* The propeller lag's factor over dt_s, exp(−dt_s/τ) (0 without a lag), which
 * shoal_actuators_step computes at every call. A stepper with a fixed dt computes it once and
 * calls shoal_actuators_step_with: the same bits, without an exp per vehicle-step. */
double shoal_actuators_decay(const shoal_vehicle *v, double dt_s);
void shoal_actuators_step_with(const shoal_vehicle *v, shoal_actuators *state,
                               const shoal_actuators *cmd, double dt_s, double decay);

/* Euler angles (φ, θ, ψ) of a unit quaternion (w, x, y, z), rad. */
void shoal_quat_to_euler(const double q[4], double euler[3]);
/* θ and ψ of shoal_quat_to_euler alone (the same bits), rad. */
double shoal_quat_pitch(const double q[4]);
double shoal_quat_yaw(const double q[4]);
void shoal_euler_to_quat(const double euler[3], double q[4]);

/* Electrical power (W) the propellers draw at relative surge u_r and rate n: Σ P_shaft/η
 * (vehicle/terms/power.h). */
double shoal_vehicle_prop_power(const shoal_vehicle *v, double u_r_m_s, double n_rps);

/* Propeller thrust (N) and torque reaction on the body (N·m) at surge u and rate n. */
void shoal_propeller_force(const shoal_propeller *p, double rho, double u_m_s, double n_rps,
                           double *thrust_N, double *torque_Nm);

#ifdef __cplusplus
}
#endif
#endif
