/* vdtest — config: reading files (and embedded files), --set overrides, and
 * the public entry points vd_config_load, vd_config_load_vehicle,
 * vd_config_validate_file. */
#include <errno.h>
#include <fnmatch.h>
#include <stdarg.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cfg.h"
#include "vdtest/control.h"
#include "vdtest/config.h"
#include "vdtest/util.h"

#define EMB "embedded:"
#define MAX_COMP 32
/* Sort order of the errors: the file loaded, its vehicle, then --set i. */
#define RANK_MAIN 0
#define RANK_VEHICLE 1
#define RANK_SET 2

/* ---- reading ------------------------------------------------------------- */
typedef struct source {
    const char *data;
    size_t len;
    char *owned;
} source;

enum { SRC_OK = 0, SRC_OPEN = -1, SRC_TOO_LARGE = -2, SRC_READ = -3, SRC_NO_EMBEDDED = -4 };

/* Read path (or "embedded:NAME") into s. On failure *err_no is the errno
 * (SRC_OPEN, SRC_READ) and *size the size seen (SRC_TOO_LARGE). */
static int read_source(const char *path, source *s, int *err_no, long long *size)
{
    memset(s, 0, sizeof *s);
    *err_no = 0;
    *size = 0;
    size_t el = strlen(EMB);
    if (strncmp(path, EMB, el) == 0) {
        const char *data;
        size_t len;
        if (vd_embedded_find(path + el, &data, &len) != 0)
            return SRC_NO_EMBEDDED;
        if (len > (size_t)CFG_MAX_FILE_BYTES) {
            *size = (long long)len;
            return SRC_TOO_LARGE;
        }
        s->data = data;
        s->len = len;
        return SRC_OK;
    }
    vd_file f;
    vd_read_result r = vd_read_file(path, (size_t)CFG_MAX_FILE_BYTES, &f);
    *err_no = f.err_no;
    *size = f.size;
    if (r == VD_READ_TOO_LARGE)
        return SRC_TOO_LARGE;
    if (r == VD_READ_ERROR || r == VD_READ_NOMEM)
        return SRC_READ;
    if (r != VD_READ_OK)
        return SRC_OPEN;
    s->data = s->owned = f.data;
    s->len = f.len;
    return SRC_OK;
}

/* Absolute, normalised form of path for messages. */
static void abs_path(const char *path, char *out, size_t n)
{
    if (path[0] == '/' || strncmp(path, EMB, strlen(EMB)) == 0) {
        if (cfg_path_normalize(path, out, n) != 0)
            snprintf(out, n, "%s", path);
        return;
    }
    char cwd[4096];
    char *joined = NULL;
    if (getcwd(cwd, sizeof cwd)) {
        size_t len = strlen(cwd) + strlen(path) + 2;
        joined = malloc(len);
        if (joined)
            snprintf(joined, len, "%s/%s", cwd, path);
    }
    if (!joined || cfg_path_normalize(joined, out, n) != 0)
        snprintf(out, n, "%s", path);
    free(joined);
}

/* ---- overrides ------------------------------------------------------------- */
enum { OV_BAD = 0, OV_SCENARIO, OV_VEHICLE, OV_VEHICLE_PATH };

typedef struct ovr {
    const char *path, *value;
    char *buf;            /* path split in place */
    char *comp[MAX_COMP]; /* for OV_VEHICLE without the leading "vehicle" */
    int ncomp;
    int target;
    cfg_node *val;   /* parsed value (a reference) */
    int fpath, fval; /* error files "--set PATH", "--set PATH=VALUE" */
    int wild;        /* a component holds '*': expanded against the tree */
} ovr;

/* A concrete path an override was applied at (after '*' expansion), to
 * find two overrides that would replace one another. */
typedef struct applied {
    char *path; /* "vehicle.tires.front.mu_nom" */
    int ov;
} applied;

typedef struct loader {
    cfg_errs errs;
    ovr *ov;
    int n_ov;
    int *file_of_ov;
    applied *ap;
    int n_ap, cap_ap;
    /* vd_config_*_params: the bound trees, for where each value came from */
    int keep;
    cfg_node *sc_root, *veh_root;
    vd_config_cache *cache; /* parsed files kept across loads, or NULL */
} loader;

/* The chain of `base:` files being loaded, innermost last (cycles). */
#define MAX_BASE_DEPTH 16
typedef struct base_chain {
    char abs[MAX_BASE_DEPTH + 2][1100];
    const char *shown[MAX_BASE_DEPTH + 2];
    int n;
} base_chain;

static void loader_free(loader *l)
{
    for (int i = 0; i < l->n_ov; i++) {
        free(l->ov[i].buf);
        cfg_node_unref(l->ov[i].val);
    }
    free(l->ov);
    free(l->file_of_ov);
    for (int i = 0; i < l->n_ap; i++)
        free(l->ap[i].path);
    free(l->ap);
    cfg_node_unref(l->sc_root);
    cfg_node_unref(l->veh_root);
    cfg_errs_free(&l->errs);
}

/* An error at node n: its --set, or its file position. */
static void node_error(loader *l, const cfg_node *n, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));
static void node_error(loader *l, const cfg_node *n, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    if (n->ov >= 0 && n->ov < l->n_ov)
        cfg_errs_vadd(&l->errs, l->file_of_ov[n->ov], 0, 0, fmt, ap);
    else
        cfg_errs_vadd(&l->errs, n->fi, n->line, n->col, fmt, ap);
    va_end(ap);
}

static int ov_file(loader *l, const char *path, const char *value, int rank)
{
    size_t len = strlen(path) + (value ? strlen(value) + 1 : 0) + 8;
    char *name = malloc(len);
    if (!name) {
        l->errs.oom = 1;
        return -1;
    }
    if (value)
        snprintf(name, len, "--set %s=%s", path, value);
    else
        snprintf(name, len, "--set %s", path);
    int f = cfg_errs_file(&l->errs, name, rank);
    free(name);
    return f;
}

/* Is a (components) a prefix of b, or equal? */
static int comp_prefix(const ovr *a, const ovr *b)
{
    if (a->target == OV_BAD || b->target == OV_BAD)
        return 0;
    int va = a->target == OV_VEHICLE || a->target == OV_VEHICLE_PATH;
    int vb = b->target == OV_VEHICLE || b->target == OV_VEHICLE_PATH;
    if (va != vb)
        return 0;
    if (a->target == OV_VEHICLE_PATH || b->target == OV_VEHICLE_PATH)
        return a->target == b->target;
    if (a->ncomp > b->ncomp)
        return 0;
    for (int i = 0; i < a->ncomp; i++)
        if (strcmp(a->comp[i], b->comp[i]) != 0)
            return 0;
    return 1;
}

/* Split o's path at the dots into o->comp; the count, or -1 (reported). */
static int split_path(loader *l, ovr *o)
{
    size_t plen = strlen(o->path);
    o->buf = malloc(plen + 1);
    if (!o->buf) {
        l->errs.oom = 1;
        return -1;
    }
    memcpy(o->buf, o->path, plen + 1);
    int n = 0, bad = plen == 0;
    for (char *s = o->buf; !bad;) {
        char *dot = strchr(s, '.');
        if (dot)
            *dot = '\0';
        if (!*s || n >= MAX_COMP)
            bad = 1;
        else
            o->comp[n++] = s;
        if (!dot)
            break;
        s = dot + 1;
    }
    if (!bad)
        return n;
    if (plen == 0)
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "empty path (expected PATH=VALUE, e.g. vehicle.mass=1500)");
    else
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "not a key path (expected names joined by '.', e.g. "
                     "vehicle.suspension.front.spring_rate)");
    return -1;
}

/* Which file the path addresses, checked against its schema (o->comp
 * loses a leading "vehicle"). The OV_* target, or OV_BAD (reported). */
static int path_target(loader *l, ovr *o, int *n, int vehicle_only)
{
    char why[1024];
    if (strcmp(o->comp[0], "vehicle") == 0) {
        if (*n == 1) {
            if (!vehicle_only)
                return OV_VEHICLE_PATH;
            cfg_errs_add(&l->errs, o->fpath, 0, 0,
                         "only a vehicle file is loaded: there is no scenario whose vehicle to "
                         "replace");
            return OV_BAD;
        }
        for (int j = 1; j < *n; j++)
            o->comp[j - 1] = o->comp[j];
        (*n)--;
        if (cfg_schema_check_path(&cfg_vehicle_table, "vehicle", o->comp, *n, why, sizeof why) ==
            0)
            return OV_VEHICLE;
        cfg_errs_add(&l->errs, o->fpath, 0, 0, "%s", why);
        return OV_BAD;
    }
    if (vehicle_only) {
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "only a vehicle file is loaded: write vehicle.%s to address it", o->path);
        return OV_BAD;
    }
    if (cfg_schema_check_path(&cfg_scenario_table, "", o->comp, *n, why, sizeof why) == 0)
        return OV_SCENARIO;
    cfg_errs_add(&l->errs, o->fpath, 0, 0, "%s", why);
    return OV_BAD;
}

/* A path with '*': which file it addresses (its keys are checked once
 * expanded against that file's tree). OV_VEHICLE, OV_SCENARIO or OV_BAD
 * (reported); o->comp loses a leading "vehicle". */
static int wild_target(loader *l, ovr *o, int *n, int vehicle_only)
{
    int veh = strcmp(o->comp[0], "vehicle") == 0;
    if ((veh && *n < 2) || strchr(o->comp[0], '*') || (veh && strchr(o->comp[1], '*') && *n < 3)) {
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "'*' stands for keys inside a mapping (e.g. vehicle.tires.*.mu_nom), not "
                     "for a whole file or a top-level key");
        return OV_BAD;
    }
    if (!veh && vehicle_only) {
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "only a vehicle file is loaded: write vehicle.%s to address it", o->path);
        return OV_BAD;
    }
    if (!veh)
        return OV_SCENARIO;
    for (int j = 1; j < *n; j++)
        o->comp[j - 1] = o->comp[j];
    (*n)--;
    return OV_VEHICLE;
}

/* The value of override i as a YAML node; 0, or -1 (reported). */
static int parse_value(loader *l, ovr *o, int i)
{
    /* The value is YAML (flow) text; its own errors carry no position in
     * a file, so drop the snippet's line:col. */
    int before = l->errs.n;
    cfg_tree t;
    int r = cfg_tree_parse(o->value, strlen(o->value), &l->errs, o->fval, i, &t);
    for (int j = before; j < l->errs.n; j++)
        l->errs.v[j].line = l->errs.v[j].col = 0;
    if (r != 0)
        return -1;
    if (!t.root) {
        t.root = cfg_node_new(CFG_SCALAR, 0, 0, i);
        if (!t.root || !(t.root->text = calloc(1, 1))) {
            cfg_node_unref(t.root);
            l->errs.oom = 1;
            return -1;
        }
    }
    o->val = t.root;
    return 0;
}

/* Override i against the earlier ones: the same path twice, or one inside
 * another, would silently replace a value. */
static void check_conflicts(loader *l, int i)
{
    ovr *o = &l->ov[i];
    for (int j = 0; j < i; j++) {
        ovr *p = &l->ov[j];
        if (p->wild)
            continue; /* checked once expanded (apply_overrides) */
        if (comp_prefix(p, o) || comp_prefix(o, p)) {
            if (strcmp(p->path, o->path) == 0)
                cfg_errs_add(&l->errs, o->fpath, 0, 0,
                             "given twice (the later value would silently replace the earlier "
                             "one)");
            else
                cfg_errs_add(&l->errs, o->fpath, 0, 0,
                             "conflicts with --set %s (one would replace the other)", p->path);
            o->target = OV_BAD;
            return;
        }
    }
}

/* Split, check against the schema and parse every override.
 * vehicle_only: vd_config_load_vehicle (no scenario to address). */
static void prep_overrides(loader *l, const vd_override *ov, int n_ov, int vehicle_only)
{
    if (n_ov <= 0 || !ov)
        return;
    l->ov = calloc((size_t)n_ov, sizeof *l->ov);
    l->file_of_ov = calloc((size_t)n_ov, sizeof *l->file_of_ov);
    if (!l->ov || !l->file_of_ov) {
        l->errs.oom = 1;
        return;
    }
    l->n_ov = n_ov;
    for (int i = 0; i < n_ov; i++) {
        ovr *o = &l->ov[i];
        o->path = ov[i].path ? ov[i].path : "";
        o->value = ov[i].value ? ov[i].value : "";
        o->fpath = ov_file(l, o->path, NULL, RANK_SET + i);
        o->fval = ov_file(l, o->path, o->value, RANK_SET + i);
        l->file_of_ov[i] = o->fval;
        o->target = OV_BAD;
        int n = split_path(l, o);
        if (n < 0)
            continue;
        for (int c = 0; c < n; c++)
            o->wild |= strchr(o->comp[c], '*') != NULL;
        int target = o->wild ? wild_target(l, o, &n, vehicle_only)
                             : path_target(l, o, &n, vehicle_only);
        if (target == OV_BAD)
            continue;
        o->ncomp = n;
        if (parse_value(l, o, i) != 0)
            continue;
        o->target = target;
        if (!o->wild)
            check_conflicts(l, i);
    }
}

/* A private copy of a shared (aliased) map before an override changes it. */
static cfg_node *unshare(loader *l, cfg_entry *e)
{
    cfg_node *n = e->val;
    if (n->refs <= 1)
        return n;
    cfg_node *c = cfg_node_new(n->kind, n->line, n->col, n->ov);
    if (!c) {
        l->errs.oom = 1;
        return NULL;
    }
    c->ov_value = n->ov_value;
    c->quoted = n->quoted;
    for (int i = 0; i < n->n; i++) {
        if (cfg_node_add(c, n->e[i].key, n->e[i].val) != 0) {
            cfg_node_unref(c);
            l->errs.oom = 1;
            return NULL;
        }
        c->e[i].dup = n->e[i].dup;
        if (n->e[i].key)
            n->e[i].key->refs++;
        n->e[i].val->refs++;
    }
    cfg_node_unref(n);
    e->val = c;
    return c;
}

static cfg_node *key_node(const char *name, int origin)
{
    cfg_node *k = cfg_node_new(CFG_SCALAR, 0, 0, origin);
    if (!k)
        return NULL;
    k->ov_value = 0;
    k->len = strlen(name);
    k->text = malloc(k->len + 1);
    if (!k->text) {
        cfg_node_unref(k);
        return NULL;
    }
    memcpy(k->text, name, k->len + 1);
    return k;
}

/* Put override i's value into the tree at the path comp[0..nc) (replace
 * or insert). */
static void apply_one(loader *l, int i, char *const *comp, int nc, cfg_node *root,
                      const char *file_name)
{
    ovr *o = &l->ov[i];
    cfg_node *cur = root;
    char sofar[512] = "";
    for (int c = 0; c < nc; c++) {
        const char *name = comp[c];
        size_t sl = strlen(sofar);
        snprintf(sofar + sl, sizeof sofar - sl, "%s%s", sl ? "." : "", name);
        cfg_entry *e = cfg_map_find(cur, name);
        if (c == nc - 1) {
            o->val->refs++;
            if (e) {
                cfg_node_unref(e->val);
                e->val = o->val;
            } else {
                cfg_node *k = key_node(name, i);
                if (!k || cfg_node_add(cur, k, o->val) != 0) {
                    cfg_node_unref(k);
                    cfg_node_unref(o->val);
                    l->errs.oom = 1;
                }
            }
            return;
        }
        if (e) {
            if (e->val->kind != CFG_MAP) {
                char what[128];
                cfg_node_describe(e->val, what, sizeof what);
                cfg_errs_add(&l->errs, o->fval, 0, 0,
                             "cannot apply: %s:%d:%d gives %s as %s, not a mapping", file_name,
                             e->val->line, e->val->col, sofar, what);
                return;
            }
            cur = unshare(l, e);
            if (!cur)
                return;
        } else {
            cfg_node *k = key_node(name, i);
            cfg_node *m = cfg_node_new(CFG_MAP, 0, 0, i);
            if (!k || !m || cfg_node_add(cur, k, m) != 0) {
                cfg_node_unref(k);
                cfg_node_unref(m);
                l->errs.oom = 1;
                return;
            }
            m->ov_value = 0; /* a container for the path, not a value */
            cur = m;
        }
    }
}

/* ---- '*' in --set paths -------------------------------------------------------- */
typedef struct expansion {
    char **v; /* concrete paths, "a.b.c" */
    int n, cap;
    int oom;
} expansion;

static void exp_add(expansion *x, char *const *comp, int nc)
{
    size_t len = 1;
    for (int c = 0; c < nc; c++)
        len += strlen(comp[c]) + 1;
    if (x->n == x->cap) {
        int cap = x->cap ? 2 * x->cap : 8;
        char **v = realloc(x->v, (size_t)cap * sizeof *v);
        if (!v) {
            x->oom = 1;
            return;
        }
        x->v = v;
        x->cap = cap;
    }
    char *p = malloc(len);
    if (!p) {
        x->oom = 1;
        return;
    }
    p[0] = '\0';
    for (int c = 0; c < nc; c++)
        strcat(strcat(p, c ? "." : ""), comp[c]);
    x->v[x->n++] = p;
}

/* Every path of the tree at node that o->comp[c..] matches: a component
 * with '*' (a shell pattern, fnmatch) stands for each key of the mapping
 * it is in; the others are taken as written (the last ones may be keys the
 * file does not give yet). */
static void expand(const ovr *o, const cfg_node *node, int c, char **buf, expansion *x)
{
    if (c == o->ncomp) {
        exp_add(x, buf, c);
        return;
    }
    const char *pat = o->comp[c];
    if (!strchr(pat, '*')) {
        const cfg_entry *e = cfg_map_find(node, pat);
        buf[c] = (char *)pat;
        expand(o, e ? e->val : NULL, c + 1, buf, x);
        return;
    }
    if (!node || node->kind != CFG_MAP)
        return;
    for (int i = 0; i < node->n; i++) {
        const cfg_entry *e = &node->e[i];
        if (e->dup || !e->key || e->key->kind != CFG_SCALAR ||
            memchr(e->key->text, '\0', e->key->len) || strchr(e->key->text, '.') ||
            fnmatch(pat, e->key->text, 0) != 0)
            continue;
        if (c + 1 < o->ncomp && e->val->kind != CFG_MAP)
            continue; /* more keys follow: only a mapping can hold them */
        buf[c] = e->key->text;
        expand(o, e->val, c + 1, buf, x);
    }
}

/* Do a and b name the same key, or one a key inside the other? */
static int path_overlaps(const char *a, const char *b)
{
    size_t la = strlen(a), lb = strlen(b), m = la < lb ? la : lb;
    return strncmp(a, b, m) == 0 && (la == lb || (la < lb ? b[m] : a[m]) == '.');
}

/* Record that override i set path (wild: it came from a '*'); 0, or -1
 * when it overlaps a path another override set (reported). */
static int record_applied(loader *l, int i, const char *path, int wild)
{
    for (int j = 0; j < l->n_ap; j++) {
        const applied *a = &l->ap[j];
        /* vehicle=FILE names the file the vehicle.* keys then address */
        int file = l->ov[a->ov].target == OV_VEHICLE_PATH || l->ov[i].target == OV_VEHICLE_PATH;
        if (a->ov == i || file || !(wild || l->ov[a->ov].wild) || !path_overlaps(a->path, path))
            continue;
        cfg_errs_add(&l->errs, l->ov[i].fpath, 0, 0,
                     "conflicts with --set %s: both set %s (one would replace the other)",
                     l->ov[a->ov].path, strlen(a->path) > strlen(path) ? a->path : path);
        return -1;
    }
    if (l->n_ap == l->cap_ap) {
        int cap = l->cap_ap ? 2 * l->cap_ap : 16;
        applied *v = realloc(l->ap, (size_t)cap * sizeof *v);
        if (!v) {
            l->errs.oom = 1;
            return -1;
        }
        l->ap = v;
        l->cap_ap = cap;
    }
    if (!(l->ap[l->n_ap].path = vd_strdup(path))) {
        l->errs.oom = 1;
        return -1;
    }
    l->ap[l->n_ap++].ov = i;
    return 0;
}

/* Override i with '*': expand it against root, check each concrete path
 * against the schema and the other overrides, and apply it there. */
static void apply_wild(loader *l, int i, cfg_node *root, const char *file_name)
{
    ovr *o = &l->ov[i];
    int vehicle = o->target == OV_VEHICLE;
    const cfg_table *t = vehicle ? &cfg_vehicle_table : &cfg_scenario_table;
    char why[1024];
    int lit = 0; /* the keys before the first '*' must be keys */
    while (lit < o->ncomp && !strchr(o->comp[lit], '*'))
        lit++;
    if (lit > 0 &&
        cfg_schema_check_path(t, vehicle ? "vehicle" : "", o->comp, lit, why, sizeof why) != 0) {
        cfg_errs_add(&l->errs, o->fpath, 0, 0, "%s", why);
        return;
    }
    expansion x = {0};
    char *buf[MAX_COMP];
    expand(o, root, 0, buf, &x);
    if (x.oom)
        l->errs.oom = 1;
    else if (x.n == 0)
        cfg_errs_add(&l->errs, o->fpath, 0, 0,
                     "'*' matches no key of %s here (the pattern is matched against the keys "
                     "the file gives; vdtest show %s lists them)",
                     file_name, file_name);
    int bad = 0;
    for (int k = 0; k < x.n; k++) {
        char tmp[1024], *comp[MAX_COMP];
        snprintf(tmp, sizeof tmp, "%s", x.v[k]);
        int nc = 0;
        for (char *s = strtok(tmp, "."); s && nc < MAX_COMP; s = strtok(NULL, "."))
            comp[nc++] = s;
        if (cfg_schema_check_path(t, vehicle ? "vehicle" : "", comp, nc, why, sizeof why) != 0) {
            if (!bad++) /* once: the other matches say the same */
                cfg_errs_add(&l->errs, o->fpath, 0, 0, "'*' gives %s%s: %s",
                             vehicle ? "vehicle." : "", x.v[k], why);
            continue;
        }
        char full[1100];
        snprintf(full, sizeof full, "%s%s", vehicle ? "vehicle." : "", x.v[k]);
        if (record_applied(l, i, full, 1) == 0)
            apply_one(l, i, comp, nc, root, file_name);
    }
    for (int k = 0; k < x.n; k++)
        free(x.v[k]);
    free(x.v);
}

static void apply_overrides(loader *l, cfg_node *root, int vehicle, const char *file_name)
{
    if (!root || root->kind != CFG_MAP)
        return;
    for (int i = 0; i < l->n_ov; i++) {
        ovr *o = &l->ov[i];
        int t = o->target;
        /* OV_VEHICLE_PATH: comp is {"vehicle"}, the scenario's key */
        if (!(vehicle ? t == OV_VEHICLE : (t == OV_SCENARIO || t == OV_VEHICLE_PATH)))
            continue;
        if (o->wild) {
            apply_wild(l, i, root, file_name);
            continue;
        }
        char path[1024] = "";
        if (t == OV_VEHICLE)
            snprintf(path, sizeof path, "vehicle.");
        for (int c = 0; c < o->ncomp; c++)
            snprintf(path + strlen(path), sizeof path - strlen(path), "%s%s",
                     c && path[0] ? "." : "", o->comp[c]);
        if (record_applied(l, i, path, 0) == 0)
            apply_one(l, i, o->comp, o->ncomp, root, file_name);
    }
}

/* Every override that was applied must have reached the binder. */
static void check_overrides_used(loader *l)
{
    if (l->errs.n > 0)
        return; /* the load fails anyway; do not add noise */
    for (int i = 0; i < l->n_ov; i++)
        if (l->ov[i].target != OV_BAD && l->ov[i].val && !l->ov[i].val->bound)
            cfg_errs_add(&l->errs, l->ov[i].fval, 0, 0, "was not applied");
}

/* ---- one file -> tree --------------------------------------------------------- */
static int load_tree(loader *l, const char *path, int fi, int rank, const cfg_node *at,
                     const char *key, cfg_tree *t, base_chain *ch);

/* "a.yaml -> b.yaml -> a.yaml" for a cycle of base: files. */
static void chain_text(const base_chain *ch, int from, const char *last, char *buf, size_t n)
{
    buf[0] = '\0';
    for (int i = from; i < ch->n; i++)
        snprintf(buf + strlen(buf), n - strlen(buf), "%s -> ", ch->shown[i]);
    snprintf(buf + strlen(buf), n - strlen(buf), "%s", last);
}

/* The file's `base: OTHER`: load OTHER (relative to this file; it may have
 * a base of its own) and merge this file's keys onto it (mappings key by
 * key, anything else replaced). 0, or -1 (reported). */
static int resolve_base(loader *l, const char *path, int rank, cfg_tree *t, base_chain *ch)
{
    cfg_entry *e = cfg_map_find(t->root, "base");
    if (!e)
        return 0;
    cfg_node *v = e->val;
    char what[128];
    if (v->kind != CFG_SCALAR || cfg_scalar_is_null(v) || v->len == 0 ||
        memchr(v->text, '\0', v->len)) {
        cfg_node_describe(v, what, sizeof what);
        node_error(l, v,
                   "base: expected the path of the file this one starts from (e.g. base: "
                   "sedan.yaml), found %s",
                   what);
        return -1;
    }
    char res[1024], abs[1100], cyc[2048];
    if (cfg_path_resolve(path, v->text, 0, res, sizeof res) != 0) {
        node_error(l, v, "base: path too long");
        return -1;
    }
    abs_path(res, abs, sizeof abs);
    for (int i = 0; i < ch->n; i++)
        if (strcmp(ch->abs[i], abs) == 0) {
            chain_text(ch, i, ch->shown[i], cyc, sizeof cyc);
            node_error(l, v, "base: '%s' starts from itself: %s", v->text, cyc);
            return -1;
        }
    if (ch->n > MAX_BASE_DEPTH) {
        node_error(l, v, "base: more than %d files deep", MAX_BASE_DEPTH);
        return -1;
    }
    int bfi = cfg_errs_file(&l->errs, res, rank);
    cfg_tree bt;
    if (load_tree(l, res, bfi, rank, v, "base", &bt, ch) != 0)
        return -1;
    cfg_node *m = cfg_node_merge(bt.root, t->root, "base");
    cfg_tree_free(&bt);
    if (!m) {
        l->errs.oom = 1;
        return -1;
    }
    cfg_node_unref(t->root);
    t->root = m;
    return 0;
}

/* Read and parse path (and its base: files); errors under file index fi
 * (rank: its base files' sort order). at: the key that named the file (a
 * scenario's vehicle, a file's base; key: its name) where "cannot open" is
 * reported, or NULL for a file named on the command line. ch: the base:
 * files being loaded around this one (NULL: none). Returns 0 with a mapping
 * root, else -1. */
static int load_tree(loader *l, const char *path, int fi, int rank, const cfg_node *at,
                     const char *key, cfg_tree *t, base_chain *ch)
{
    memset(t, 0, sizeof *t);
    source s;
    int en;
    long long size;
    int r = read_source(path, &s, &en, &size);
    if (r != SRC_OK) {
        char abs[1100];
        abs_path(path, abs, sizeof abs);
        char why[256];
        /* whole-file problems are reported at 1:1, so that every error
         * about a file's contents reads FILE:LINE:COL: */
        if (r == SRC_TOO_LARGE) {
            cfg_errs_add(&l->errs, fi, 1, 1, "file too large (%lld bytes or more; at most %ld)",
                         size, CFG_MAX_FILE_BYTES);
            return -1;
        }
        if (r == SRC_NO_EMBEDDED)
            snprintf(why, sizeof why, "no such embedded file");
        else
            snprintf(why, sizeof why, "%s", strerror(en));
        if (at)
            node_error(l, at, "%s: cannot open '%.400s' (resolved to %s): %s", key, at->text,
                       abs, why);
        else if (r == SRC_READ)
            cfg_errs_add(&l->errs, fi, 0, 0, "cannot read: %s", why);
        else if (strcmp(abs, path) != 0)
            cfg_errs_add(&l->errs, fi, 0, 0, "cannot open (resolved to %s): %s", abs, why);
        else
            cfg_errs_add(&l->errs, fi, 0, 0, "cannot open: %s", why);
        return -1;
    }
    r = cfg_tree_parse(s.data, s.len, &l->errs, fi, -1, t);
    free(s.owned);
    if (r != 0)
        return -1;
    if (!t->root || cfg_scalar_is_null(t->root)) {
        cfg_tree_free(t);
        cfg_errs_add(&l->errs, fi, 1, 1, "empty document (expected a mapping)");
        return -1;
    }
    if (t->root->kind != CFG_MAP) {
        char what[128];
        cfg_node_describe(t->root, what, sizeof what);
        cfg_errs_add(&l->errs, fi, t->root->line, t->root->col,
                     "expected a mapping of keys at the top level, found %s", what);
        cfg_tree_free(t);
        return -1;
    }
    base_chain local;
    if (!ch) {
        local.n = 0;
        ch = &local;
    }
    abs_path(path, ch->abs[ch->n], sizeof ch->abs[ch->n]);
    ch->shown[ch->n++] = path;
    int r2 = resolve_base(l, path, rank, t, ch);
    ch->n--;
    if (r2 != 0)
        cfg_tree_free(t);
    return r2;
}

/* ---- parsed files kept across loads (vd_config_cache) ----------------------- */
/* A file's tree after its base: files are merged, as load_tree made it, and
 * the error files that load registered (its base files), so that a later
 * load that registers the same files in the same order finds every node's
 * file index (cfg_node.fi) naming the same file. */
#define CACHE_MAX 16
typedef struct cache_ent {
    char *path;
    int fi, rank, nfiles0; /* the file's index, its rank, files registered before it */
    int n_new;             /* files its load registered (indices nfiles0 + 1 ...) */
    char **new_names;
    int *new_ranks;
    cfg_node *root;
    int nodes;
} cache_ent;

struct vd_config_cache {
    cache_ent e[CACHE_MAX];
    int n;
};

vd_config_cache *vd_config_cache_new(void)
{
    return calloc(1, sizeof(vd_config_cache));
}

static void cache_ent_free(cache_ent *c)
{
    for (int i = 0; i < c->n_new; i++)
        free(c->new_names[i]);
    free(c->new_names);
    free(c->new_ranks);
    free(c->path);
    cfg_node_unref(c->root);
    memset(c, 0, sizeof *c);
}

void vd_config_cache_free(vd_config_cache *c)
{
    for (int i = 0; c && i < c->n; i++)
        cache_ent_free(&c->e[i]);
    free(c);
}

/* The binder marks what it reached (bound); a cached tree starts each load
 * unmarked, as a freshly parsed one does. */
static void clear_bound(cfg_node *n)
{
    n->bound = 0;
    for (int i = 0; i < n->n; i++) {
        if (n->e[i].key)
            clear_bound(n->e[i].key);
        clear_bound(n->e[i].val);
    }
}

/* Every node's file index is fi or one its load registered (lo..hi):
 * else the tree cannot be reused (its indices depend on earlier loads). */
static int fi_in(const cfg_node *n, int fi, int lo, int hi)
{
    if (n->ov >= 0 || (n->fi != fi && n->fi != -1 && (n->fi < lo || n->fi >= hi)))
        return 0;
    for (int i = 0; i < n->n; i++)
        if ((n->e[i].key && !fi_in(n->e[i].key, fi, lo, hi)) || !fi_in(n->e[i].val, fi, lo, hi))
            return 0;
    return 1;
}

/* A private top-level mapping over the cached one's entries: the overrides
 * change it, and unshare() copies each shared mapping below it on their
 * path (its refs are > 1), so the cached tree never changes. */
static cfg_node *copy_top(loader *l, cfg_node *n)
{
    cfg_entry tmp = {NULL, n, 0};
    n->refs++;
    cfg_node *c = unshare(l, &tmp);
    if (!c)
        cfg_node_unref(n);
    return c;
}

static cache_ent *cache_find(loader *l, const char *path, int fi, int rank)
{
    vd_config_cache *c = l->cache;
    for (int i = 0; c && i < c->n; i++) {
        cache_ent *e = &c->e[i];
        if (e->fi == fi && e->rank == rank && e->nfiles0 == l->errs.nfiles &&
            strcmp(e->path, path) == 0)
            return e;
    }
    return NULL;
}

/* Register the files e's load registered; 0 when each got its index back. */
static int cache_replay(loader *l, const cache_ent *e)
{
    for (int i = 0; i < e->n_new; i++)
        if (cfg_errs_file(&l->errs, e->new_names[i], e->new_ranks[i]) != e->nfiles0 + i)
            return -1;
    return 0;
}

/* Keep the tree load_tree just made (it registered files nfiles0 .. now);
 * 1 when kept (the cache holds a reference to its root). */
static int cache_store(loader *l, const char *path, int fi, int rank, int nfiles0, cfg_tree *t)
{
    vd_config_cache *c = l->cache;
    int hi = l->errs.nfiles;
    if (!c || c->n == CACHE_MAX || !fi_in(t->root, fi, nfiles0, hi))
        return 0;
    cache_ent *e = &c->e[c->n];
    e->n_new = hi - nfiles0;
    e->new_names = calloc((size_t)e->n_new + 1, sizeof *e->new_names);
    e->new_ranks = calloc((size_t)e->n_new + 1, sizeof *e->new_ranks);
    e->path = vd_strdup(path);
    int ok = e->new_names && e->new_ranks && e->path;
    for (int i = 0; ok && i < e->n_new; i++) {
        e->new_ranks[i] = l->errs.files[nfiles0 + i].rank;
        ok = (e->new_names[i] = vd_strdup(l->errs.files[nfiles0 + i].name)) != NULL;
    }
    if (!ok) {
        cache_ent_free(e);
        return 0;
    }
    e->fi = fi;
    e->rank = rank;
    e->nfiles0 = nfiles0;
    e->root = t->root;
    e->nodes = t->nodes;
    t->root->refs++;
    c->n++;
    return 1;
}

/* load_tree for a file named by the command line or the scenario, through
 * the cache when the loader has one: a file parsed by an earlier load with
 * the same files registered before it is not read again. The tree returned
 * is the caller's to change and free either way. */
static int load_top(loader *l, const char *path, int fi, int rank, const cfg_node *at,
                    const char *key, cfg_tree *t)
{
    memset(t, 0, sizeof *t);
    cache_ent *e = cache_find(l, path, fi, rank);
    if (e && cache_replay(l, e) == 0) {
        clear_bound(e->root);
        t->nodes = e->nodes;
        return (t->root = copy_top(l, e->root)) ? 0 : -1;
    }
    int nfiles0 = l->errs.nfiles;
    if (load_tree(l, path, fi, rank, at, key, t, NULL) != 0)
        return -1;
    if (e || !cache_store(l, path, fi, rank, nfiles0, t))
        return 0;
    cfg_node *c = copy_top(l, t->root);
    cfg_node_unref(t->root); /* the cache's reference stays */
    t->root = c;
    return c ? 0 : -1;
}

static void binder_init(cfg_binder *b, loader *l, int fi)
{
    memset(b, 0, sizeof *b);
    b->errs = &l->errs;
    b->file = fi;
    b->ovs.file_of_ov = l->file_of_ov;
    b->ovs.n = l->n_ov;
}

/* vd_vehicle_check's message names a key path: point at it in the tree. */
static void report_vehicle_check(cfg_binder *b, const cfg_node *root, const vd_error *e)
{
    const char *msg = e->msg;
    const char *colon = strstr(msg, ": ");
    char key[256] = "";
    if (colon && (size_t)(colon - msg) < sizeof key) {
        int ok = 1;
        for (const char *c = msg; c < colon; c++)
            if (!((*c >= 'a' && *c <= 'z') || (*c >= 'A' && *c <= 'Z') ||
                  (*c >= '0' && *c <= '9') || *c == '_' || *c == '.'))
                ok = 0;
        if (ok)
            snprintf(key, sizeof key, "%.*s", (int)(colon - msg), msg);
    }
    const char *k = key;
    if (strncmp(k, "vehicle.", 8) == 0)
        k += 8;
    const cfg_node *n = k[0] ? cfg_tree_lookup(root, k) : NULL;
    if (n)
        cfg_bind_error(b, n, "%s", msg);
    else /* a key that is not in the file: at the top-level mapping */
        cfg_bind_error(b, root, "%s", msg);
}

/* Load, override, bind and check the vehicle file at path (named at the
 * scenario's key at, or NULL). */
static void load_vehicle_file(loader *l, const char *path, int rank, const cfg_node *at,
                              vd_vehicle_params *veh)
{
    int fi = cfg_errs_file(&l->errs, path, rank);
    cfg_tree t;
    if (load_top(l, path, fi, rank, at, "vehicle", &t) != 0)
        return;
    apply_overrides(l, t.root, 1, path);
    cfg_binder b;
    binder_init(&b, l, fi);
    cfg_bind_vehicle(&b, t.root, veh);
    if (b.errors == 0) {
        vd_error e;
        memset(&e, 0, sizeof e);
        if (vd_vehicle_check(veh, &e) != VD_OK)
            report_vehicle_check(&b, t.root, &e);
    }
    if (l->keep) {
        l->veh_root = t.root;
        t.root = NULL;
    }
    cfg_tree_free(&t);
}

static vd_status finish(loader *l, vd_errlist *errs)
{
    check_overrides_used(l);
    int bad = l->errs.n > 0 || l->errs.dropped > 0 || l->errs.oom;
    vd_errlist tmp;
    cfg_errs_export(&l->errs, errs ? errs : &tmp);
    loader_free(l);
    return bad ? VD_ERR_INPUT : VD_OK;
}

/* The effective parameters into params after a load that kept its trees;
 * VD_ERR_INPUT when out of memory. */
static vd_status collect(loader *l, const vd_scenario *sc, const vd_vehicle_params *veh,
                         vd_param_list *params)
{
    cfg_prov pv = {&l->errs, l->file_of_ov, l->n_ov};
    if (sc)
        cfg_params_scenario(params, sc, l->sc_root, &pv);
    cfg_params_vehicle(params, veh, l->veh_root, &pv);
    if (params->oom) {
        cfg_errs_add(&l->errs, -1, 0, 0, "out of memory while listing the parameters");
        return VD_ERR_INPUT;
    }
    return VD_OK;
}

/* driver.sample_time and driver.delay as written must be whole numbers of
 * steps (the control law and the delay line count steps); the defaults
 * round (vd_driver_init). Marks which were written. */
static void check_driver_steps(cfg_binder *b, const cfg_node *root, vd_scenario *sc)
{
    const cfg_entry *d = root && root->kind == CFG_MAP ? cfg_map_find(root, "driver") : NULL;
    if (!d || d->val->kind != CFG_MAP)
        return;
    static const char *const name[2] = {"sample_time", "delay"};
    double v[2] = {sc->driver.sample_time, sc->driver.delay}, dt = sc->simulation.dt;
    int *given[2] = {&sc->driver.sample_time_given, &sc->driver.delay_given};
    for (int k = 0; k < 2; k++) {
        const cfg_entry *e = cfg_map_find(d->val, name[k]);
        if (!e)
            continue;
        *given[k] = 1;
        if (v[k] > 0.0 && !vd_whole_steps(v[k], dt))
            cfg_bind_error(b, e->val,
                           "driver.%s: %g s is not a whole number of steps of %g s (the law "
                           "counts steps)",
                           name[k], v[k], dt);
    }
}

/* ---- public ------------------------------------------------------------------ */
vd_status vd_config_load_cached(vd_config_cache *cache, const char *scenario_path,
                                const vd_override *ov, int n_ov, vd_scenario *sc,
                                vd_vehicle_params *veh, vd_param_list *params, vd_errlist *errs)
{
    loader l;
    memset(&l, 0, sizeof l);
    cfg_errs_init(&l.errs);
    l.keep = params != NULL;
    l.cache = cache;
    vd_scenario_defaults(sc);
    vd_vehicle_defaults(veh);
    const char *path = scenario_path ? scenario_path : "";
    int fi = cfg_errs_file(&l.errs, path, RANK_MAIN);
    prep_overrides(&l, ov, n_ov, 0);
    if (strlen(path) >= sizeof sc->path) {
        cfg_errs_add(&l.errs, fi, 0, 0, "path too long");
        return finish(&l, errs);
    }
    snprintf(sc->path, sizeof sc->path, "%s", path);
    cfg_tree t;
    if (load_top(&l, path, fi, RANK_MAIN, NULL, NULL, &t) != 0)
        return finish(&l, errs);
    apply_overrides(&l, t.root, 0, path);
    cfg_binder b;
    binder_init(&b, &l, fi);
    b.scenario_path = path;
    sc->vehicle_path[0] = '\0';
    cfg_bind_scenario(&b, t.root, sc);
    check_driver_steps(&b, t.root, sc);
    if (b.vehicle_node && sc->vehicle_path[0])
        load_vehicle_file(&l, sc->vehicle_path, RANK_VEHICLE, b.vehicle_node, veh);
    /* the effective parameters list what the run will use */
    for (int i = 0; i < veh->controllers.n; i++)
        vd_ctl_abs_block_values(veh, &veh->controllers.c[i]);
    if (l.errs.n == 0)
        cfg_check_ctl(&l.errs, sc, veh);
    if (l.keep) {
        l.sc_root = t.root;
        t.root = NULL;
    }
    cfg_tree_free(&t);
    check_overrides_used(&l);
    if (params && l.errs.n == 0 && !l.errs.oom)
        collect(&l, sc, veh, params);
    return finish(&l, errs);
}

vd_status vd_config_load_params(const char *scenario_path, const vd_override *ov, int n_ov,
                                vd_scenario *sc, vd_vehicle_params *veh, vd_param_list *params,
                                vd_errlist *errs)
{
    return vd_config_load_cached(NULL, scenario_path, ov, n_ov, sc, veh, params, errs);
}

vd_status vd_config_load(const char *scenario_path, const vd_override *ov, int n_ov,
                         vd_scenario *sc, vd_vehicle_params *veh, vd_errlist *errs)
{
    return vd_config_load_params(scenario_path, ov, n_ov, sc, veh, NULL, errs);
}

vd_status vd_config_load_vehicle_params(const char *path, const vd_override *ov, int n_ov,
                                        vd_vehicle_params *veh, vd_param_list *params,
                                        vd_errlist *errs)
{
    loader l;
    memset(&l, 0, sizeof l);
    cfg_errs_init(&l.errs);
    l.keep = params != NULL;
    vd_vehicle_defaults(veh);
    const char *p = path ? path : "";
    cfg_errs_file(&l.errs, p, RANK_MAIN);
    prep_overrides(&l, ov, n_ov, 1);
    load_vehicle_file(&l, p, RANK_MAIN, NULL, veh);
    check_overrides_used(&l);
    if (params && l.errs.n == 0 && !l.errs.oom)
        collect(&l, NULL, veh, params);
    return finish(&l, errs);
}

vd_status vd_config_load_vehicle(const char *path, const vd_override *ov, int n_ov,
                                 vd_vehicle_params *veh, vd_errlist *errs)
{
    return vd_config_load_vehicle_params(path, ov, n_ov, veh, NULL, errs);
}

vd_status vd_config_file_kind(const char *path, int *is_scenario, vd_errlist *errs)
{
    loader l;
    memset(&l, 0, sizeof l);
    cfg_errs_init(&l.errs);
    const char *p = path ? path : "";
    int fi = cfg_errs_file(&l.errs, p, RANK_MAIN);
    cfg_tree t;
    *is_scenario = 0;
    if (load_tree(&l, p, fi, RANK_MAIN, NULL, NULL, &t, NULL) != 0)
        return finish(&l, errs);
    /* after its base: files are merged in: a derived file may give only a
     * few keys */
    int scenario = cfg_map_find(t.root, "maneuver") || cfg_map_find(t.root, "vehicle");
    int vehicle = cfg_map_find(t.root, "mass") || cfg_map_find(t.root, "wheelbase");
    *is_scenario = scenario;
    if (scenario || vehicle) {
        /* the load that follows reports what else is wrong (once) */
        cfg_tree_free(&t);
        loader_free(&l);
        return VD_OK;
    }
    cfg_errs_add(&l.errs, fi, t.root->line, t.root->col,
                 "cannot tell whether this is a vehicle or a scenario file (no 'maneuver' or "
                 "'mass' key)");
    cfg_tree_free(&t);
    return finish(&l, errs);
}

vd_status vd_config_validate_file(const char *path, vd_errlist *errs)
{
    const char *p = path ? path : "";
    int scenario;
    if (vd_config_file_kind(p, &scenario, errs) != VD_OK)
        return VD_ERR_INPUT;
    /* the structs are large: keep them off the stack */
    vd_scenario *sc = scenario ? malloc(sizeof *sc) : NULL;
    vd_vehicle_params *veh = malloc(sizeof *veh);
    vd_status st;
    if (!veh || (scenario && !sc)) {
        if (errs) {
            memset(errs, 0, sizeof *errs);
            errs->n = 1;
            vd_error_set(&errs->e[0], VD_ERR_INPUT, p, 0, 0, "out of memory");
        }
        st = VD_ERR_INPUT;
    } else if (scenario) {
        st = vd_config_load(p, NULL, 0, sc, veh, errs);
        vd_scenario_free(sc); /* its tables (after a failed load too) */
    } else {
        st = vd_config_load_vehicle(p, NULL, 0, veh, errs);
    }
    free(sc);
    free(veh);
    return st;
}
