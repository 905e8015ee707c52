/* vdtest — config: the binder. It walks a YAML tree against the key tables
 * (include/vdtest/keys.h) and fills the structs: every problem is reported
 * with the key path and the position, and binding goes on, so one run of
 * the loader lists all of a file's mistakes. The tables themselves are in
 * schema.c (vehicle, scenario) and in the maneuver and tire definitions. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfg.h"
#include "vdtest/tire.h"

#define MAX_KEYS 96

/* ---- ranges ------------------------------------------------------------------ */
static int in_range(const cfg_range *r, double v)
{
    if (r->has_lo && (r->lo_open ? !(v > r->lo) : !(v >= r->lo)))
        return 0;
    if (r->has_hi && (r->hi_open ? !(v < r->hi) : !(v <= r->hi)))
        return 0;
    return 1;
}

/* The bound v violates ("> 0 kg"), and the whole range ("(0, 100000] kg"). */
static void range_text(const cfg_range *r, double v, const char *unit, char *side, size_t sn,
                       char *whole, size_t wn)
{
    const char *sp = unit[0] ? " " : "";
    int low = r->has_lo && (r->lo_open ? !(v > r->lo) : !(v >= r->lo));
    if (low)
        snprintf(side, sn, "%s %.6g%s%s", r->lo_open ? ">" : ">=", r->lo, sp, unit);
    else if (r->has_hi)
        snprintf(side, sn, "%s %.6g%s%s", r->hi_open ? "<" : "<=", r->hi, sp, unit);
    else
        snprintf(side, sn, "finite");
    whole[0] = '\0';
    if (r->has_lo && r->has_hi)
        snprintf(whole, wn, "%c%.6g, %.6g%c%s%s", r->lo_open ? '(' : '[', r->lo, r->hi,
                 r->hi_open ? ')' : ']', sp, unit);
}

/* ---- errors ------------------------------------------------------------------- */
void cfg_bind_error(cfg_binder *b, const cfg_node *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (n && n->ov >= 0 && n->ov < b->ovs.n)
        cfg_errs_vadd(b->errs, b->ovs.file_of_ov[n->ov], 0, 0, fmt, ap);
    else
        cfg_errs_vadd(b->errs, n && n->fi >= 0 ? n->fi : b->file, n ? n->line : 0,
                      n ? n->col : 0, fmt, ap);
    va_end(ap);
    b->errors++;
}

/* out = path.name (or name at the top), truncated to n. */
int cfg_join_path(char *out, size_t n, const char *path, const char *name)
{
    size_t lp = strlen(path), ln = strlen(name), need = (lp ? lp + 1 : 0) + ln + 1;
    if (need > n)
        return -1;
    if (lp) {
        memcpy(out, path, lp);
        out[lp] = '.';
        memcpy(out + lp + 1, name, ln + 1);
    } else {
        memcpy(out, name, ln + 1);
    }
    return 0;
}

/* ---- scalars --------------------------------------------------------------- */
/* "the key takes": a speed: km/h, ... */
static void takes_text(vd_dim dim, char *buf, size_t n)
{
    if (dim == VD_DIM_NONE) {
        snprintf(buf, n, "a plain number (or %%)");
        return;
    }
    char units[160];
    cfg_dim_units(dim, units, sizeof units);
    snprintf(buf, n, "%s %s: %s", cfg_dim_article(dim), cfg_dim_name(dim), units);
}

static const char *expect_unit(vd_dim dim)
{
    return vd_dim_si_unit(dim);
}

/* The path of a number for its messages: base, then [i] and [j] where
 * they are >= 0 (a list's item, a table point's x or y). Formatted only
 * when a message needs it: a sweep worker binds every key of its point
 * again, and the texts were most of that. */
typedef struct num_path {
    const char *base;
    int i, j;
} num_path;

static const char *num_path_text(const num_path *np, char *buf, size_t n)
{
    if (np->i < 0)
        return np->base;
    if (np->j < 0)
        snprintf(buf, n, "%s[%d]", np->base, np->i);
    else
        snprintf(buf, n, "%s[%d][%d]", np->base, np->i, np->j);
    return buf;
}

/* "a number in m/s" or "a number" */
static const char *expect_text(vd_dim dim, char *buf, size_t n)
{
    const char *si = expect_unit(dim);
    if (si[0])
        snprintf(buf, n, "a number in %s", si);
    else
        snprintf(buf, n, "a number");
    return buf;
}

/* Parse a number with units at n. label is the key name used in "X takes
 * ...". plain_only: no unit suffix at all (KPI limits). Returns 0 or -1
 * (reported). */
static int get_number_at(cfg_binder *b, cfg_node *n, vd_dim dim, const cfg_range *range,
                         num_path np, const char *label, int plain_only, double *out)
{
    char what[128], pb[400], eb[64];
    if (n->kind != CFG_SCALAR || cfg_scalar_is_null(n)) {
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected %s, found %s", num_path_text(&np, pb, sizeof pb),
                       expect_text(dim, eb, sizeof eb), what);
        return -1;
    }
    if (n->quoted) {
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected %s, found %s (write numbers without quotes)",
                       num_path_text(&np, pb, sizeof pb), expect_text(dim, eb, sizeof eb), what);
        return -1;
    }
    if (memchr(n->text, '\0', n->len)) {
        cfg_bind_error(b, n, "%s: expected %s, found text with a NUL byte",
                       num_path_text(&np, pb, sizeof pb), expect_text(dim, eb, sizeof eb));
        return -1;
    }
    cfg_uparse r;
    cfg_ures res;
    if (n->num_dim == (int)dim + 1 && !(plain_only && n->num_unit)) {
        res = CFG_U_OK; /* read before (the unit text only matters for the error below) */
        r.value = n->num_value;
        r.has_unit = n->num_unit;
    } else if ((res = cfg_units_parse(n->text, dim, &r)) == CFG_U_OK) {
        n->num_dim = (int)dim + 1;
        n->num_unit = r.has_unit;
        n->num_value = r.value;
    }
    if (res == CFG_U_OK && plain_only && r.has_unit) {
        cfg_bind_error(b, n,
                       "%s: expected a plain number without a unit, found '%s' (the "
                       "KPI's unit is part of its name)",
                       num_path_text(&np, pb, sizeof pb), r.unit);
        return -1;
    }
    if (res == CFG_U_OK && (!range || in_range(range, r.value))) {
        *out = r.value;
        return 0;
    }
    const char *path = num_path_text(&np, pb, sizeof pb), *si = expect_unit(dim);
    char takes[200];
    switch (res) {
    case CFG_U_OK:
        break;
    case CFG_U_EMPTY:
    case CFG_U_NOTNUM:
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected %s, found %s", path, expect_text(dim, eb, sizeof eb),
                       what);
        return -1;
    case CFG_U_NONFINITE:
        cfg_bind_error(b, n, "%s: value must be finite (got '%.40s')", path, n->text);
        return -1;
    case CFG_U_UNKNOWN_UNIT:
        takes_text(dim, takes, sizeof takes);
        if (plain_only)
            cfg_bind_error(b, n, "%s: expected a plain number, found '%.40s'", path, n->text);
        else
            cfg_bind_error(b, n, "%s: unknown unit '%s'; %s takes %s", path, r.unit, label,
                           takes);
        return -1;
    case CFG_U_WRONG_DIM:
        takes_text(dim, takes, sizeof takes);
        if (plain_only)
            cfg_bind_error(b, n, "%s: expected a plain number, found '%.40s'", path, n->text);
        else
            cfg_bind_error(b, n, "%s: '%s' is %s %s; %s takes %s", path, r.unit,
                           cfg_dim_article(r.found_dim), cfg_dim_name(r.found_dim), label, takes);
        return -1;
    }
    /* out of range */
    char side[64], whole[96], got[128], allowed[128] = "";
    range_text(range, r.value, si, side, sizeof side, whole, sizeof whole);
    if (r.has_unit)
        snprintf(got, sizeof got, "%.40s = %.6g%s%s", n->text, r.value, si[0] ? " " : "", si);
    else
        snprintf(got, sizeof got, "%.40s", n->text);
    if (whole[0])
        snprintf(allowed, sizeof allowed, "; allowed: %s", whole);
    cfg_bind_error(b, n, "%s: must be %s (got %s)%s", path, side, got, allowed);
    return -1;
}

int cfg_get_number(cfg_binder *b, cfg_node *n, vd_dim dim, const cfg_range *range,
                   const char *path, const char *label, int plain_only, double *out)
{
    num_path np = {path, -1, -1};
    return get_number_at(b, n, dim, range, np, label, plain_only, out);
}

static int ieq(const char *a, const char *b)
{
    for (; *a && *b; a++, b++) {
        int ca = *a >= 'A' && *a <= 'Z' ? *a - 'A' + 'a' : *a;
        int cb = *b >= 'A' && *b <= 'Z' ? *b - 'A' + 'a' : *b;
        if (ca != cb)
            return 0;
    }
    return *a == *b;
}

static int get_bool(cfg_binder *b, cfg_node *n, const char *path, int *out)
{
    static const char *const t[] = {"true", "yes", "on"};
    static const char *const f[] = {"false", "no", "off"};
    if (n->kind == CFG_SCALAR && !n->quoted) {
        for (int i = 0; i < 3; i++) {
            if (ieq(n->text, t[i])) {
                *out = 1;
                return 0;
            }
            if (ieq(n->text, f[i])) {
                *out = 0;
                return 0;
            }
        }
    }
    char what[128];
    cfg_node_describe(n, what, sizeof what);
    cfg_bind_error(b, n, "%s: expected true or false, found %s", path, what);
    return -1;
}

int cfg_get_bool(cfg_binder *b, cfg_node *n, const char *path, int *out)
{
    return get_bool(b, n, path, out);
}

/* A string value (any scalar). Returns its text or NULL (reported). */
const char *cfg_get_text(cfg_binder *b, cfg_node *n, const char *path, size_t size)
{
    char what[128];
    if (n->kind != CFG_SCALAR) {
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected text, found %s", path, what);
        return NULL;
    }
    if (memchr(n->text, '\0', n->len)) {
        cfg_bind_error(b, n, "%s: text contains a NUL byte", path);
        return NULL;
    }
    if (n->len >= size) {
        cfg_bind_error(b, n, "%s: too long (%zu bytes; at most %zu)", path, n->len, size - 1);
        return NULL;
    }
    return n->text;
}

/* ---- lists ----------------------------------------------------------------- */
int cfg_expect_seq(cfg_binder *b, cfg_node *n, const char *path, const char *of)
{
    if (n->kind == CFG_SEQ)
        return 0;
    char what[128];
    cfg_node_describe(n, what, sizeof what);
    cfg_bind_error(b, n, "%s: expected a list %s, found %s", path, of, what);
    return -1;
}

/* The n->n points [x, y] of list n into x[], y[] (room for n->n): 0, or
 * -1 when a point was bad (reported). */
static int bind_points(cfg_binder *b, const cfg_key *k, cfg_node *n, double *x, double *y,
                       const char *path)
{
    int bad = 0;
    char xl[96], yl[96];
    snprintf(xl, sizeof xl, "%s x", k->name);
    snprintf(yl, sizeof yl, "%s y", k->name);
    for (int i = 0; i < n->n; i++) {
        cfg_node *pt = n->e[i].val;
        pt->bound = 1;
        num_path px = {path, i, 0}, py = {path, i, 1};
        char pb[400];
        if (pt->kind != CFG_SEQ || pt->n != 2) {
            char what[128];
            if (pt->kind == CFG_SEQ)
                snprintf(what, sizeof what, "a list of %d", pt->n);
            else
                cfg_node_describe(pt, what, sizeof what);
            num_path pp = {path, i, -1};
            cfg_bind_error(b, pt, "%s: expected a point [x, y], found %s",
                           num_path_text(&pp, pb, sizeof pb), what);
            bad = 1;
            continue;
        }
        pt->e[0].val->bound = pt->e[1].val->bound = 1;
        int ex = get_number_at(b, pt->e[0].val, k->dim, &k->range, px, xl, 0, &x[i]);
        int ey = get_number_at(b, pt->e[1].val, k->ydim, &k->yrange, py, yl, 0, &y[i]);
        if (ex || ey) {
            bad = 1;
            continue;
        }
        if (i > 0 && !bad && !(x[i] > x[i - 1])) {
            cfg_bind_error(b, pt->e[0].val,
                           "%s: x must be strictly increasing (got %.6g after %.6g)",
                           num_path_text(&px, pb, sizeof pb), x[i], x[i - 1]);
            bad = 1;
        }
    }
    return bad ? -1 : 0;
}

/* n is a list of at least k->min_n points: 0, or -1 (reported). */
static int points_seq(cfg_binder *b, const cfg_key *k, cfg_node *n, const char *path)
{
    if (cfg_expect_seq(b, n, path, "of [x, y] points") != 0)
        return -1;
    if (n->n < k->min_n) {
        cfg_bind_error(b, n, "%s: needs at least %d point%s [x, y], found %d", path, k->min_n,
                       k->min_n == 1 ? "" : "s", n->n);
        return -1;
    }
    return 0;
}

static void bind_curve(cfg_binder *b, const cfg_key *k, cfg_node *n, vd_curve *out,
                       const char *path)
{
    if (points_seq(b, k, n, path) != 0)
        return;
    if (n->n > VD_MAX_CURVE) {
        cfg_bind_error(b, n, "%s: too many points (%d; at most %d)", path, n->n, VD_MAX_CURVE);
        return;
    }
    vd_curve c;
    memset(&c, 0, sizeof c);
    if (bind_points(b, k, n, c.x, c.y, path) == 0) {
        c.n = n->n;
        *out = c;
    }
}

/* A table of any length (the node bound of the YAML tree bounds it: three
 * nodes a point), on the heap, owned by the scenario (vd_scenario_free). */
static void bind_table(cfg_binder *b, const cfg_key *k, cfg_node *n, vd_table *out,
                       const char *path)
{
    if (points_seq(b, k, n, path) != 0 || n->n < 1)
        return;
    double *xy = malloc(2 * (size_t)n->n * sizeof *xy);
    if (!xy) {
        cfg_bind_error(b, n, "%s: out of memory for %d points", path, n->n);
        return;
    }
    if (bind_points(b, k, n, xy, xy + n->n, path) == 0)
        vd_table_adopt(out, n->n, xy);
    else
        free(xy);
}

static void bind_numlist(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                         const char *path)
{
    if (cfg_expect_seq(b, n, path, "of numbers") != 0)
        return;
    if (n->n < k->min_n || n->n > k->max_n) {
        cfg_bind_error(b, n, "%s: needs %d to %d values, found %d", path, k->min_n, k->max_n,
                       n->n);
        return;
    }
    double v[64];
    int bad = 0;
    for (int i = 0; i < n->n; i++) {
        num_path pp = {path, i, -1};
        n->e[i].val->bound = 1;
        if (get_number_at(b, n->e[i].val, k->dim, &k->range, pp, k->name, 0, &v[i]) != 0)
            bad = 1;
    }
    if (bad)
        return;
    double *dst = (double *)((char *)base + k->off);
    for (int i = 0; i < n->n; i++)
        dst[i] = v[i];
    *(int *)((char *)base + k->count_off) = n->n;
}

static void bind_vec3(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    if (cfg_expect_seq(b, n, path, "[x, y, z]") != 0)
        return;
    if (n->n != 3) {
        cfg_bind_error(b, n, "%s: expected 3 values [x, y, z], found %d", path, n->n);
        return;
    }
    double v[3];
    int bad = 0;
    for (int i = 0; i < 3; i++) {
        num_path pp = {path, i, -1};
        n->e[i].val->bound = 1;
        if (get_number_at(b, n->e[i].val, k->dim, &k->range, pp, k->name, 0, &v[i]) != 0)
            bad = 1;
    }
    if (!bad)
        memcpy((char *)base + k->off, v, sizeof v);
}

static void bind_enum(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    int cnt = 0;
    while (k->enum_names[cnt])
        cnt++;
    if (n->kind == CFG_SCALAR && !cfg_scalar_is_null(n)) {
        for (int i = 0; i < cnt; i++)
            if (cfg_scalar_is(n, k->enum_names[i])) {
                if (k->enum_set)
                    k->enum_set((char *)base + k->off, k->enum_values[i]);
                else
                    *(int *)((char *)base + k->off) = k->enum_values[i];
                return;
            }
        char list[256];
        cfg_list_names(k->enum_names, cnt, list, sizeof list);
        const char *s = memchr(n->text, '\0', n->len) ? NULL
                                                      : cfg_suggest(n->text, k->enum_names, cnt);
        if (s)
            cfg_bind_error(b, n, "%s: unknown value '%.40s' (did you mean '%s'?)", path, n->text,
                           s);
        else
            cfg_bind_error(b, n, "%s: unknown value '%.40s' (expected one of %s)", path, n->text,
                           list);
        return;
    }
    char what[128], list[256];
    cfg_node_describe(n, what, sizeof what);
    cfg_list_names(k->enum_names, cnt, list, sizeof list);
    cfg_bind_error(b, n, "%s: expected one of %s, found %s", path, list, what);
}

/* ---- whole numbers, lists of records ---------------------------------------- */
int cfg_bind_item(cfg_binder *b, const cfg_table *t, cfg_node *list, int i, void *rec,
                  const char *path, char *ipath, size_t n)
{
    cfg_node *item = list->e[i].val;
    item->bound = 1;
    snprintf(ipath, n, "%s[%d]", path, i);
    int before = b->errors;
    cfg_bind_map(b, t, item, rec, ipath, ipath);
    return b->errors != before || item->kind != CFG_MAP ? -1 : 0;
}

static void bind_int(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    double v;
    if (cfg_get_number(b, n, VD_DIM_NONE, &k->range, path, path, 1, &v) != 0)
        return;
    if (v != floor(v)) {
        cfg_bind_error(b, n, "%s: must be a whole number (got %g)", path, v);
        return;
    }
    *(int *)((char *)base + k->off) = (int)v;
}

/* A list of mappings, each bound with k->sub onto the next record; a record
 * with an error is left out (the error is reported). */
static void bind_records(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                         const char *path)
{
    char of[620], list[600];
    const char *names[MAX_KEYS];
    int nn = 0;
    for (int i = 0; i < k->sub->n && nn < MAX_KEYS; i++)
        names[nn++] = k->sub->keys[i].name;
    cfg_list_names(names, nn, list, sizeof list);
    snprintf(of, sizeof of, "of {%s}", list);
    if (cfg_expect_seq(b, n, path, of) != 0)
        return;
    if (n->n > k->max_n) {
        cfg_bind_error(b, n, "%s: too many entries (%d; at most %d)", path, n->n, k->max_n);
        return;
    }
    char *arr = (char *)base + k->off;
    unsigned char rec[1024];
    if (k->size > sizeof rec) {
        cfg_bind_error(b, n, "%s: internal error: record too large", path);
        return;
    }
    int cnt = 0;
    for (int i = 0; i < n->n; i++) {
        char rp[300];
        memset(rec, 0, k->size);
        if (cfg_bind_item(b, k->sub, n, i, rec, path, rp, sizeof rp) != 0)
            continue;
        memcpy(arr + (size_t)cnt * k->size, rec, k->size);
        cnt++;
    }
    *(int *)((char *)base + k->count_off) = cnt;
}

/* ---- maps ------------------------------------------------------------------ */
static void bind_value(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                       const char *path);

/* What one mapping is bound with: up to three (table, struct) parts -- a
 * plain map has one; a VD_KEY_SELECT map has the holder's common keys and
 * the chosen definition's -- and, for a SELECT map, its registry (to tell a
 * key of another definition from a typo) and selector key. */
typedef struct map_parts {
    const cfg_table *t[2];
    void *base[2];
    int n;
    const vd_registry *reg;
    const vd_keydef *def; /* the chosen definition; NULL when not known */
    const char *sel_key;
} map_parts;

static const cfg_key *parts_find(const map_parts *mp, const cfg_node *key, int *part)
{
    for (int p = 0; p < mp->n; p++)
        for (int j = 0; mp->t[p] && j < mp->t[p]->n; j++)
            if (cfg_scalar_is(key, mp->t[p]->keys[j].name)) {
                *part = p;
                return &mp->t[p]->keys[j];
            }
    return NULL;
}

/* The names a map takes, the selector first. */
static int parts_names(const map_parts *mp, const char **names, int max)
{
    int nn = 0;
    if (mp->sel_key && nn < max)
        names[nn++] = mp->sel_key;
    for (int p = 0; p < mp->n; p++)
        for (int j = 0; mp->t[p] && j < mp->t[p]->n && nn < max; j++)
            names[nn++] = mp->t[p]->keys[j].name;
    return nn;
}

/* "a braking maneuver", "an iso3888-1 maneuver". */
void cfg_def_phrase(const vd_registry *reg, const vd_keydef *def, char *buf, size_t n)
{
    const char *v = strchr("aeiouAEIOU", def->name[0]) && def->name[0] ? "an" : "a";
    snprintf(buf, n, "%s %s %s", v, def->name, reg->noun);
}

/* The definitions of mp->reg other than the chosen one that take key, as
 * "a, b" (0 when none). */
static int foreign_defs(const map_parts *mp, const cfg_node *key, char *buf, size_t n)
{
    int cnt = 0;
    size_t o = 0;
    buf[0] = '\0';
    for (int d = 0; mp->reg && d < mp->reg->n; d++) {
        const vd_keydef *def = mp->reg->defs[d];
        if (def == mp->def || !def->keys)
            continue;
        for (int j = 0; j < def->keys->n; j++)
            if (cfg_scalar_is(key, def->keys->keys[j].name)) {
                if (o < n) {
                    int r = snprintf(buf + o, n - o, "%s%s", cnt ? ", " : "", def->name);
                    o += r > 0 ? (size_t)r : 0;
                }
                cnt++;
                break;
            }
    }
    return cnt;
}

/* Every key a definition of the registry takes (for did-you-mean when the
 * definition is not known). */
static int all_def_names(const vd_registry *reg, const char **names, int nn, int max)
{
    for (int d = 0; reg && d < reg->n; d++) {
        const vd_keytab *t = reg->defs[d]->keys;
        for (int j = 0; t && j < t->n && nn < max; j++) {
            int dup = 0;
            for (int i = 0; i < nn && !dup; i++)
                dup = strcmp(names[i], t->keys[j].name) == 0;
            if (!dup)
                names[nn++] = t->keys[j].name;
        }
    }
    return nn;
}

/* A key no part takes: a key of another definition ("'dwell' is not a key
 * of a braking maneuver"), or unknown (with a did-you-mean). Returns the
 * suggested name (a table's string) or NULL. */
static const char *report_stray_key(cfg_binder *b, const map_parts *mp, const cfg_entry *e,
                                    const char *where)
{
    char msg[1400];
    if (b->errs->n >= CFG_MAX_STORED_ERRORS) {
        /* only counted from here on: skip the did-you-mean search */
        cfg_bind_error(b, e->key, "unknown key in %s", where);
        return NULL;
    }
    if (memchr(e->key->text, '\0', e->key->len)) {
        cfg_bind_error(b, e->key, "unknown key with a NUL byte in %s", where);
        return NULL;
    }
    const char *names[MAX_KEYS * 4];
    int nn = parts_names(mp, names, MAX_KEYS);
    char owners[400];
    if (mp->reg && foreign_defs(mp, e->key, owners, sizeof owners) > 0) {
        if (!mp->def) /* the definition is unknown (reported): cannot judge */
            return NULL;
        char what[160], list[900];
        cfg_def_phrase(mp->reg, mp->def, what, sizeof what);
        cfg_list_names(names, nn, list, sizeof list);
        cfg_bind_error(b, e->key,
                       "%s: '%.80s' is not a key of %s (it belongs to %s); it takes: %s", where,
                       e->key->text, what, owners, list);
        return NULL;
    }
    if (mp->reg && !mp->def)
        nn = all_def_names(mp->reg, names, nn, (int)(sizeof names / sizeof names[0]));
    const char *sg = cfg_unknown_key_msg(e->key->text, where, names, nn, msg, sizeof msg);
    cfg_bind_error(b, e->key, "%s", msg);
    return sg;
}

static void bind_parts(cfg_binder *b, const map_parts *mp, cfg_node *n, const char *path,
                       const char *where)
{
    if (n->kind != CFG_MAP) {
        char what[128];
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected a mapping, found %s", path[0] ? path : where, what);
        return;
    }
    /* A missing required key that an unknown key's "did you mean" already
     * names is not reported twice. */
    const char *suggested[MAX_KEYS];
    int nsug = 0;
    for (int i = 0; i < n->n; i++) {
        const cfg_entry *e = &n->e[i];
        if (e->dup)
            continue;
        if (e->key->kind != CFG_SCALAR) {
            char what[128];
            cfg_node_describe(e->key, what, sizeof what);
            cfg_bind_error(b, e->key, "keys in %s must be names, found %s", where, what);
            continue;
        }
        int part;
        if (parts_find(mp, e->key, &part) || (mp->sel_key && cfg_scalar_is(e->key, mp->sel_key)))
            continue;
        const char *sg = report_stray_key(b, mp, e, where);
        if (sg && nsug < MAX_KEYS)
            suggested[nsug++] = sg;
    }
    for (int p = 0; p < mp->n; p++) {
        const cfg_table *t = mp->t[p];
        for (int j = 0; t && j < t->n; j++) {
            const cfg_key *k = &t->keys[j];
            cfg_entry *e = cfg_map_find(n, k->name);
            if (!e) {
                int named = 0;
                for (int i = 0; i < nsug && !named; i++)
                    named = suggested[i] == k->name;
                if (k->required && !named)
                    cfg_bind_error(b, n, "missing required key '%s' in %s", k->name, where);
                continue;
            }
            char kp[256];
            cfg_join_path(kp, sizeof kp, path, k->name);
            e->val->bound = 1;
            bind_value(b, k, e->val, mp->base[p], kp);
        }
    }
}

void cfg_bind_map(cfg_binder *b, const cfg_table *t, cfg_node *n, void *base, const char *path,
                  const char *where)
{
    map_parts mp = {{t, NULL}, {base, NULL}, 1, NULL, NULL, NULL};
    bind_parts(b, &mp, n, path, where);
}

const vd_keydef *cfg_registry_find(const vd_registry *reg, const char *name)
{
    for (int d = 0; d < reg->n; d++)
        if (strcmp(reg->defs[d]->name, name) == 0)
            return reg->defs[d];
    return NULL;
}

/* The selector's value: the definition it names, or NULL (reported). */
static const vd_keydef *select_def(cfg_binder *b, const vd_key_select *sel, cfg_node *v,
                                   const char *path)
{
    const char *names[64];
    int nn = 0;
    for (int d = 0; d < sel->reg->n && nn < 64; d++)
        names[nn++] = sel->reg->defs[d]->name;
    char list[900];
    cfg_list_names(names, nn, list, sizeof list);
    if (v->kind != CFG_SCALAR || cfg_scalar_is_null(v) || memchr(v->text, '\0', v->len)) {
        char what[128];
        cfg_node_describe(v, what, sizeof what);
        cfg_bind_error(b, v, "%s: expected one of %s, found %s", path, list, what);
        return NULL;
    }
    const vd_keydef *def = cfg_registry_find(sel->reg, v->text);
    if (def)
        return def;
    const char *s = cfg_suggest(v->text, names, nn);
    if (s)
        cfg_bind_error(b, v, "%s: unknown %s %s '%.40s' (did you mean '%s'?)", path,
                       sel->reg->noun, sel->key, v->text, s);
    else
        cfg_bind_error(b, v, "%s: unknown %s %s '%.40s' (expected one of %s)", path,
                       sel->reg->noun, sel->key, v->text, list);
    return NULL;
}

const vd_keydef *cfg_binder_chosen(const cfg_binder *b, const vd_key_select *sel)
{
    for (int i = b->n_chosen - 1; i >= 0; i--)
        if (b->chosen_sel[i] == sel)
            return b->chosen_def[i];
    return NULL;
}

static void note_chosen(cfg_binder *b, const vd_key_select *sel, const vd_keydef *def)
{
    for (int i = 0; i < b->n_chosen; i++)
        if (b->chosen_sel[i] == sel) {
            b->chosen_def[i] = def;
            return;
        }
    if (b->n_chosen < (int)(sizeof b->chosen_sel / sizeof b->chosen_sel[0])) {
        b->chosen_sel[b->n_chosen] = sel;
        b->chosen_def[b->n_chosen++] = def;
    }
}

/* A .tir file, or a built-in copy ("embedded:tires/x.tir": a built-in
 * vehicle's tire). */
static vd_status load_tir(const char *res, vd_tire_params *t, vd_errlist *errs, vd_errlist *notes)
{
    if (strncmp(res, "embedded:", 9) != 0)
        return vd_tir_load(res, t, errs, notes);
    const char *data;
    size_t len;
    if (vd_embedded_find(res + 9, &data, &len) != 0) {
        vd_error_set(&errs->e[errs->n++], VD_ERR_IO, res, 0, 0,
                     "cannot read: no such built-in file");
        return VD_ERR_IO;
    }
    return vd_tir_parse(res, data, len, t, errs, notes);
}

/* A tire map's `tir: FILE` (path relative to the file that says it, or to
 * the working directory for a --set): the .tir is read into the holder
 * (model "mf", its coefficients and the common fields derived from it);
 * the map's other keys are then bound over it. The definition chosen, or
 * NULL when there is no tir key (or it failed: reported at the .tir's
 * FILE:LINE:COL, or at the key when the file cannot be read). */
static const vd_keydef *bind_tir(cfg_binder *b, const vd_key_select *sel, cfg_node *n,
                                 char *holder, const char *path)
{
    cfg_entry *e = sel->reg == &vd_tire_registry ? cfg_map_find(n, "tir") : NULL;
    if (!e)
        return NULL;
    cfg_node *v = e->val;
    e->val->bound = 1;
    char tp[256], res[1024];
    cfg_join_path(tp, sizeof tp, path, "tir");
    if (v->kind != CFG_SCALAR || cfg_scalar_is_null(v) || v->len == 0 ||
        memchr(v->text, '\0', v->len)) {
        cfg_bind_error(b, v, "%s: expected the path of a .tir file", tp);
        return NULL;
    }
    int from_set = v->ov >= 0 || v->fi < 0;
    const char *base = from_set ? "" : b->errs->files[v->fi].name;
    if (cfg_path_resolve(base, v->text, from_set, res, sizeof res) != 0) {
        cfg_bind_error(b, v, "%s: path too long", tp);
        return NULL;
    }
    vd_errlist errs, notes;
    memset(&errs, 0, sizeof errs);
    memset(&notes, 0, sizeof notes);
    vd_status st = load_tir(res, (vd_tire_params *)(void *)holder, &errs, &notes);
    for (int i = 0; i < notes.n; i++) {
        char buf[1600];
        vd_error_format(&notes.e[i], buf, sizeof buf);
        fprintf(stderr, "vdtest: note: %s\n", buf);
    }
    if (st == VD_ERR_IO) {
        const char *why = errs.n ? errs.e[0].msg : "error";
        if (strncmp(why, "cannot read: ", 13) == 0)
            why += 13;
        cfg_bind_error(b, v, "%s: cannot read '%s' (resolved to %s): %s", tp, v->text, res, why);
        return NULL;
    }
    int rank = v->fi >= 0 ? b->errs->files[v->fi].rank : 0;
    int fi = cfg_errs_file(b->errs, res, rank);
    for (int i = 0; i < errs.n; i++) {
        cfg_errs_add(b->errs, fi, errs.e[i].line, errs.e[i].col, "%s", errs.e[i].msg);
        b->errors++;
    }
    if (st != VD_OK)
        return NULL;
    return ((const vd_tire_params *)(const void *)holder)->model;
}

int cfg_tir_gives(const char *key)
{
    static const char *const common[] = {
        "radius", "cz", "dz", "cx", "cy", "width", "rolling_resistance", NULL};
    for (int i = 0; common[i]; i++)
        if (strcmp(common[i], key) == 0)
            return 1;
    return 0;
}

/* Is v from a base of the file that holds the node at file fi (fi -1:
 * from a --set, so every file's node is), i.e. registered after it? */
static int from_base_of(const cfg_node *v, int fi, int set)
{
    return v->ov < 0 && v->fi >= 0 && (set || v->fi > fi);
}

/* The entries of n a variant's choice of definition keeps: a tire read
 * from a .tir (at) replaces the base files' tire keys the file gives
 * (every model key, cfg_tir_gives' common ones); a `model:` (at)
 * that switches model drops the base files' keys of other models. Dropped
 * entries count as reached (bound = 2: src/config/params.c lists the
 * .tir's values instead). The kept ones into out (n->n of them room);
 * their number. */
static int variant_entries(const map_parts *mp, const cfg_node *n, const cfg_node *at,
                           int loaded, cfg_entry *out)
{
    int k = 0, set = at && (at->ov >= 0 || at->fi < 0);
    for (int i = 0; i < n->n; i++) {
        cfg_entry *e = &n->e[i];
        int part, drop = 0;
        if (at && e->val && from_base_of(e->val, at->fi, set) && e->key->kind == CFG_SCALAR &&
            !cfg_scalar_is(e->key, "tir"))
            drop = loaded ? !cfg_table_find(mp->t[0], e->key->text) || cfg_tir_gives(e->key->text)
                          : !parts_find(mp, e->key, &part);
        if (drop)
            e->val->bound = 2; /* reached, and replaced (the effective parameters skip it) */
        else
            out[k++] = *e;
    }
    return k;
}

/* The VD_TIR_* bits of the common keys a tire map gives itself. */
static unsigned given_common(const cfg_node *n)
{
    static const char *const name[] = {
        "radius", "width", "cz", "dz", "cx", "cy", "rolling_resistance"};
    unsigned keep = 0;
    for (int i = 0; i < 7; i++)
        if (cfg_map_find(n, name[i]))
            keep |= 1u << i;
    return keep;
}

/* A mapping whose selector key picks a definition: the definition's
 * defaults (or a .tir file's values, bind_tir), then the common keys onto
 * the holder and the definition's keys onto its parameters. */
static void bind_select(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                        const char *path)
{
    const vd_key_select *sel = k->select;
    char *holder = (char *)base + k->off;
    if (n->kind != CFG_MAP) {
        char what[128];
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected a mapping, found %s", path, what);
        return;
    }
    const vd_keydef *def = bind_tir(b, sel, n, holder, path);
    int loaded = def != NULL;
    cfg_entry *es = cfg_map_find(n, sel->key), *et = cfg_map_find(n, "tir");
    const cfg_node *at = et ? et->val : es ? es->val : NULL;
    char sp[256];
    cfg_join_path(sp, sizeof sp, path, sel->key);
    if (loaded && es) {
        es->val->bound = 1;
        if (select_def(b, sel, es->val, sp) != def)
            cfg_bind_error(b, es->val, "%s: a tire read from a .tir file is model %s", sp,
                           def->name);
    } else if (loaded) {
        /* the .tir chose it */
    } else if (es) {
        es->val->bound = 1;
        def = select_def(b, sel, es->val, sp);
    } else if (sel->default_name) {
        def = cfg_registry_find(sel->reg, sel->default_name);
    } else {
        cfg_bind_error(b, n, "missing required key '%s' in %s", sel->key, path);
    }
    map_parts mp = {{sel->common, NULL}, {holder, NULL}, 1, sel->reg, def, sel->key};
    if (def) {
        const vd_keydef **slot = (const vd_keydef **)(void *)(holder + sel->sel_off);
        char *params = holder + sel->def_off;
        if (def->params_size > sel->def_room) {
            cfg_bind_error(b, n, "%s: internal error: %s parameters too large", path, def->name);
            return;
        }
        if (!loaded) {
            memset(params, 0, sel->def_room);
            if (def->defaults)
                def->defaults(params);
        }
        *slot = def;
        note_chosen(b, sel, def);
        mp.t[1] = def->keys;
        mp.base[1] = params;
        mp.n = 2;
    }
    cfg_entry *kept = n->n ? malloc((size_t)n->n * sizeof *kept) : NULL;
    if (n->n && !kept) {
        b->errs->oom = 1;
        return;
    }
    cfg_node view = *n;
    view.e = kept;
    view.n = variant_entries(&mp, n, at, loaded, kept);
    bind_parts(b, &mp, &view, path, path);
    if (loaded)
        vd_tir_derive((vd_tire_params *)(void *)holder, given_common(&view));
    free(kept);
}

static void bind_value(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    void *field = (char *)base + k->off;
    switch (k->kind) {
    case K_NUM: {
        double v;
        if (cfg_get_number(b, n, k->dim, &k->range, path, k->name, 0, &v) == 0)
            *(double *)field = v;
        return;
    }
    case K_INT:
        bind_int(b, k, n, base, path);
        return;
    case K_BOOL:
    case K_TRIBOOL: {
        int v;
        if (get_bool(b, n, path, &v) == 0)
            *(int *)field = v;
        return;
    }
    case K_STR: {
        const char *s = cfg_get_text(b, n, path, k->size);
        if (!s)
            return;
        if (k->required && (cfg_scalar_is_null(n) || s[0] == '\0')) {
            cfg_bind_error(b, n, "%s: must not be empty", path);
            return;
        }
        snprintf((char *)field, k->size, "%s", cfg_scalar_is_null(n) ? "" : s);
        return;
    }
    case K_ENUM:
        bind_enum(b, k, n, base, path);
        return;
    case K_MAP:
        cfg_bind_map(b, k->sub, n, field, path, path);
        return;
    case K_CURVE:
        bind_curve(b, k, n, (vd_curve *)field, path);
        return;
    case K_TABLE:
        bind_table(b, k, n, (vd_table *)field, path);
        return;
    case K_VEC3:
        bind_vec3(b, k, n, base, path);
        return;
    case K_NUMLIST:
        bind_numlist(b, k, n, base, path);
        return;
    case K_RECORDS:
        bind_records(b, k, n, base, path);
        return;
    case K_SELECT:
        bind_select(b, k, n, base, path);
        return;
    case K_CUSTOM:
        k->fn(b, k, n, base, path);
        return;
    }
}

/* ---- schema lookups ----------------------------------------------------------- */
const cfg_key *cfg_table_find(const cfg_table *t, const char *name)
{
    for (int i = 0; t && i < t->n; i++)
        if (strcmp(t->keys[i].name, name) == 0)
            return &t->keys[i];
    return NULL;
}

/* A key of a SELECT map under any definition (NULL: none takes it; the
 * selector key itself is not a table key). */
const cfg_key *cfg_select_find(const vd_key_select *sel, const char *name)
{
    const cfg_key *k = cfg_table_find(sel->common, name);
    for (int d = 0; !k && d < sel->reg->n; d++)
        k = cfg_table_find(sel->reg->defs[d]->keys, name);
    return k;
}

int cfg_select_names(const vd_key_select *sel, const char **names, int max)
{
    map_parts mp = {{sel->common, NULL}, {NULL, NULL}, 1, sel->reg, NULL, sel->key};
    int nn = parts_names(&mp, names, max);
    return all_def_names(sel->reg, names, nn, max);
}

const char *cfg_key_kind_text(const cfg_key *k)
{
    switch (k->kind) {
    case K_NUM:
        return "a number";
    case K_INT:
        return "a whole number";
    case K_BOOL:
    case K_TRIBOOL:
        return "true or false";
    case K_STR:
        return "text";
    case K_ENUM:
        return "a name";
    case K_CURVE:
    case K_TABLE:
        return "a list of [x, y] points";
    case K_VEC3:
        return "a list [x, y, z]";
    case K_NUMLIST:
        return "a list of numbers";
    case K_RECORDS:
        return "a list of mappings";
    case K_MAP:
    case K_SELECT:
        return "a mapping";
    case K_CUSTOM:
        break;
    }
    return "a value";
}
