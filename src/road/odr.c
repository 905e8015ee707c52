/* vdtest — OpenDRIVE (.xodr 1.4-1.8) reader: libxml2's tree, walked for
 * what the road model uses (header, road, planView geometry, elevation,
 * superelevation, laneOffset, laneSection, lane width and material);
 * everything else is counted by element name for one summary note. An
 * element's line is libxml2's (xmlGetLineNo); the column is 1 (libxml2
 * keeps no element columns), a syntax error's is libxml2's own. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>
#include <libxml/tree.h>

#include "odr.h"

#define MAX_IGN 24

typedef struct prs {
    const char *name;
    vd_error *err;
    int failed;
    char ign[MAX_IGN][32]; /* ignored element names and their counts */
    int nign[MAX_IGN], ni, ign_more;
} prs;

static int is(const xmlNode *n, const char *name)
{
    return n->type == XML_ELEMENT_NODE && strcmp((const char *)n->name, name) == 0;
}

static int line_of(const xmlNode *n)
{
    long l = xmlGetLineNo(n);
    return l > 0 && l < 2147483647L ? (int)l : 0;
}

static int fail(prs *p, const xmlNode *n, const char *fmt, const char *a, const char *b)
{
    if (!p->failed) {
        char msg[600];
        snprintf(msg, sizeof msg, fmt, a, b);
        vd_error_set(p->err, VD_ERR_INPUT, p->name, n ? line_of(n) : 0, 1, "%s", msg);
    }
    p->failed = 1;
    return -1;
}

static void ignore(prs *p, const xmlNode *n)
{
    const char *nm = (const char *)n->name;
    for (int i = 0; i < p->ni; i++)
        if (strcmp(p->ign[i], nm) == 0) {
            p->nign[i]++;
            return;
        }
    if (p->ni == MAX_IGN) {
        p->ign_more++;
        return;
    }
    snprintf(p->ign[p->ni], sizeof p->ign[0], "%s", nm);
    p->nign[p->ni++] = 1;
}

/* attribute att of n as a number; optional (absent: def) unless req */
static int num(prs *p, const xmlNode *n, const char *att, int req, double def, double *out)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)att);
    if (!v) {
        *out = def;
        return req ? fail(p, n, "<%s>: attribute '%s' is missing", (const char *)n->name, att)
                   : 0;
    }
    char *end;
    errno = 0;
    double d = strtod((const char *)v, &end);
    while (*end == ' ' || *end == '\t' || *end == '\n' || *end == '\r')
        end++;
    int ok = end != (char *)v && *end == '\0' && isfinite(d) && errno != ERANGE;
    xmlFree(v);
    if (!ok)
        return fail(p, n, "<%s>: attribute '%s' is not a finite number", (const char *)n->name,
                    att);
    *out = d;
    return 0;
}

static void str(const xmlNode *n, const char *att, char *out, size_t size)
{
    xmlChar *v = xmlGetProp(n, (const xmlChar *)att);
    snprintf(out, size, "%s", v ? (const char *)v : "");
    xmlFree(v);
}

static int count(const xmlNode *n, const char *name)
{
    int c = 0;
    for (const xmlNode *k = n ? n->children : NULL; k; k = k->next)
        c += is(k, name);
    return c;
}

static const xmlNode *child(const xmlNode *n, const char *name)
{
    for (const xmlNode *k = n ? n->children : NULL; k; k = k->next)
        if (is(k, name))
            return k;
    return NULL;
}

static int by_s(const void *a, const void *b)
{
    double x = ((const odr_poly *)a)->s, y = ((const odr_poly *)b)->s;
    return x < y ? -1 : x > y;
}

/* the <name s|sOffset a b c d/> children of n into ps */
static int polys(prs *p, const xmlNode *n, const char *name, const char *sname, odr_polys *ps)
{
    int c = count(n, name);
    ps->n = 0;
    ps->p = c ? calloc((size_t)c, sizeof *ps->p) : NULL;
    if (c && !ps->p)
        return fail(p, n, "out of memory", "", "");
    for (const xmlNode *k = n ? n->children : NULL; k; k = k->next) {
        if (!is(k, name))
            continue;
        odr_poly *q = &ps->p[ps->n++];
        if (num(p, k, sname, 1, 0, &q->s) || num(p, k, "a", 0, 0, &q->a) ||
            num(p, k, "b", 0, 0, &q->b) || num(p, k, "c", 0, 0, &q->c) ||
            num(p, k, "d", 0, 0, &q->d))
            return -1;
    }
    if (ps->n > 1)
        qsort(ps->p, (size_t)ps->n, sizeof *ps->p, by_s); /* stable enough: equal s are rare */
    return 0;
}

/* ---- planView ---------------------------------------------------------------------- */
static int geo_kind(prs *p, const xmlNode *gn, odr_geo *g)
{
    for (const xmlNode *k = gn->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE)
            continue;
        if (is(k, "line")) {
            g->kind = ODR_LINE;
        } else if (is(k, "arc")) {
            g->kind = ODR_ARC;
            if (num(p, k, "curvature", 1, 0, &g->k0))
                return -1;
            g->k1 = g->k0;
        } else if (is(k, "spiral")) {
            g->kind = ODR_SPIRAL;
            if (num(p, k, "curvStart", 1, 0, &g->k0) || num(p, k, "curvEnd", 1, 0, &g->k1))
                return -1;
            if (!(g->len > 0.0))
                return fail(p, k,
                            "<spiral>: the record's length must be > 0 (a spiral of zero "
                            "length has no curvature rate)",
                            "", "");
        } else if (is(k, "poly3")) {
            static const char *const cn[] = {"a", "b", "c", "d"};
            g->kind = ODR_POLY3;
            for (int i = 0; i < 4; i++)
                if (num(p, k, cn[i], 1, 0, &g->c[i]))
                    return -1;
        } else if (is(k, "paramPoly3")) {
            static const char *const cn[] = {"aU", "bU", "cU", "dU", "aV", "bV", "cV", "dV"};
            g->kind = ODR_PPOLY3;
            for (int i = 0; i < 8; i++)
                if (num(p, k, cn[i], 1, 0, &g->c[i]))
                    return -1;
            char pr[32];
            str(k, "pRange", pr, sizeof pr);
            if (pr[0] && strcmp(pr, "arcLength") != 0 && strcmp(pr, "normalized") != 0)
                return fail(p, k, "<paramPoly3>: pRange '%s' is neither arcLength nor normalized",
                            pr, "");
            g->normalized = strcmp(pr, "normalized") == 0;
        } else {
            return fail(p, k,
                        "<geometry>: unsupported geometry <%s> (line, arc, spiral, poly3 "
                        "and paramPoly3 are)",
                        (const char *)k->name, "");
        }
        return 0;
    }
    return fail(p, gn, "<geometry>: no line, arc, spiral, poly3 or paramPoly3 in it", "", "");
}

static int plan_view(prs *p, const xmlNode *pv, odr_road *rd)
{
    int c = count(pv, "geometry");
    if (c == 0)
        return fail(p, pv ? pv : NULL, "road '%s': no planView geometry", rd->id, "");
    rd->geo = calloc((size_t)c, sizeof *rd->geo);
    if (!rd->geo)
        return fail(p, pv, "out of memory", "", "");
    for (const xmlNode *k = pv->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE)
            continue;
        if (!is(k, "geometry")) {
            ignore(p, k);
            continue;
        }
        odr_geo *g = &rd->geo[rd->ngeo++];
        g->line = line_of(k);
        if (num(p, k, "s", 1, 0, &g->s) || num(p, k, "x", 1, 0, &g->x) ||
            num(p, k, "y", 1, 0, &g->y) || num(p, k, "hdg", 1, 0, &g->hdg) ||
            num(p, k, "length", 1, 0, &g->len))
            return -1;
        if (!(g->len >= 0.0))
            return fail(p, k, "<geometry>: length must be >= 0", "", "");
        if (geo_kind(p, k, g))
            return -1;
        odr_geo_prepare(g);
        if (!(g->len > 0.0) && g->kind != ODR_LINE && g->kind != ODR_ARC)
            return fail(p, k, "<geometry>: length must be > 0", "", "");
    }
    return 0;
}

/* ---- lanes --------------------------------------------------------------------------- */
static int drivable_type(const char *t)
{
    static const char *const dr[] = {"driving",  "entry",          "exit",
                                     "onRamp",   "offRamp",        "connectingRamp",
                                     "slipLane", "bidirectional",  "onramp",
                                     "offramp",  "connectingramp", NULL};
    for (int i = 0; dr[i]; i++)
        if (strcmp(dr[i], t) == 0)
            return 1;
    return 0;
}

static int lane_link(prs *p, const xmlNode *k, int *has, int *id)
{
    double v;
    if (!k)
        return 0;
    if (num(p, k, "id", 1, 0, &v))
        return -1;
    if (v != floor(v) || fabs(v) > 1000)
        return fail(p, k, "<%s>: id must be a whole number", (const char *)k->name, "");
    *has = 1;
    *id = (int)v;
    return 0;
}

static int lane_links(prs *p, const xmlNode *lk, odr_lane *l)
{
    return lane_link(p, child(lk, "predecessor"), &l->has_pred, &l->pred) ||
                   lane_link(p, child(lk, "successor"), &l->has_succ, &l->succ)
               ? -1
               : 0;
}

static int lane(prs *p, const xmlNode *ln, odr_lane *l)
{
    double id;
    char type[64];
    l->line = line_of(ln);
    if (num(p, ln, "id", 1, 0, &id))
        return -1;
    if (id != floor(id) || fabs(id) > 1000)
        return fail(p, ln, "<lane>: id must be a whole number", "", "");
    l->id = (int)id;
    str(ln, "type", type, sizeof type);
    l->drivable = drivable_type(type);
    if (polys(p, ln, "width", "sOffset", &l->width))
        return -1;
    if (l->width.n == 0 && polys(p, ln, "border", "sOffset", &l->border))
        return -1;
    int nm = count(ln, "material");
    l->mat = nm ? calloc((size_t)nm, sizeof *l->mat) : NULL;
    if (lane_links(p, child(ln, "link"), l))
        return -1;
    for (const xmlNode *k = ln->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE || is(k, "width") || is(k, "link") ||
            (is(k, "border") && l->width.n == 0))
            continue; /* a border beside widths is not used: counted as ignored below */
        if (!is(k, "material")) {
            ignore(p, k);
            continue;
        }
        odr_material *m = &l->mat[l->nmat++];
        if (num(p, k, "sOffset", 0, 0, &m->s) || num(p, k, "friction", 1, 0, &m->friction))
            return -1;
        if (!(m->friction > 0.0 && m->friction <= 3.0))
            return fail(p, k, "<material>: friction must be in (0, 3]", "", "");
    }
    return 0;
}

static int section(prs *p, const xmlNode *sn, odr_section *sec)
{
    sec->line = line_of(sn);
    if (num(p, sn, "s", 1, 0, &sec->s))
        return -1;
    int c = 0;
    for (const xmlNode *side = sn->children; side; side = side->next)
        if (is(side, "left") || is(side, "right") || is(side, "center"))
            c += count(side, "lane");
    sec->lane = c ? calloc((size_t)c, sizeof *sec->lane) : NULL;
    for (const xmlNode *side = sn->children; side; side = side->next) {
        if (side->type != XML_ELEMENT_NODE)
            continue;
        if (!is(side, "left") && !is(side, "right") && !is(side, "center")) {
            ignore(p, side);
            continue;
        }
        for (const xmlNode *k = side->children; k; k = k->next) {
            if (k->type != XML_ELEMENT_NODE)
                continue;
            if (!is(k, "lane")) {
                ignore(p, k);
                continue;
            }
            if (lane(p, k, &sec->lane[sec->nlane++]))
                return -1;
        }
    }
    return 0;
}

static int lanes(prs *p, const xmlNode *ln, odr_road *rd)
{
    if (!ln)
        return fail(p, NULL, "road '%s': no <lanes>", rd->id, "");
    if (polys(p, ln, "laneOffset", "s", &rd->offset))
        return -1;
    int c = count(ln, "laneSection");
    if (c == 0)
        return fail(p, ln, "road '%s': no laneSection", rd->id, "");
    rd->sec = calloc((size_t)c, sizeof *rd->sec);
    if (!rd->sec)
        return fail(p, ln, "out of memory", "", "");
    for (const xmlNode *k = ln->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE || is(k, "laneOffset"))
            continue;
        if (!is(k, "laneSection")) {
            ignore(p, k);
            continue;
        }
        odr_section *sec = &rd->sec[rd->nsec++];
        if (section(p, k, sec))
            return -1;
        if (rd->nsec > 1 && !(sec->s >= rd->sec[rd->nsec - 2].s))
            return fail(p, k, "<laneSection>: s must not decrease", "", "");
    }
    return 0;
}

/* ---- road ---------------------------------------------------------------------------- */
static int profiles(prs *p, const xmlNode *rn, odr_road *rd)
{
    const xmlNode *ep = child(rn, "elevationProfile"), *lp = child(rn, "lateralProfile");
    if (polys(p, ep, "elevation", "s", &rd->elev) ||
        polys(p, lp, "superelevation", "s", &rd->super))
        return -1;
    for (const xmlNode *k = ep ? ep->children : NULL; k; k = k->next)
        if (k->type == XML_ELEMENT_NODE && !is(k, "elevation"))
            ignore(p, k);
    for (const xmlNode *k = lp ? lp->children : NULL; k; k = k->next)
        if (k->type == XML_ELEMENT_NODE && !is(k, "superelevation"))
            ignore(p, k); /* shape, crossfall (1.4) */
    return 0;
}

static int road_link(prs *p, const xmlNode *k, odr_link *lk)
{
    char t[64], c[64];
    if (!k)
        return 0;
    lk->line = line_of(k);
    str(k, "elementType", t, sizeof t);
    str(k, "elementId", lk->id, sizeof lk->id);
    str(k, "contactPoint", c, sizeof c);
    lk->kind = strcmp(t, "road") == 0 ? 1 : strcmp(t, "junction") == 0 ? 2 : 0;
    if (!lk->kind)
        return fail(p, k, "<%s>: elementType '%s' is neither road nor junction",
                    (const char *)k->name, t);
    lk->contact = strcmp(c, "start") == 0 ? 0 : strcmp(c, "end") == 0 ? 1 : -1;
    if (c[0] && lk->contact < 0)
        return fail(p, k, "<%s>: contactPoint '%s' is neither start nor end",
                    (const char *)k->name, c);
    return 0;
}

static int road(prs *p, const xmlNode *rn, odr_road *rd)
{
    rd->line = line_of(rn);
    str(rn, "id", rd->id, sizeof rd->id);
    str(rn, "junction", rd->junction, sizeof rd->junction);
    const xmlNode *lk = child(rn, "link");
    if (road_link(p, child(lk, "predecessor"), &rd->pred) ||
        road_link(p, child(lk, "successor"), &rd->succ))
        return -1;
    if (num(p, rn, "length", 1, 0, &rd->length))
        return -1;
    if (!(rd->length > 0.0))
        return fail(p, rn, "road '%s': length must be > 0", rd->id, "");
    for (const xmlNode *k = rn->children; k; k = k->next)
        if (k->type == XML_ELEMENT_NODE && !is(k, "planView") && !is(k, "lanes") &&
            !is(k, "elevationProfile") && !is(k, "lateralProfile") && !is(k, "link"))
            ignore(p, k);
    if (plan_view(p, child(rn, "planView"), rd) || profiles(p, rn, rd) ||
        lanes(p, child(rn, "lanes"), rd))
        return -1;
    return 0;
}

static int header(prs *p, const xmlNode *root)
{
    const xmlNode *h = child(root, "header");
    if (!h)
        return fail(p, root, "<OpenDRIVE>: no <header>", "", "");
    double ma, mi;
    if (num(p, h, "revMajor", 1, 0, &ma) || num(p, h, "revMinor", 1, 0, &mi))
        return -1;
    if (ma != 1.0 || mi < 4.0 || mi > 8.0) {
        char v[64];
        snprintf(v, sizeof v, "%g.%g", ma, mi);
        return fail(p, h, "<header>: OpenDRIVE %s is not supported (1.4 to 1.8 are)", v, "");
    }
    for (const xmlNode *k = h->children; k; k = k->next)
        if (k->type == XML_ELEMENT_NODE)
            ignore(p, k); /* geoReference, offset, userData */
    return 0;
}

static void note_ignored(const prs *p, char *notes, size_t nn)
{
    size_t o = 0;
    notes[0] = '\0';
    for (int i = 0; i < p->ni && o < nn; i++) {
        int w = snprintf(notes + o, nn - o, "%s%d <%s>", i ? ", " : "", p->nign[i], p->ign[i]);
        o += w > 0 ? (size_t)w : 0;
    }
    if (p->ign_more && o < nn)
        snprintf(notes + o, nn - o, " and %d more", p->ign_more);
}

static int walk(prs *p, const xmlNode *root, odr_file *f)
{
    if (!root || !is(root, "OpenDRIVE"))
        return fail(p, root, "not an OpenDRIVE file (the root element is not <OpenDRIVE>)", "",
                    "");
    if (header(p, root))
        return -1;
    int c = count(root, "road");
    if (c == 0)
        return fail(p, root, "<OpenDRIVE>: no <road>", "", "");
    f->road = calloc((size_t)c, sizeof *f->road);
    if (!f->road)
        return fail(p, root, "out of memory", "", "");
    for (const xmlNode *k = root->children; k; k = k->next) {
        if (k->type != XML_ELEMENT_NODE || is(k, "header"))
            continue;
        if (!is(k, "road")) {
            ignore(p, k); /* junction, controller, station, ... */
            continue;
        }
        if (road(p, k, &f->road[f->nroad++]))
            return -1;
    }
    return 0;
}

/* the file's bytes (read here: libxml2's own reading prints its I/O
 * warnings); NULL with err set */
static char *read_file(const char *name, size_t *len, vd_error *err)
{
    FILE *fp = fopen(name, "rb");
    char *buf = NULL;
    size_t n = 0, cap = 0;
    while (fp) {
        if (n == cap) {
            char *nb = cap < ((size_t)1 << 30) ? realloc(buf, cap ? 2 * cap : 65536) : NULL;
            if (!nb)
                break;
            buf = nb;
            cap = cap ? 2 * cap : 65536;
        }
        size_t r = fread(buf + n, 1, cap - n, fp);
        n += r;
        if (r == 0)
            break;
    }
    int e = errno;
    if (fp && !ferror(fp) && feof(fp)) {
        fclose(fp);
        *len = n;
        return buf;
    }
    if (fp)
        fclose(fp);
    free(buf);
    vd_error_set(err, VD_ERR_IO, name, 0, 0, "cannot read: %s", strerror(e ? e : EIO));
    return NULL;
}

vd_status odr_parse(const char *name, const char *data, size_t len, odr_file *f, vd_error *err,
                    char *notes, size_t nnotes)
{
    memset(f, 0, sizeof *f);
    if (!data) {
        char *own = read_file(name, &len, err);
        if (!own)
            return VD_ERR_IO;
        vd_status st = odr_parse(name, own, len, f, err, notes, nnotes);
        free(own);
        return st;
    }
    if (len > 2147483647u)
        return vd_error_set(err, VD_ERR_INPUT, name, 0, 0, "too large for an OpenDRIVE file");
    snprintf(f->name, sizeof f->name, "%s", name);
    notes[0] = '\0';
    xmlParserCtxtPtr ctx = xmlNewParserCtxt();
    if (!ctx) {
        return vd_error_set(err, VD_ERR_INTERNAL, name, 0, 0, "out of memory");
    }
    int opt = XML_PARSE_NONET | XML_PARSE_NOERROR | XML_PARSE_NOWARNING | XML_PARSE_HUGE;
    xmlDocPtr doc = xmlCtxtReadMemory(ctx, data, (int)len, name, NULL, opt);
    if (!doc) {
        const xmlError *e = xmlCtxtGetLastError(ctx);
        char msg[400];
        snprintf(msg, sizeof msg, "%s", e && e->message ? e->message : "cannot read");
        size_t l = strlen(msg);
        while (l && (msg[l - 1] == '\n' || msg[l - 1] == ' '))
            msg[--l] = '\0';
        int io = !e || e->domain == XML_FROM_IO || e->code == XML_IO_LOAD_ERROR;
        vd_status st = vd_error_set(err, io ? VD_ERR_IO : VD_ERR_INPUT, name, e ? e->line : 0,
                                    e && e->int2 > 0 ? e->int2 : 1, "%s%s",
                                    io ? "cannot read: " : "", msg);
        xmlFreeParserCtxt(ctx);
        return st;
    }
    prs p = {.name = name, .err = err};
    int r = walk(&p, xmlDocGetRootElement(doc), f);
    xmlFreeDoc(doc);
    xmlFreeParserCtxt(ctx);
    if (r == 0) {
        note_ignored(&p, notes, nnotes);
        return VD_OK;
    }
    odr_file_free(f);
    return VD_ERR_INPUT;
}

void odr_file_free(odr_file *f)
{
    for (int i = 0; i < f->nroad; i++) {
        odr_road *rd = &f->road[i];
        free(rd->geo);
        free(rd->elev.p);
        free(rd->super.p);
        free(rd->offset.p);
        for (int j = 0; j < rd->nsec; j++) {
            for (int k = 0; k < rd->sec[j].nlane; k++) {
                free(rd->sec[j].lane[k].width.p);
                free(rd->sec[j].lane[k].border.p);
                free(rd->sec[j].lane[k].mat);
            }
            free(rd->sec[j].lane);
        }
        free(rd->sec);
    }
    free(f->road);
    memset(f, 0, sizeof *f);
}
