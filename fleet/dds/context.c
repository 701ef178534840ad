/* context.c — the loopback configuration, its selection, the domain/participant/topics and the
 * QoS recipes of fleet/dds/.
 *
 * Network safety: the domain is always created explicitly by dds_create_domain() with the
 * configuration shoal_dds_config_select() returns, before any participant exists, so Cyclone never
 * falls back to its default (external interface, multicast off the machine).
 */
#define _POSIX_C_SOURCE 200809L
#include <ctype.h>
#include <errno.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "dds_internal.h"

/* Equivalent of the loopback configuration measured on these machines (fleet/dds/README.md,
 * "Measured facts"):
 *  - `lo` only: NetworkInterface lo alone caps a domain at 10 participants and warns;
 *  - AllowMulticast false alone gives no discovery, so discovery is unicast to the peer 127.0.0.1
 *    over participant indices 0..32 (ports 7400 + 250·domain + 10 + 2·index);
 *  - a 4 MB socket receive buffer, for batches of thousands of states. */
static const char shoal_dds_loopback_xml[] =
    "<CycloneDDS xmlns=\"https://cdds.io/config\">"
    "<Domain id=\"any\">"
    "<General>"
    "<Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
    "<AllowMulticast>false</AllowMulticast>"
    "</General>"
    "<Discovery>"
    "<ParticipantIndex>auto</ParticipantIndex>"
    "<MaxAutoParticipantIndex>32</MaxAutoParticipantIndex>"
    "<Peers><Peer address=\"127.0.0.1\"/></Peers>"
    "</Discovery>"
    "<Internal><SocketReceiveBufferSize min=\"4MB\"/></Internal>"
    "</Domain>"
    "</CycloneDDS>";

const char *shoal_dds_config_default(void) { return shoal_dds_loopback_xml; }

shoal_status shoal_dds_fleet_check(const char *name, const char *what, shoal_error *err) {
    if (!what) what = "fleet";
    if (!name || !name[0])
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "%s: a fleet name is needed (got none)", what);
    size_t n = 0;
    for (const char *c = name; *c; c++, n++) {
        if (n == SHOAL_DDS_FLEET_MAX - 1)
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "%s: a fleet name has at most %d characters (got %zu, "
                                   "'%.40s...')",
                                   what, SHOAL_DDS_FLEET_MAX - 1, strlen(name), name);
        if (!(isalnum((unsigned char)*c) || *c == '_' || *c == '-'))
            return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                                   "%s: a fleet name holds letters, digits, '_' and '-' only "
                                   "(got '%.40s')",
                                   what, name);
    }
    return SHOAL_OK;
}

shoal_status shoal_dds_config_check(const char *config_file, shoal_error *err) {
    struct stat sb;
    if (!config_file || !config_file[0])
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "the DDS configuration file: no file named");
    if (stat(config_file, &sb) != 0)
        return shoal_error_set(err, SHOAL_ERR_IO, config_file, 0, 0,
                               "cannot read the DDS configuration file: %s", strerror(errno));
    if (!S_ISREG(sb.st_mode))
        return shoal_error_set(err, SHOAL_ERR_IO, config_file, 0, 0,
                               "the DDS configuration file must be a regular file, not "
                               "a folder, FIFO or device");
    if (sb.st_size > (off_t)SHOAL_DDS_CONFIG_MAX_BYTES)
        return shoal_error_set(err, SHOAL_ERR_INVALID, config_file, 0, 0,
                               "the DDS configuration file is %lld bytes, more than the "
                               "%u a Cyclone XML file needs",
                               (long long)sb.st_size, SHOAL_DDS_CONFIG_MAX_BYTES);
    FILE *f = fopen(config_file, "r");
    if (!f)
        return shoal_error_set(err, SHOAL_ERR_IO, config_file, 0, 0,
                               "cannot read the DDS configuration file: %s", strerror(errno));
    int c;
    while ((c = fgetc(f)) != EOF && isspace(c)) {
    }
    const int failed = ferror(f);
    fclose(f);
    if (failed)
        return shoal_error_set(err, SHOAL_ERR_IO, config_file, 0, 0,
                               "cannot read the DDS configuration file");
    if (c == EOF)
        return shoal_error_set(err, SHOAL_ERR_INVALID, config_file, 0, 0,
                               "the DDS configuration file is empty: Cyclone would use "
                               "its own default (external interface, multicast)");
    if (c != '<')
        return shoal_error_set(err, SHOAL_ERR_INVALID, config_file, 1, 0,
                               "the DDS configuration file is not XML: it must start "
                               "with '<' (got '%c')",
                               isprint(c) ? c : '?');
    return SHOAL_OK;
}

shoal_status shoal_dds_config_select(const char *config_file, const char *env_uri, char *buf,
                                     size_t bufsize, shoal_dds_config_source *src,
                                     shoal_error *err) {
    const char *text;
    shoal_dds_config_source s;
    char tmp[4200]; /* "file://" + a path */
    if (config_file && config_file[0]) {
        shoal_status st = shoal_dds_config_check(config_file, err);
        if (st) return st;
        /* Cyclone reads "file://" URIs itself; a path containing ',' would split the list. */
        if (strchr(config_file, ','))
            return shoal_error_set(err, SHOAL_ERR_RANGE, config_file, 0, 0,
                                   "a DDS configuration path may not contain ',' (got '%s')",
                                   config_file);
        int k = snprintf(tmp, sizeof tmp, "file://%s", config_file);
        if (k < 0 || (size_t)k >= sizeof tmp)
            return shoal_error_set(err, SHOAL_ERR_RANGE, config_file, 0, 0,
                                   "DDS configuration path too long (%zu bytes)",
                                   strlen(config_file));
        text = tmp;
        s = SHOAL_DDS_CONFIG_FILE;
    } else if (env_uri && env_uri[0]) {
        /* An empty CYCLONEDDS_URI would mean Cyclone's default: treated as unset. */
        text = env_uri;
        s = SHOAL_DDS_CONFIG_ENV;
    } else {
        text = shoal_dds_loopback_xml;
        s = SHOAL_DDS_CONFIG_EMBEDDED;
    }
    size_t len = strlen(text);
    if (!buf || len + 1 > bufsize)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "DDS configuration buffer too small (need %zu bytes, got %zu)",
                               len + 1, buf ? bufsize : 0);
    memcpy(buf, text, len + 1);
    if (src) *src = s;
    return SHOAL_OK;
}

shoal_status shoal_dds_fail(shoal_error *err, const char *what, dds_return_t rc) {
    return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0, "DDS: %s failed (%s)", what,
                           dds_strretcode(rc));
}

const char *shoal_dds_event_kind_str(shoal_dds_event_kind k) {
    switch (k) {
    case SHOAL_DDS_EVENT_COLLISION: return "collision";
    case SHOAL_DDS_EVENT_DIVERGED: return "diverged";
    case SHOAL_DDS_EVENT_WAYPOINT_REACHED: return "waypoint";
    case SHOAL_DDS_EVENT_RECONFIGURED: return "reconfigured";
    case SHOAL_DDS_EVENT_COMMAND_REJECTED: return "rejected";
    case SHOAL_DDS_EVENT_COMMAND_APPLIED: return "applied";
    case SHOAL_DDS_EVENT_COMMAND_IGNORED: return "ignored";
    case SHOAL_DDS_EVENT_WAYPOINT_MISSED: return "waypoint_missed";
    case SHOAL_DDS_EVENT_MISSION_END: return "mission_end";
    }
    return "unknown";
}

/* The C face's constants are the IDL's: a mismatch would silently change the wire meaning. */
_Static_assert(SHOAL_DDS_CMD_SPEED == shoal_msg_dds__VehicleCommand_Constants_FIELD_SPEED, "speed");
_Static_assert(SHOAL_DDS_CMD_DEPTH == shoal_msg_dds__VehicleCommand_Constants_FIELD_DEPTH, "depth");
_Static_assert(SHOAL_DDS_CMD_ALTITUDE == shoal_msg_dds__VehicleCommand_Constants_FIELD_ALTITUDE,
               "altitude");
_Static_assert(SHOAL_DDS_CMD_HEADING == shoal_msg_dds__VehicleCommand_Constants_FIELD_HEADING,
               "heading");
_Static_assert(SHOAL_DDS_CMD_WAYPOINTS == shoal_msg_dds__VehicleCommand_Constants_FIELD_WAYPOINTS,
               "waypoints");
_Static_assert(SHOAL_DDS_CMD_ABORT == shoal_msg_dds__VehicleCommand_Constants_FIELD_ABORT, "abort");
_Static_assert(SHOAL_DDS_WAYPOINTS_WIRE ==
                   shoal_msg_dds__VehicleCommand_Constants_WAYPOINTS_WIRE_MAX,
               "waypoint bound");
_Static_assert(SHOAL_DDS_CHUNK_MAX == shoal_msg_dds__VehicleStateArrays_Constants_CHUNK_WIRE_MAX,
               "chunk bound");
_Static_assert(SHOAL_DDS_EVENT_COLLISION == shoal_msg_dds__FleetEvent_Constants_COLLISION, "ev");
_Static_assert(SHOAL_DDS_EVENT_DIVERGED == shoal_msg_dds__FleetEvent_Constants_DIVERGED, "ev");
_Static_assert(SHOAL_DDS_EVENT_WAYPOINT_REACHED ==
                   shoal_msg_dds__FleetEvent_Constants_WAYPOINT_REACHED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_RECONFIGURED == shoal_msg_dds__FleetEvent_Constants_RECONFIGURED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_COMMAND_REJECTED ==
                   shoal_msg_dds__FleetEvent_Constants_COMMAND_REJECTED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_COMMAND_APPLIED ==
                   shoal_msg_dds__FleetEvent_Constants_COMMAND_APPLIED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_COMMAND_IGNORED ==
                   shoal_msg_dds__FleetEvent_Constants_COMMAND_IGNORED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_WAYPOINT_MISSED ==
                   shoal_msg_dds__FleetEvent_Constants_WAYPOINT_MISSED,
               "ev");
_Static_assert(SHOAL_DDS_EVENT_MISSION_END == shoal_msg_dds__FleetEvent_Constants_MISSION_END,
               "ev");
_Static_assert(SHOAL_DDS_NO_VEHICLE == shoal_msg_dds__FleetEvent_Constants_NONE, "none");
_Static_assert(sizeof(((shoal_msg_dds__VehicleState_ *)0)->configuration) == SHOAL_DDS_NAME_MAX,
               "configuration bound");
_Static_assert(sizeof(((shoal_msg_dds__FleetEvent_ *)0)->text) == SHOAL_DDS_TEXT_MAX, "text bound");
_Static_assert(sizeof(((shoal_msg_dds__VehicleState_ *)0)->fleet) == SHOAL_DDS_FLEET_MAX, "fleet");
_Static_assert(sizeof(((shoal_msg_dds__VehicleStateArrays_ *)0)->fleet) == SHOAL_DDS_FLEET_MAX,
               "fleet");
_Static_assert(SHOAL_DDS_CHUNK_MAX <= 65536u, "a chunk's configuration_index is a uint16");
_Static_assert(sizeof(((shoal_msg_dds__VehicleCommand_ *)0)->fleet) == SHOAL_DDS_FLEET_MAX,
               "fleet");
_Static_assert(sizeof(((shoal_msg_dds__FleetEvent_ *)0)->fleet) == SHOAL_DDS_FLEET_MAX, "fleet");

void shoal_dds_ctx_def_default(shoal_dds_ctx_def *def) { memset(def, 0, sizeof *def); }

shoal_status shoal_dds_ctx_create(const shoal_dds_ctx_def *def, shoal_dds_ctx **out,
                                  shoal_error *err) {
    shoal_status st;
    dds_return_t rc;
    shoal_dds_config_source src;
    if (!def || !out) return shoal_error_set(err, SHOAL_ERR_USAGE, NULL, 0, 0, "NULL argument");
    if (def->domain_id > SHOAL_DDS_DOMAIN_MAX)
        return shoal_error_set(err, SHOAL_ERR_RANGE, NULL, 0, 0,
                               "DDS domain id must be in [0, %u] (got %u)", SHOAL_DDS_DOMAIN_MAX,
                               def->domain_id);
    size_t need = sizeof shoal_dds_loopback_xml;
    if (def->config_file && strlen(def->config_file) + 8 > need)
        need = strlen(def->config_file) + 8;
    if (def->env_uri && strlen(def->env_uri) + 1 > need) need = strlen(def->env_uri) + 1;
    char *config = malloc(need);
    if (!config) return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS configuration");
    st = shoal_dds_config_select(def->config_file, def->env_uri, config, need, &src, err);
    if (st != SHOAL_OK) {
        free(config);
        return st;
    }

    shoal_dds_ctx *c = calloc(1, sizeof *c);
    if (!c) {
        free(config);
        return shoal_error_set(err, SHOAL_ERR_NOMEM, NULL, 0, 0, "DDS context");
    }
    c->domain_id = def->domain_id;
    c->source = src;

    c->domain = dds_create_domain((dds_domainid_t)def->domain_id, config);
    free(config);
    if (c->domain == DDS_RETCODE_PRECONDITION_NOT_MET) {
        st = shoal_error_set(err, SHOAL_ERR_INVALID, NULL, 0, 0,
                             "DDS domain %u already exists in this process: share its context",
                             def->domain_id);
        goto fail_domain;
    }
    if (c->domain < 0 && src == SHOAL_DDS_CONFIG_FILE) {
        st = shoal_error_set(err, SHOAL_ERR_INVALID, def->config_file, 0, 0,
                             "Cyclone DDS refused this configuration file (its reason is printed "
                             "above): %s",
                             dds_strretcode(c->domain));
        goto fail_domain;
    }
    if (c->domain < 0) {
        st = shoal_dds_fail(err, "dds_create_domain", c->domain);
        goto fail_domain;
    }
    /* The domain exists now, so this joins it rather than creating one from the defaults. */
    c->participant = dds_create_participant((dds_domainid_t)def->domain_id, NULL, NULL);
    if (c->participant < 0) {
        st = shoal_dds_fail(err, "dds_create_participant", c->participant);
        goto fail_entities;
    }
    dds_qos_t *pq = dds_create_qos();
    if (def->partition && def->partition[0]) dds_qset_partition1(pq, def->partition);
    c->publisher = dds_create_publisher(c->participant, pq, NULL);
    c->subscriber = dds_create_subscriber(c->participant, pq, NULL);
    dds_delete_qos(pq);
    if (c->publisher < 0 || c->subscriber < 0) {
        st = shoal_dds_fail(err, "dds_create_publisher/subscriber",
                            c->publisher < 0 ? c->publisher : c->subscriber);
        goto fail_entities;
    }
    c->t_state = dds_create_topic(c->participant, &shoal_msg_dds__VehicleState__desc,
                                  SHOAL_DDS_TOPIC_STATE, NULL, NULL);
    c->t_batch = dds_create_topic(c->participant, &shoal_msg_dds__VehicleStateArrays__desc,
                                  SHOAL_DDS_TOPIC_STATE_ARRAYS, NULL, NULL);
    c->t_command = dds_create_topic(c->participant, &shoal_msg_dds__VehicleCommand__desc,
                                    SHOAL_DDS_TOPIC_COMMAND, NULL, NULL);
    c->t_event = dds_create_topic(c->participant, &shoal_msg_dds__FleetEvent__desc,
                                  SHOAL_DDS_TOPIC_EVENT, NULL, NULL);
    rc = c->t_state < 0     ? c->t_state
         : c->t_batch < 0   ? c->t_batch
         : c->t_command < 0 ? c->t_command
         : c->t_event < 0   ? c->t_event
                            : 0;
    if (rc < 0) {
        st = shoal_dds_fail(err, "dds_create_topic", rc);
        goto fail_entities;
    }
    *out = c;
    return SHOAL_OK;

fail_entities:
    dds_delete(c->domain); /* and every entity in it */
fail_domain:
    free(c);
    return st;
}

void shoal_dds_ctx_destroy(shoal_dds_ctx *ctx) {
    if (!ctx) return;
    dds_delete(ctx->domain);
    free(ctx);
}

shoal_dds_config_source shoal_dds_ctx_config_source(const shoal_dds_ctx *ctx) {
    return ctx->source;
}

uint32_t shoal_dds_ctx_domain(const shoal_dds_ctx *ctx) { return ctx->domain_id; }

/* ---- fleets in USER_DATA ---- */

void shoal_dds_qos_fleet(dds_qos_t *q, const char *fleet) {
    char ud[sizeof SHOAL_DDS_USERDATA_PREFIX + SHOAL_DDS_FLEET_MAX];
    int k = snprintf(ud, sizeof ud, "%s%s", SHOAL_DDS_USERDATA_PREFIX, fleet);
    if (k > 0) dds_qset_userdata(q, ud, (size_t)k < sizeof ud ? (size_t)k : sizeof ud - 1);
}

int shoal_dds_endpoint_fleet(const dds_qos_t *q, char out[SHOAL_DDS_FLEET_MAX]) {
    void *v = NULL;
    size_t sz = 0;
    const size_t pre = sizeof SHOAL_DDS_USERDATA_PREFIX - 1;
    int ok = 0;
    if (q && dds_qget_userdata(q, &v, &sz) && v && sz > pre && sz - pre < SHOAL_DDS_FLEET_MAX &&
        !memcmp(v, SHOAL_DDS_USERDATA_PREFIX, pre)) {
        memcpy(out, (const char *)v + pre, sz - pre);
        out[sz - pre] = '\0';
        ok = shoal_dds_fleet_check(out, NULL, NULL) == SHOAL_OK; /* a peer's bytes: checked */
    }
    dds_free(v);
    return ok;
}

shoal_status shoal_dds_matched_fleets(dds_entity_t e, int is_reader,
                                      char (*names)[SHOAL_DDS_FLEET_MAX], size_t max, size_t *n,
                                      shoal_error *err) {
    dds_instance_handle_t h[256];
    dds_return_t m = is_reader ? dds_get_matched_publications(e, h, 256)
                               : dds_get_matched_subscriptions(e, h, 256);
    if (m < 0) return shoal_dds_fail(err, "dds_get_matched_publications/subscriptions", m);
    if (m > 256) m = 256; /* a domain of more than 256 matched peers lists the first 256 */
    for (dds_return_t i = 0; i < m; i++) {
        dds_builtintopic_endpoint_t *ep = is_reader ? dds_get_matched_publication_data(e, h[i])
                                                    : dds_get_matched_subscription_data(e, h[i]);
        if (!ep) continue; /* it left since the list was made */
        char f[SHOAL_DDS_FLEET_MAX];
        if (shoal_dds_endpoint_fleet(ep->qos, f)) {
            size_t k = 0;
            while (k < *n && strcmp(names[k], f)) k++;
            if (k == *n && *n < max) memcpy(names[(*n)++], f, sizeof f);
        }
        dds_builtintopic_free_endpoint(ep);
    }
    return SHOAL_OK;
}

/* ---- QoS recipes ---- */

dds_qos_t *shoal_dds_qos_state_writer(int reliable, int keep_all, double block_s) {
    dds_qos_t *q = dds_create_qos();
    /* A KEEP_ALL writer blocks while its readers catch up: on the publisher thread, for up to
     * block_s (1 s when 0) per write before it counts a write error. */
    const dds_duration_t block = block_s > 0 ? (dds_duration_t)(block_s * 1e9) : DDS_SECS(1);
    if (reliable)
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, keep_all ? block : DDS_MSECS(100));
    else
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
    if (keep_all)
        dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    else
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    return q;
}

dds_qos_t *shoal_dds_qos_state_reader(int reliable, int batch) {
    dds_qos_t *q = dds_create_qos();
    /* What a peer can make a monitor hold: at most 10^6 states (~250 MB) keyed, or 64 waiting
     * batches / 1 024 chunk instances (a batch is at most 16 384 states). Beyond that a reliable
     * writer is throttled and a best-effort one loses samples; the monitor stays bounded. */
    int32_t max_samples = batch ? 64 : 1000000, max_instances = batch ? 1024 : 1000000;
    if (reliable) {
        /* A logger: every sample, a bounded backlog. */
        dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
        dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
        dds_qset_resource_limits(q, max_samples, max_instances, DDS_LENGTH_UNLIMITED);
    } else {
        dds_qset_reliability(q, DDS_RELIABILITY_BEST_EFFORT, 0);
        dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
        dds_qset_resource_limits(q, max_instances, max_instances, 1);
    }
    dds_qset_durability(q, DDS_DURABILITY_VOLATILE);
    return q;
}

dds_qos_t *shoal_dds_qos_event_writer(size_t history) {
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    /* What a late joiner gets: the last `history` events (Cyclone sizes the writer's
     * transient-local history from the durability-service history). */
    dds_qset_durability_service(q, 0, DDS_HISTORY_KEEP_LAST, (int32_t)history, DDS_LENGTH_UNLIMITED,
                                DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    return q;
}

dds_qos_t *shoal_dds_qos_event_reader(void) {
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    dds_qset_resource_limits(q, 100000, DDS_LENGTH_UNLIMITED, DDS_LENGTH_UNLIMITED);
    return q;
}

dds_qos_t *shoal_dds_qos_command_writer(void) {
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_LAST, 1);
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    return q;
}

dds_qos_t *shoal_dds_qos_command_reader(size_t history) {
    dds_qos_t *q = dds_create_qos();
    dds_qset_reliability(q, DDS_RELIABILITY_RELIABLE, DDS_MSECS(100));
    dds_qset_history(q, DDS_HISTORY_KEEP_ALL, 0);
    dds_qset_durability(q, DDS_DURABILITY_TRANSIENT_LOCAL);
    /* A peer cannot make the fleet hold more than `history` unread commands. */
    dds_qset_resource_limits(q, (int32_t)history, DDS_LENGTH_UNLIMITED, (int32_t)history);
    return q;
}
