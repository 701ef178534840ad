/* arrays.c — a chunk of a snapshot as primitive arrays (shoal.idl's VehicleStateArrays_), and
 * back. Each per-vehicle quantity is a sequence of doubles (or integers), component-major, so
 * Cyclone serialises and deserialises it as one block copy instead of walking a struct per
 * vehicle; the configuration names, the only strings, go once per distinct name in the chunk
 * with a uint16 index per vehicle. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "dds_internal.h"

shoal_dds_arrays *shoal_dds_arrays_create(size_t cap) {
    shoal_dds_arrays *a = calloc(1, sizeof *a);
    if (!a) return NULL;
    a->cap = cap;
    a->id = malloc(cap * sizeof *a->id);
    a->pos = malloc(3 * cap * sizeof *a->pos);
    a->quat = malloc(4 * cap * sizeof *a->quat);
    a->euler = malloc(3 * cap * sizeof *a->euler);
    a->nu = malloc(6 * cap * sizeof *a->nu);
    a->fin = malloc(2 * cap * sizeof *a->fin);
    a->prop = malloc(cap * sizeof *a->prop);
    a->alt = malloc(cap * sizeof *a->alt);
    a->est = malloc(2 * cap * sizeof *a->est);
    a->sigma = malloc(cap * sizeof *a->sigma);
    a->replica = malloc(SHOAL_DDS_REPLICA_N * cap * sizeof *a->replica);
    a->mission = malloc(cap * sizeof *a->mission);
    a->result = malloc(cap * sizeof *a->result);
    a->health = malloc(cap * sizeof *a->health);
    a->names = malloc(cap * sizeof *a->names);
    a->cfg = malloc(cap * sizeof *a->cfg);
    if (!a->id || !a->pos || !a->quat || !a->euler || !a->nu || !a->fin || !a->prop || !a->alt ||
        !a->est || !a->sigma || !a->replica || !a->mission || !a->result || !a->health ||
        !a->names || !a->cfg) {
        shoal_dds_arrays_destroy(a);
        return NULL;
    }
    return a;
}

void shoal_dds_arrays_destroy(shoal_dds_arrays *a) {
    if (!a) return;
    free(a->id);
    free(a->pos);
    free(a->quat);
    free(a->euler);
    free(a->nu);
    free(a->fin);
    free(a->prop);
    free(a->alt);
    free(a->est);
    free(a->sigma);
    free(a->replica);
    free(a->mission);
    free(a->result);
    free(a->health);
    free(a->names);
    free(a->cfg);
    free(a);
}

#define SEQ(field, buf, len)                                  \
    do {                                                      \
        (field)._buffer = (buf);                              \
        (field)._length = (field)._maximum = (uint32_t)(len); \
        (field)._release = false;                             \
    } while (0)

void shoal_dds_arrays_pack(shoal_dds_arrays *a, const shoal_dds_state *states, size_t n,
                           shoal_msg_dds__VehicleStateArrays_ *m) {
    size_t nnames = 0, last = 0;
    /* Replica records: every state's or none (a shard sends them for all its lanes); a state
     * without one in a chunk that has them sends NaN. */
    int with_rec = 0;
    for (size_t i = 0; i < n && !with_rec; i++) with_rec = states[i].replica != NULL;
    for (size_t i = 0; i < n; i++) {
        const shoal_dds_state *s = &states[i];
        a->id[i] = s->id;
        for (size_t k = 0; k < 3; k++) a->pos[k * n + i] = s->pos_m[k];
        for (size_t k = 0; k < 4; k++) a->quat[k * n + i] = s->quat[k];
        for (size_t k = 0; k < 3; k++) a->euler[k * n + i] = s->euler_rad[k];
        for (size_t k = 0; k < 6; k++) a->nu[k * n + i] = s->nu[k];
        a->fin[i] = s->fin_rad[0];
        a->fin[n + i] = s->fin_rad[1];
        a->prop[i] = s->prop_rps;
        a->alt[i] = s->altitude_m;
        a->est[i] = s->est_m[0];
        a->est[n + i] = s->est_m[1];
        a->sigma[i] = s->nav_sigma_m;
        a->mission[i] = s->mission;
        a->result[i] = s->result;
        a->health[i] = s->health;
        if (with_rec) {
            double *r = a->replica + SHOAL_DDS_REPLICA_N * i;
            if (s->replica)
                memcpy(r, s->replica, SHOAL_DDS_REPLICA_N * sizeof *r);
            else
                for (size_t k = 0; k < SHOAL_DDS_REPLICA_N; k++) r[k] = NAN;
        }
        /* The chunk's names: a fleet has few configurations, and neighbours often share one. */
        if (nnames == 0 || strncmp(a->names[last], s->config, SHOAL_DDS_NAME_MAX)) {
            size_t j = 0;
            while (j < nnames && strncmp(a->names[j], s->config, SHOAL_DDS_NAME_MAX)) j++;
            if (j == nnames) {
                memset(a->names[j], 0, sizeof a->names[j]);
                shoal_dds_copy_str(a->names[j], sizeof a->names[j], s->config);
                nnames++;
            }
            last = j;
        }
        a->cfg[i] = (uint16_t)last; /* < n <= SHOAL_DDS_CHUNK_MAX <= 65536 */
    }
    SEQ(m->id, a->id, n);
    SEQ(m->position_m, a->pos, 3 * n);
    SEQ(m->quaternion, a->quat, 4 * n);
    SEQ(m->euler_rad, a->euler, 3 * n);
    SEQ(m->nu, a->nu, 6 * n);
    SEQ(m->fin_rad, a->fin, 2 * n);
    SEQ(m->propeller_rps, a->prop, n);
    SEQ(m->altitude_m, a->alt, n);
    SEQ(m->est_position_m, a->est, 2 * n);
    SEQ(m->nav_sigma_m, a->sigma, n);
    SEQ(m->mission_status, a->mission, n);
    SEQ(m->mission_result, a->result, n);
    SEQ(m->health, a->health, n);
    SEQ(m->configurations, a->names, nnames);
    SEQ(m->configuration_index, a->cfg, n);
    SEQ(m->replica_state, a->replica, with_rec ? SHOAL_DDS_REPLICA_N * n : 0);
}

long shoal_dds_arrays_check(const shoal_msg_dds__VehicleStateArrays_ *m) {
    const uint32_t n = m->id._length;
    if (n > SHOAL_DDS_CHUNK_MAX) return -1;
    if (m->position_m._length != 3 * n || m->quaternion._length != 4 * n ||
        m->euler_rad._length != 3 * n || m->nu._length != 6 * n || m->fin_rad._length != 2 * n ||
        m->propeller_rps._length != n || m->altitude_m._length != n ||
        m->est_position_m._length != 2 * n || m->nav_sigma_m._length != n ||
        m->mission_status._length != n || m->mission_result._length != n ||
        m->health._length != n || m->configuration_index._length != n ||
        (m->replica_state._length != 0 && m->replica_state._length != SHOAL_DDS_REPLICA_N * n))
        return -1;
    const uint32_t nnames = m->configurations._length;
    for (uint32_t i = 0; i < n; i++)
        if (m->configuration_index._buffer[i] >= nnames) return -1;
    return (long)n;
}

void shoal_dds_arrays_chunk(const shoal_msg_dds__VehicleStateArrays_ *m, size_t n,
                            shoal_dds_chunk *c) {
    c->fleet = m->fleet;
    c->fleet_size = m->fleet_size;
    c->time_s = m->time_s;
    c->n = n;
    c->id = m->id._buffer;
    c->pos_m = m->position_m._buffer;
    c->quat = m->quaternion._buffer;
    c->euler_rad = m->euler_rad._buffer;
    c->nu = m->nu._buffer;
    c->fin_rad = m->fin_rad._buffer;
    c->prop_rps = m->propeller_rps._buffer;
    c->altitude_m = m->altitude_m._buffer;
    c->est_m = m->est_position_m._buffer;
    c->nav_sigma_m = m->nav_sigma_m._buffer;
    c->mission = m->mission_status._buffer;
    c->result = m->mission_result._buffer;
    c->health = m->health._buffer;
    c->configs = (const char(*)[SHOAL_DDS_NAME_MAX])m->configurations._buffer;
    c->config_index = m->configuration_index._buffer;
    c->replica = m->replica_state._length ? m->replica_state._buffer : NULL;
    c->keep = NULL;
}

void shoal_dds_chunk_state(const shoal_dds_chunk *c, size_t k, shoal_dds_state *s) {
    const size_t n = c->n;
    s->id = c->id[k];
    s->fleet_size = c->fleet_size;
    s->time_s = c->time_s;
    for (size_t j = 0; j < 3; j++) s->pos_m[j] = c->pos_m[j * n + k];
    for (size_t j = 0; j < 4; j++) s->quat[j] = c->quat[j * n + k];
    for (size_t j = 0; j < 3; j++) s->euler_rad[j] = c->euler_rad[j * n + k];
    for (size_t j = 0; j < 6; j++) s->nu[j] = c->nu[j * n + k];
    s->fin_rad[0] = c->fin_rad[k];
    s->fin_rad[1] = c->fin_rad[n + k];
    s->prop_rps = c->prop_rps[k];
    s->altitude_m = c->altitude_m[k];
    s->est_m[0] = c->est_m[k];
    s->est_m[1] = c->est_m[n + k];
    s->nav_sigma_m = c->nav_sigma_m[k];
    s->mission = c->mission[k];
    s->result = c->result[k];
    s->health = c->health[k];
    s->replica = c->replica ? c->replica + SHOAL_DDS_REPLICA_N * k : NULL;
    /* string<31> on the wire, char[32] here: a fixed-size copy, NUL-terminated whatever the
     * peer sent */
    shoal_dds_chunk_config(c, k, s->config);
    shoal_dds_copy_str(s->fleet, sizeof s->fleet, c->fleet);
}

void shoal_dds_arrays_state(const shoal_msg_dds__VehicleStateArrays_ *m, size_t n, size_t k,
                            shoal_dds_state *s) {
    shoal_dds_chunk c;
    shoal_dds_arrays_chunk(m, n, &c);
    shoal_dds_chunk_state(&c, k, s);
}
