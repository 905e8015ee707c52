/* vdtest — sweeps: every axis checked against the base scenario before any run.
 *
 * The base scenario is loaded through vd_config_load (the same code every
 * run uses) once with the first point's values and once with the last
 * point's: a wrong path, a value of the wrong unit or out of range fails here,
 * and the loader's "--set PATH=VALUE: message" is reported at the line of the
 * sweep file that gives the value. */
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/config.h"
#include "vdtest/sweep.h"

/* Is a a path prefix of b ("vehicle.inertia" of "vehicle.inertia.roll"), or
 * equal? "vehicle" alone names the vehicle file, which the vehicle.* keys
 * then address: no prefix of them (as for vdtest run). */
static int path_prefix(const char *a, const char *b)
{
    size_t n = strlen(a);
    if (strcmp(a, "vehicle") == 0 && strcmp(b, "vehicle") != 0)
        return 0;
    return strncmp(a, b, n) == 0 && (b[n] == '\0' || b[n] == '.');
}

static void add_err(vd_errlist *l, const vd_error *e)
{
    for (int i = 0; i < l->n; i++)
        if (l->e[i].line == e->line && l->e[i].col == e->col &&
            strcmp(l->e[i].file, e->file) == 0 && strcmp(l->e[i].msg, e->msg) == 0)
            return;
    if (l->n < VD_MAX_ERRORS)
        l->e[l->n++] = *e;
    else
        l->dropped++;
}

__attribute__((format(printf, 5, 6))) static void add_errf(vd_errlist *l, const char *file,
                                                           int line, int col, const char *fmt,
                                                           ...)
{
    vd_error e;
    memset(&e, 0, sizeof e);
    snprintf(e.file, sizeof e.file, "%s", file);
    e.line = line;
    e.col = col;
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(e.msg, sizeof e.msg, fmt, ap);
    va_end(ap);
    add_err(l, &e);
}

/* Report a loader error of probe `last` (0: first point, 1: last point). */
static void remap(const vd_sweep *sw, const vd_error *e, int last, int n_probes, vd_errlist *out)
{
    static const char set[] = "--set ";
    size_t sl = strlen(set);
    if (strncmp(e->file, set, sl) == 0) {
        const char *p = e->file + sl;
        const char *eq = strchr(p, '=');
        size_t pl = eq ? (size_t)(eq - p) : strlen(p);
        for (int a = 0; a < sw->n_axes; a++) {
            const vd_sweep_axis *ax = &sw->axes[a];
            if (strlen(ax->path) != pl || strncmp(ax->path, p, pl) != 0)
                continue;
            if (!eq) { /* the path itself */
                add_errf(out, sw->path, ax->line, ax->col, "%s: %s", ax->path, e->msg);
                return;
            }
            char vb[VD_SWEEP_VALUE_MAX];
            const char *v = vd_sweep_axis_value(ax, last ? ax->n - 1 : 0, vb);
            const char *which = n_probes == 1 ? "the value"
                                : last        ? "the last value"
                                              : "the first value";
            add_errf(out, ax->values_osc ? sw->osc_path : sw->path,
                     last ? ax->last_line : ax->first_line, last ? ax->last_col : ax->first_col,
                     "%s=%.200s (%s of the axis): %s", ax->path, v, which, e->msg);
            return;
        }
        add_err(out, e); /* an extra --set of the command line */
        return;
    }
    if (e->line == 0 && strcmp(e->file, sw->scenario) == 0) {
        add_errf(out, sw->path, sw->scenario_line, sw->scenario_col, "scenario %.400s: %s",
                 sw->scenario, e->msg);
        return;
    }
    add_err(out, e);
}

vd_status vd_sweep_check_inputs(const vd_sweep *sw, const vd_override *extra, int n_extra,
                                vd_errlist *errs)
{
    memset(errs, 0, sizeof *errs);
    for (int i = 0; i < n_extra; i++)
        for (int a = 0; a < sw->n_axes; a++) {
            const char *p = sw->axes[a].path;
            if (path_prefix(p, extra[i].path) || path_prefix(extra[i].path, p))
                add_errf(errs, sw->path, sw->axes[a].line, sw->axes[a].col,
                         "%s is swept here and also set by --set %s=%s (one would replace "
                         "the other)",
                         p, extra[i].path, extra[i].value);
        }
    for (int a = 0; a < sw->n_axes; a++)
        for (int b = 0; b < a; b++)
            if (path_prefix(sw->axes[b].path, sw->axes[a].path) ||
                path_prefix(sw->axes[a].path, sw->axes[b].path))
                add_errf(errs, sw->path, sw->axes[a].line, sw->axes[a].col,
                         "%s conflicts with the axis %s (line %d): one would replace the other",
                         sw->axes[a].path, sw->axes[b].path, sw->axes[b].line);
    if (errs->n > 0)
        return VD_ERR_INPUT;

    int n = n_extra + sw->n_axes;
    vd_override *ov = calloc((size_t)n + 1, sizeof *ov);
    vd_scenario *sc = calloc(1, sizeof *sc); /* zeroed: vd_scenario_free is safe */
    vd_vehicle_params *veh = malloc(sizeof *veh);
    vd_errlist *le = malloc(sizeof *le);
    vd_sweep_vals *pv = malloc(sizeof *pv);
    vd_status st = VD_OK;
    if (!ov || !sc || !veh || !le || !pv) {
        add_errf(errs, sw->path, 0, 0, "out of memory");
        st = VD_ERR_INTERNAL;
        goto done;
    }
    for (int i = 0; i < n_extra; i++)
        ov[i] = extra[i];
    int n_probes = sw->n_points > 1 ? 2 : 1;
    for (int probe = 0; probe < n_probes; probe++) {
        long long id = probe ? sw->n_points - 1 : 0;
        vd_sweep_point_values(sw, id, pv);
        for (int a = 0; a < sw->n_axes; a++) {
            ov[n_extra + a].path = sw->axes[a].path;
            ov[n_extra + a].value = pv->v[a];
        }
        vd_status ls = vd_config_load(sw->scenario, ov, n, sc, veh, le);
        vd_scenario_free(sc); /* its tables (after a failed load too) */
        if (ls == VD_OK)
            continue;
        for (int i = 0; i < le->n; i++)
            remap(sw, &le->e[i], probe, n_probes, errs);
        errs->dropped += le->dropped;
        if (le->n == 0)
            add_errf(errs, sw->path, sw->scenario_line, sw->scenario_col,
                     "scenario %.400s does not load", sw->scenario);
    }
    if (errs->n > 0 || errs->dropped > 0)
        st = VD_ERR_INPUT;
done:
    free(ov);
    free(sc);
    free(veh);
    free(le);
    free(pv);
    return st;
}
