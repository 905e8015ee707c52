/* vdtest — sweeps: one point run in-process, its files, and the results table.
 *
 * A point is the base scenario loaded through vd_config_load with the
 * point's --set values (and the sweep's extra ones), run by vd_run without a
 * trace (with --traces: DIR/points/NNNNNN/{trace.csv.gz, summary.json,
 * course.csv}). Its result goes to DIR/points/NNNNNN.json (tmp + fsync +
 * rename): the run's summary plus the point id, its values and the manifest
 * hash. A point whose inputs do not load or whose simulation diverges is a
 * result too, with verdict "error" and the reason.
 *
 * results.csv is built from the point files alone (by `sweep` and by
 * `merge` with the same code), so a sharded and merged table is
 * byte-identical to an unsharded one. */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "vdtest/golden.h"
#include "vdtest/io.h"
#include "vdtest/sim.h"
#include "vdtest/summary.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"

#include "tmplock.h"

int vd_sweep_point_path(char *buf, size_t n, const char *dir, long long id)
{
    int k = snprintf(buf, n, "%s/points/%06lld.json", dir, id);
    return k < 0 || (size_t)k >= n ? -1 : 0;
}

static int point_dir(char *buf, size_t n, const char *dir, long long id)
{
    int k = snprintf(buf, n, "%s/points/%06lld", dir, id);
    return k < 0 || (size_t)k >= n ? -1 : 0;
}

/* ---- running a point ----------------------------------------------------------- */

vd_status vd_sweep_runner_init(vd_sweep_runner *r)
{
    int n = r->n_sets + r->sw->n_axes;
    r->sc = calloc(1, sizeof *r->sc); /* zeroed: vd_scenario_free is safe */
    r->veh = malloc(sizeof *r->veh);
    r->res = malloc(sizeof *r->res);
    r->errs = malloc(sizeof *r->errs);
    r->ov = calloc((size_t)n + 1, sizeof *r->ov);
    r->ov_text = calloc((size_t)n + 1, sizeof *r->ov_text);
    r->ov_buf = calloc((size_t)r->sw->n_axes + 1, sizeof *r->ov_buf);
    r->cache = vd_config_cache_new();
    r->axis_paths = calloc((size_t)r->sw->n_axes + 1, sizeof *r->axis_paths);
    r->vals = malloc(sizeof *r->vals);
    if (!r->sc || !r->veh || !r->res || !r->errs || !r->ov || !r->ov_text || !r->ov_buf ||
        !r->cache || !r->axis_paths || !r->vals) {
        vd_sweep_runner_free(r);
        return VD_ERR_INTERNAL;
    }
    for (int i = 0; i < r->n_sets; i++) {
        r->ov[i] = r->sets[i];
        r->ov_text[i] = r->set_texts[i];
    }
    for (int a = 0; a < r->sw->n_axes; a++)
        r->axis_paths[a] = r->sw->axes[a].path;
    return VD_OK;
}

void vd_sweep_runner_free(vd_sweep_runner *r)
{
    if (r->ov_buf)
        for (int a = 0; a < r->sw->n_axes; a++)
            free(r->ov_buf[a]);
    if (r->sc)
        vd_scenario_free(r->sc); /* the last point's tables */
    free(r->sc);
    free(r->veh);
    free(r->res);
    free(r->errs);
    free(r->ov);
    free(r->ov_text);
    free(r->ov_buf);
    vd_config_cache_free(r->cache);
    free(r->axis_paths);
    free(r->vals);
    r->vals = NULL;
    r->cache = NULL;
    r->axis_paths = NULL;
    r->sc = NULL;
    r->veh = NULL;
    r->res = NULL;
    r->errs = NULL;
    r->ov = NULL;
    r->ov_text = NULL;
    r->ov_buf = NULL;
}

typedef struct pinfo {
    long long id;
    const char *const *vals;
    const char *verdict;
    const char *reason;
    int ran;                /* the inputs loaded: sc, veh, res are meaningful */
    const char *trace_name; /* relative to the JSON file's directory, or NULL */
    const char *sc_hash, *veh_hash;
    const vd_param_list *params; /* the effective parameters (inputs loaded), or NULL */
} pinfo;

/* The point's summary.json (the keys of `vdtest run`'s). */
static void point_summary(const vd_sweep_runner *r, const pinfo *p, vd_summary *s)
{
    memset(s, 0, sizeof *s);
    if (p->ran) {
        s->sc = r->sc;
        s->veh = r->veh;
        s->res = r->res;
        s->dt = r->sc->simulation.dt;
        s->output_rate = r->sc->simulation.output_rate;
        s->format = r->sc->simulation.format;
    }
    s->verdict = p->verdict;
    s->reason = p->reason;
    s->trace = p->trace_name;
    s->overrides = r->ov_text;
    s->n_overrides = r->n_sets + r->sw->n_axes;
    s->scenario_path = r->sw->scenario;
    s->scenario_sha256 = p->sc_hash;
    s->vehicle_path = p->ran ? r->sc->vehicle_path : r->vehicle_path;
    s->vehicle_sha256 = p->veh_hash;
}

/* Does the --set path pattern (a '*' stands for one component) name path? */
static int path_matches(const char *pat, const char *path)
{
    while (*pat && *path) {
        size_t lp = strcspn(pat, "."), lq = strcspn(path, ".");
        if (!(lp == 1 && pat[0] == '*') && (lp != lq || strncmp(pat, path, lp) != 0))
            return 0;
        pat += lp;
        path += lq;
        if (*pat != *path)
            return 0;
        pat += *pat == '.';
        path += *path == '.';
    }
    return !*pat && !*path;
}

/* The effective parameter an axis set: its path's (a '*' path: the first
 * it matched), when that is one number; else NULL. */
static const vd_param *axis_param(const vd_param_list *pl, const char *axis)
{
    for (int i = 0; pl && i < pl->n; i++)
        if (path_matches(axis, pl->v[i].path))
            return pl->v[i].number ? &pl->v[i] : NULL;
    return NULL;
}

/* "values_si": {PATH: {"value": SI number, "unit": SI unit}} of the axes
 * whose value the loader bound as one number ("45 km/h" -> 12.5 m/s):
 * results.csv's numeric columns beside the values as written. */
static void write_values_si(vd_json *j, const vd_sweep *sw, const vd_param_list *pl)
{
    vd_json_begin_object(j, "values_si");
    for (int a = 0; a < sw->n_axes; a++) {
        const vd_param *pr = axis_param(pl, sw->axes[a].path);
        if (!pr)
            continue;
        vd_json_begin_object_inline(j, sw->axes[a].path);
        vd_json_number(j, "value", strtod(pr->value, NULL));
        vd_json_string(j, "unit", pr->unit);
        vd_json_end_object(j);
    }
    vd_json_end_object(j);
}

/* The summary alone (point 0: DIR/points/NNNNNN/summary.json), or with the
 * point's id, values and manifest hash first (DIR/points/NNNNNN.json). */
static vd_status write_json_now(const char *path, const vd_sweep_runner *r, const pinfo *p,
                                int point, vd_error *err)
{
    vd_summary s;
    point_summary(r, p, &s);
    if (!point)
        return vd_summary_write(path, &s, err);
    const vd_sweep *sw = r->sw;
    vd_json j;
    vd_json_init(&j);
    vd_json_begin_object(&j, NULL);
    vd_json_int(&j, "point", p->id);
    vd_json_string(&j, "manifest", r->hash);
    vd_json_begin_object(&j, "values");
    for (int a = 0; a < sw->n_axes; a++)
        vd_json_string(&j, sw->axes[a].path, p->vals[a]);
    vd_json_end_object(&j);
    write_values_si(&j, sw, p->params);
    vd_summary_keys(&j, &s);
    vd_json_end_object(&j);
    vd_status st;
    if (j.out.failed)
        st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    else /* no fsync: the sweep syncs once before its table (vd_sweep_sync_dir) */
        st = vd_tmp_write_unsynced(path, j.out.p, j.out.len, err);
    vd_json_free(&j);
    return st;
}

/* write_json_now with its temporary locked while it is written: --resume
 * tells a dead writer's temporary from a live one by that lock (tmplock.c;
 * a point file's writer takes it itself). */
static vd_status write_json(const char *path, const vd_sweep_runner *r, const pinfo *p,
                            int point, vd_error *err)
{
    if (point)
        return write_json_now(path, r, p, point, err);
    vd_tmp_lock h;
    vd_tmp_hold(&h, path);
    vd_status st = write_json_now(path, r, p, point, err);
    vd_tmp_release(&h);
    return st;
}

/* The point's values as --set options after the sweep's own. */
static vd_status set_point_values(vd_sweep_runner *r, const char *const *vals, vd_error *err)
{
    const vd_sweep *sw = r->sw;
    for (int a = 0; a < sw->n_axes; a++) {
        int k = r->n_sets + a;
        r->ov[k].path = sw->axes[a].path;
        r->ov[k].value = vals[a];
        free(r->ov_buf[a]);
        size_t len = strlen(sw->axes[a].path) + strlen(vals[a]) + 2;
        if (!(r->ov_buf[a] = malloc(len)))
            return vd_error_set(err, VD_ERR_INTERNAL, r->dir, 0, 0, "out of memory");
        snprintf(r->ov_buf[a], len, "%s=%s", sw->axes[a].path, vals[a]);
        r->ov_text[k] = r->ov_buf[a];
    }
    return VD_OK;
}

/* A point's files: its result, and with --traces its directory's. */
typedef struct ppaths {
    char json[4096], dir[4096], trace[4200], course[4200], summary[4200];
} ppaths;

/* With --traces: the paths in the point's directory, which is made. */
static vd_status prepare_traces(ppaths *pp, const char *tname, vd_run_options *ro, vd_error *err)
{
    int k1 = snprintf(pp->trace, sizeof pp->trace, "%s/%s", pp->dir, tname);
    int k2 = snprintf(pp->course, sizeof pp->course, "%s/course.csv", pp->dir);
    int k3 = snprintf(pp->summary, sizeof pp->summary, "%s/summary.json", pp->dir);
    if (k1 < 0 || (size_t)k1 >= sizeof pp->trace || k2 < 0 || (size_t)k2 >= sizeof pp->course ||
        k3 < 0 || (size_t)k3 >= sizeof pp->summary)
        return vd_error_set(err, VD_ERR_IO, pp->dir, 0, 0, "path too long");
    vd_status st = vd_mkdir_p(pp->dir, err);
    if (st != VD_OK)
        return st;
    unlink(pp->course);
    ro->trace_path = pp->trace;
    ro->course_path = pp->course;
    return VD_OK;
}

/* "input: FILE:LINE:COL: message" for a point whose inputs do not load: a
 * combination the up-front check (first and last point) did not cover. */
static void load_reason(const vd_errlist *errs, char *reason, size_t n)
{
    if (errs->n > 0) {
        char line[2048];
        vd_error_format(&errs->e[0], line, sizeof line);
        int more = errs->n - 1 + errs->dropped;
        snprintf(reason, n, "input: %.1900s%s", line, more > 0 ? " (and more)" : "");
    } else {
        snprintf(reason, n, "input: the scenario does not load");
    }
}

/* The reason of a run that stopped (a divergence, bad input): 0; -1 when it
 * could not be done at all (a trace not writable, out of memory). */
static int run_error_reason(vd_status st, const vd_result *res, const vd_error *rerr,
                            char *reason, size_t n)
{
    if (st == VD_ERR_DIVERGED) {
        const char *state = res->fail_state[0] ? res->fail_state : rerr->msg;
        const char *sep = strstr(state, " s: ");
        if (strncmp(state, "t=", 2) == 0 && sep)
            state = sep + 4;
        snprintf(reason, n, "diverged at t=%.4g s: %.1900s", res->fail_time_s, state);
        return 0;
    }
    if (st == VD_ERR_CONTROLLER) { /* "controller NAME: t=T s: crashed (SIGSEGV)" */
        snprintf(reason, n, "%.1900s", res->fail_state[0] ? res->fail_state : rerr->msg);
        return 0;
    }
    if (st == VD_ERR_INPUT || st == VD_ERR_USAGE) {
        char line[2048];
        vd_error_format(rerr, line, sizeof line);
        snprintf(reason, n, "input: %.1900s", line);
        return 0;
    }
    return -1;
}

/* The files of a point that ran to its verdict. */
static vd_status write_verdict(const vd_sweep_runner *r, const ppaths *pp, pinfo *p,
                               const char *tname, int *verdict, vd_error *err)
{
    p->verdict = r->res->verdict == VD_PASS ? "pass" : "fail";
    p->reason = r->res->reason;
    *verdict = r->res->verdict == VD_PASS ? 0 : 1;
    vd_status st = VD_OK;
    char trace_rel[64];
    if (r->traces) {
        snprintf(trace_rel, sizeof trace_rel, "%06lld/%s", p->id, tname);
        p->trace_name = tname;
        st = write_json(pp->summary, r, p, 0, err);
        p->trace_name = trace_rel;
    }
    if (st == VD_OK)
        st = write_json(pp->json, r, p, 1, err);
    p->trace_name = NULL;
    if (st != VD_OK && r->traces) {
        /* no result (the point runs again on --resume): its trace and
         * summary must not stay as if they were one */
        unlink(pp->summary);
        unlink(pp->trace);
        unlink(pp->course);
    }
    return st;
}

/* Run a point whose inputs loaded and write its files. */
static vd_status run_loaded(vd_sweep_runner *r, ppaths *pp, pinfo *p, int *verdict, vd_error *err)
{
    vd_run_options ro;
    memset(&ro, 0, sizeof ro);
    ro.format = r->sc->simulation.format;
    const char *tname = ro.format == VD_FMT_CSV ? "trace.csv" : "trace.csv.gz";
    vd_status st;
    if (r->traces && (st = prepare_traces(pp, tname, &ro, err)) != VD_OK)
        return st;
    vd_error rerr;
    memset(&rerr, 0, sizeof rerr);
    /* the trace and course temporaries locked while the run writes them */
    vd_tmp_lock ht = {.fd = -1}, hc = {.fd = -1};
    if (r->traces) {
        vd_tmp_hold(&ht, pp->trace);
        vd_tmp_hold(&hc, pp->course);
    }
    st = vd_run(r->sc, r->veh, &ro, r->res, &rerr);
    vd_tmp_release(&ht);
    vd_tmp_release(&hc);
    if (st == VD_OK)
        return write_verdict(r, pp, p, tname, verdict, err);
    if (r->traces) {
        unlink(pp->trace);
        unlink(pp->course);
    }
    char reason[2048];
    if (run_error_reason(st, r->res, &rerr, reason, sizeof reason) != 0) {
        /* no result; the point runs again on --resume */
        *err = rerr;
        return st;
    }
    p->verdict = "error";
    p->reason = reason;
    *verdict = 2;
    if (r->traces && (st = write_json(pp->summary, r, p, 0, err)) != VD_OK)
        return st;
    st = write_json(pp->json, r, p, 1, err);
    if (st != VD_OK && r->traces)
        unlink(pp->summary);
    return st;
}

vd_status vd_sweep_run_point(vd_sweep_runner *r, long long id, int *verdict, vd_error *err)
{
    const vd_sweep *sw = r->sw;
    vd_sweep_point_values(sw, id, r->vals);
    const char *const *vals = r->vals->v;
    vd_status st = set_point_values(r, vals, err);
    if (st != VD_OK)
        return st;
    ppaths pp;
    if (vd_sweep_point_path(pp.json, sizeof pp.json, r->dir, id) != 0 ||
        point_dir(pp.dir, sizeof pp.dir, r->dir, id) != 0)
        return vd_error_set(err, VD_ERR_IO, r->dir, 0, 0, "path too long");
    pinfo p;
    memset(&p, 0, sizeof p);
    p.id = id;
    p.vals = vals;
    p.sc_hash = r->scenario_sha256;
    p.veh_hash = r->vehicle_sha256;
    memset(r->res, 0, sizeof *r->res);
    vd_scenario_free(r->sc); /* the previous point's tables */
    /* only the axes' parameters (their values in SI: values_si) */
    vd_param_list params = {.only = r->axis_paths, .n_only = sw->n_axes};
    st = vd_config_load_cached(r->cache, sw->scenario, r->ov, r->n_sets + sw->n_axes, r->sc,
                               r->veh, &params, r->errs);
    if (st != VD_OK) {
        char reason[2048];
        load_reason(r->errs, reason, sizeof reason);
        p.verdict = "error";
        p.reason = reason;
        *verdict = 2;
        return write_json(pp.json, r, &p, 1, err);
    }
    p.ran = 1;
    p.params = &params;
    /* the vehicle may be an axis itself */
    char veh_hash[65];
    if (strcmp(r->sc->vehicle_path, r->vehicle_path) != 0) {
        vd_error he;
        if (vd_sha256_file(r->sc->vehicle_path, veh_hash, &he) != VD_OK)
            snprintf(veh_hash, sizeof veh_hash, "unknown");
        p.veh_hash = veh_hash;
    }
    st = run_loaded(r, &pp, &p, verdict, err);
    vd_param_list_free(&params);
    return st;
}

/* ---- reading points back ---------------------------------------------------------- */

static int intern(vd_sweep_table *t, const char *name, int hint)
{
    if (hint < t->n_names && strcmp(t->names[hint], name) == 0)
        return hint;
    for (int i = 0; i < t->n_names; i++)
        if (strcmp(t->names[i], name) == 0)
            return i;
    if (t->frozen)
        return -2; /* the header is out: the point file changed since the first pass */
    if (t->n_names == t->cap_names) {
        int nc = t->cap_names ? 2 * t->cap_names : 32;
        char **nv = realloc(t->names, (size_t)nc * sizeof *nv);
        if (!nv)
            return -1;
        t->names = nv;
        t->cap_names = nc;
    }
    size_t l = strlen(name);
    char *d = malloc(l + 1);
    if (!d)
        return -1;
    memcpy(d, name, l + 1);
    t->names[t->n_names] = d;
    return t->n_names++;
}

/* A point file's "values_si" (optional: a point whose inputs did not load
 * has none): each entry an axis's {"value": number, "unit": text}. Into
 * pt->si (NaN where none) and the table's units (the first file that gives
 * one, before the header is out) when t is given. */
static vd_status read_values_si(const vd_sweep_manifest *m, vd_sweep_table *t,
                                const vd_jvalue *root, const char *path, vd_sweep_point *pt,
                                vd_error *err)
{
    for (int a = 0; pt && a < VD_SWEEP_MAX_AXES; a++)
        pt->si[a] = NAN;
    const vd_jvalue *vs = vd_jget(root, "values_si");
    if (!vs)
        return VD_OK;
    if (vs->kind != VD_JOBJECT)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "values_si is not an object");
    for (int a = 0; a < m->n_axes; a++) {
        const vd_jvalue *e = vd_jget(vs, m->axis_paths[a]);
        if (!e)
            continue;
        const vd_jvalue *v = vd_jget(e, "value"), *u = vd_jget(e, "unit");
        if (e->kind != VD_JOBJECT || !v || v->kind != VD_JNUMBER || !u || u->kind != VD_JSTRING)
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0,
                                "values_si.%s is not {\"value\": a number, \"unit\": text}",
                                m->axis_paths[a]);
        if (pt)
            pt->si[a] = v->number;
        if (t && !t->frozen && !t->si_unit[a][0])
            snprintf(t->si_unit[a], sizeof t->si_unit[a], "%s", u->string[0] ? u->string : "1");
    }
    return VD_OK;
}

/* Validate a parsed point against the manifest; fill pt when t is given. */
static vd_status check_point(const vd_sweep_manifest *m, vd_sweep_table *t,
                             const vd_jvalue *root, const char *path, long long id,
                             int need_trace, vd_sweep_point *pt, vd_error *err)
{
    const vd_jvalue *v;
    v = vd_jget(root, "point");
    if (!v || v->kind != VD_JNUMBER || v->number != (double)id)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "not point %lld", id);
    v = vd_jget(root, "manifest");
    if (!v || v->kind != VD_JSTRING || strcmp(v->string, m->hash) != 0)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0,
                            "of another sweep (manifest hash %.64s, expected %s)",
                            v && v->kind == VD_JSTRING ? v->string : "missing", m->hash);
    const vd_jvalue *vals = vd_jget(root, "values");
    if (!vals || vals->kind != VD_JOBJECT || vals->n != m->n_axes)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "values missing or incomplete");
    for (int a = 0; a < m->n_axes; a++) {
        const vd_jvalue *x = vd_jget(vals, m->axis_paths[a]);
        char wb[VD_SWEEP_VALUE_MAX];
        const char *want = vd_sweep_manifest_value(m, a, id, wb);
        if (!x || x->kind != VD_JSTRING || strcmp(x->string, want) != 0)
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0,
                                "values.%s is not '%s' as the manifest says", m->axis_paths[a],
                                want);
    }
    const vd_jvalue *verdict = vd_jget(root, "verdict"), *reason = vd_jget(root, "reason");
    if (!verdict || verdict->kind != VD_JSTRING ||
        (strcmp(verdict->string, "pass") != 0 && strcmp(verdict->string, "fail") != 0 &&
         strcmp(verdict->string, "error") != 0))
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "verdict missing or invalid");
    if (!reason || reason->kind != VD_JSTRING)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "reason missing");
    const vd_jvalue *kpis = vd_jget(root, "kpis");
    if (!kpis || kpis->kind != VD_JOBJECT)
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "kpis missing");
    for (int i = 0; i < kpis->n; i++)
        if (kpis->items[i].kind != VD_JNUMBER && kpis->items[i].kind != VD_JNULL)
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "kpis.%s is not a number",
                                kpis->keys[i]);
    const vd_jvalue *tr = vd_jget(root, "trace");
    int has_trace = tr && tr->kind == VD_JSTRING;
    if (need_trace && strcmp(verdict->string, "error") != 0) {
        /* the trace must be there too (it was committed before the point file) */
        char tp[4200];
        const char *slash = strrchr(path, '/');
        int dl = slash ? (int)(slash - path) : 0;
        int k = has_trace ? snprintf(tp, sizeof tp, "%.*s/%s", dl, path, tr->string) : -1;
        if (k < 0 || (size_t)k >= sizeof tp || strstr(tr->string, "..") || tr->string[0] == '/')
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "run without a trace");
        struct stat sb;
        if (stat(tp, &sb) != 0 || !S_ISREG(sb.st_mode))
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "trace %s missing", tp);
    }
    if (!t)
        return read_values_si(m, NULL, root, path, NULL, err);
    memset(pt, 0, sizeof *pt);
    vd_status st = read_values_si(m, t, root, path, pt, err);
    if (st != VD_OK)
        return st;
    pt->id = id;
    snprintf(pt->verdict, sizeof pt->verdict, "%s", verdict->string);
    pt->has_trace = has_trace;
    size_t rl = strlen(reason->string);
    pt->reason = malloc(rl + 1);
    pt->kpi = malloc((size_t)(kpis->n + 1) * sizeof *pt->kpi);
    pt->value = malloc((size_t)(kpis->n + 1) * sizeof *pt->value);
    if (!pt->reason || !pt->kpi || !pt->value)
        goto oom;
    memcpy(pt->reason, reason->string, rl + 1);
    for (int i = 0; i < kpis->n; i++) {
        int k = intern(t, kpis->keys[i], i);
        if (k == -2) {
            vd_sweep_point_free(pt);
            return vd_error_set(err, VD_ERR_INPUT, path, 0, 0,
                                "KPI '%.80s' appeared while the table was written (the file "
                                "changed)",
                                kpis->keys[i]);
        }
        if (k < 0)
            goto oom;
        pt->kpi[i] = k;
        pt->value[i] = kpis->items[i].kind == VD_JNUMBER ? kpis->items[i].number : NAN;
    }
    pt->n_kpis = kpis->n;
    return VD_OK;
oom:
    free(pt->reason);
    free(pt->kpi);
    free(pt->value);
    memset(pt, 0, sizeof *pt);
    return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
}

static vd_status read_point(const vd_sweep_manifest *m, vd_sweep_table *t, const char *path,
                            long long id, int need_trace, vd_sweep_point *pt, vd_error *err)
{
    vd_jvalue root;
    vd_status st = vd_jparse_file(path, &root, err);
    if (st != VD_OK)
        return st == VD_ERR_INTERNAL ? st : VD_ERR_INPUT;
    st = check_point(m, t, &root, path, id, need_trace, pt, err);
    vd_jfree(&root);
    return st;
}

vd_status vd_sweep_read_point(vd_sweep_table *t, const char *path, long long id, int need_trace,
                              vd_sweep_point *pt, vd_error *err)
{
    return read_point(t->m, t, path, id, need_trace, pt, err);
}

int vd_sweep_point_done(const vd_sweep_manifest *m, const char *dir, long long id, int need_trace)
{
    char path[4096];
    if (vd_sweep_point_path(path, sizeof path, dir, id) != 0)
        return 0;
    if (access(path, F_OK) != 0)
        return 0;
    vd_error err;
    return read_point(m, NULL, path, id, need_trace, NULL, &err) == VD_OK;
}

/* ---- the table ------------------------------------------------------------------ */

void vd_sweep_point_free(vd_sweep_point *pt)
{
    free(pt->reason);
    free(pt->kpi);
    free(pt->value);
    memset(pt, 0, sizeof *pt);
}

/* Is s a number with a unit after it ("45 km/h", "8deg", "50 %")? */
static int has_unit(const char *s)
{
    char *end;
    while (*s == ' ' || *s == '\t')
        s++;
    (void)strtod(s, &end);
    if (end == s)
        return 0;
    while (*end == ' ' || *end == '\t')
        end++;
    return *end != '\0';
}

void vd_sweep_table_init(vd_sweep_table *t, const vd_sweep_manifest *m, long long first,
                         long long end)
{
    memset(t, 0, sizeof *t);
    t->m = m;
    t->first = first;
    t->end = end;
    char vb[VD_SWEEP_VALUE_MAX];
    for (int a = 0; a < m->n_axes && a < VD_SWEEP_MAX_AXES; a++) {
        if (m->axis_range[a].on) { /* a range's values share one unit */
            t->si_col[a] = has_unit(vd_sweep_manifest_value(m, a, 0, vb));
            continue;
        }
        for (int i = 0; i < m->axis_n[a] && !t->si_col[a]; i++)
            t->si_col[a] = has_unit(m->axis_values[a][i]);
    }
}

void vd_sweep_table_count(vd_sweep_table *t, const vd_sweep_point *pt)
{
    if (strcmp(pt->verdict, "pass") == 0)
        t->n_pass++;
    else if (strcmp(pt->verdict, "fail") == 0)
        t->n_fail++;
    else
        t->n_error++;
}

void vd_sweep_table_free(vd_sweep_table *t)
{
    for (int i = 0; i < t->n_names; i++)
        free(t->names[i]);
    free(t->names);
    memset(t, 0, sizeof *t);
}

/* A CSV field, quoted when it holds a comma, a quote, CR, LF or edge blanks. */
static void tfield(vd_buf *b, const char *s)
{
    size_t n = strlen(s);
    int q = strpbrk(s, ",\"\r\n") != NULL ||
            (n > 0 && (s[0] == ' ' || s[0] == '\t' || s[n - 1] == ' ' || s[n - 1] == '\t'));
    if (!q) {
        vd_buf_put(b, s, n);
        return;
    }
    vd_buf_put(b, "\"", 1);
    for (const char *c = s; *c; c++) {
        if (*c == '"')
            vd_buf_put(b, "\"", 1);
        vd_buf_put(b, c, 1);
    }
    vd_buf_put(b, "\"", 1);
}

/* The shortest of %.15g..%.17g that reads back to v (as in summary.json). */
static void tnumber(vd_buf *b, double v)
{
    if (!isfinite(v))
        return; /* null: empty */
    char s[VD_FMT_SHORTEST_MAX];
    vd_buf_put(b, s, (size_t)vd_fmt_shortest(s, v));
}

static char *tdone(vd_buf *b, size_t *len)
{
    *len = b->len;
    return vd_buf_take(b);
}

char *vd_sweep_table_csv_header(vd_sweep_table *t, size_t *len)
{
    vd_buf b = {0};
    const vd_sweep_manifest *m = t->m;
    vd_buf_put(&b, "point", 5);
    for (int a = 0; a < m->n_axes; a++) {
        vd_buf_put(&b, ",", 1);
        tfield(&b, m->axis_paths[a]);
        if (!t->si_col[a])
            continue;
        /* "maneuver.initial_speed[m/s]": the values in SI (no blank: the
         * plot scripts split the header at blanks) */
        size_t hl = strlen(m->axis_paths[a]) + sizeof t->si_unit[a] + 4;
        char *h = malloc(hl);
        if (!h) {
            b.failed = 1;
            break;
        }
        snprintf(h, hl, "%s[%s]", m->axis_paths[a], t->si_unit[a][0] ? t->si_unit[a] : "SI");
        vd_buf_put(&b, ",", 1);
        tfield(&b, h);
        free(h);
    }
    vd_buf_put(&b, ",verdict,reason", 15);
    for (int k = 0; k < t->n_names; k++) {
        vd_buf_put(&b, ",", 1);
        tfield(&b, t->names[k]);
    }
    vd_buf_put(&b, "\n", 1);
    t->frozen = 1;
    return tdone(&b, len);
}

char *vd_sweep_table_csv_row(const vd_sweep_table *t, const vd_sweep_point *p, size_t *len)
{
    vd_buf b = {0};
    const vd_sweep_manifest *m = t->m;
    char id[32];
    int k = snprintf(id, sizeof id, "%lld", p->id);
    vd_buf_put(&b, id, (size_t)k);
    for (int a = 0; a < m->n_axes; a++) {
        char vb[VD_SWEEP_VALUE_MAX];
        vd_buf_put(&b, ",", 1);
        tfield(&b, vd_sweep_manifest_value(m, a, p->id, vb));
        if (t->si_col[a]) {
            vd_buf_put(&b, ",", 1);
            tnumber(&b, p->si[a]);
        }
    }
    vd_buf_put(&b, ",", 1);
    tfield(&b, p->verdict);
    vd_buf_put(&b, ",", 1);
    tfield(&b, p->reason ? p->reason : "");
    for (int c = 0; c < t->n_names; c++) {
        double v = NAN; /* the point's value of KPI c, if it has one */
        for (int q = 0; q < p->n_kpis; q++)
            if (p->kpi[q] == c)
                v = p->value[q];
        vd_buf_put(&b, ",", 1);
        tnumber(&b, v);
    }
    vd_buf_put(&b, "\n", 1);
    return tdone(&b, len);
}

vd_status vd_sweep_copy_file(const char *from, const char *to, vd_error *err)
{
    vd_file f;
    switch (vd_read_file(from, SIZE_MAX, &f)) {
    case VD_READ_OK:
        break;
    case VD_READ_OPEN:
        return vd_error_set(err, VD_ERR_IO, from, 0, 0, "cannot open: %s", strerror(f.err_no));
    case VD_READ_NOMEM:
        return vd_error_set(err, VD_ERR_INTERNAL, from, 0, 0, "out of memory");
    default:
        return vd_error_set(err, VD_ERR_IO, from, 0, 0, "cannot read: %s", strerror(f.err_no));
    }
    vd_status st = vd_write_file_atomic(to, f.data, f.len, err);
    free(f.data);
    return st;
}
