/* vdtest — an OpenDRIVE road as vdtest drives it: the chosen lane's centre
 * as a chain of road.c segments, and the surface, edges and friction
 * around it.
 *
 * The driven line. The lane centre is the reference line moved along its
 * normal by d(s) = laneOffset(s) + the widths of the lanes between the
 * centre lane and the chosen one + half the chosen lane's width (+ left).
 * Where d is 0 (at both ends, at every metre and at every width, offset and
 * section break of the record) a line, arc or spiral record becomes one
 * segment of the same kind, length and curvatures: evaluated by road.c's
 * code exactly as a YAML centre line (the same course as YAML and as
 * OpenDRIVE gives the same numbers). Where d is constant over a line or
 * an arc, its parallel is exact: a line, or an arc of curvature
 * k / (1 - k d) and length L (1 - k d). Everywhere else (a spiral under an
 * offset lane, a varying offset; poly3 and paramPoly3) the lane centre is sampled from the exact geometry
 * (odr_geom.c) at nodes at most 1 m and 0.02 rad of turning apart (and at
 * every break of d), and each piece between nodes becomes a clothoid with
 * the exact lane length (8-point Gauss-Legendre of |dP/ds| =
 * sqrt((1 - k d)^2 + d'^2)), the start curvature from the centred
 * difference of the exact lane headings, and the end curvature that makes
 * the piece turn exactly by the exact heading change: the chain's heading
 * is exact at every node and its position within ~1e-6 m a piece.
 * Records are chained from the first record's stated start (road.c
 * chains them); a stated start off the previous record's end is counted
 * for the summary note, never jumped to.
 *
 * Stations. The trace's station is along the lane centre; each segment
 * maps its lane stations linearly onto the reference stations it covers
 * (exact for an exact record: equal lengths). The surface at lane station
 * s and offset r: reference station s_ref, lateral position t = d + r,
 * height elevation(s_ref) + t tan(superelevation(s_ref)), friction from
 * the material of the lane that holds t (the scenario's road.mu where
 * there is none). The edges are the outer borders of the outermost
 * drivable lanes on each side (none on a side: the centre lane), measured
 * from the lane centre. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <libxml/parser.h>

#include "odr.h"
#include "vdtest/util.h"

#define NODE_STEP 1.0  /* [m] */
#define NODE_TURN 0.02 /* [rad] */
#define TOL_POS 1e-6   /* record start against the previous record's end [m] */
#define TOL_HDG 1e-9   /* [rad] */
#define GAP_ERROR 0.1  /* beyond: the road is not continuous, an error [m] */

/* what a driven segment covers: reference stations rs -> re (decreasing
 * when the road is driven backwards) of road `road` (index in the file),
 * its lane, its direction (+1 along s, -1 against) */
typedef struct seg_map {
    double rs, re;
    int road, lane, dir;
} seg_map;

struct vd_road_ext {
    char name[1024], road[256];
    int key_lane; /* the lane asked for (the cache's key) */
    int lane;     /* while building: the lane on the road being added (then: the first's) */
    odr_file f;
    const odr_road *rd; /* while building: the road being added (then: the first) */
    int dir, ri;        /* while building: its direction and index */
    int nseg, cap;
    vd_road_segment *seg;
    double *ls;  /* lane station at each start (ls[nseg] = total) */
    seg_map *sm; /* [nseg] */
    double x0, y0, h0;
    struct vd_road_ext *next;
};

static vd_road_ext *cache;

/* ---- the lane centre's offset ------------------------------------------------------ */
/* d(s) of the lane and its derivative: halfway between its inner and
 * outer borders (the centre lane: laneOffset) */
static double lane_d(const odr_road *rd, int lane, double s, double *dd)
{
    const odr_section *sec = &rd->sec[odr_section_at(rd, s)];
    if (lane == 0)
        return odr_lane_outer(rd, sec, s, 0, dd);
    int sg = lane > 0 ? 1 : -1;
    double di, d_o, ti = odr_lane_outer(rd, sec, s, lane - sg, &di);
    double to = odr_lane_outer(rd, sec, s, lane, &d_o);
    *dd = 0.5 * (di + d_o);
    return 0.5 * (ti + to);
}

/* lateral position t of the outer border of lane id's side up to |id| */
static double border(const odr_road *rd, const odr_section *sec, double s, int upto)
{
    return odr_lane_outer(rd, sec, s, upto, NULL);
}

static int outer_drivable(const odr_section *sec, int sg)
{
    int best = 0;
    for (int i = 0; i < sec->nlane; i++) {
        int id = sec->lane[i].id;
        if (sec->lane[i].drivable && id * sg > best * sg)
            best = id;
    }
    return best;
}

/* ---- building the driven line -------------------------------------------------------- */
static int add_seg(vd_road_ext *e, vd_segment_type ty, double len, double k0, double k1,
                   double rs, double re)
{
    if (e->nseg + 1 >= e->cap) {
        int cap = e->cap ? 2 * e->cap : 256;
        vd_road_segment *s = realloc(e->seg, (size_t)cap * sizeof *s);
        if (s)
            e->seg = s;
        double *a = realloc(e->ls, (size_t)(cap + 1) * sizeof *a);
        if (a)
            e->ls = a;
        seg_map *m = realloc(e->sm, (size_t)cap * sizeof *m);
        if (m)
            e->sm = m;
        if (!s || !a || !m)
            return -1;
        e->cap = cap;
    }
    if (e->nseg == 0)
        e->ls[0] = 0.0;
    e->seg[e->nseg] = (vd_road_segment){ty, len, k0, k1};
    e->sm[e->nseg] = (seg_map){rs, re, e->ri, e->lane, e->dir};
    e->ls[e->nseg + 1] = e->ls[e->nseg] + len;
    e->nseg++;
    return 0;
}

static int add_break(double *b, int nb, int cap, double s, double lo, double hi)
{
    if (nb < cap && s > lo && s < hi)
        b[nb++] = s;
    return nb;
}

static int by_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* the breaks of d inside (lo, hi), sorted, with lo and hi at the ends */
static int breaks(const odr_road *rd, int lane, double lo, double hi, double *b, int cap)
{
    int nb = 0;
    b[nb++] = lo;
    for (int i = 0; i < rd->offset.n; i++)
        nb = add_break(b, nb, cap - 1, rd->offset.p[i].s, lo, hi);
    for (int i = 0; i < rd->nsec; i++) {
        const odr_section *sec = &rd->sec[i];
        nb = add_break(b, nb, cap - 1, sec->s, lo, hi);
        for (int j = 0; j < sec->nlane; j++) {
            const odr_lane *ln = &sec->lane[j];
            if (lane == 0 || ln->id * lane <= 0 || abs(ln->id) > abs(lane))
                continue;
            for (int q = 0; q < ln->width.n; q++)
                nb = add_break(b, nb, cap - 1, sec->s + ln->width.p[q].s, lo, hi);
            for (int q = 0; q < ln->border.n; q++)
                nb = add_break(b, nb, cap - 1, sec->s + ln->border.p[q].s, lo, hi);
        }
    }
    b[nb++] = hi;
    qsort(b + 1, (size_t)(nb - 2), sizeof *b, by_double);
    return nb;
}

static int d_zero(const odr_road *rd, int lane, const double *b, int nb)
{
    double dd;
    for (int i = 0; i + 1 < nb; i++) {
        int m = (int)ceil((b[i + 1] - b[i]) / NODE_STEP);
        for (int j = 0; j <= m; j++)
            if (lane_d(rd, lane, b[i] + (b[i + 1] - b[i]) * j / (m > 0 ? m : 1), &dd) != 0.0)
                return 0;
    }
    return 1;
}

/* |dP_ref/ds|: 1, but a poly3's or paramPoly3's true arc length is
 * scaled to its stated length (odr_geom.c) */
static double ref_speed(const odr_geo *g)
{
    return g->kind >= ODR_POLY3 && g->len > 0.0 && g->plen > 0.0 ? g->plen / g->len : 1.0;
}

/* d constant (value and zero slope) at every metre and break: *d0 */
static int d_const(const odr_road *rd, int lane, const double *b, int nb, double *d0)
{
    double dd;
    *d0 = lane_d(rd, lane, b[0], &dd);
    for (int i = 0; i + 1 < nb; i++) {
        int m = (int)ceil((b[i + 1] - b[i]) / NODE_STEP);
        for (int j = 0; j <= m; j++) {
            double s = b[i] + (b[i + 1] - b[i]) * j / (m > 0 ? m : 1);
            if (lane_d(rd, lane, s, &dd) != *d0 || dd != 0.0)
                return 0;
        }
    }
    return 1;
}

static double lane_heading(const odr_road *rd, const odr_geo *g, int lane, double s, double *k)
{
    double x, y, h, dd, d = lane_d(rd, lane, s, &dd);
    odr_geo_eval(g, s - g->s, &x, &y, &h, k);
    return h + atan2(dd, ref_speed(g) * (1.0 - *k * d));
}

static double lane_len(const odr_road *rd, const odr_geo *g, int lane, double a, double b)
{
    static const double gx[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                                 -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                                 0.7966664774136267,  0.9602898564975363};
    static const double gw[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                                 0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                                 0.2223810344533745, 0.1012285362903763};
    double m = 0.5 * (a + b), h = 0.5 * (b - a), sum = 0.0, f = ref_speed(g);
    for (int q = 0; q < 8; q++) {
        double s = m + h * gx[q], x, y, hd, k, dd, d = lane_d(rd, lane, s, &dd);
        odr_geo_eval(g, s - g->s, &x, &y, &hd, &k);
        sum += gw[q] * hypot(f * (1.0 - k * d), dd);
    }
    return h * sum;
}

static double max_turn_rate(const odr_geo *g)
{
    double a = fabs(g->k0), b = fabs(g->k1);
    if (g->kind == ODR_POLY3 || g->kind == ODR_PPOLY3) {
        double m = 0.0, x, y, h, k;
        for (int i = 0; i <= 64; i++) {
            odr_geo_eval(g, g->len * i / 64.0, &x, &y, &h, &k);
            m = fabs(k) > m ? fabs(k) : m;
        }
        return 2.0 * m;
    }
    return a > b ? a : b;
}

/* the nodes of record g between its breaks: count, into nd (cap) */
static int nodes(const odr_geo *g, const double *b, int nb, double *nd, int cap)
{
    double kr = max_turn_rate(g);
    int n = 0;
    for (int i = 0; i + 1 < nb; i++) {
        double L = b[i + 1] - b[i];
        int m = (int)ceil(L / NODE_STEP);
        int mt = (int)ceil(L * kr / NODE_TURN);
        m = mt > m ? mt : m;
        m = m < 1 ? 1 : m;
        for (int j = 0; j < m && n < cap - 1; j++)
            nd[n++] = b[i] + L * j / m;
    }
    nd[n++] = b[nb - 1];
    return n;
}

static int fit_record(vd_road_ext *e, const odr_geo *g, const double *nd, int n, vd_error *err)
{
    double *H = malloc(sizeof(double) * (size_t)(2 * n));
    if (!H)
        return vd_error_set(err, VD_ERR_INTERNAL, e->name, 0, 0, "out of memory"), -1;
    double *L = H + n, k;
    for (int j = 0; j < n; j++) {
        double dd, d = lane_d(e->rd, e->lane, nd[j], &dd);
        H[j] = lane_heading(e->rd, g, e->lane, nd[j], &k);
        if (!(1.0 - k * d > 0.0)) {
            free(H);
            vd_error_set(err, VD_ERR_INPUT, e->name, g->line, 1,
                         "road '%s': lane %d's centre (%.6g m from the reference line) lies "
                         "beyond the centre of curvature at s = %.6g m",
                         e->rd->id, e->lane, d, nd[j]);
            return -1;
        }
        if (j + 1 < n)
            L[j] = lane_len(e->rd, g, e->lane, nd[j], nd[j + 1]);
    }
    if (e->dir < 0) { /* driven backwards: the nodes from the end, headings turned */
        for (int j = 0; j < n / 2; j++) {
            double t = H[j];
            H[j] = H[n - 1 - j];
            H[n - 1 - j] = t;
        }
        for (int j = 0; j < (n - 1) / 2; j++) {
            double t = L[j];
            L[j] = L[n - 2 - j];
            L[n - 2 - j] = t;
        }
        for (int j = 0; j < n; j++)
            H[j] += VD_PI;
    }
    int rc = 0;
    for (int j = 0; j + 1 < n && rc == 0; j++) {
        double kj = j == 0 ? (H[1] - H[0]) / L[0] : (H[j + 1] - H[j - 1]) / (L[j - 1] + L[j]);
        double k1 = 2.0 * (H[j + 1] - H[j]) / L[j] - kj;
        int a = e->dir < 0 ? n - 1 - j : j, b = e->dir < 0 ? n - 2 - j : j + 1;
        if (L[j] > 0.0)
            rc = add_seg(e, VD_SEG_CLOTHOID, L[j], kj, k1, nd[a], nd[b]);
    }
    free(H);
    if (rc)
        vd_error_set(err, VD_ERR_INTERNAL, e->name, 0, 0, "out of memory");
    return rc;
}

static int record(vd_road_ext *e, const odr_geo *g, vd_error *err)
{
    enum { CAP = 4096 };
    static double b[CAP], nd[4 * CAP]; /* fork()ed workers: no threads share these */
    if (!(g->len > 0.0))
        return 0;
    int nb = breaks(e->rd, e->lane, g->s, g->s + g->len, b, CAP);
    if (g->kind <= ODR_SPIRAL && d_zero(e->rd, e->lane, b, nb)) {
        vd_segment_type ty = g->kind == ODR_LINE                    ? VD_SEG_LINE
                             : g->kind == ODR_ARC || g->k0 == g->k1 ? VD_SEG_ARC
                                                                    : VD_SEG_CLOTHOID;
        double k0 = g->kind == ODR_LINE ? 0.0 : g->k0, k1 = g->kind == ODR_LINE ? 0.0 : g->k1;
        if (ty == VD_SEG_ARC && k0 == 0.0)
            ty = VD_SEG_LINE;
        int fw = e->dir > 0; /* backwards: from the end, curvatures turned */
        if (add_seg(e, ty, g->len, fw ? k0 : -k1, fw ? k1 : -k0, fw ? g->s : g->s + g->len,
                    fw ? g->s + g->len : g->s))
            return vd_error_set(err, VD_ERR_INTERNAL, e->name, 0, 0, "out of memory"), -1;
        return 0;
    }
    double d0;
    if ((g->kind == ODR_LINE || g->kind == ODR_ARC) && d_const(e->rd, e->lane, b, nb, &d0)) {
        /* a line's or an arc's parallel at a constant offset: a line, or an
         * arc of curvature k / (1 - k d) and length L (1 - k d) */
        double k = g->kind == ODR_ARC ? g->k0 : 0.0, m = 1.0 - k * d0;
        if (!(m > 0.0))
            return vd_error_set(err, VD_ERR_INPUT, e->name, g->line, 1,
                                "road '%s': lane %d's centre (%.6g m from the reference line) "
                                "lies beyond the arc's centre of curvature",
                                e->rd->id, e->lane, d0),
                   -1;
        double kl = e->dir * k / m;
        int fw = e->dir > 0;
        if (add_seg(e, k != 0.0 ? VD_SEG_ARC : VD_SEG_LINE, g->len * m, kl, kl,
                    fw ? g->s : g->s + g->len, fw ? g->s + g->len : g->s))
            return vd_error_set(err, VD_ERR_INTERNAL, e->name, 0, 0, "out of memory"), -1;
        return 0;
    }
    int n = nodes(g, b, nb, nd, 4 * CAP);
    return fit_record(e, g, nd, n, err);
}

static int check_lane(const vd_road_ext *e, vd_error *err)
{
    for (int i = 0; i < e->rd->nsec; i++) {
        const odr_section *sec = &e->rd->sec[i];
        if (e->lane != 0 && !odr_lane_find(sec, e->lane)) {
            char ids[200] = "";
            size_t o = 0;
            for (int j = 0; j < sec->nlane && o < sizeof ids; j++)
                o += (size_t)snprintf(ids + o, sizeof ids - o, "%s%d", j ? ", " : "",
                                      sec->lane[j].id);
            vd_error_set(err, VD_ERR_INPUT, e->name, sec->line, 1,
                         "road '%s': lane %d does not exist in the laneSection at s = %.6g m "
                         "(its lanes: %s)",
                         e->rd->id, e->lane, sec->s, ids);
            return -1;
        }
    }
    return 0;
}

/* record starts against the previous records' ends: the note, or an error
 * beyond GAP_ERROR */
static int check_starts(const vd_road_ext *e, vd_error *err, char *note, size_t nn)
{
    const odr_road *rd = e->rd;
    int bad = 0, wl = 0;
    double wp = 0.0, wh = 0.0;
    for (int i = 1; i < rd->ngeo; i++) {
        const odr_geo *p = &rd->geo[i - 1], *g = &rd->geo[i];
        double x, y, h, k;
        odr_geo_eval(p, p->len, &x, &y, &h, &k);
        double gap = hypot(g->x - x, g->y - y), dh = remainder(g->hdg - h, 2.0 * VD_PI);
        if (gap > GAP_ERROR) {
            vd_error_set(err, VD_ERR_INPUT, e->name, g->line, 1,
                         "road '%s': this geometry starts %.6g m from the previous record's end "
                         "(the reference line must be continuous)",
                         rd->id, gap);
            return -1;
        }
        if (gap > TOL_POS || fabs(dh) > TOL_HDG) {
            bad++;
            if (gap > wp || fabs(dh) > wh)
                wl = g->line;
            wp = gap > wp ? gap : wp;
            wh = fabs(dh) > wh ? fabs(dh) : wh;
        }
    }
    if (bad)
        snprintf(note, nn,
                 "%.300s: road '%.64s': %d geometry records start off the previous record's end "
                 "by more than 1e-6 m / 1e-9 rad (worst %.3g m, %.3g rad, near line %d); the road "
                 "chains them from the first record's start",
                 e->name, rd->id, bad, wp, wh, wl);
    return 0;
}

static int pick_road(vd_road_ext *e, const char *road, vd_error *err)
{
    const odr_file *f = &e->f;
    for (int i = 0; i < f->nroad; i++)
        if ((road[0] == '\0' && f->nroad == 1) || strcmp(f->road[i].id, road) == 0) {
            e->rd = &f->road[i];
            return 0;
        }
    char ids[300] = "";
    size_t o = 0;
    for (int i = 0; i < f->nroad && o < sizeof ids; i++)
        o += (size_t)snprintf(ids + o, sizeof ids - o, "%s'%s'", i ? ", " : "", f->road[i].id);
    if (road[0] == '\0')
        vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                     "%s holds %d roads: say which (road: ID; one of %s)", e->name, f->nroad,
                     ids);
    else
        vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "%s has no road '%s' (its roads: %s)",
                     e->name, road, ids);
    return -1;
}

static void ext_free(vd_road_ext *e)
{
    odr_file_free(&e->f);
    free(e->seg);
    free(e->ls);
    free(e->sm);
    free(e);
}

static int find_road(const odr_file *f, const char *id)
{
    for (int i = 0; i < f->nroad; i++)
        if (strcmp(f->road[i].id, id) == 0)
            return i;
    return -1;
}

/* a road ri driven in direction dir on lane: its checks and segments */
static int add_road(vd_road_ext *e, int ri, int dir, int lane, vd_error *err, char *note,
                    size_t nn)
{
    e->ri = ri;
    e->rd = &e->f.road[ri];
    e->dir = dir;
    e->lane = lane;
    if (check_lane(e, err))
        return -1;
    char st[600] = "";
    if (check_starts(e, err, st, sizeof st))
        return -1;
    if (st[0]) {
        size_t o = strlen(note);
        snprintf(note + o, nn - o, "%s%s", o ? "\n" : "", st);
    }
    int n = e->rd->ngeo;
    for (int i = 0; i < n; i++)
        if (record(e, &e->rd->geo[dir > 0 ? i : n - 1 - i], err))
            return -1;
    return 0;
}

static int link_names(const odr_link *l, const odr_road *r)
{
    return l->kind == 1 && strcmp(l->id, r->id) == 0;
}

/* the direction of b entered from a (left in direction da): +1 at b's
 * start, -1 at its end; 0 (err set) when they are not linked */
static int next_dir(const vd_road_ext *e, const odr_road *a, int da, const odr_road *b,
                    vd_error *err)
{
    const odr_link *out = da > 0 ? &a->succ : &a->pred;
    if (out->kind == 1 && strcmp(out->id, b->id) == 0 && out->contact >= 0)
        return out->contact == 0 ? 1 : -1;
    int via = out->kind == 1 ? strcmp(out->id, b->id) == 0
                             : out->kind == 2 && strcmp(out->id, b->junction) == 0;
    if (via && link_names(&b->pred, a))
        return 1;
    if (via && link_names(&b->succ, a))
        return -1;
    vd_error_set(err, VD_ERR_INPUT, e->name, out->kind ? out->line : a->line, 1,
                 "route: road '%s' does not lead to road '%s' at its %s (its %s link: %s '%s'%s)",
                 a->id, b->id, da > 0 ? "end" : "start", da > 0 ? "successor" : "predecessor",
                 out->kind == 1   ? "road"
                 : out->kind == 2 ? "junction"
                                  : "none",
                 out->id,
                 out->kind == 2 ? ", of which it is no connecting road linked back" : "");
    return 0;
}

/* the lane on b continuing lane la of a: b's lane linked to it, else a's
 * lane's link, else the same side of the driver */
static int next_lane(const odr_road *a, int da, int la, const odr_road *b, int db)
{
    const odr_section *bs = &b->sec[db > 0 ? 0 : b->nsec - 1];
    for (int i = 0; i < bs->nlane; i++) {
        const odr_lane *l = &bs->lane[i];
        if (db > 0 ? l->has_pred && l->pred == la : l->has_succ && l->succ == la)
            return l->id;
    }
    const odr_section *as = &a->sec[da > 0 ? a->nsec - 1 : 0];
    const odr_lane *l = odr_lane_find(as, la);
    if (l && strcmp(a->succ.id, b->id) == 0 && da > 0 && l->has_succ)
        return l->succ;
    if (l && strcmp(a->pred.id, b->id) == 0 && da < 0 && l->has_pred)
        return l->pred;
    return la * da * db;
}

static int route(vd_road_ext *e, const char *ids, vd_error *err, char *note, size_t nn)
{
    char buf[256];
    snprintf(buf, sizeof buf, "%s", ids);
    int prev = -1, dir = 1, lane = e->lane;
    for (char *save = NULL, *id = strtok_r(buf, "\n", &save); id;
         id = strtok_r(NULL, "\n", &save)) {
        int ri = find_road(&e->f, id);
        if (ri < 0)
            return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "%s has no road '%s' (route)",
                                e->name, id),
                   -1;
        if (prev >= 0) {
            const odr_road *a = &e->f.road[prev], *b = &e->f.road[ri];
            int db = next_dir(e, a, dir, b, err);
            if (!db)
                return -1;
            lane = next_lane(a, dir, lane, b, db);
            dir = db;
        }
        if (add_road(e, ri, dir, lane, err, note, nn))
            return -1;
        prev = ri;
    }
    return 0;
}

static int build(vd_road_ext *e, const char *road, vd_error *err, char *note, size_t nn)
{
    int lane = e->lane;
    if (strchr(road, '\n')) {
        if (route(e, road, err, note, nn))
            return -1;
    } else if (pick_road(e, road, err) ||
               add_road(e, (int)(e->rd - e->f.road), 1, lane, err, note, nn)) {
        return -1;
    }
    e->ri = e->sm[0].road;
    e->rd = &e->f.road[e->ri];
    e->lane = lane;
    e->dir = 1;
    const odr_geo *g = &e->rd->geo[0];
    double k, dd, d = lane_d(e->rd, e->lane, g->s, &dd);
    e->h0 = lane_heading(e->rd, g, e->lane, g->s, &k);
    e->x0 = g->x - d * sin(g->hdg);
    e->y0 = g->y + d * cos(g->hdg);
    return 0;
}

vd_status vd_odr_load(const char *name, const char *data, size_t len, const char *road, int lane,
                      const vd_road_ext **out, vd_error *err, char *note, size_t nnote)
{
    note[0] = '\0';
    for (vd_road_ext *c = cache; c; c = c->next)
        if (strcmp(c->name, name) == 0 && strcmp(c->road, road) == 0 && c->key_lane == lane) {
            *out = c;
            return VD_OK;
        }
    vd_road_ext *e = calloc(1, sizeof *e);
    if (!e)
        return vd_error_set(err, VD_ERR_INTERNAL, name, 0, 0, "out of memory");
    snprintf(e->name, sizeof e->name, "%s", name);
    snprintf(e->road, sizeof e->road, "%s", road);
    e->lane = e->key_lane = lane;
    char ign[600];
    vd_status st = odr_parse(name, data, len, &e->f, err, ign, sizeof ign);
    if (st != VD_OK) {
        free(e);
        return st;
    }
    if (ign[0])
        snprintf(note, nnote, "%s: ignored (vdtest does not use them): %s", name, ign);
    if (build(e, road, err, note, nnote) != 0) {
        ext_free(e);
        return VD_ERR_INPUT;
    }
    e->next = cache;
    cache = e;
    *out = e;
    return VD_OK;
}

void vd_odr_release_all(void)
{
    while (cache) {
        vd_road_ext *n = cache->next;
        ext_free(cache);
        cache = n;
    }
    xmlCleanupParser();
}

/* ---- for road.c ------------------------------------------------------------------------ */
const vd_road_segment *odr_ext_segments(const vd_road_ext *e, int *n)
{
    *n = e->nseg;
    return e->seg;
}

void odr_ext_start(const vd_road_ext *e, double *x, double *y, double *h)
{
    *x = e->x0;
    *y = e->y0;
    *h = e->h0;
}

/* the segment at lane station s: its reference station (clamped to its
 * road), ds_ref / ds_lane, and its road, lane and direction */
typedef struct at {
    double sr, ratio;
    const odr_road *rd;
    int lane, dir;
} at;

static at locate_seg(const vd_road_ext *e, double s)
{
    int lo = 0, hi = e->nseg - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (e->ls[mid] <= s)
            lo = mid;
        else
            hi = mid - 1;
    }
    const seg_map *m = &e->sm[lo];
    double L = e->ls[lo + 1] - e->ls[lo];
    at a = {0.0, L > 0.0 ? (m->re - m->rs) / L : (double)m->dir, &e->f.road[m->road], m->lane,
            m->dir};
    double r = m->rs + (s - e->ls[lo]) * a.ratio;
    a.sr = r < 0.0 ? 0.0 : r > a.rd->length ? a.rd->length : r;
    return a;
}

static double ref_station(const vd_road_ext *e, double s, double *ratio)
{
    at a = locate_seg(e, s);
    *ratio = a.ratio;
    return a.sr;
}

static double friction(const odr_road *rd, double mu0, double s, double t)
{
    const odr_section *sec = &rd->sec[odr_section_at(rd, s)];
    double a = odr_polys_eval(&rd->offset, s, NULL);
    int sg = t >= a ? 1 : -1;
    for (int j = sg;; j += sg) {
        const odr_lane *ln = odr_lane_find(sec, j);
        if (!ln)
            return mu0;
        double edge = odr_lane_outer(rd, sec, s, j, NULL);
        if ((t - edge) * sg <= 0.0) {
            double m = mu0;
            for (int q = 0; q < ln->nmat; q++)
                if (ln->mat[q].s <= s - sec->s)
                    m = ln->mat[q].friction;
            return m;
        }
    }
}

void odr_ext_surface(const vd_road_ext *e, double mu0, double s, double r, double k, double c,
                     double sn, double *h, double n[3], double *mu)
{
    at a = locate_seg(e, s);
    double dd, d = lane_d(a.rd, a.lane, a.sr, &dd);
    double t = d + a.dir * r, dz0, z0 = odr_polys_eval(&a.rd->elev, a.sr, &dz0);
    double dth, th = odr_polys_eval(&a.rd->super, a.sr, &dth), ta = tan(th);
    double zr = a.dir * ta, zs = (dz0 + t * dth * (1.0 + ta * ta) + ta * dd) * a.ratio;
    double m = 1.0 - k * r;
    m = m > 1e-3 ? m : 1e-3;
    double q = zs / m;
    double gx = q * c - zr * sn, gy = q * sn + zr * c;
    double inv = 1.0 / sqrt(gx * gx + gy * gy + 1.0);
    *h = z0 + t * ta;
    n[0] = -gx * inv;
    n[1] = -gy * inv;
    n[2] = inv;
    *mu = friction(a.rd, mu0, a.sr, t);
}

void odr_ext_edges(const vd_road_ext *e, double s, double *left, double *right)
{
    at a = locate_seg(e, s);
    double dd, d = lane_d(a.rd, a.lane, a.sr, &dd);
    const odr_section *sec = &a.rd->sec[odr_section_at(a.rd, a.sr)];
    double tl = border(a.rd, sec, a.sr, outer_drivable(sec, 1)) - d;
    double tr = border(a.rd, sec, a.sr, outer_drivable(sec, -1)) - d;
    *left = a.dir > 0 ? tl : -tr;
    *right = a.dir > 0 ? tr : -tl;
}

void vd_road_ext_profile(const vd_road_ext *e, double s, double *z, double *superelevation,
                         double *width)
{
    at a = locate_seg(e, s);
    const odr_section *sec = &a.rd->sec[odr_section_at(a.rd, a.sr)];
    *z = odr_polys_eval(&a.rd->elev, a.sr, NULL);
    *superelevation = a.dir * odr_polys_eval(&a.rd->super, a.sr, NULL);
    if (a.lane != 0) {
        int sg = a.lane > 0 ? 1 : -1;
        *width = sg * (border(a.rd, sec, a.sr, a.lane) - border(a.rd, sec, a.sr, a.lane - sg));
        return;
    }
    *width = border(a.rd, sec, a.sr, outer_drivable(sec, 1)) -
             border(a.rd, sec, a.sr, outer_drivable(sec, -1));
}

double vd_road_ext_ref_station(const vd_road_ext *e, double s)
{
    double ratio;
    return ref_station(e, s, &ratio);
}

int vd_road_ext_reference(const vd_road_ext *e, double s, double *x, double *y, double *z,
                          double *h, double *k, double *superelevation, double *width)
{
    const odr_road *rd = e->rd;
    double sr = s < 0.0 ? 0.0 : s > rd->length ? rd->length : s;
    const odr_section *sec = &rd->sec[odr_section_at(rd, sr)];
    odr_ref_eval(rd, sr, x, y, h, k);
    *z = odr_polys_eval(&rd->elev, sr, NULL);
    *superelevation = odr_polys_eval(&rd->super, sr, NULL);
    *width = border(rd, sec, sr, outer_drivable(sec, 1)) -
             border(rd, sec, sr, outer_drivable(sec, -1));
    return e->lane == 0;
}

double vd_road_ext_length(const vd_road_ext *e)
{
    return e->rd->length;
}

double vd_road_ext_road_id(const vd_road_ext *e, double s)
{
    at a = locate_seg(e, s);
    char *end;
    double id = strtod(a.rd->id, &end);
    if (end != a.rd->id && *end == '\0' && isfinite(id))
        return id;
    return (double)(a.rd - e->f.road) + 1.0; /* a name, not a number: its place in the file */
}

int vd_road_ext_lane_border(const vd_road_ext *e, double s, int id, double *off)
{
    at a = locate_seg(e, s);
    const odr_section *sec = &a.rd->sec[odr_section_at(a.rd, a.sr)];
    /* the driven lane's id on this road (a route's later roads may run
     * against their s: ids and t change sign with the direction) */
    int lid = id * a.dir;
    if (lid != 0 && !odr_lane_find(sec, lid))
        return 0;
    double dd, d = lane_d(a.rd, a.lane, a.sr, &dd);
    *off = a.dir * (border(a.rd, sec, a.sr, lid) - d);
    return 1;
}
