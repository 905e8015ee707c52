/* vdtest — sweeps: an OpenSCENARIO 1.1-1.3 ParameterValueDistribution file
 * (.xosc) as the points of a sweep.
 *
 * Read with libxml2 (no network, no entity expansion, element lines kept);
 * checked strictly like every input: an element or attribute this file
 * cannot hold, a missing one, a number that is not one, an empty
 * distribution are errors at FILE:LINE:COL (libxml2 gives the line of an
 * element; the column is found in the text, at the element's '<' or at the
 * attribute's name).
 *
 * Deterministic: each DeterministicSingleParameterDistribution is one
 * dimension (DistributionSet: its Elements as written; DistributionRange:
 * lowerLimit + i stepWidth up to upperLimit, printed like a sweep file's
 * {from, to, step}), each ValueSetDistribution one dimension whose
 * parameters advance together (a sweep file's zip group); the points are
 * their Cartesian product, first distribution slowest. Stochastic:
 * numberOfTestRuns points, one dimension; each point draws every parameter
 * in document order from one generator seeded with randomSeed (rng.c),
 * up front, so the points do not depend on -j or on shards. */
#include <errno.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "vdtest/io.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"
#include "internal.h"

#define OSC_MAX_FILE_BYTES (16L * 1024L * 1024L)
#define OSC_MAX_TRIES 1000000 /* draws of a truncated normal before giving up */

enum { D_UNIFORM, D_NORMAL, D_HIST, D_SET };

/* A stochastic parameter's distribution, drawn after the whole file is read. */
typedef struct odist {
    int kind;
    double lo, hi; /* its Range (uniform; the normal's truncation) */
    int has_range;
    double mean, sd;
    int n, cap;        /* histogram bins or set elements */
    double *w;         /* their weights */
    double *blo, *bhi; /* the bins' ranges */
    char **vals;       /* the elements' values */
    double total;      /* sum of the weights */
    int line, col;     /* the distribution's element */
} odist;

typedef struct oload {
    cfg_errs *errs;
    int fi;
    const char *text;
    size_t len;
    size_t *line_off; /* offset of each line's first byte, line 1 at [0] */
    int n_lines;
    vd_osc *o;
    odist dist[VD_SWEEP_MAX_AXES];
    int oom;
} oload;

/* ---- positions ------------------------------------------------------------------ */

static int index_lines(oload *L)
{
    int cap = 1024;
    L->line_off = malloc((size_t)cap * sizeof *L->line_off);
    if (!L->line_off)
        return -1;
    L->line_off[0] = 0;
    L->n_lines = 1;
    for (size_t i = 0; i < L->len; i++) {
        if (L->text[i] != '\n')
            continue;
        if (L->n_lines == cap) {
            cap *= 2;
            size_t *nl = realloc(L->line_off, (size_t)cap * sizeof *nl);
            if (!nl)
                return -1;
            L->line_off = nl;
        }
        L->line_off[L->n_lines++] = i + 1;
    }
    return 0;
}

static void off_to_pos(const oload *L, size_t off, int *line, int *col)
{
    int lo = 0, hi = L->n_lines - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (L->line_off[mid] <= off)
            lo = mid;
        else
            hi = mid - 1;
    }
    *line = lo + 1;
    *col = (int)(off - L->line_off[lo]) + 1;
}

static int is_name_char(char c)
{
    return (c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') ||
           c == '_' || c == '-' || c == '.' || c == ':';
}

/* The next node after n in document order, NULL at the end. */
static const xmlNode *doc_next(const xmlNode *n)
{
    if (n->children && n->type == XML_ELEMENT_NODE)
        return n->children;
    for (; n; n = n->parent) {
        if (n->next)
            return n->next;
        if (!n->parent || n->parent->type != XML_ELEMENT_NODE)
            return NULL;
    }
    return NULL;
}

/* The offset of "<NAME" of element n; (size_t)-1 when not found. libxml2
 * gives the line where the start tag ends: the '<' is the last "<NAME" up
 * to that line's end but for the elements of that name that follow n and
 * end on the same line (several on one line), on that line or before (a
 * start tag over several lines). */
static size_t tag_offset(const oload *L, const xmlNode *n)
{
    long line = xmlGetLineNo(n);
    size_t nl = strlen((const char *)n->name);
    if (line < 1 || line > L->n_lines)
        return (size_t)-1;
    int skip = 0;
    for (const xmlNode *f = doc_next(n); f; f = doc_next(f)) {
        if (f->type != XML_ELEMENT_NODE)
            continue;
        if (xmlGetLineNo(f) != line)
            break;
        skip += strcmp((const char *)f->name, (const char *)n->name) == 0;
    }
    size_t b = line < L->n_lines ? L->line_off[line] : L->len;
    size_t a = line > 200 ? L->line_off[line - 200] : 0;
    for (size_t i = b; i-- > a;) {
        if (L->text[i] != '<' || i + 1 + nl > L->len)
            continue;
        if (memcmp(L->text + i + 1, n->name, nl) == 0 &&
            (i + 1 + nl == L->len || !is_name_char(L->text[i + 1 + nl])) && skip-- == 0)
            return i;
    }
    return (size_t)-1;
}

/* Where element n (attr NULL) or its attribute attr is written. */
static void node_pos(const oload *L, const xmlNode *n, const char *attr, int *line, int *col)
{
    long ln = n ? xmlGetLineNo(n) : 0;
    *line = ln > 0 ? (int)ln : 0;
    *col = *line ? 1 : 0;
    size_t t = n ? tag_offset(L, n) : (size_t)-1;
    if (t == (size_t)-1)
        return;
    off_to_pos(L, t, line, col);
    if (!attr)
        return;
    size_t al = strlen(attr);
    for (size_t i = t + 1; i + al < L->len && L->text[i] != '>'; i++) {
        if (memcmp(L->text + i, attr, al) != 0 || is_name_char(L->text[i - 1]))
            continue;
        size_t j = i + al;
        while (j < L->len && (L->text[j] == ' ' || L->text[j] == '\t' || L->text[j] == '\n' ||
                              L->text[j] == '\r'))
            j++;
        if (j < L->len && L->text[j] == '=') {
            off_to_pos(L, i, line, col);
            return;
        }
    }
}

static void oerr(oload *L, const xmlNode *n, const char *attr, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static void oerr(oload *L, const xmlNode *n, const char *attr, const char *fmt, ...)
{
    int line, col;
    node_pos(L, n, attr, &line, &col);
    va_list ap;
    va_start(ap, fmt);
    cfg_errs_vadd(L->errs, L->fi, line, col, fmt, ap);
    va_end(ap);
}

/* ---- elements and attributes ----------------------------------------------------- */

static const char *ename(const xmlNode *n)
{
    return (const char *)n->name;
}

static int is(const xmlNode *n, const char *name)
{
    return strcmp(ename(n), name) == 0;
}

/* The element children of n, text between them checked: only blanks. */
static xmlNode *next_el(oload *L, const xmlNode *parent, xmlNode *c)
{
    for (; c; c = c->next) {
        if (c->type == XML_ELEMENT_NODE)
            return c;
        if (c->type == XML_TEXT_NODE || c->type == XML_CDATA_SECTION_NODE) {
            for (const xmlChar *p = c->content; p && *p; p++)
                if (*p != ' ' && *p != '\t' && *p != '\n' && *p != '\r') {
                    int k = 0; /* the text up to its line's end, at most 40 bytes */
                    while (k < 40 && p[k] && p[k] != '\n' && p[k] != '\r')
                        k++;
                    oerr(L, parent, NULL, "<%s> holds text ('%.*s'); it takes only elements",
                         ename(parent), k, (const char *)p);
                    break;
                }
        }
    }
    return NULL;
}

static xmlNode *first_el(oload *L, const xmlNode *n)
{
    return next_el(L, n, n->children);
}

static xmlNode *after(oload *L, const xmlNode *parent, const xmlNode *c)
{
    return next_el(L, parent, c->next);
}

static const char *attr(const xmlNode *n, const char *name)
{
    for (const xmlAttr *a = n->properties; a; a = a->next)
        if (!a->ns && strcmp((const char *)a->name, name) == 0)
            return a->children && a->children->content ? (const char *)a->children->content : "";
    return NULL;
}

/* Every attribute of n (outside a namespace: xsi:... is the schema's) is
 * one of valid[0..nv); else an error naming it, with a "did you mean". */
static void check_attrs(oload *L, const xmlNode *n, const char *const *valid, int nv)
{
    for (const xmlAttr *a = n->properties; a; a = a->next) {
        if (a->ns)
            continue;
        const char *an = (const char *)a->name;
        int ok = 0;
        for (int i = 0; i < nv; i++)
            ok |= strcmp(an, valid[i]) == 0;
        if (ok)
            continue;
        char list[400];
        cfg_list_names(valid, nv, list, sizeof list);
        const char *s = nv ? cfg_suggest(an, valid, nv) : NULL;
        if (s)
            oerr(L, n, an, "<%s>: unknown attribute '%.80s' (did you mean '%s'?)", ename(n), an,
                 s);
        else
            oerr(L, n, an, "<%s>: unknown attribute '%.80s' (%s%s)", ename(n), an,
                 nv ? "it takes: " : "it takes none", list);
    }
}

static const char *req_attr(oload *L, const xmlNode *n, const char *name)
{
    const char *v = attr(n, name);
    if (!v)
        oerr(L, n, NULL, "<%s>: missing attribute '%s'", ename(n), name);
    return v;
}

/* An element where another was expected: an error naming what may be there. */
static void unexpected(oload *L, const xmlNode *c, const char *where, const char *const *valid,
                       int nv)
{
    char list[600];
    cfg_list_names(valid, nv, list, sizeof list);
    const char *s = cfg_suggest(ename(c), valid, nv);
    if (s)
        oerr(L, c, NULL, "unknown element <%.80s> in %s (did you mean <%s>?)", ename(c), where,
             s);
    else
        oerr(L, c, NULL, "unknown element <%.80s> in %s (it takes: %s)", ename(c), where, list);
}

/* The attribute as a number (XML blanks around it allowed); r gets its
 * decimals. 0, or -1 with an error (missing when required). */
static int num_attr(oload *L, const xmlNode *n, const char *name, int required, sweep_rnum *r)
{
    const char *v = required ? req_attr(L, n, name) : attr(n, name);
    if (!v)
        return -1;
    char buf[128];
    while (*v == ' ' || *v == '\t' || *v == '\n' || *v == '\r')
        v++;
    size_t l = strlen(v);
    while (l > 0 && (v[l - 1] == ' ' || v[l - 1] == '\t' || v[l - 1] == '\n' || v[l - 1] == '\r'))
        l--;
    if (l >= sizeof buf) {
        oerr(L, n, name, "<%s> %s: expected a number, found %zu characters", ename(n), name, l);
        return -1;
    }
    memcpy(buf, v, l);
    buf[l] = '\0';
    if (buf[0] == '$') {
        oerr(L, n, name,
             "<%s> %s=\"%s\": a parameter reference; a distribution's numbers must be "
             "written out",
             ename(n), name, buf);
        return -1;
    }
    if (l == 0 || sweep_scan_number(buf, r) != 0 || r->unit[0]) {
        oerr(L, n, name, "<%s> %s=\"%.60s\": expected a number (plain, in SI)", ename(n), name,
             buf);
        return -1;
    }
    return 0;
}

/* ---- parameters and their values ---------------------------------------------- */

static char *ostrdup(oload *L, const char *s)
{
    char *d = vd_strdup(s);
    if (!d)
        L->oom = 1;
    return d;
}

/* A new parameter named by attribute `aname` of n, on dimension dim; NULL
 * on an error (missing, named twice, too many). */
static vd_osc_param *new_param(oload *L, const xmlNode *n, const char *aname, int dim)
{
    const char *name = req_attr(L, n, aname);
    if (!name)
        return NULL;
    if (name[0] == '$') /* a reference written with its '$': the name is after it */
        name++;
    if (!name[0]) {
        oerr(L, n, aname, "<%s> %s: an empty parameter name", ename(n), aname);
        return NULL;
    }
    vd_osc *o = L->o;
    for (int i = 0; i < o->n_params; i++)
        if (strcmp(o->params[i].name, name) == 0) {
            oerr(L, n, aname, "parameter '%.80s' is distributed twice (first at line %d)", name,
                 o->params[i].line);
            return NULL;
        }
    if (o->n_params >= VD_SWEEP_MAX_AXES) {
        oerr(L, n, aname, "more than %d parameters", VD_SWEEP_MAX_AXES);
        return NULL;
    }
    vd_osc_param *p = &o->params[o->n_params];
    memset(p, 0, sizeof *p);
    if (!(p->name = ostrdup(L, name)))
        return NULL;
    o->n_params++;
    node_pos(L, n, aname, &p->line, &p->col);
    p->dim = dim;
    return p;
}

static int add_value(oload *L, vd_osc_param *p, int *cap, const char *text)
{
    if (p->n == *cap) {
        int nc = *cap ? 2 * *cap : 16;
        char **nv = realloc(p->values, (size_t)nc * sizeof *nv);
        if (!nv) {
            L->oom = 1;
            return -1;
        }
        p->values = nv;
        *cap = nc;
    }
    char *d = ostrdup(L, text);
    if (!d)
        return -1;
    p->values[p->n++] = d;
    return 0;
}

/* The next dimension, of n values (the product bounded). */
static int add_dim(oload *L, const xmlNode *at, long long n)
{
    vd_osc *o = L->o;
    if (o->n_dims >= VD_SWEEP_MAX_AXES) {
        oerr(L, at, NULL, "more than %d distributions", VD_SWEEP_MAX_AXES);
        return -1;
    }
    if (n < 1 || o->n_points * n > VD_SWEEP_MAX_POINTS) {
        oerr(L, at, NULL, "the distribution has more than %lld points", VD_SWEEP_MAX_POINTS);
        return -1;
    }
    o->dim_len[o->n_dims++] = (int)n;
    o->n_points *= n;
    return 0;
}

/* <Range lowerLimit upperLimit/>: lo <= hi. */
static int read_range(oload *L, const xmlNode *r, sweep_rnum *lo, sweep_rnum *hi)
{
    static const char *const keys[] = {"lowerLimit", "upperLimit"};
    check_attrs(L, r, keys, 2);
    int bad = num_attr(L, r, "lowerLimit", 1, lo);
    bad |= num_attr(L, r, "upperLimit", 1, hi);
    if (bad)
        return -1;
    if (lo->v > hi->v) {
        oerr(L, r, "upperLimit", "<Range>: upperLimit %g is below lowerLimit %g", hi->v, lo->v);
        return -1;
    }
    if (first_el(L, r))
        oerr(L, first_el(L, r), NULL, "<Range> takes no elements");
    return 0;
}

/* The single child element named `name` of n (an error for any other). */
static xmlNode *only_child(oload *L, const xmlNode *n, const char *name, int required)
{
    xmlNode *c = first_el(L, n), *got = NULL;
    for (; c; c = after(L, n, c)) {
        if (!is(c, name)) {
            char where[120];
            snprintf(where, sizeof where, "<%s>", ename(n));
            unexpected(L, c, where, &name, 1);
        } else if (got) {
            oerr(L, c, NULL, "<%s> takes one <%s> (the first at line %ld)", ename(n), name,
                 xmlGetLineNo(got));
        } else {
            got = c;
        }
    }
    if (!got && required)
        oerr(L, n, NULL, "<%s>: missing <%s>", ename(n), name);
    return got;
}

/* ---- deterministic ------------------------------------------------------------------- */

/* <DistributionSet><Element value="..."/>...: the values as written. */
static int read_dset(oload *L, vd_osc_param *p, const xmlNode *n)
{
    static const char *const ekeys[] = {"value"}, *const kids[] = {"Element"};
    check_attrs(L, n, NULL, 0);
    int cap = 0;
    for (xmlNode *c = first_el(L, n); c; c = after(L, n, c)) {
        if (!is(c, "Element")) {
            unexpected(L, c, "<DistributionSet>", kids, 1);
            continue;
        }
        check_attrs(L, c, ekeys, 1);
        const char *v = req_attr(L, c, "value");
        if (!v)
            continue;
        int line, col;
        node_pos(L, c, "value", &line, &col);
        if (p->n == 0)
            p->first_line = line, p->first_col = col;
        p->last_line = line;
        p->last_col = col;
        if (add_value(L, p, &cap, v) != 0)
            return -1;
    }
    if (p->n == 0) {
        oerr(L, n, NULL, "<DistributionSet> for '%s' holds no <Element>", p->name);
        return -1;
    }
    return 0;
}

/* <DistributionRange stepWidth><Range/>: lowerLimit + i stepWidth, i = 0, 1,
 * ..., up to upperLimit, printed with the decimals of lowerLimit and
 * stepWidth (as a sweep file's {from, to, step}). */
static int read_drange(oload *L, vd_osc_param *p, const xmlNode *n)
{
    static const char *const keys[] = {"stepWidth"};
    check_attrs(L, n, keys, 1);
    sweep_rnum step, lo, hi;
    int bad = num_attr(L, n, "stepWidth", 1, &step);
    if (!bad && !(step.v > 0)) {
        oerr(L, n, "stepWidth", "<DistributionRange> stepWidth=%g: must be > 0", step.v);
        bad = 1;
    }
    const xmlNode *r = only_child(L, n, "Range", 1);
    if (!r || read_range(L, r, &lo, &hi) != 0 || bad)
        return -1;
    double k = (hi.v - lo.v) / step.v;
    if (!(k < (double)VD_SWEEP_MAX_POINTS)) {
        oerr(L, n, "stepWidth", "<DistributionRange>: more than %lld values",
             VD_SWEEP_MAX_POINTS);
        return -1;
    }
    long long count = sweep_step_count(k);
    int dec = lo.decimals > step.decimals ? lo.decimals : step.decimals, cap = 0;
    for (long long i = 0; i < count; i++) {
        char text[512];
        if (sweep_step_text(text, sizeof text, lo.v, step.v, i, dec, "", 0) < 0) {
            oerr(L, n, NULL, "<DistributionRange>: value %lld cannot be printed", i);
            return -1;
        }
        if (add_value(L, p, &cap, text) != 0)
            return -1;
    }
    node_pos(L, r, "lowerLimit", &p->first_line, &p->first_col);
    node_pos(L, r, "upperLimit", &p->last_line, &p->last_col);
    return 0;
}

static void read_single(oload *L, const xmlNode *n)
{
    static const char *const keys[] = {"parameterName"};
    static const char *const kinds[] = {"DistributionSet", "DistributionRange",
                                        "UserDefinedDistribution"};
    check_attrs(L, n, keys, 1);
    vd_osc_param *p = new_param(L, n, "parameterName", L->o->n_dims);
    xmlNode *c = first_el(L, n);
    if (!c) {
        oerr(L, n, NULL, "<%s>: no distribution (DistributionSet or DistributionRange)",
             ename(n));
        return;
    }
    if (after(L, n, c))
        oerr(L, after(L, n, c), NULL, "<%s> takes one distribution", ename(n));
    if (is(c, "UserDefinedDistribution")) {
        oerr(L, c, NULL,
             "<UserDefinedDistribution>: not supported (its content is another "
             "tool's; write a DistributionSet)");
        return;
    }
    if (!is(c, "DistributionSet") && !is(c, "DistributionRange")) {
        unexpected(L, c, "<DeterministicSingleParameterDistribution>", kinds, 3);
        return;
    }
    if (!p)
        return;
    if ((is(c, "DistributionSet") ? read_dset(L, p, c) : read_drange(L, p, c)) == 0)
        add_dim(L, c, p->n);
}

/* One <ParameterValueSet>: its assignments in the order of the first set's
 * parameters (the first set defines them: first0..n_params). */
static int read_valueset(oload *L, const xmlNode *s, int first0, int is_first, int *caps)
{
    static const char *const keys[] = {"parameterRef", "value"};
    static const char *const kids[] = {"ParameterAssignment"};
    vd_osc *o = L->o;
    check_attrs(L, s, NULL, 0);
    int set_idx = is_first ? 0 : o->params[first0].n, bad = 0;
    int got[VD_SWEEP_MAX_AXES] = {0};
    for (xmlNode *a = first_el(L, s); a; a = after(L, s, a)) {
        if (!is(a, "ParameterAssignment")) {
            unexpected(L, a, "<ParameterValueSet>", kids, 1);
            bad = 1;
            continue;
        }
        check_attrs(L, a, keys, 2);
        const char *ref = req_attr(L, a, "parameterRef"), *v = req_attr(L, a, "value");
        if (!ref || !v) {
            bad = 1;
            continue;
        }
        const char *name = ref[0] == '$' ? ref + 1 : ref;
        int k = -1;
        for (int i = first0; i < o->n_params; i++)
            if (strcmp(o->params[i].name, name) == 0)
                k = i;
        if (k < 0 && is_first) {
            vd_osc_param *p = new_param(L, a, "parameterRef", o->n_dims);
            if (!p)
                return -1;
            k = o->n_params - 1;
        } else if (k < 0) {
            oerr(L, a, "parameterRef",
                 "'%.80s' is not assigned by the first ParameterValueSet (line %d): every set "
                 "assigns the same parameters",
                 name, o->params[first0].first_line);
            bad = 1;
            continue;
        } else if (got[k - first0]) {
            oerr(L, a, "parameterRef", "'%.80s' is assigned twice in one ParameterValueSet",
                 name);
            bad = 1;
            continue;
        }
        got[k - first0] = 1;
        vd_osc_param *p = &o->params[k];
        int line, col;
        node_pos(L, a, "value", &line, &col);
        if (set_idx == 0)
            p->first_line = line, p->first_col = col;
        p->last_line = line;
        p->last_col = col;
        if (add_value(L, p, &caps[k - first0], v) != 0)
            return -1;
    }
    for (int i = first0; i < o->n_params && !bad; i++)
        if (!got[i - first0]) {
            oerr(L, s, NULL,
                 "<ParameterValueSet> assigns no value to '%.80s' (the first set does)",
                 o->params[i].name);
            bad = 1;
        }
    if (is_first && o->n_params == first0) {
        oerr(L, s, NULL, "<ParameterValueSet> holds no <ParameterAssignment>");
        bad = 1;
    }
    return bad ? -1 : 0;
}

static void read_multi(oload *L, const xmlNode *n)
{
    check_attrs(L, n, NULL, 0);
    const xmlNode *vs = only_child(L, n, "ValueSetDistribution", 1);
    if (!vs)
        return;
    check_attrs(L, vs, NULL, 0);
    static const char *const kids[] = {"ParameterValueSet"};
    int first0 = L->o->n_params, n_sets = 0, bad = 0;
    int caps[VD_SWEEP_MAX_AXES] = {0};
    for (xmlNode *s = first_el(L, vs); s; s = after(L, vs, s)) {
        if (!is(s, "ParameterValueSet")) {
            unexpected(L, s, "<ValueSetDistribution>", kids, 1);
            bad = 1;
            continue;
        }
        if (read_valueset(L, s, first0, n_sets == 0, caps) != 0) {
            bad = 1;
            if (n_sets == 0)
                return;
        }
        n_sets++;
    }
    if (n_sets == 0) {
        oerr(L, vs, NULL, "<ValueSetDistribution> holds no <ParameterValueSet>");
        return;
    }
    if (!bad)
        add_dim(L, vs, n_sets);
}

static void read_deterministic(oload *L, const xmlNode *n)
{
    static const char *const kinds[] = {"DeterministicSingleParameterDistribution",
                                        "DeterministicMultiParameterDistribution"};
    check_attrs(L, n, NULL, 0);
    int any = 0;
    for (xmlNode *c = first_el(L, n); c; c = after(L, n, c)) {
        any = 1;
        if (is(c, kinds[0]))
            read_single(L, c);
        else if (is(c, kinds[1]))
            read_multi(L, c);
        else
            unexpected(L, c, "<Deterministic> (where a distribution is expected)", kinds, 2);
    }
    if (!any)
        oerr(L, n, NULL,
             "<Deterministic> holds no distribution (DeterministicSingleParameterDistribution "
             "or DeterministicMultiParameterDistribution): no points");
}

/* ---- stochastic ------------------------------------------------------------------ */

static int dist_grow(oload *L, odist *d)
{
    if (d->n < d->cap)
        return 0;
    int nc = d->cap ? 2 * d->cap : 8;
    double *w = realloc(d->w, (size_t)nc * sizeof *w);
    if (w)
        d->w = w;
    double *a = w ? realloc(d->blo, (size_t)nc * sizeof *a) : NULL;
    if (a)
        d->blo = a;
    double *b = a ? realloc(d->bhi, (size_t)nc * sizeof *b) : NULL;
    if (b)
        d->bhi = b;
    char **v = b ? realloc(d->vals, (size_t)nc * sizeof *v) : NULL;
    if (v)
        d->vals = v;
    if (!v) {
        L->oom = 1;
        return -1;
    }
    d->cap = nc;
    return 0;
}

/* A weight: a number >= 0. */
static int weight_attr(oload *L, const xmlNode *n, double *w)
{
    sweep_rnum r;
    if (num_attr(L, n, "weight", 1, &r) != 0)
        return -1;
    if (!(r.v >= 0)) {
        oerr(L, n, "weight", "<%s> weight=%g: must be >= 0", ename(n), r.v);
        return -1;
    }
    *w = r.v;
    return 0;
}

static int read_hist(oload *L, odist *d, const xmlNode *n)
{
    static const char *const kids[] = {"HistogramBin"}, *const keys[] = {"weight"};
    check_attrs(L, n, NULL, 0);
    int bad = 0;
    for (xmlNode *b = first_el(L, n); b; b = after(L, n, b)) {
        if (!is(b, "HistogramBin")) {
            unexpected(L, b, "<Histogram>", kids, 1);
            bad = 1;
            continue;
        }
        check_attrs(L, b, keys, 1);
        double w;
        sweep_rnum lo, hi;
        const xmlNode *r = only_child(L, b, "Range", 1);
        int wb = weight_attr(L, b, &w);
        if (wb || !r || read_range(L, r, &lo, &hi) != 0 || dist_grow(L, d) != 0) {
            bad = 1;
            continue;
        }
        d->w[d->n] = w;
        d->blo[d->n] = lo.v;
        d->bhi[d->n] = hi.v;
        d->vals[d->n++] = NULL;
        d->total += w;
    }
    if (!bad && d->n == 0)
        oerr(L, n, NULL, "<Histogram> holds no <HistogramBin>");
    else if (!bad && !(d->total > 0))
        oerr(L, n, NULL, "<Histogram>: the weights add up to 0");
    return bad || d->n == 0 || !(d->total > 0) ? -1 : 0;
}

static int read_pset(oload *L, odist *d, const xmlNode *n)
{
    static const char *const kids[] = {"Element"}, *const keys[] = {"value", "weight"};
    check_attrs(L, n, NULL, 0);
    int bad = 0;
    for (xmlNode *e = first_el(L, n); e; e = after(L, n, e)) {
        if (!is(e, "Element")) {
            unexpected(L, e, "<ProbabilityDistributionSet>", kids, 1);
            bad = 1;
            continue;
        }
        check_attrs(L, e, keys, 2);
        double w;
        const char *v = req_attr(L, e, "value");
        if (weight_attr(L, e, &w) != 0 || !v || dist_grow(L, d) != 0) {
            bad = 1;
            continue;
        }
        if (!(d->vals[d->n] = ostrdup(L, v)))
            return -1;
        d->w[d->n++] = w;
        d->total += w;
    }
    if (!bad && d->n == 0)
        oerr(L, n, NULL, "<ProbabilityDistributionSet> holds no <Element>");
    else if (!bad && !(d->total > 0))
        oerr(L, n, NULL, "<ProbabilityDistributionSet>: the weights add up to 0");
    return bad || d->n == 0 || !(d->total > 0) ? -1 : 0;
}

static int read_normal(oload *L, odist *d, const xmlNode *n)
{
    static const char *const keys[] = {"expectedValue", "variance"};
    check_attrs(L, n, keys, 2);
    sweep_rnum mean, var, lo, hi;
    int bad = num_attr(L, n, "expectedValue", 1, &mean);
    if (num_attr(L, n, "variance", 1, &var) != 0) {
        bad = 1;
    } else if (!(var.v >= 0)) {
        oerr(L, n, "variance", "<NormalDistribution> variance=%g: must be >= 0", var.v);
        bad = 1;
    }
    const xmlNode *r = only_child(L, n, "Range", 0);
    if (r && read_range(L, r, &lo, &hi) != 0)
        bad = 1;
    if (bad)
        return -1;
    d->mean = mean.v;
    d->sd = sqrt(var.v);
    if (r) {
        d->has_range = 1;
        d->lo = lo.v;
        d->hi = hi.v;
    }
    return 0;
}

static int read_uniform(oload *L, odist *d, const xmlNode *n)
{
    check_attrs(L, n, NULL, 0);
    sweep_rnum lo, hi;
    const xmlNode *r = only_child(L, n, "Range", 1);
    if (!r || read_range(L, r, &lo, &hi) != 0)
        return -1;
    d->lo = lo.v;
    d->hi = hi.v;
    d->has_range = 1;
    return 0;
}

static void read_sdist(oload *L, const xmlNode *n)
{
    static const char *const keys[] = {"parameterName"};
    static const char *const kinds[] = {"UniformDistribution", "NormalDistribution", "Histogram",
                                        "ProbabilityDistributionSet"};
    check_attrs(L, n, keys, 1);
    vd_osc_param *p = new_param(L, n, "parameterName", 0);
    xmlNode *c = first_el(L, n);
    if (!c) {
        oerr(L, n, NULL, "<StochasticDistribution>: no distribution (%s, %s, %s or %s)",
             kinds[0], kinds[1], kinds[2], kinds[3]);
        return;
    }
    if (after(L, n, c))
        oerr(L, after(L, n, c), NULL, "<StochasticDistribution> takes one distribution");
    int k = -1;
    for (int i = 0; i < 4; i++)
        if (is(c, kinds[i]))
            k = i;
    if (k < 0) {
        if (is(c, "PoissonDistribution") || is(c, "LogNormalDistribution") ||
            is(c, "UserDefinedDistribution"))
            oerr(L, c, NULL, "<%s>: not supported (vdtest draws %s, %s, %s and %s)", ename(c),
                 kinds[0], kinds[1], kinds[2], kinds[3]);
        else
            unexpected(L, c, "<StochasticDistribution> (where a distribution is expected)",
                       kinds, 4);
        return;
    }
    if (!p)
        return;
    odist *d = &L->dist[L->o->n_params - 1];
    d->kind = k;
    node_pos(L, c, NULL, &d->line, &d->col);
    p->first_line = p->last_line = d->line;
    p->first_col = p->last_col = d->col;
    static int (*const readers[])(oload *, odist *, const xmlNode *) = {read_uniform, read_normal,
                                                                        read_hist, read_pset};
    readers[k](L, d, c);
}

/* numberOfTestRuns: a whole number 1..10^6; randomSeed: a whole number
 * 0..2^53 (an xsd:double in the schema: exact in a double up to 2^53). */
static int read_runs(oload *L, const xmlNode *n)
{
    vd_osc *o = L->o;
    sweep_rnum r;
    int bad = 0;
    if (num_attr(L, n, "numberOfTestRuns", 1, &r) != 0) {
        bad = 1;
    } else if (!(r.v >= 1 && r.v <= (double)VD_SWEEP_MAX_POINTS && r.v == floor(r.v))) {
        oerr(L, n, "numberOfTestRuns",
             "<Stochastic> numberOfTestRuns=%g: expected a whole "
             "number from 1 to %lld",
             r.v, VD_SWEEP_MAX_POINTS);
        bad = 1;
    } else {
        o->n_runs = (long long)r.v;
    }
    if (!attr(n, "randomSeed"))
        return bad ? -1 : 0;
    if (num_attr(L, n, "randomSeed", 1, &r) != 0)
        return -1;
    if (!(r.v >= 0 && r.v <= 9007199254740992.0 && r.v == floor(r.v))) {
        oerr(L, n, "randomSeed",
             "<Stochastic> randomSeed=%g: expected a whole number from 0 to "
             "2^53",
             r.v);
        return -1;
    }
    o->seed = (uint64_t)r.v;
    o->has_seed = 1;
    return bad ? -1 : 0;
}

/* One value of distribution d. */
static int draw(oload *L, const odist *d, vd_sweep_rng *g, double *v, const char **text)
{
    *text = NULL;
    if (d->kind == D_UNIFORM) {
        *v = d->lo + vd_sweep_rng_uniform(g) * (d->hi - d->lo);
        return 0;
    }
    if (d->kind == D_NORMAL) {
        for (int t = 0; t < OSC_MAX_TRIES; t++) { /* truncated by rejection */
            *v = d->mean + d->sd * vd_sweep_rng_normal(g);
            if (!d->has_range || (*v >= d->lo && *v <= d->hi))
                return 0;
        }
        cfg_errs_add(L->errs, L->fi, d->line, d->col,
                     "<NormalDistribution>: no value inside its Range in %d draws (the Range "
                     "holds almost none of the distribution)",
                     OSC_MAX_TRIES);
        return -1;
    }
    /* a histogram bin or a set element, by weight */
    double u = vd_sweep_rng_uniform(g) * d->total, acc = 0;
    int k = d->n - 1;
    for (int i = 0; i < d->n; i++) {
        acc += d->w[i];
        if (u < acc && d->w[i] > 0) {
            k = i;
            break;
        }
    }
    while (d->w[k] <= 0) /* u rounded up to the total: the last bin of weight > 0 */
        k--;
    if (d->kind == D_SET) {
        *text = d->vals[k];
        return 0;
    }
    *v = d->blo[k] + vd_sweep_rng_uniform(g) * (d->bhi[k] - d->blo[k]);
    return 0;
}

/* Every run's values, in id order, every parameter in document order. */
static int generate(oload *L)
{
    vd_osc *o = L->o;
    vd_sweep_rng g;
    vd_sweep_rng_seed(&g, o->seed);
    int caps[VD_SWEEP_MAX_AXES] = {0};
    for (long long i = 0; i < o->n_runs; i++)
        for (int p = 0; p < o->n_params; p++) {
            double v = 0;
            const char *text;
            char buf[40];
            if (draw(L, &L->dist[p], &g, &v, &text) != 0)
                return -1;
            if (!text) {
                vd_fmt_shortest(buf, v);
                text = buf;
            }
            if (add_value(L, &o->params[p], &caps[p], text) != 0)
                return -1;
        }
    return 0;
}

static void read_stochastic(oload *L, const xmlNode *n)
{
    static const char *const keys[] = {"numberOfTestRuns", "randomSeed"};
    static const char *const kids[] = {"StochasticDistribution"};
    vd_osc *o = L->o;
    o->stochastic = 1;
    check_attrs(L, n, keys, 2);
    int before = L->errs->n;
    read_runs(L, n);
    int any = 0;
    for (xmlNode *c = first_el(L, n); c; c = after(L, n, c)) {
        any = 1;
        if (is(c, kids[0]))
            read_sdist(L, c);
        else
            unexpected(L, c, "<Stochastic> (where a distribution is expected)", kids, 1);
    }
    if (!any) {
        oerr(L, n, NULL, "<Stochastic> holds no <StochasticDistribution>: no points");
        return;
    }
    if (L->errs->n > before || L->oom || o->n_runs < 1)
        return;
    if (generate(L) == 0)
        add_dim(L, n, o->n_runs);
}

/* ---- the file ------------------------------------------------------------------------ */

static void read_header(oload *L, const xmlNode *n)
{
    vd_osc *o = L->o;
    o->header_line = (int)xmlGetLineNo(n);
    sweep_rnum maj, min;
    if (num_attr(L, n, "revMajor", 1, &maj) != 0 || num_attr(L, n, "revMinor", 1, &min) != 0)
        return;
    if (maj.v != 1 || !(min.v >= 1 && min.v <= 3) || min.v != floor(min.v)) {
        oerr(L, n, "revMinor",
             "<FileHeader>: OpenSCENARIO %g.%g; vdtest reads the parameter value "
             "distributions of 1.1 to 1.3",
             maj.v, min.v);
        return;
    }
    o->rev_minor = (int)min.v;
}

static void read_pvd(oload *L, const xmlNode *n)
{
    static const char *const kids[] = {"ScenarioFile", "Deterministic", "Stochastic"};
    static const char *const skeys[] = {"filepath"};
    vd_osc *o = L->o;
    check_attrs(L, n, NULL, 0);
    const xmlNode *dist = NULL;
    for (xmlNode *c = first_el(L, n); c; c = after(L, n, c)) {
        if (is(c, "ScenarioFile")) {
            check_attrs(L, c, skeys, 1);
            const char *f = req_attr(L, c, "filepath");
            if (f && !o->scenario_file) {
                o->scenario_file = ostrdup(L, f);
                o->scenario_line = (int)xmlGetLineNo(c);
            }
        } else if (is(c, "Deterministic") || is(c, "Stochastic")) {
            if (dist) {
                oerr(L, c, NULL,
                     "<ParameterValueDistribution> takes one distribution, Deterministic or "
                     "Stochastic (the first at line %ld)",
                     xmlGetLineNo(dist));
                continue;
            }
            dist = c;
            (is(c, "Deterministic") ? read_deterministic : read_stochastic)(L, c);
        } else {
            unexpected(L, c, "<ParameterValueDistribution>", kids, 3);
        }
    }
    if (!dist)
        oerr(L, n, NULL,
             "<ParameterValueDistribution> holds no distribution (a Deterministic or a "
             "Stochastic element): no points");
}

static void read_root(oload *L, const xmlNode *root)
{
    static const char *const kids[] = {"FileHeader", "ParameterValueDistribution"};
    static const char *const scenario[] = {"Storyboard",       "Entities",
                                           "RoadNetwork",      "ParameterDeclarations",
                                           "CatalogLocations", "Catalog"};
    if (!is(root, "OpenSCENARIO")) {
        oerr(L, root, NULL, "the root element is <%.80s>: not an OpenSCENARIO file", ename(root));
        return;
    }
    const xmlNode *hdr = NULL, *pvd = NULL;
    for (xmlNode *c = first_el(L, root); c; c = after(L, root, c)) {
        int k = is(c, kids[0]) ? 0 : is(c, kids[1]) ? 1 : -1;
        if (k >= 0 && (k ? pvd : hdr)) {
            oerr(L, c, NULL, "a second <%s>", kids[k]);
        } else if (k == 0) {
            read_header(L, hdr = c);
        } else if (k == 1) {
            read_pvd(L, pvd = c);
        } else {
            int scen = 0;
            for (int i = 0; i < 6; i++)
                scen |= is(c, scenario[i]);
            if (scen)
                oerr(L, c, NULL,
                     "<%s>: this is a scenario or a catalog, not a parameter value "
                     "distribution file (OpenSCENARIO/ParameterValueDistribution)",
                     ename(c));
            else
                unexpected(L, c, "<OpenSCENARIO>", kids, 2);
        }
    }
    if (!hdr)
        oerr(L, root, NULL, "<OpenSCENARIO>: missing <FileHeader>");
    if (!pvd)
        oerr(L, root, NULL,
             "<OpenSCENARIO> holds no <ParameterValueDistribution>: no distribution, no points");
}

void vd_osc_free(vd_osc *o)
{
    if (!o)
        return;
    for (int i = 0; i < o->n_params; i++) {
        for (int k = 0; k < o->params[i].n; k++)
            free(o->params[i].values[k]);
        free(o->params[i].values);
        free(o->params[i].name);
    }
    free(o->path);
    free(o->scenario_file);
    memset(o, 0, sizeof *o);
}

static void free_dists(oload *L)
{
    for (int i = 0; i < VD_SWEEP_MAX_AXES; i++) {
        odist *d = &L->dist[i];
        for (int k = 0; k < d->n; k++)
            free(d->vals[k]);
        free(d->vals);
        free(d->w);
        free(d->blo);
        free(d->bhi);
    }
    free(L->line_off);
}

/* libxml2's message for a file that is not well-formed, at its position. */
static void xml_error(oload *L, xmlParserCtxtPtr ctxt)
{
    const xmlError *e = ctxt ? xmlCtxtGetLastError(ctxt) : NULL;
    char msg[400];
    snprintf(msg, sizeof msg, "%s", e && e->message ? e->message : "not well-formed XML");
    size_t l = strlen(msg);
    while (l > 0 && (msg[l - 1] == '\n' || msg[l - 1] == ' '))
        msg[--l] = '\0';
    int line = e && e->line > 0 ? e->line : 1, col = e && e->int2 > 0 ? e->int2 : 1;
    cfg_errs_add(L->errs, L->fi, line, col, "not well-formed XML: %s", msg);
}

int vd_osc_parse(const char *data, size_t len, const char *path, vd_osc *o, cfg_errs *errs,
                 int fi)
{
    memset(o, 0, sizeof *o);
    oload L;
    memset(&L, 0, sizeof L);
    L.errs = errs;
    L.fi = fi;
    L.text = data;
    L.len = len;
    L.o = o;
    o->n_points = 1;
    int before = errs->n;
    o->path = ostrdup(&L, path);
    if (index_lines(&L) != 0 || len > (size_t)INT_MAX) {
        errs->oom = 1;
        free_dists(&L);
        vd_osc_free(o);
        return -1;
    }
    xmlParserCtxtPtr ctxt = xmlNewParserCtxt();
    xmlDocPtr doc = ctxt ? xmlCtxtReadMemory(ctxt, data, (int)len, path, NULL,
                                             XML_PARSE_NONET | XML_PARSE_NOERROR |
                                                 XML_PARSE_NOWARNING | XML_PARSE_BIG_LINES)
                         : NULL;
    if (!doc)
        xml_error(&L, ctxt);
    else if (!xmlDocGetRootElement(doc))
        cfg_errs_add(errs, fi, 1, 1, "no root element (expected <OpenSCENARIO>)");
    else
        read_root(&L, xmlDocGetRootElement(doc));
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctxt);
    xmlCleanupParser();
    free_dists(&L);
    if (L.oom)
        errs->oom = 1;
    if (errs->n > before || L.oom || errs->dropped) {
        vd_osc_free(o);
        return -1;
    }
    return 0;
}

vd_status vd_osc_load(const char *path, vd_osc *o, vd_errlist *errs)
{
    memset(o, 0, sizeof *o);
    memset(errs, 0, sizeof *errs);
    vd_file f;
    vd_read_result r = vd_read_file(path, (size_t)OSC_MAX_FILE_BYTES, &f);
    if (r != VD_READ_OK) {
        errs->n = 1;
        vd_error_set(&errs->e[0], VD_ERR_INPUT, path, 0, 0, "%s",
                     r == VD_READ_TOO_LARGE ? "file too large (at most 16 MiB)"
                                            : strerror(f.err_no));
        return VD_ERR_INPUT;
    }
    cfg_errs ce;
    cfg_errs_init(&ce);
    int fi = cfg_errs_file(&ce, path, 0);
    int rc = vd_osc_parse(f.data, f.len, path, o, &ce, fi);
    free(f.data);
    int oom = ce.oom && ce.n == 0;
    if (rc != 0)
        cfg_errs_export(&ce, errs);
    cfg_errs_free(&ce);
    return rc == 0 ? VD_OK : oom ? VD_ERR_INTERNAL : VD_ERR_INPUT;
}
