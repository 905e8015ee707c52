/* vdtest — sweeps: the sweep file, its axes and values, point ids, shards.
 *
 * The file is parsed with the configuration loader's libyaml tree (FILE:LINE:COL
 * positions, duplicate keys, bounds against hostile YAML) and checked strictly
 * here: unknown keys with a "did you mean", wrong types, empty axes, ranges
 * that do not make sense, zip groups of unequal length, too many points.
 *
 * Range values are computed as from + i*step (or from + i*(to-from)/(count-1))
 * and printed rounded to the decimals the range is written with, so
 * 0.55 + 40*0.01 = 0.9500000000000001 prints "0.95". */
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "vdtest/yaml.h"
#include "vdtest/io.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"
#include "internal.h"

typedef struct gload {
    cfg_errs errs;
    int fi;
    vd_sweep *sw;
    char *osc_scenario; /* the .xosc's ScenarioFile resolved, for the note */
    int osc_scenario_line;
    int osc_header_line;
    int osc_stochastic;
    int osc_no_seed; /* stochastic without a randomSeed: seed 0 */
} gload;

static void gerr(gload *L, const cfg_node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

static void gerr(gload *L, const cfg_node *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    cfg_errs_vadd(&L->errs, L->fi, n ? n->line : 0, n ? n->col : 0, fmt, ap);
    va_end(ap);
}

static char *xstrdup(gload *L, const char *s)
{
    char *d = vd_strdup(s);
    if (!d)
        L->errs.oom = 1;
    return d;
}

static const char *const top_keys[] = {"name", "description", "scenario",
                                       "grid", "zip",         "openscenario"};
static const char *const osc_keys[] = {"file", "map"};
static const char *const range_keys[] = {"from", "to", "step", "count"};

static void unknown_key(gload *L, const cfg_node *key, const char *where,
                        const char *const *valid, int nvalid)
{
    char msg[1200];
    cfg_unknown_key_msg(key->kind == CFG_SCALAR ? key->text : NULL, where, valid, nvalid, msg,
                        sizeof msg);
    gerr(L, key, "%s", msg);
}

/* A non-empty text scalar without NUL bytes. */
static int text_scalar(gload *L, const cfg_node *n, const char *where, const char **out)
{
    char what[96];
    cfg_node_describe(n, what, sizeof what);
    if (!n || n->kind != CFG_SCALAR || cfg_scalar_is_null(n) || n->len == 0) {
        gerr(L, n, "%s: expected text, found %s", where, what);
        return -1;
    }
    if (strlen(n->text) != n->len) {
        gerr(L, n, "%s: a NUL byte in the text", where);
        return -1;
    }
    *out = n->text;
    return 0;
}

/* ---- numbers of a range -------------------------------------------------------- */

typedef sweep_rnum rnum;

int sweep_scan_number(const char *s, sweep_rnum *r)
{
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    int digits = 0, frac = 0;
    while (*p >= '0' && *p <= '9')
        p++, digits++;
    if (*p == '.') {
        p++;
        while (*p >= '0' && *p <= '9')
            p++, frac++;
    }
    if (digits + frac == 0)
        return -1;
    long ex = 0;
    if (*p == 'e' || *p == 'E') {
        const char *q = p + 1;
        int neg = 0;
        if (*q == '+' || *q == '-')
            neg = *q++ == '-';
        if (*q >= '0' && *q <= '9') {
            while (*q >= '0' && *q <= '9') {
                if (ex < 10000)
                    ex = ex * 10 + (*q - '0');
                q++;
            }
            if (neg)
                ex = -ex;
            p = q;
        }
    }
    char num[128];
    size_t nl = (size_t)(p - s);
    if (nl >= sizeof num)
        return -1;
    memcpy(num, s, nl);
    num[nl] = '\0';
    errno = 0;
    char *end;
    r->v = strtod(num, &end);
    if (*end != '\0' || !isfinite(r->v))
        return -1;
    long d = frac - ex;
    r->decimals = d < 0 ? 0 : d > 17 ? 17 : (int)d;
    r->space = 0;
    while (*p == ' ' || *p == '\t') {
        p++;
        r->space = 1;
    }
    size_t ul = strlen(p);
    while (ul > 0 && (p[ul - 1] == ' ' || p[ul - 1] == '\t'))
        ul--;
    if (ul >= sizeof r->unit)
        return -1;
    memcpy(r->unit, p, ul);
    r->unit[ul] = '\0';
    if (ul == 0)
        r->space = 0;
    return 0;
}

static int read_rnum(gload *L, const cfg_node *n, const char *where, rnum *r)
{
    char what[96];
    cfg_node_describe(n, what, sizeof what);
    if (!n || n->kind != CFG_SCALAR || cfg_scalar_is_null(n) || strlen(n->text) != n->len) {
        gerr(L, n, "%s: expected a number (a unit allowed, e.g. 45 km/h), found %s", where, what);
        return -1;
    }
    if (n->quoted) {
        gerr(L, n, "%s: expected a number, found %s (write numbers without quotes)", where, what);
        return -1;
    }
    if (sweep_scan_number(n->text, r) != 0) {
        gerr(L, n, "%s: expected a number (a unit allowed, e.g. 45 km/h), found %s", where, what);
        return -1;
    }
    return 0;
}

int vd_sweep_format_number(char *buf, size_t n, double v, int decimals)
{
    if (decimals < 0)
        decimals = 0;
    if (decimals > 17)
        decimals = 17;
    if (!isfinite(v))
        return -1;
    int k = snprintf(buf, n, "%.*f", decimals, v);
    if (k < 0 || (size_t)k >= n)
        return -1;
    /* a non-C LC_NUMERIC could have written a decimal comma */
    for (char *c = buf; *c; c++)
        if (*c == ',')
            *c = '.';
    if (strchr(buf, '.')) {
        while (k > 0 && buf[k - 1] == '0')
            buf[--k] = '\0';
        if (k > 0 && buf[k - 1] == '.')
            buf[--k] = '\0';
    }
    if (strcmp(buf, "-0") == 0) {
        buf[0] = '0';
        buf[1] = '\0';
        k = 1;
    }
    return k;
}

long long sweep_step_count(double k)
{
    return (long long)floor(k + 1e-9 * (k > 1 ? k : 1)) + 1;
}

int sweep_value_text(char *buf, size_t n, double v, int decimals, const char *unit, int space)
{
    char num[400];
    int k;
    if (decimals >= 0) {
        k = vd_sweep_format_number(num, sizeof num, v, decimals);
    } else {
        k = snprintf(num, sizeof num, "%.15g", v);
        for (char *c = num; *c; c++)
            if (*c == ',')
                *c = '.';
    }
    if (k < 0)
        return -1;
    k = snprintf(buf, n, "%s%s%s", num, space && unit[0] ? " " : "", unit);
    return k < 0 || (size_t)k >= n ? -1 : k;
}

int sweep_step_text(char *buf, size_t n, double from, double inc, long long i, int decimals,
                    const char *unit, int space)
{
    return sweep_value_text(buf, n, from + (double)i * inc, decimals, unit, space);
}

/* Does the spacing have a representation with d decimals (to 3e-14 of
 * itself: (to - from) / (count - 1) carries a few ulps of rounding)? */
static int fits_decimals(double step, int d)
{
    double p = pow(10.0, d);
    return fabs(step - floor(step * p + 0.5) / p) <= 3e-14 * fabs(step);
}

/* ---- one axis ----------------------------------------------------------------- */

static int add_value(gload *L, vd_sweep_axis *a, int *cap, const char *text)
{
    if (a->n == *cap) {
        int nc = *cap ? 2 * *cap : 16;
        char **nv = realloc(a->values, (size_t)nc * sizeof *nv);
        if (!nv) {
            L->errs.oom = 1;
            return -1;
        }
        a->values = nv;
        *cap = nc;
    }
    char *d = xstrdup(L, text);
    if (!d)
        return -1;
    a->values[a->n++] = d;
    return 0;
}

/* The keys of a range mapping into nodes[from, to, step, count]; -1 on an
 * unknown key, missing bounds or neither/both of step and count. */
static int range_nodes(gload *L, const vd_sweep_axis *a, const cfg_node *map,
                       const cfg_node **nodes)
{
    int bad = 0;
    for (int i = 0; i < map->n; i++) {
        const cfg_entry *e = &map->e[i];
        if (e->dup)
            continue;
        int k = -1;
        for (int j = 0; j < 4; j++)
            if (cfg_scalar_is(e->key, range_keys[j]))
                k = j;
        if (k < 0) {
            char where[200];
            snprintf(where, sizeof where, "the range of %.120s", a->path);
            unknown_key(L, e->key, where, range_keys, 4);
            bad = 1;
            continue;
        }
        nodes[k] = e->val;
    }
    if (bad)
        return -1;
    if (!nodes[0] || !nodes[1]) {
        gerr(L, map, "%s: a range needs from and to (and step or count)%s", a->path,
             !nodes[0] && !nodes[1] ? ""
             : !nodes[0]            ? "; from is missing"
                                    : "; to is missing");
        return -1;
    }
    if (!nodes[2] == !nodes[3]) {
        gerr(L, map, "%s: a range takes %s", a->path,
             nodes[2] ? "step or count, not both" : "a step or a count");
        return -1;
    }
    return 0;
}

/* How a range steps: count values from `from` by inc, printed with
 * decimals (-1: 15 significant digits). */
typedef struct rsteps {
    long long count;
    double inc;
    int decimals;
} rsteps;

/* {from, to, step}: the step in the bounds' unit, towards to. */
static int range_by_step(gload *L, const vd_sweep_axis *a, const cfg_node *node,
                         const rnum *from, const rnum *to, rsteps *rs)
{
    char w[200];
    rnum step = {0};
    snprintf(w, sizeof w, "%.120s.step", a->path);
    if (read_rnum(L, node, w, &step) != 0)
        return -1;
    if (strcmp(step.unit, from->unit) != 0) {
        gerr(L, node,
             "%s: the step is written in another unit than from and to "
             "('%s', '%s')",
             a->path, step.unit, from->unit);
        return -1;
    }
    if (step.v == 0) {
        gerr(L, node, "%s.step: must not be 0", a->path);
        return -1;
    }
    if ((to->v - from->v) * step.v < 0) {
        gerr(L, node, "%s.step: %s goes away from to (from %g, to %g); use %s%s", a->path,
             step.v > 0 ? "a positive step" : "a negative step", from->v, to->v,
             step.v > 0 ? "-" : "", node->text[0] == '-' ? node->text + 1 : node->text);
        return -1;
    }
    double k = (to->v - from->v) / step.v;
    if (!(k < (double)VD_SWEEP_MAX_POINTS)) {
        gerr(L, node, "%s: more than %lld values", a->path, VD_SWEEP_MAX_POINTS);
        return -1;
    }
    /* inclusive: the last value is the last from + i*step not beyond to
     * (1e-9 absorbs the rounding of (to-from)/step) */
    rs->count = sweep_step_count(k);
    rs->inc = step.v;
    rs->decimals = from->decimals > step.decimals ? from->decimals : step.decimals;
    return 0;
}

/* {from, to, count}: a whole number >= 1 of evenly spaced values. */
static int range_by_count(gload *L, const vd_sweep_axis *a, const cfg_node *c, const rnum *from,
                          const rnum *to, rsteps *rs)
{
    char w[200];
    snprintf(w, sizeof w, "%.120s.count", a->path);
    char what[96];
    cfg_node_describe(c, what, sizeof what);
    char *end = NULL;
    long long v = -1;
    if (c && c->kind == CFG_SCALAR && !c->quoted && c->len > 0 && strlen(c->text) == c->len &&
        c->text[0] >= '0' && c->text[0] <= '9') {
        errno = 0;
        v = strtoll(c->text, &end, 10);
        if (errno || *end)
            v = -1;
    }
    if (v < 1) {
        gerr(L, c, "%s: expected a whole number >= 1, found %s", w, what);
        return -1;
    }
    if (v > VD_SWEEP_MAX_POINTS) {
        gerr(L, c, "%s: more than %lld values", w, VD_SWEEP_MAX_POINTS);
        return -1;
    }
    if (v == 1 && from->v != to->v) {
        gerr(L, c, "%s: a count of 1 needs from == to", w);
        return -1;
    }
    rs->count = v;
    rs->inc = v > 1 ? (to->v - from->v) / (double)(v - 1) : 0;
    /* the decimals the bounds are written with, more when the spacing
     * needs them; -1: print 15 significant digits */
    rs->decimals = from->decimals > to->decimals ? from->decimals : to->decimals;
    while (rs->decimals <= 15 && !fits_decimals(rs->inc, rs->decimals))
        rs->decimals++;
    if (rs->decimals > 15)
        rs->decimals = -1;
    return 0;
}

int vd_sweep_range_text(const vd_sweep_range *r, long long i, char *buf, size_t n)
{
    double v = r->counted && i == r->count - 1 ? r->to : r->from + (double)i * r->inc;
    return sweep_value_text(buf, n, v, r->decimals, r->unit, r->space);
}

/* The range's generator (nothing per value: vd_sweep_range) with the
 * bounds' unit; with a count the last value is `to` itself. Its ends must
 * print (the values between them have no more digits). */
static int range_values(gload *L, vd_sweep_axis *a, const cfg_node *map, const rnum *from,
                        const rnum *to, const rsteps *rs, int counted)
{
    vd_sweep_range *r = &a->range;
    r->count = rs->count;
    r->from = from->v;
    r->inc = rs->inc;
    r->to = to->v;
    r->counted = counted;
    r->decimals = rs->decimals;
    snprintf(r->unit, sizeof r->unit, "%s", from->unit);
    r->space = from->space;
    char text[VD_SWEEP_VALUE_MAX];
    for (int end = 0; end < 2; end++) {
        long long i = end ? rs->count - 1 : 0;
        if (vd_sweep_range_text(r, i, text, sizeof text) < 0) {
            gerr(L, map, "%s: value %lld cannot be printed", a->path, i);
            return -1;
        }
    }
    a->n = (int)rs->count;
    r->on = 1;
    return 0;
}

/* {from, to, step} or {from, to, count} */
static int read_range(gload *L, vd_sweep_axis *a, const cfg_node *map)
{
    const cfg_node *nodes[4] = {NULL, NULL, NULL, NULL};
    if (range_nodes(L, a, map, nodes) != 0)
        return -1;
    char w[200];
    rnum from, to;
    snprintf(w, sizeof w, "%.120s.from", a->path);
    int r = read_rnum(L, nodes[0], w, &from);
    snprintf(w, sizeof w, "%.120s.to", a->path);
    r |= read_rnum(L, nodes[1], w, &to);
    if (r != 0)
        return -1;
    if (strcmp(from.unit, to.unit) != 0) {
        gerr(L, nodes[1],
             "%s: from and to are written in different units ('%s', '%s'); "
             "give both (and the step) in one unit",
             a->path, from.unit, to.unit);
        return -1;
    }
    a->first_line = nodes[0]->line;
    a->first_col = nodes[0]->col;
    a->last_line = nodes[1]->line;
    a->last_col = nodes[1]->col;
    rsteps rs;
    if ((nodes[2] ? range_by_step(L, a, nodes[2], &from, &to, &rs)
                  : range_by_count(L, a, nodes[3], &from, &to, &rs)) != 0)
        return -1;
    return range_values(L, a, map, &from, &to, &rs, nodes[3] != NULL);
}

/* An axis: a list of values or a range mapping. */
static int read_axis(gload *L, vd_sweep_axis *a, const cfg_node *key, const cfg_node *val)
{
    a->line = key->line;
    a->col = key->col;
    char what[96];
    cfg_node_describe(val, what, sizeof what);
    if (val && val->kind == CFG_MAP)
        return read_range(L, a, val);
    if (!val || val->kind != CFG_SEQ) {
        gerr(L, val ? val : key,
             "%s: expected a list of values or a range {from, to, step} / {from, to, count}, "
             "found %s",
             a->path, what);
        return -1;
    }
    if (val->n == 0) {
        gerr(L, val, "%s: an empty list (an axis needs at least one value)", a->path);
        return -1;
    }
    if (val->n > VD_SWEEP_MAX_POINTS) {
        gerr(L, val, "%s: more than %lld values", a->path, VD_SWEEP_MAX_POINTS);
        return -1;
    }
    int cap = 0, bad = 0;
    for (int i = 0; i < val->n; i++) {
        const cfg_node *it = val->e[i].val;
        char w[200];
        snprintf(w, sizeof w, "%.120s[%d]", a->path, i);
        const char *t;
        if (it && it->kind != CFG_SCALAR) {
            char iw[96];
            cfg_node_describe(it, iw, sizeof iw);
            gerr(L, it,
                 "%s: expected a value as it would follow --set %s=, found %s "
                 "(quote a YAML list or mapping to pass it as text)",
                 w, a->path, iw);
            bad = 1;
            continue;
        }
        if (text_scalar(L, it, w, &t) != 0) {
            bad = 1;
            continue;
        }
        if (add_value(L, a, &cap, t) != 0)
            return -1;
    }
    if (bad)
        return -1;
    const cfg_node *f = val->e[0].val, *l = val->e[val->n - 1].val;
    a->first_line = f->line;
    a->first_col = f->col;
    a->last_line = l->line;
    a->last_col = l->col;
    return 0;
}

/* The key of an axis: a --set path. */
static int axis_key(gload *L, const cfg_node *key, const char **path)
{
    if (key->kind != CFG_SCALAR || key->len == 0 || strlen(key->text) != key->len) {
        gerr(L, key, "an axis is named by a parameter path (e.g. vehicle.cg_height)");
        return -1;
    }
    if (strchr(key->text, '=') || strchr(key->text, ' ')) {
        gerr(L, key,
             "'%.80s' is not a parameter path (names joined by '.', e.g. "
             "vehicle.cg_height; the values go after the colon)",
             key->text);
        return -1;
    }
    vd_sweep *sw = L->sw;
    for (int i = 0; i < sw->n_axes; i++)
        if (strcmp(sw->axes[i].path, key->text) == 0) {
            gerr(L, key, "%.120s is swept twice (first at line %d)", key->text, sw->axes[i].line);
            return -1;
        }
    if (sw->n_axes >= VD_SWEEP_MAX_AXES) {
        gerr(L, key, "more than %d axes", VD_SWEEP_MAX_AXES);
        return -1;
    }
    *path = key->text;
    return 0;
}

/* The product's size so far times n, bounded. */
static int grow_points(gload *L, const cfg_node *at, int n)
{
    vd_sweep *sw = L->sw;
    if (sw->n_points * (long long)n > VD_SWEEP_MAX_POINTS) {
        gerr(L, at, "the sweep has more than %lld points (%lld so far times %d)",
             VD_SWEEP_MAX_POINTS, sw->n_points, n);
        sw->n_points = VD_SWEEP_MAX_POINTS + 1;
        return -1;
    }
    sw->n_points *= n;
    return 0;
}

/* The next axis, named path (NULL: out of memory). */
static vd_sweep_axis *add_axis(gload *L, const char *path)
{
    vd_sweep *sw = L->sw;
    vd_sweep_axis *a = &sw->axes[sw->n_axes];
    memset(a, 0, sizeof *a);
    if (!(a->path = xstrdup(L, path)))
        return NULL;
    sw->n_axes++;
    return a;
}

static void read_grid(gload *L, const cfg_node *map)
{
    vd_sweep *sw = L->sw;
    if (!map || map->kind != CFG_MAP) {
        char what[96];
        cfg_node_describe(map, what, sizeof what);
        gerr(L, map, "grid: expected a mapping of parameter paths to values, found %s", what);
        return;
    }
    for (int i = 0; i < map->n; i++) {
        const cfg_entry *e = &map->e[i];
        if (e->dup)
            continue;
        const char *path;
        if (axis_key(L, e->key, &path) != 0)
            continue;
        vd_sweep_axis *a = add_axis(L, path);
        if (!a)
            return;
        if (read_axis(L, a, e->key, e->val) != 0)
            continue;
        a->dim = sw->n_dims;
        sw->dim_len[sw->n_dims++] = a->n;
        grow_points(L, e->key, a->n);
    }
}

static void read_zip(gload *L, const cfg_node *seq)
{
    vd_sweep *sw = L->sw;
    if (!seq || seq->kind != CFG_SEQ) {
        char what[96];
        cfg_node_describe(seq, what, sizeof what);
        gerr(L, seq,
             "zip: expected a list of groups ({path: [values], path: [values]}), found %s", what);
        return;
    }
    for (int g = 0; g < seq->n; g++) {
        const cfg_node *map = seq->e[g].val;
        if (!map || map->kind != CFG_MAP || map->n == 0) {
            char what[96];
            cfg_node_describe(map, what, sizeof what);
            gerr(L, map,
                 "zip[%d]: expected a mapping of parameter paths to values (axes "
                 "that advance together), found %s",
                 g, what);
            continue;
        }
        int first = sw->n_axes, ok = 1;
        for (int i = 0; i < map->n; i++) {
            const cfg_entry *e = &map->e[i];
            if (e->dup)
                continue;
            const char *path;
            if (axis_key(L, e->key, &path) != 0) {
                ok = 0;
                continue;
            }
            vd_sweep_axis *a = add_axis(L, path);
            if (!a)
                return;
            if (read_axis(L, a, e->key, e->val) != 0)
                ok = 0;
        }
        if (!ok || sw->n_axes == first)
            continue;
        int n = sw->axes[first].n;
        for (int k = first + 1; k < sw->n_axes; k++)
            if (sw->axes[k].n != n) {
                gerr(L, map,
                     "zip[%d]: %s has %d value%s, %s %d: the axes of a zip group "
                     "advance together and need equally many values",
                     g, sw->axes[first].path, n, n == 1 ? "" : "s", sw->axes[k].path,
                     sw->axes[k].n);
                ok = 0;
                break;
            }
        if (!ok)
            continue;
        for (int k = first; k < sw->n_axes; k++)
            sw->axes[k].dim = sw->n_dims;
        sw->dim_len[sw->n_dims++] = n;
        grow_points(L, map, n);
    }
}

/* ---- openscenario: {file, map}: the points of a .xosc distribution ---------------- */

/* A map entry's value: a --set path. */
static int osc_path_value(gload *L, const cfg_node *v, const char *param, const char **path)
{
    char w[200];
    snprintf(w, sizeof w, "openscenario.map.%.100s", param);
    if (text_scalar(L, v, w, path) != 0)
        return -1;
    if (strchr(*path, '=') || strchr(*path, ' ') || strlen(*path) > 200) {
        gerr(L, v,
             "%s: '%.80s%s' is not a parameter path (names joined by '.', e.g. "
             "vehicle.cg_height)",
             w, *path, strlen(*path) > 80 ? "..." : "");
        return -1;
    }
    for (int i = 0; i < L->sw->n_axes; i++)
        if (strcmp(L->sw->axes[i].path, *path) == 0) {
            gerr(L, v, "%.120s is swept twice (first at line %d)", *path, L->sw->axes[i].line);
            return -1;
        }
    return 0;
}

/* The map's entries against the file's parameters: mapped[k] is the value
 * node of parameter k. 0, or -1 after errors (an entry naming no parameter,
 * a parameter without an entry, at the parameter's element). */
static int osc_match(gload *L, const vd_osc *o, const cfg_node *map, int fi,
                     const cfg_node **mapped)
{
    int bad = 0, named[VD_SWEEP_MAX_AXES] = {0};
    for (int i = 0; i < map->n; i++) {
        const cfg_entry *e = &map->e[i];
        if (e->dup)
            continue;
        int k = -1;
        for (int j = 0; j < o->n_params && e->key->kind == CFG_SCALAR; j++)
            if (strcmp(o->params[j].name, e->key->text) == 0)
                k = j;
        if (k < 0) {
            const char *names[VD_SWEEP_MAX_AXES];
            char list[900];
            for (int j = 0; j < o->n_params; j++)
                names[j] = o->params[j].name;
            cfg_list_names(names, o->n_params, list, sizeof list);
            gerr(L, e->key,
                 "openscenario.map: '%.80s' names no parameter of %s (it distributes %s)",
                 e->key->kind == CFG_SCALAR ? e->key->text : "?", o->path, list);
            bad = 1;
            continue;
        }
        const char *path;
        named[k] = 1;
        if (osc_path_value(L, e->val, o->params[k].name, &path) != 0)
            bad = 1;
        else
            mapped[k] = e->val;
    }
    for (int k = 0; k < o->n_params; k++)
        if (!mapped[k] && !named[k]) {
            const vd_osc_param *p = &o->params[k];
            cfg_errs_add(&L->errs, fi, p->line, p->col,
                         "parameter '%.80s' is not mapped to a --set path: add '%.80s: PATH' to "
                         "openscenario.map in %s",
                         p->name, p->name, L->sw->path);
            gerr(L, map, "openscenario.map: no entry for '%.80s' (a parameter of %s, line %d)",
                 p->name, o->path, p->line);
            bad = 1;
        }
    if (!bad && L->sw->n_axes + o->n_params > VD_SWEEP_MAX_AXES) {
        gerr(L, map, "more than %d axes", VD_SWEEP_MAX_AXES);
        bad = 1;
    }
    return bad ? -1 : 0;
}

/* The file's parameters as axes (their values moved from o), its
 * dimensions after those read so far. */
static void osc_bind(gload *L, vd_osc *o, const cfg_node *map, int fi)
{
    vd_sweep *sw = L->sw;
    const cfg_node *mapped[VD_SWEEP_MAX_AXES] = {0};
    if (osc_match(L, o, map, fi, mapped) != 0)
        return;
    int dim0 = sw->n_dims;
    for (int k = 0; k < o->n_params; k++) {
        vd_osc_param *p = &o->params[k];
        vd_sweep_axis *a = add_axis(L, mapped[k]->text);
        if (!a)
            return;
        a->values = p->values;
        a->n = p->n;
        p->values = NULL;
        p->n = 0;
        a->dim = dim0 + p->dim;
        a->line = mapped[k]->line;
        a->col = mapped[k]->col;
        a->values_osc = 1;
        a->first_line = p->first_line;
        a->first_col = p->first_col;
        a->last_line = p->last_line;
        a->last_col = p->last_col;
    }
    for (int d = 0; d < o->n_dims; d++) {
        sw->dim_len[sw->n_dims++] = o->dim_len[d];
        if (grow_points(L, map, o->dim_len[d]) != 0)
            return;
    }
    L->osc_header_line = o->header_line;
    L->osc_stochastic = o->stochastic;
    L->osc_no_seed = o->stochastic && !o->has_seed;
    if (o->scenario_file) {
        char res[4096];
        if (cfg_path_resolve(o->path, o->scenario_file, 0, res, sizeof res) == 0)
            L->osc_scenario = xstrdup(L, res);
        L->osc_scenario_line = o->scenario_line;
    }
    sw->osc_path = xstrdup(L, o->path);
}

/* The file's keys: file and map, both required. */
static int osc_keys_of(gload *L, const cfg_node *val, const cfg_node **file, const cfg_node **map)
{
    int bad = 0;
    for (int i = 0; i < val->n; i++) {
        const cfg_entry *e = &val->e[i];
        if (e->dup)
            continue;
        if (cfg_scalar_is(e->key, "file"))
            *file = e->val;
        else if (cfg_scalar_is(e->key, "map"))
            *map = e->val;
        else {
            unknown_key(L, e->key, "openscenario", osc_keys, 2);
            bad = 1;
        }
    }
    if (bad)
        return -1;
    if (!*file)
        gerr(L, val, "openscenario: missing key 'file' (the .xosc, relative to the sweep file)");
    if (!*map)
        gerr(L, val,
             "openscenario: missing key 'map' (OpenSCENARIO parameter names to --set paths)");
    if (*map && ((*map)->kind != CFG_MAP || (*map)->n == 0)) {
        char what[96];
        cfg_node_describe(*map, what, sizeof what);
        gerr(L, *map,
             "openscenario.map: expected a mapping of OpenSCENARIO parameter names to --set "
             "paths ({CgHeight: vehicle.cg_height}), found %s",
             what);
        return -1;
    }
    return *file && *map ? 0 : -1;
}

/* openscenario: {file: X.xosc, map: {Param: --set path, ...}} */
static void read_osc(gload *L, const cfg_node *key, const cfg_node *val)
{
    if (!val || val->kind != CFG_MAP) {
        char what[96];
        cfg_node_describe(val, what, sizeof what);
        gerr(L, val ? val : key,
             "openscenario: expected a mapping {file: X.xosc, map: {Param: path, ...}}, found %s",
             what);
        return;
    }
    const cfg_node *file = NULL, *map = NULL;
    const char *t;
    if (osc_keys_of(L, val, &file, &map) != 0 || text_scalar(L, file, "openscenario.file", &t))
        return;
    char res[4096];
    if (cfg_path_resolve(L->sw->path, t, 0, res, sizeof res) != 0) {
        gerr(L, file, "openscenario.file: path too long");
        return;
    }
    vd_file f;
    vd_read_result r = vd_read_file(res, (size_t)16 * 1024 * 1024, &f);
    if (r != VD_READ_OK) {
        gerr(L, file, "openscenario.file: %s %s: %s",
             r == VD_READ_OPEN ? "cannot open" : "cannot read", res,
             r == VD_READ_TOO_LARGE ? "larger than 16 MiB" : strerror(f.err_no));
        return;
    }
    int fi = cfg_errs_file(&L->errs, res, 1);
    vd_osc o;
    int rc = vd_osc_parse(f.data, f.len, res, &o, &L->errs, fi);
    free(f.data);
    if (rc == 0)
        osc_bind(L, &o, map, fi);
    vd_osc_free(&o);
}

/* What of the .xosc defines no points: one note. */
static void osc_note(gload *L)
{
    vd_sweep *sw = L->sw;
    char a[4096], b[4096], note[4096], other[1200] = "";
    int same = 0;
    if (L->osc_scenario && sw->scenario)
        same = strcmp(L->osc_scenario, sw->scenario) == 0 ||
               (realpath(L->osc_scenario, a) && realpath(sw->scenario, b) && strcmp(a, b) == 0);
    if (L->osc_scenario && !same)
        snprintf(other, sizeof other, "; its ScenarioFile (line %d) names %.1000s instead",
                 L->osc_scenario_line, L->osc_scenario);
    snprintf(
        note, sizeof note,
        "%.1000s: the FileHeader (line %d; only its version is read)%s %s not used: the "
        "points are the %s distribution's, the base scenario is the sweep file's (%.1000s)%s%s",
        sw->osc_path, L->osc_header_line, L->osc_scenario ? " and the ScenarioFile" : "",
        L->osc_scenario ? "are" : "is", L->osc_stochastic ? "Stochastic" : "Deterministic",
        sw->scenario ? sw->scenario : "none", other,
        L->osc_no_seed ? "; it gives no randomSeed: the points are drawn with seed 0" : "");
    sw->note = xstrdup(L, note);
}

void vd_sweep_free(vd_sweep *sw)
{
    if (!sw)
        return;
    for (int i = 0; i < sw->n_axes; i++) {
        for (int k = 0; sw->axes[i].values && k < sw->axes[i].n; k++)
            free(sw->axes[i].values[k]);
        free(sw->axes[i].values);
        free(sw->axes[i].path);
    }
    free(sw->path);
    free(sw->name);
    free(sw->scenario);
    free(sw->osc_path);
    free(sw->note);
    memset(sw, 0, sizeof *sw);
}

vd_status vd_sweep_parse(const char *text, size_t len, const char *path, vd_sweep *sw,
                         vd_errlist *errs)
{
    memset(sw, 0, sizeof *sw);
    memset(errs, 0, sizeof *errs);
    gload L;
    memset(&L, 0, sizeof L);
    cfg_errs_init(&L.errs);
    L.fi = cfg_errs_file(&L.errs, path, 0);
    L.sw = sw;
    sw->n_points = 1;
    sw->path = xstrdup(&L, path);
    cfg_tree tree = {0};
    const cfg_node *scen = NULL, *name = NULL;
    int have_axes_key = 0, unknown = 0;
    if (cfg_tree_parse(text, len, &L.errs, L.fi, -1, &tree) == 0) {
        const cfg_node *root = tree.root;
        if (!root || cfg_scalar_is_null(root)) {
            cfg_errs_add(&L.errs, L.fi, 1, 1,
                         "empty document (expected a sweep: name, scenario, grid and/or zip)");
        } else if (root->kind != CFG_MAP) {
            char what[96];
            cfg_node_describe(root, what, sizeof what);
            gerr(&L, root,
                 "a sweep file is a mapping with name, scenario, grid and/or zip; "
                 "found %s",
                 what);
        } else {
            for (int i = 0; i < root->n; i++) {
                const cfg_entry *e = &root->e[i];
                if (e->dup)
                    continue;
                if (cfg_scalar_is(e->key, "name")) {
                    name = e->key;
                    const char *t;
                    /* the name goes into the manifest, which holds at most
                     * sizeof name - 1 bytes of it: longer, and the sweep
                     * would write a manifest it cannot read back */
                    size_t max = sizeof((vd_sweep_manifest *)0)->name - 1;
                    if (text_scalar(&L, e->val, "name", &t) != 0)
                        ;
                    else if (strlen(t) > max)
                        gerr(&L, e->val, "name: too long (%zu bytes; at most %zu)", strlen(t),
                             max);
                    else
                        sw->name = xstrdup(&L, t);
                } else if (cfg_scalar_is(e->key, "description")) {
                    const char *t;
                    text_scalar(&L, e->val, "description", &t);
                } else if (cfg_scalar_is(e->key, "scenario")) {
                    scen = e->key;
                    const char *t;
                    if (text_scalar(&L, e->val, "scenario", &t) == 0) {
                        char res[4096];
                        if (cfg_path_resolve(path, t, 0, res, sizeof res) != 0)
                            gerr(&L, e->val, "scenario: path too long");
                        else
                            sw->scenario = xstrdup(&L, res);
                        sw->scenario_line = e->val->line;
                        sw->scenario_col = e->val->col;
                    }
                } else if (cfg_scalar_is(e->key, "grid")) {
                    have_axes_key = 1;
                    read_grid(&L, e->val);
                } else if (cfg_scalar_is(e->key, "zip")) {
                    have_axes_key = 1;
                    read_zip(&L, e->val);
                } else if (cfg_scalar_is(e->key, "openscenario")) {
                    have_axes_key = 1;
                    read_osc(&L, e->key, e->val);
                } else {
                    unknown_key(&L, e->key, "the sweep file", top_keys, 6);
                    unknown = 1;
                }
            }
            /* a misspelt key is reported as unknown (with a "did you mean"),
             * not again as missing */
            if (!name && !unknown)
                gerr(&L, root, "missing key 'name' (the sweep's name: out/sweeps/NAME)");
            if (!scen && !unknown)
                gerr(&L, root,
                     "missing key 'scenario' (the base scenario, a path relative to "
                     "the sweep file)");
            if (!have_axes_key && !unknown)
                gerr(&L, root,
                     "missing key 'grid' (or 'zip', or 'openscenario'): nothing to sweep");
            if (have_axes_key && sw->n_axes == 0 && L.errs.n == 0)
                gerr(&L, root, "no axes: grid and zip are empty");
        }
    }
    cfg_tree_free(&tree);
    if (L.errs.n == 0 && sw->osc_path)
        osc_note(&L);
    free(L.osc_scenario);
    if (L.errs.n > 0 || L.errs.oom || L.errs.dropped) {
        int oom = L.errs.oom && L.errs.n == 0;
        cfg_errs_export(&L.errs, errs);
        cfg_errs_free(&L.errs);
        vd_sweep_free(sw);
        return oom ? VD_ERR_INTERNAL : VD_ERR_INPUT;
    }
    cfg_errs_free(&L.errs);
    vd_sha256_hex(text, len, sw->sha256);
    return VD_OK;
}

vd_status vd_sweep_load(const char *path, vd_sweep *sw, vd_errlist *errs)
{
    memset(sw, 0, sizeof *sw);
    memset(errs, 0, sizeof *errs);
    vd_file f;
    vd_read_result r = vd_read_file(path, (size_t)CFG_MAX_FILE_BYTES, &f);
    if (r != VD_READ_OK) {
        errs->n = 1;
        if (r == VD_READ_TOO_LARGE)
            vd_error_set(&errs->e[0], VD_ERR_INPUT, path, 1, 1,
                         "file too large (at most %ld bytes)", CFG_MAX_FILE_BYTES);
        else
            vd_error_set(&errs->e[0], VD_ERR_INPUT, path, 0, 0, "%s: %s",
                         r == VD_READ_OPEN ? "cannot open" : "cannot read", strerror(f.err_no));
        return VD_ERR_INPUT;
    }
    vd_status s = vd_sweep_parse(f.data, f.len, path, sw, errs);
    free(f.data);
    return s;
}

/* ---- points and shards ------------------------------------------------------- */

void vd_sweep_point_index(const vd_sweep *sw, long long id, int *idx)
{
    for (int d = sw->n_dims - 1; d >= 0; d--) {
        idx[d] = (int)(id % sw->dim_len[d]);
        id /= sw->dim_len[d];
    }
}

const char *sweep_value_at(const vd_sweep_range *r, char *const *values, long long i, char *buf)
{
    if (!r->on)
        return values[i];
    if (vd_sweep_range_text(r, i, buf, VD_SWEEP_VALUE_MAX) < 0)
        buf[0] = '\0';
    return buf;
}

const char *vd_sweep_axis_value(const vd_sweep_axis *a, long long i, char *buf)
{
    return sweep_value_at(&a->range, a->values, i, buf);
}

void vd_sweep_point_values(const vd_sweep *sw, long long id, vd_sweep_vals *out)
{
    int idx[VD_SWEEP_MAX_AXES];
    vd_sweep_point_index(sw, id, idx);
    for (int a = 0; a < sw->n_axes; a++)
        out->v[a] = vd_sweep_axis_value(&sw->axes[a], idx[sw->axes[a].dim], out->buf[a]);
}

int vd_sweep_parse_shard(const char *text, int *index, int *count)
{
    const char *slash = strchr(text, '/');
    if (!slash || slash == text || !slash[1])
        return -1;
    char *end;
    errno = 0;
    long i = strtol(text, &end, 10);
    if (end != slash || errno || text[0] < '0' || text[0] > '9')
        return -1;
    long n = strtol(slash + 1, &end, 10);
    if (*end || errno || slash[1] < '0' || slash[1] > '9')
        return -1;
    if (n < 1 || n > VD_SWEEP_MAX_POINTS || i < 1 || i > n)
        return -1;
    *index = (int)i;
    *count = (int)n;
    return 0;
}

void vd_sweep_shard_range(long long n_points, int index, int count, long long *first,
                          long long *end)
{
    *first = n_points * (long long)(index - 1) / count;
    *end = n_points * (long long)index / count;
}
