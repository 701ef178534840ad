/* gnuplot.c — every PNG of the command line is drawn by gnuplot (Debian gnuplot-nox, pngcairo)
 * run as a subprocess on a script file; one place starts it and turns its exit into a status. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <unistd.h>

#include "shoal_cli.h"

shoal_status shoal_cli_gnuplot(const char *script, shoal_error *err) {
    fflush(NULL);
    pid_t pid = fork();
    if (pid < 0)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0, "cannot start gnuplot: %s",
                               strerror(errno));
    if (pid == 0) {
        char *argv[] = {"gnuplot", (char *)script, NULL};
        execvp("gnuplot", argv);
        _exit(127);
    }
    int status = 0;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR)
            return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0, "waiting for gnuplot: %s",
                                   strerror(errno));
    if (WIFEXITED(status) && WEXITSTATUS(status) == 127)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "gnuplot not found (install gnuplot-nox: scripts/deps.sh)");
    if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
        return shoal_error_set(err, SHOAL_ERR_IO, NULL, 0, 0,
                               "gnuplot failed (exit status %d) drawing the plots",
                               WIFEXITED(status) ? WEXITSTATUS(status) : -1);
    return SHOAL_OK;
}
