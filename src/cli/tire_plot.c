/* vdtest tire --plot — the characteristic drawn by gnuplot (plots/tire.gp):
 * the table goes to a temporary CSV beside the picture, gnuplot writes a
 * temporary PNG, which is checked complete and renamed; the temporaries
 * are removed whatever happens. */
#include <errno.h>
#include <limits.h>
#include <spawn.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/io.h"

extern char **environ;

void vd_gp_str(vd_buf *b, const char *name, const char *value)
{
    vd_buf_printf(b, "%s='", name);
    for (const char *p = value; *p; p++) {
        if (*p == '\'')
            vd_buf_puts(b, "''");
        else
            vd_buf_put(b, p, 1);
    }
    vd_buf_puts(b, "'; ");
}

static int gp_vars(vd_buf *v, const char *csv, const char *out, const char *title,
                   const double *fz, int nfz, const vd_tire_cut *cut)
{
    vd_gp_str(v, "table", csv);
    vd_gp_str(v, "out", out);
    vd_gp_str(v, "title", title);
    vd_buf_puts(v, "loads='");
    for (int i = 0; i < nfz; i++)
        vd_buf_printf(v, "%s%.17g", i ? " " : "", fz[i]);
    vd_buf_printf(v, "'; kappa0=%.17g; alpha0=%.17g; na=%d; nk=%d", cut->kappa0, cut->alpha0,
                  cut->na, cut->nk);
    return v->failed ? -1 : 0;
}

int vd_gnuplot_run(const char *cmd, const char *gnuplot, const char *script, const char *vars)
{
    char *argv[] = {(char *)gnuplot, (char *)"-d",   (char *)"-e",
                    (char *)vars,    (char *)script, NULL};
    posix_spawn_file_actions_t fa;
    if (posix_spawn_file_actions_init(&fa) != 0 ||
        posix_spawn_file_actions_adddup2(&fa, 2, 1) != 0) {
        fprintf(stderr, "vdtest %s: cannot start gnuplot: out of memory\n", cmd);
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t pid;
    int err = posix_spawn(&pid, gnuplot, &fa, NULL, argv, environ);
    posix_spawn_file_actions_destroy(&fa);
    if (err != 0) {
        fprintf(stderr, "vdtest %s: cannot run %s: %s\n", cmd, gnuplot, strerror(err));
        return -1;
    }
    int status;
    while (waitpid(pid, &status, 0) < 0)
        if (errno != EINTR) {
            fprintf(stderr, "vdtest %s: waiting for gnuplot: %s\n", cmd, strerror(errno));
            return -1;
        }
    if (WIFEXITED(status) && WEXITSTATUS(status) == 0)
        return 0;
    fprintf(stderr, "vdtest %s: gnuplot failed on %s\n", cmd, script);
    return -1;
}

/* The picture from the temporary CSV: 0 or -1 (message). */
static int draw(const char *png, const char *tcsv, const char *tpng, const char *title,
                const double *fz, int nfz, const vd_tire_cut *cut)
{
    char gnuplot[PATH_MAX], scripts[PATH_MAX], script[PATH_MAX + 16];
    if (vd_plot_tools(gnuplot, sizeof gnuplot, scripts, sizeof scripts) != 0)
        return -1;
    snprintf(script, sizeof script, "%s/tire.gp", scripts);
    vd_buf v = {0};
    int rc = gp_vars(&v, tcsv, tpng, title, fz, nfz, cut);
    if (rc)
        fprintf(stderr, "vdtest tire: out of memory\n");
    else
        rc = vd_gnuplot_run("tire", gnuplot, script, v.p);
    vd_buf_free(&v);
    char why[160];
    if (!rc && vd_plot_complete(tpng, "png", why, sizeof why) != 0) {
        fprintf(stderr, "vdtest tire: %s: %s\n", png, why);
        rc = -1;
    }
    if (!rc && rename(tpng, png) != 0) {
        fprintf(stderr, "vdtest tire: %s: %s\n", png, strerror(errno));
        rc = -1;
    }
    return rc;
}

int vd_tire_plot(const char *png, const char *csv, size_t n, const char *title, const double *fz,
                 int nfz, const vd_tire_cut *cut)
{
    char tcsv[PATH_MAX], tpng[PATH_MAX];
    int k1 = snprintf(tcsv, sizeof tcsv, "%s.tmp.%ld.csv", png, (long)getpid());
    int k2 = snprintf(tpng, sizeof tpng, "%s.tmp.%ld.png", png, (long)getpid());
    if (k1 < 0 || k2 < 0 || (size_t)k1 >= sizeof tcsv || (size_t)k2 >= sizeof tpng)
        return vd_usage_error("tire", "--plot '%s': path too long", png);
    vd_error err;
    vd_status st = vd_write_file_atomic(tcsv, csv, n, &err);
    if (st != VD_OK) {
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    int rc = draw(png, tcsv, tpng, title, fz, nfz, cut);
    remove(tcsv);
    remove(tpng);
    return rc ? VD_EXIT_INTERNAL : 0;
}
