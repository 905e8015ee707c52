/* vdtest — the effective parameters of a load (`vdtest show`, summary.json's
 * "parameters"): every key of the key tables with the value the structs
 * hold after the files, their base: files and the --set overrides, in SI,
 * and where it came from -- the node of the bound tree that gave it
 * (file:line:col, or the --set), else "default". Walked from the same
 * tables the binder binds with, so a key cannot be bound and not listed. */
#include <math.h>
#include <fnmatch.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfg.h"
#include "vdtest/control.h"
#include "vdtest/io.h"
#include "vdtest/maneuver.h"
#include "vdtest/sim.h"

/* A table this long is listed by its ends, its length and a digest. */
#define CURVE_LIST_MAX 32

typedef struct walk {
    vd_param_list *out;
    const cfg_prov *pv;
    const char *tir; /* inside a tire read from this .tir: its values' source */
    int tir_key;     /* the key being listed is one the .tir gives */
    int tir_all;     /* listing the model's own keys: the .tir gives them all */
} walk;

/* ---- values as text ------------------------------------------------------------ */

/* Append "a, b, c" of v[0..cnt) (stride doubles apart) to buf. */
static void fmt_list(char *buf, size_t n, const double *v, int cnt)
{
    size_t l = strlen(buf);
    snprintf(buf + l, n - l, "[");
    for (int i = 0; i < cnt; i++) {
        char g[40];
        vd_fmt_shortest(g, v[i]);
        l = strlen(buf);
        snprintf(buf + l, n - l, "%s%s", i ? ", " : "", g);
    }
    l = strlen(buf);
    snprintf(buf + l, n - l, "]");
}

/* The points of a curve or of a table of any length (vd_table): listed,
 * or beyond CURVE_LIST_MAX their count, ends and digest. */
static void fmt_points(char *buf, size_t n, int np, const double *px, const double *py)
{
    buf[0] = '\0';
    if (np == 0) {
        snprintf(buf, n, "none");
        return;
    }
    char a[40], b[40], x[40], y[40];
    if (np > CURVE_LIST_MAX) {
        /* a digest of the points, so that any change shows */
        char hex[65];
        vd_buf d = {0};
        for (int i = 0; i < np; i++) {
            vd_buf_put(&d, (const char *)&px[i], sizeof px[i]);
            vd_buf_put(&d, (const char *)&py[i], sizeof py[i]);
        }
        vd_sha256_hex(d.p ? d.p : "", d.len, hex);
        vd_buf_free(&d);
        vd_fmt_shortest(a, px[0]);
        vd_fmt_shortest(b, py[0]);
        vd_fmt_shortest(x, px[np - 1]);
        vd_fmt_shortest(y, py[np - 1]);
        snprintf(buf, n, "%d points from [%s, %s] to [%s, %s], sha256 %.16s", np, a, b, x, y,
                 hex);
        return;
    }
    size_t l = 0;
    snprintf(buf, n, "[");
    for (int i = 0; i < np; i++) {
        vd_fmt_shortest(x, px[i]);
        vd_fmt_shortest(y, py[i]);
        l = strlen(buf);
        snprintf(buf + l, n - l, "%s[%s, %s]", i ? ", " : "", x, y);
    }
    l = strlen(buf);
    snprintf(buf + l, n - l, "]");
}

static void fmt_curve(char *buf, size_t n, const vd_curve *c)
{
    fmt_points(buf, n, c->n, c->x, c->y);
}

/* ---- where a value came from ---------------------------------------------------- */
static const cfg_node *child(const cfg_node *n, const char *name)
{
    const cfg_entry *e = n && n->kind == CFG_MAP ? cfg_map_find(n, name) : NULL;
    /* bound 2: a base's value a variant's .tir replaced (bind.c) */
    return e && e->val->bound != 2 ? e->val : NULL;
}

static const cfg_node *item(const cfg_node *n, int i)
{
    return n && n->kind == CFG_SEQ && i < n->n ? n->e[i].val : NULL;
}

static void source_of(const walk *w, const cfg_node *n, char *buf, size_t len)
{
    const cfg_errs *e = w->pv->errs;
    if (n && n->ov >= 0 && n->ov < w->pv->n_ov) {
        int f = w->pv->file_of_ov[n->ov];
        snprintf(buf, len, "%s", f >= 0 && f < e->nfiles ? e->files[f].name : "--set");
    } else if (n && n->fi >= 0 && n->fi < e->nfiles) {
        snprintf(buf, len, "%s:%d:%d", e->files[n->fi].name, n->line, n->col);
    } else if (w->tir && w->tir_key) {
        snprintf(buf, len, "%s", w->tir);
    } else {
        snprintf(buf, len, "default");
    }
}

/* Did the file write the value as it is listed ("0.90" for 0.9, "60 m"
 * for 60 m)? Then "(written ...)" would say nothing. */
static int same_as_written(const char *text, const char *value, const char *unit, int number)
{
    if (strcmp(text, value) == 0)
        return 1;
    if (!number)
        return 0;
    char *end;
    double a = strtod(text, &end), b = strtod(value, NULL);
    if (end == text || a != b)
        return 0;
    while (*end == ' ')
        end++;
    return *end == '\0' || strcmp(end, unit) == 0;
}

/* A parameter's path into buf. A path longer than buf is cut short (it
 * names a listed parameter, nothing more); vsnprintf, so that gcc's
 * truncation warning does not ask for a check nobody would act on. */
static void pathf(char *buf, size_t n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void pathf(char *buf, size_t n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, n, fmt, ap);
    va_end(ap);
}

/* Does the --set path pattern pat name path, or (below) a key inside it?
 * Component by component, each a shell pattern (fnmatch) as the loader
 * expands a '*' of --set against the tree (load.c). */
static int path_wanted(const char *pat, const char *path, int below)
{
    for (;;) {
        size_t lp = strcspn(pat, "."), lq = strcspn(path, ".");
        char cp[256], cq[256];
        if (lp >= sizeof cp || lq >= sizeof cq)
            return 0;
        memcpy(cp, pat, lp);
        cp[lp] = '\0';
        memcpy(cq, path, lq);
        cq[lq] = '\0';
        if (fnmatch(cp, cq, 0) != 0)
            return 0;
        pat += lp;
        path += lq;
        if (!*path)
            return below || !*pat;
        if (!*pat)
            return 0;
        pat++;
        path++;
    }
}

/* Is path listed (vd_param_list.only), or (below) may a key inside it be? */
static int wanted(const walk *w, const char *path, int below)
{
    if (w->out->n_only <= 0)
        return 1;
    for (int i = 0; i < w->out->n_only; i++)
        if (path_wanted(w->out->only[i], path, below))
            return 1;
    return 0;
}

/* One parameter; n: the node that gave it (NULL: the default). */
static void emit(walk *w, const char *path, const char *value, const char *unit,
                 const cfg_node *n, int number)
{
    if (!wanted(w, path, 0))
        return;
    char src[1300];
    source_of(w, n, src, sizeof src);
    const char *written = NULL;
    char wbuf[128];
    if (n && n->kind == CFG_SCALAR && n->len < sizeof wbuf && !memchr(n->text, '\0', n->len) &&
        !same_as_written(n->text, value, unit, number)) {
        snprintf(wbuf, sizeof wbuf, "%s", n->text);
        written = wbuf;
    }
    vd_param_add(w->out, path, value, unit, src, written, number);
}

static void emit_num(walk *w, const char *path, double v, const char *unit, const cfg_node *n)
{
    char g[40];
    vd_fmt_shortest(g, v);
    /* inf (a time that never comes: neutral_from) is no JSON number: text */
    emit(w, path, g, unit, n, isfinite(v));
}

/* ---- the tables ------------------------------------------------------------------ */
static void walk_table(walk *w, const vd_keytab *t, const void *base, const char *prefix,
                       const cfg_node *node);

static const void *at(const void *base, size_t off)
{
    return (const char *)base + off;
}

static void walk_select(walk *w, const vd_key *k, const void *base, const char *path,
                        const cfg_node *n)
{
    const vd_key_select *sel = k->select;
    const void *holder = at(base, k->off);
    const vd_keydef *def = *(const vd_keydef *const *)at(holder, sel->sel_off);
    char p[512], pre[512];
    pathf(pre, sizeof pre, "%s.", path);
    /* a tire read from a .tir: what the map does not write is the file's */
    const cfg_node *tn = child(n, "tir");
    char tir[1100];
    walk wt = *w;
    if (tn && tn->kind == CFG_SCALAR && !memchr(tn->text, '\0', tn->len)) {
        const cfg_errs *e = w->pv->errs;
        int set = tn->ov >= 0 || tn->fi < 0 || tn->fi >= e->nfiles;
        if (cfg_path_resolve(set ? "" : e->files[tn->fi].name, tn->text, set, tir, sizeof tir) ==
            0)
            wt.tir = tir;
    }
    pathf(p, sizeof p, "%s.%s", path, sel->key);
    wt.tir_key = 1;
    emit(&wt, p, def ? def->name : "none", "", child(n, sel->key), 0);
    walk_table(&wt, sel->common, holder, pre, n);
    wt.tir_all = 1;
    if (def)
        walk_table(&wt, def->keys, at(holder, sel->def_off), pre, n);
}

static void walk_records(walk *w, const vd_key *k, const void *base, const char *path,
                         const cfg_node *n)
{
    int cnt = *(const int *)at(base, k->count_off);
    if (cnt == 0) {
        emit(w, path, "[]", "", n, 0);
        return;
    }
    for (int i = 0; i < cnt; i++) {
        char pre[512];
        pathf(pre, sizeof pre, "%s[%d].", path, i);
        walk_table(w, k->sub, at(base, k->off + (size_t)i * k->size), pre, item(n, i));
    }
}

/* ---- the scenario's own keys (bound by functions of schema.c) --------------------- */
static void walk_route(walk *w, const vd_road_params *r, const char *path, const cfg_node *n)
{
    char v[600];
    size_t o = 0;
    v[o++] = '[';
    for (const char *c = r->odr_route; *c && o + 3 < sizeof v; c++) {
        if (*c == '\n') {
            v[o++] = ',';
            v[o++] = ' ';
        } else {
            v[o++] = *c;
        }
    }
    v[o++] = ']';
    v[o] = '\0';
    emit(w, path, v, "", n, 0);
}

static void walk_centerline(walk *w, const vd_road_params *r, const char *path, const cfg_node *n)
{
    static const char *const type[] = {"line", "arc", "clothoid"};
    if (r->n_segments == 0)
        emit(w, path, "[]", "", n, 0);
    for (int i = 0; i < r->n_segments; i++) {
        const vd_road_segment *s = &r->segments[i];
        const cfg_node *it = item(n, i);
        char p[512];
        pathf(p, sizeof p, "%s[%d].type", path, i);
        emit(w, p, s->type >= 0 && s->type < 3 ? type[s->type] : "?", "", child(it, "type"), 0);
        pathf(p, sizeof p, "%s[%d].length", path, i);
        emit_num(w, p, s->length, "m", child(it, "length"));
        /* an arc's curvature may be written as curvature or radius */
        const cfg_node *c0 = child(it, "curvature_start");
        const cfg_node *c1 = child(it, "curvature_end");
        if (s->type == VD_SEG_ARC) {
            c0 = c1 = child(it, "curvature") ? child(it, "curvature") : child(it, "radius");
        }
        pathf(p, sizeof p, "%s[%d].curvature_start", path, i);
        emit_num(w, p, s->curvature_start, "1/m", c0 ? c0 : it);
        pathf(p, sizeof p, "%s[%d].curvature_end", path, i);
        emit_num(w, p, s->curvature_end, "1/m", c1 ? c1 : it);
    }
}

static void walk_bumps(walk *w, const vd_road_params *r, const char *path, const cfg_node *n)
{
    static const char *const name[] = {"station", "offset", "length", "width", "height"};
    if (r->n_bumps == 0)
        emit(w, path, "[]", "", n, 0);
    for (int i = 0; i < r->n_bumps; i++) {
        const vd_bump *b = &r->bumps[i];
        const double v[] = {b->station, b->offset, b->length, b->width, b->height};
        for (int f = 0; f < 5; f++) {
            char p[512];
            pathf(p, sizeof p, "%s[%d].%s", path, i, name[f]);
            emit_num(w, p, v[f], "m", child(item(n, i), name[f]));
        }
    }
}

static void walk_zones(walk *w, const vd_road_params *r, const char *path, const cfg_node *n)
{
    if (r->n_zones == 0)
        emit(w, path, "[]", "", n, 0);
    for (int i = 0; i < r->n_zones; i++) {
        const vd_friction_zone *z = &r->zones[i];
        const cfg_node *it = item(n, i), *mu = child(it, "mu");
        char p[512];
        pathf(p, sizeof p, "%s[%d].from", path, i);
        emit_num(w, p, z->from, "m", child(it, "from"));
        pathf(p, sizeof p, "%s[%d].to", path, i);
        emit_num(w, p, z->to, "m", child(it, "to"));
        pathf(p, sizeof p, "%s[%d].mu_left", path, i);
        emit_num(w, p, z->mu_left, "", mu ? mu : child(it, "mu_left"));
        pathf(p, sizeof p, "%s[%d].mu_right", path, i);
        emit_num(w, p, z->mu_right, "", mu ? mu : child(it, "mu_right"));
    }
}

static void walk_signals(walk *w, const vd_sim_params *sp, const char *path, const cfg_node *n)
{
    if (sp->n_signals == 0) {
        emit(w, path, "default", "", n, 0);
        return;
    }
    vd_buf b = {0};
    vd_buf_puts(&b, "[");
    for (int i = 0; i < sp->n_signals; i++) {
        if (i)
            vd_buf_puts(&b, ", ");
        vd_buf_puts(&b, vd_signal_get(sp->signals[i])->name);
    }
    vd_buf_puts(&b, "]");
    if (b.failed)
        w->out->oom = 1;
    else
        emit(w, path, b.p, "", n, 0);
    vd_buf_free(&b);
}

static void walk_criteria(walk *w, const vd_scenario *sc, const char *path, const cfg_node *n)
{
    if (sc->n_criteria == 0)
        emit(w, path, "none", "", n, 0);
    for (int i = 0; i < sc->n_criteria; i++) {
        const vd_criterion *c = &sc->criteria[i];
        const cfg_node *cn = child(n, c->kpi);
        vd_dim dim;
        double si;
        const char *unit = vd_kpi_unit(c->kpi, &dim, &si);
        char p[512];
        if (strcmp(unit, "1") == 0)
            unit = "";
        if (c->has_min) {
            pathf(p, sizeof p, "%s.%s.min", path, c->kpi);
            emit_num(w, p, c->min, unit, child(cn, "min") ? child(cn, "min") : cn);
        }
        if (c->has_max) {
            pathf(p, sizeof p, "%s.%s.max", path, c->kpi);
            emit_num(w, p, c->max, unit, child(cn, "max") ? child(cn, "max") : cn);
        }
    }
}

/* controllers: each entry's name (or library), period, budget, params */
static void walk_ctl_list(walk *w, const vd_ctl_list *l, const char *path, const cfg_node *n,
                          const char *none)
{
    if (!l->given || l->n == 0) {
        emit(w, path, l->given ? "none" : none, "", n, 0);
        return;
    }
    for (int i = 0; i < l->n; i++) {
        const vd_ctl_spec *s = &l->c[i];
        const cfg_node *in = item(n, i);
        const vd_ctl_plugin *d = s->library[0] ? NULL : vd_ctl_builtin_find(s->name);
        char p[600];
        pathf(p, sizeof p, "%s[%d].%s", path, i, s->library[0] ? "library" : "builtin");
        emit(w, p, s->library[0] ? s->library : s->name, "", child(in, p + strlen(p) - 7), 0);
        pathf(p, sizeof p, "%s[%d].period", path, i);
        emit_num(w, p, s->period, "s", child(in, "period"));
        if (s->budget > 0.0) {
            pathf(p, sizeof p, "%s[%d].budget", path, i);
            emit_num(w, p, s->budget, "s", child(in, "budget"));
        }
        const cfg_node *pm = child(in, "params");
        for (int k = 0; k < s->n_param; k++) {
            const char *nm = d ? d->params[k].name : NULL;
            char kn[32];
            snprintf(kn, sizeof kn, "param%d", k);
            pathf(p, sizeof p, "%s[%d].params.%s", path, i, nm ? nm : kn);
            emit_num(w, p, s->param[k], d ? d->params[k].unit : "", nm ? child(pm, nm) : NULL);
        }
    }
}

static void walk_control(walk *w, const vd_scenario *sc, const char *path, const cfg_node *n)
{
    if (sc->n_switch == 0)
        emit(w, path, "none", "", n, 0);
    for (int i = 0; i < sc->n_switch; i++) {
        char p[300];
        pathf(p, sizeof p, "%s.%s", path, sc->control[i].name);
        emit(w, p, sc->control[i].on ? "on" : "off", "", child(n, sc->control[i].name), 0);
    }
}

static void walk_sensors(walk *w, const vd_scenario *sc, const char *path, const cfg_node *n)
{
    static const char *const what[] = {"offset", "noise", "quantum", "delay"};
    const vd_ctl_sensor_setup *ss = &sc->sensors;
    int any = 0;
    for (int k = 0; k < VD_SENS_COUNT; k++) {
        const vd_ctl_sensor_cfg *c = &ss->s[k];
        const double v[] = {c->offset, c->noise, c->quantum, c->delay};
        const cfg_node *sn = child(n, vd_ctl_sensor_name(k));
        for (int j = 0; j < 4; j++) {
            if (v[j] == 0.0)
                continue;
            char p[300];
            pathf(p, sizeof p, "%s.%s.%s", path, vd_ctl_sensor_name(k), what[j]);
            emit_num(w, p, v[j], "", child(sn, what[j]));
            any = 1;
        }
    }
    if (!any) {
        emit(w, path, "ideal", "", n, 0);
        return;
    }
    char p[300];
    pathf(p, sizeof p, "%s.seed", path);
    emit_num(w, p, (double)ss->seed, "", child(n, "seed"));
}

static void walk_custom(walk *w, const vd_key *k, const void *base, const char *path,
                        const cfg_node *n)
{
    const char *name = k->name;
    if (strcmp(name, "vehicle") == 0) /* as written: a run elsewhere names the same file */
        emit(w, path,
             n && n->kind == CFG_SCALAR && !memchr(n->text, '\0', n->len)
                 ? n->text
                 : ((const vd_scenario *)base)->vehicle_path,
             "", n, 0);
    else if (strcmp(name, "tir") == 0) { /* as written, relative to its file; only when given */
        if (n && n->kind == CFG_SCALAR && !memchr(n->text, '\0', n->len))
            emit(w, path, n->text, "", n, 0);
    } else if (strcmp(name, "opendrive") == 0) { /* as written, relative to its file */
        if (n && n->kind == CFG_SCALAR && !memchr(n->text, '\0', n->len))
            emit(w, path, n->text, "", n, 0);
    } else if (strcmp(name, "route") == 0) { /* the ids, as odr_route joins them */
        if (n)
            walk_route(w, base, path, n);
    } else if (strcmp(name, "mu") == 0)
        emit_num(w, path, *(const double *)at(base, k->off), "", n);
    else if (strcmp(name, "centerline") == 0)
        walk_centerline(w, base, path, n);
    else if (strcmp(name, "bumps") == 0)
        walk_bumps(w, base, path, n);
    else if (strcmp(name, "friction_zones") == 0)
        walk_zones(w, base, path, n);
    else if (strcmp(name, "signals") == 0)
        walk_signals(w, base, path, n);
    else if (strcmp(name, "criteria") == 0)
        walk_criteria(w, base, path, n);
    else if (strcmp(name, "controllers") == 0)
        walk_ctl_list(w, (const vd_ctl_list *)at(base, k->off), path, n,
                      strncmp(path, "vehicle", 7) == 0 ? "abs block (abs-pi)" : "none");
    else if (strcmp(name, "control") == 0)
        walk_control(w, base, path, n);
    else if (strcmp(name, "sensors") == 0)
        walk_sensors(w, base, path, n);
    else /* a key bound by a function this walker does not know: say so */
        emit(w, path, n ? "(given; not listed)" : "(default; not listed)", "", n, 0);
}

static void walk_enum(walk *w, const vd_key *k, const void *f, const char *path,
                      const cfg_node *n)
{
    int v = k->enum_set ? (int)*(const unsigned *)f : *(const int *)f;
    const char *name = "?";
    for (int i = 0; k->enum_names[i]; i++)
        if (k->enum_values[i] == v)
            name = k->enum_names[i];
    emit(w, path, name, "", n, 0);
}

/* road.opendrive, road.road, road.route, road.lane of a road without an
 * OpenDRIVE file: they mean nothing there, and are not listed (a golden
 * made before they existed names no parameter changed) */
static int unused_odr_key(const vd_key *k, const void *base, const char *prefix)
{
    static const char *const odr[] = {"opendrive", "road", "route", "lane", NULL};
    if (strcmp(prefix, "road.") != 0 || ((const vd_road_params *)base)->opendrive[0])
        return 0;
    for (int i = 0; odr[i]; i++)
        if (strcmp(k->name, odr[i]) == 0)
            return 1;
    return 0;
}

static void walk_key(walk *w, const vd_key *k, const void *base, const char *prefix,
                     const cfg_node *node)
{
    if (unused_odr_key(k, base, prefix))
        return;
    char path[512], buf[4096], unit[64];
    snprintf(path, sizeof path, "%s%s", prefix, k->name);
    if (!wanted(w, path, 1))
        return;
    const cfg_node *n = child(node, k->name);
    const void *f = at(base, k->off);
    const char *u = vd_dim_si_unit(k->dim);
    w->tir_key = w->tir_all || cfg_tir_gives(k->name);
    buf[0] = '\0';
    switch (k->kind) {
    case K_NUM:
        emit_num(w, path, *(const double *)f, u, n);
        return;
    case K_INT:
        snprintf(buf, sizeof buf, "%d", *(const int *)f);
        emit(w, path, buf, "", n, 1);
        return;
    case K_BOOL:
        emit(w, path, *(const int *)f ? "true" : "false", "", n, 0);
        return;
    case K_TRIBOOL: {
        int v = *(const int *)f;
        emit(w, path, v < 0 ? "unset" : v ? "true" : "false", "", n, 0);
        return;
    }
    case K_STR:
        emit(w, path, (const char *)f, "", n, 0);
        return;
    case K_ENUM:
        walk_enum(w, k, f, path, n);
        return;
    case K_MAP:
        snprintf(buf, sizeof buf, "%s.", path);
        walk_table(w, k->sub, f, buf, n);
        return;
    case K_SELECT:
        walk_select(w, k, base, path, n);
        return;
    case K_CURVE:
    case K_TABLE:
        if (k->kind == K_CURVE)
            fmt_curve(buf, sizeof buf, f);
        else
            fmt_points(buf, sizeof buf, ((const vd_table *)f)->n, ((const vd_table *)f)->x,
                       ((const vd_table *)f)->y);
        snprintf(unit, sizeof unit, "%s -> %s", u[0] ? u : "1",
                 vd_dim_si_unit(k->ydim)[0] ? vd_dim_si_unit(k->ydim) : "1");
        emit(w, path, buf, unit, n, 0);
        return;
    case K_VEC3:
        fmt_list(buf, sizeof buf, f, 3);
        emit(w, path, buf, u, n, 0);
        return;
    case K_NUMLIST:
        fmt_list(buf, sizeof buf, f, *(const int *)at(base, k->count_off));
        emit(w, path, buf, u, n, 0);
        return;
    case K_RECORDS:
        walk_records(w, k, base, path, n);
        return;
    case K_CUSTOM:
        walk_custom(w, k, base, path, n);
        return;
    }
}

static void walk_table(walk *w, const vd_keytab *t, const void *base, const char *prefix,
                       const cfg_node *node)
{
    for (int i = 0; t && i < t->n; i++)
        walk_key(w, &t->keys[i], base, prefix, node);
}

void cfg_params_scenario(vd_param_list *out, const vd_scenario *sc, const cfg_node *root,
                         const cfg_prov *pv)
{
    walk w = {out, pv, NULL, 0, 0};
    walk_table(&w, &cfg_scenario_table, sc, "", root);
}

void cfg_params_vehicle(vd_param_list *out, const vd_vehicle_params *veh, const cfg_node *root,
                        const cfg_prov *pv)
{
    walk w = {out, pv, NULL, 0, 0};
    walk_table(&w, &cfg_vehicle_table, veh, "vehicle.", root);
}
