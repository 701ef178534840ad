/* actuators.c — fin and propeller actuators (vehicle/MODEL.md §2, §7, §8).
 *
 * Fins: δ ← δ + clamp(clamp(δ_cmd, ±δ_max) − δ, ±δ̇_max·dt): saturation, then a slew-rate limit.
 * Propeller: n_cmd saturates at ±n_max, and n follows with a first-order lag τ ṅ = n_cmd − n,
 * discretised exactly over the step: n ← n_cmd + (n − n_cmd)·e^(−dt/τ), so the lag is stable for
 * any dt. A limit or time constant ≤ 0 means none (instant / unlimited).
 */
#include <math.h>

#include "shoal_terms.h"
#include "shoal_vehicle.h"

/* x clamped to [−lim, lim] (lim > 0), NaN kept, as x > lim ? lim : (x < −lim ? −lim : x); written
 * as a minimum then a maximum so the compiler emits minsd/maxsd, not two branches that mispredict
 * on noisy fin commands (the same bits). */
static double clampd(double x, double lim) {
    const double hi = lim < x ? lim : x;
    return -lim > hi ? -lim : hi;
}

/* One fin pair: saturate the command, then move at most rate·dt toward it. */
static double fin_step(double cur, double cmd, double dmax, double rate, double dt) {
    const double target = dmax > 0.0 ? clampd(cmd, dmax) : cmd;
    if (rate <= 0.0) return target;
    return cur + clampd(target - cur, rate * dt);
}

double shoal_actuators_decay(const shoal_vehicle *v, double dt_s) {
    if (v->nprop < 1 || !(v->prop[0].tau_s > 0.0)) return 0.0;
    return exp(-dt_s / v->prop[0].tau_s);
}

void shoal_actuators_step_with(const shoal_vehicle *v, shoal_actuators *state,
                               const shoal_actuators *cmd, double dt_s, double decay) {
    state->delta_r_rad = fin_step(state->delta_r_rad, cmd->delta_r_rad, v->delta_max_rad,
                                  v->rate_max_rad_s, dt_s);
    state->delta_s_rad = fin_step(state->delta_s_rad, cmd->delta_s_rad, v->delta_max_rad,
                                  v->rate_max_rad_s, dt_s);

    if (v->nprop < 1) {
        state->n_rps = cmd->n_rps;
        return;
    }
    const shoal_propeller *p = &v->prop[0]; /* one shaft rate for every propeller */
    const double nmax = p->max_rpm / 60.0;  /* rev/s */
    const double target = nmax > 0.0 ? clampd(cmd->n_rps, nmax) : cmd->n_rps;
    if (p->tau_s > 0.0)
        state->n_rps = target + (state->n_rps - target) * decay;
    else
        state->n_rps = target;
}

void shoal_actuators_step(const shoal_vehicle *v, shoal_actuators *state,
                          const shoal_actuators *cmd, double dt_s) {
    shoal_actuators_step_with(v, state, cmd, dt_s, shoal_actuators_decay(v, dt_s));
}

void shoal_propeller_force(const shoal_propeller *p, double rho, double u_m_s, double n_rps,
                           double *thrust_N, double *torque_Nm) {
    shoal_term_propeller(p, rho, u_m_s, n_rps, thrust_N, torque_Nm);
}

double shoal_vehicle_prop_power(const shoal_vehicle *v, double u_r_m_s, double n_rps) {
    double P = 0.0;
    for (int k = 0; k < v->nprop && k < 2; k++)
        P += shoal_term_prop_power(&v->prop[k], v->rho_kg_m3, u_r_m_s, n_rps);
    return P;
}
