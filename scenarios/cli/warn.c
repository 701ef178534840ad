/* warn.c — the static-stability warnings every command that flies a vehicle prints on stderr
 * (`shoal model`, `maneuver`, `control`, `fleet`, `run`): |B − W| above 2 % of W, a CG not
 * below the CB, no propeller (vehicle/control/stability.c). They warn; they do not refuse: a
 * heavy vehicle can be what a user means to study. */
#include <stdio.h>
#include <stdlib.h>

#include "../../vehicle/control/shoal_ctrl.h"
#include "shoal_cli.h"

void shoal_cli_stability_warn(const char *cmd, const shoal_vehicle *v) {
    shoal_ctrl_stability s;
    char line[1024];
    /* The warnings do not depend on the speed; 1.5 m/s is the published operating speed. */
    if (shoal_ctrl_stability_at(v, 1.5, &s, NULL) != SHOAL_OK) return;
    if (shoal_ctrl_stability_warnings(v, &s, line, sizeof line))
        fprintf(stderr, "shoal %s: warning: %s\n", cmd, line);
}

void shoal_cli_stability_warn_def(const char *cmd, const shoal_vehicle_def *def) {
    shoal_vehicle *v = malloc(sizeof *v);
    if (v && shoal_vehicle_assemble(def, v, NULL) == SHOAL_OK) shoal_cli_stability_warn(cmd, v);
    free(v);
}
