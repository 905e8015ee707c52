/* vdtest — the road: centre line (lines, arcs, clothoids), the track system
 * (station s, offset r), the surface (grade, crossfall, bumps) and friction
 * zones. See road.h for the contract.
 *
 * Geometry. Within a segment the curvature is linear in arc length u:
 * kappa(u) = k0 + dk u, heading h(u) = h0 + k0 u + dk u^2 / 2, position =
 * start + integral of (cos h, sin h). Lines and arcs are closed form (an arc
 * by its chord: length 2 sin(k u / 2) / k, direction h0 + k u / 2).
 * A clothoid is evaluated from the nearest of its knots (exact poses every
 * dstep metres, made at init) by the Taylor series of
 * y(t) = exp(i (a t + b t^2)): y' = i (a + 2 b t) y gives the three-term
 * recurrence (n + 1) y[n+1] = i (a y[n] + 2 b y[n-1]); summed it is the
 * tangent, integrated term by term the position. The knots are spaced so
 * that the phase varies by less than KNOT_PHASE within half a spacing,
 * where 10-14 terms reach 1e-18; no trig in the series. Longer stretches
 * (init, or a road with more clothoid than VD_ROAD_MAX_KNOTS covers) are
 * marched in chunks of at most SERIES_MAX rad.
 *
 * Projection (x, y) -> (s, r). From the hinted segment: lines in closed
 * form, arcs by the angle around their centre, clothoids by Newton on the
 * tangent condition g(u) = (P - C(u)).T(u) = 0 inside a bracket
 * (g >= 0 at the start, <= 0 at the end; bisection when a step leaves it).
 * A segment whose bracket fails says "before" or "after" and the walk moves
 * on (turning back at a joint means the joint is the foot); before the
 * first and after the last segment the line goes on straight. The answer is
 * the nearest point of the whole centre line when its distance is below the
 * segment's clearance (from init: the turning and curvature of the segment
 * and its neighbours, the separation of bounding circles of the others);
 * otherwise every segment whose circle comes nearer is searched (the
 * "scan"). A moving point costs one segment: O(1), no allocation.
 *
 * Surface. z = grade s + crossfall r + bumps (raised cosine in s and r).
 * dP/ds = T (1 - kappa r), dP/dr = N, so the inertial gradient is
 * T z_s / (1 - kappa r) + N z_r and the normal normalise(-grad z, 1). */
#include <math.h>
#include <stddef.h>
#include <string.h>

#include "vdtest/road.h"

#define PI 3.14159265358979323846
#define K_LINE 0
#define K_ARC 1
#define K_CLO 2
#define ARC_MIN_K 1e-6   /* |kappa| below: an arc is evaluated as a clothoid (no far centre) */
#define KNOT_PHASE 0.2   /* bound of |a d| + |2 b d^2| at half a knot spacing [rad] */
#define SERIES_MAX 0.6   /* beyond: march in chunks of at most CHUNK */
#define CHUNK 0.5
#define NEWTON_TOL 1e-10 /* station step at convergence [m] */
#define NEWTON_MAX 60
#define BIG 1e150        /* "no bound": squares stay finite */

enum { IN = 0, BEFORE = -1, AFTER = 1 };

/* A point of the centre line, the nearest found so far to P. */
typedef struct foot {
    double s, u;  /* station; local station in its segment */
    double x, y;  /* position */
    double c, sn; /* unit tangent */
    double k;     /* curvature */
    double d2;    /* squared distance to P */
    int seg;      /* segment (continuations: 0 or n - 1) */
    int ok;       /* 0: Newton hit its iteration bound */
} foot;

/* ---- clothoid integrals ------------------------------------------------------- */
#define SERIES_TERMS 46
static const double inv_n[SERIES_TERMS + 2] = {
    0.0,        1.0,        1.0 / 2,  1.0 / 3,  1.0 / 4,  1.0 / 5,  1.0 / 6,  1.0 / 7,
    1.0 / 8,    1.0 / 9,    1.0 / 10, 1.0 / 11, 1.0 / 12, 1.0 / 13, 1.0 / 14, 1.0 / 15,
    1.0 / 16,   1.0 / 17,   1.0 / 18, 1.0 / 19, 1.0 / 20, 1.0 / 21, 1.0 / 22, 1.0 / 23,
    1.0 / 24,   1.0 / 25,   1.0 / 26, 1.0 / 27, 1.0 / 28, 1.0 / 29, 1.0 / 30, 1.0 / 31,
    1.0 / 32,   1.0 / 33,   1.0 / 34, 1.0 / 35, 1.0 / 36, 1.0 / 37, 1.0 / 38, 1.0 / 39,
    1.0 / 40,   1.0 / 41,   1.0 / 42, 1.0 / 43, 1.0 / 44, 1.0 / 45, 1.0 / 46, 1.0 / 47};

/* F = integral_0^d exp(i (a t + b t^2)) dt and E = exp(i (a d + b d^2)) for
 * |a d| + |2 b d^2| <= SERIES_MAX. Y[n] = y[n] d^n: Y[0] = 1, Y[1] = i A,
 * (n + 1) Y[n+1] = i (A Y[n] + B Y[n-1]) with A = a d, B = 2 b d^2;
 * E = sum Y[n], F = d sum Y[n] / (n + 1). */
static void series(double a, double b, double d, double *fr, double *fi, double *er,
                   double *ei)
{
    double A = a * d, B = 2.0 * b * d * d;
    double pr = 1.0, pi = 0.0, cr = 0.0, ci = A;
    double sr = 1.0, si = A, ir = 1.0, ii = 0.5 * A;
    for (int n = 1; n < SERIES_TERMS; n++) {
        double tr = A * cr + B * pr, ti = A * ci + B * pi;
        double nr = -ti * inv_n[n + 1], ni = tr * inv_n[n + 1];
        sr += nr;
        si += ni;
        ir += nr * inv_n[n + 2];
        ii += ni * inv_n[n + 2];
        pr = cr;
        pi = ci;
        cr = nr;
        ci = ni;
        if (fabs(cr) + fabs(ci) + fabs(pr) + fabs(pi) < 1e-18)
            break;
    }
    *er = sr;
    *ei = si;
    *fr = d * ir;
    *fi = d * ii;
}

/* The same for any d: chunks of at most CHUNK rad, each started from the
 * exact phase (cos/sin) so nothing drifts. */
static void clo_int(double a, double b, double d, double *fr, double *fi, double *er,
                    double *ei)
{
    double w = (fabs(a) + 2.0 * fabs(b * d)) * fabs(d) + 2.0 * fabs(b) * d * d;
    if (!(w > SERIES_MAX)) {
        series(a, b, d, fr, fi, er, ei);
        return;
    }
    double qd = ceil(w / CHUNK);
    long q = qd < 1e8 ? (long)qd : 100000000L;
    double h = d / (double)q, Fr = 0.0, Fi = 0.0;
    for (long j = 0; j < q; j++) {
        double t = (double)j * h, ph = t * (a + b * t);
        double c = cos(ph), s = sin(ph), f1, f2, e1, e2;
        series(a + 2.0 * b * t, b, h, &f1, &f2, &e1, &e2);
        Fr += c * f1 - s * f2;
        Fi += s * f1 + c * f2;
    }
    double ph = d * (a + b * d);
    *fr = Fr;
    *fi = Fi;
    *er = cos(ph);
    *ei = sin(ph);
}

/* ---- evaluation along a segment -------------------------------------------------- */
static double knot_u(const vd_road_seg *g, int j)
{
    return j == g->nknot - 1 ? g->len : (double)j * g->dstep;
}

/* Clothoid segment i at local station u (clamped to the segment). */
static void clo_eval(const vd_road *r, int i, double u, double *x, double *y, double *c,
                     double *sn)
{
    const vd_road_seg *g = &r->seg[i];
    double uc = u >= 0.0 ? (u <= g->len ? u : g->len) : 0.0; /* NaN -> 0 */
    int j = (int)(uc / g->dstep + 0.5);
    if (j > g->nknot - 1)
        j = g->nknot - 1;
    double uj = knot_u(g, j), d = u - uj;
    const vd_road_knot *k = &r->knot[g->knot0 + j];
    double fr, fi, er, ei;
    clo_int(g->k0 + g->dk * uj, 0.5 * g->dk, d, &fr, &fi, &er, &ei);
    *x = k->x + k->c * fr - k->sn * fi;
    *y = k->y + k->sn * fr + k->c * fi;
    *c = k->c * er - k->sn * ei;
    *sn = k->sn * er + k->c * ei;
}

/* Segment i at local station u: position, tangent, curvature. */
static void seg_eval(const vd_road *r, int i, double u, double *x, double *y, double *c,
                     double *sn, double *k)
{
    const vd_road_seg *g = &r->seg[i];
    switch (g->kind) {
    case K_LINE:
        *x = r->x0[i] + u * g->c;
        *y = r->y0[i] + u * g->sn;
        *c = g->c;
        *sn = g->sn;
        *k = 0.0;
        return;
    case K_ARC: {
        double hm = 0.5 * g->k0 * u, sh = sin(hm), chh = cos(hm);
        double chord = hm != 0.0 ? sh / (0.5 * g->k0) : u;
        double mc = g->c * chh - g->sn * sh, ms = g->sn * chh + g->c * sh; /* h0 + hm */
        double c2 = chh * chh - sh * sh, s2 = 2.0 * sh * chh;               /* 2 hm */
        *x = r->x0[i] + chord * mc;
        *y = r->y0[i] + chord * ms;
        *c = g->c * c2 - g->sn * s2;
        *sn = g->sn * c2 + g->c * s2;
        *k = g->k0;
        return;
    }
    default:
        clo_eval(r, i, u, x, y, c, sn);
        *k = g->k0 + g->dk * u;
        return;
    }
}

static void set_foot(foot *f, const vd_road *r, int i, double u, double x, double y, double c,
                     double sn, double k, double px, double py)
{
    f->s = r->s0[i] + u;
    f->u = u;
    f->x = x;
    f->y = y;
    f->c = c;
    f->sn = sn;
    f->k = k;
    f->d2 = (px - x) * (px - x) + (py - y) * (py - y);
    f->seg = i;
    f->ok = 1;
}

/* Pose at the start (end = 0) or end (1) of segment i. */
static void seg_end_foot(const vd_road *r, int i, int end, double px, double py, foot *f)
{
    const vd_road_seg *g = &r->seg[i];
    int e = i + end;
    double k = end ? g->k0 + g->dk * g->len : g->k0;
    set_foot(f, r, i, end ? g->len : 0.0, r->x0[e], r->y0[e], r->seg[e].c, r->seg[e].sn, k, px,
             py);
}

/* ---- projection onto one segment ------------------------------------------------ */
/* Newton on g(u) = (P - C).T in [lo, hi], g(lo) >= 0 >= g(hi). */
static void clo_root(const vd_road *r, int i, double px, double py, double lo, double hi,
                     double glo, double ghi, foot *f)
{
    const vd_road_seg *g = &r->seg[i];
    double u = glo - ghi > 0.0 ? lo + (hi - lo) * (glo / (glo - ghi)) : 0.5 * (lo + hi);
    if (!(u >= lo && u <= hi))
        u = 0.5 * (lo + hi);
    for (int it = 0;; it++) {
        double x, y, c, sn;
        clo_eval(r, i, u, &x, &y, &c, &sn);
        double k = g->k0 + g->dk * u;
        double dx = px - x, dy = py - y;
        double gg = dx * c + dy * sn, off = dy * c - dx * sn;
        if (gg > 0.0)
            lo = u;
        else
            hi = u;
        double den = 1.0 - k * off; /* -g'(u) */
        double un = den > 1e-9 ? u + gg / den : 0.5 * (lo + hi);
        if (!(un >= lo && un <= hi))
            un = 0.5 * (lo + hi);
        int done = fabs(un - u) < NEWTON_TOL;
        if (done || it == NEWTON_MAX) {
            set_foot(f, r, i, u, x, y, c, sn, k, px, py);
            f->ok = done;
            return;
        }
        u = un;
    }
}

static double g_at(double px, double py, double x, double y, double c, double sn)
{
    return (px - x) * c + (py - y) * sn;
}

static void consider(foot *best, const foot *f)
{
    if (f->d2 < best->d2)
        *best = *f;
}

static int arc_local(const vd_road *r, int i, double px, double py, foot *f)
{
    const vd_road_seg *g = &r->seg[i];
    double k = g->k0, ak = fabs(k);
    double vx = px - g->cx, vy = py - g->cy;
    double ax = r->x0[i] - g->cx, ay = r->y0[i] - g->cy;
    double phi = atan2(ax * vy - ay * vx, ax * vx + ay * vy);
    double u = phi / k, per = 2.0 * PI / ak;
    if (u < 0.0)
        u += per;
    if (!(u <= g->len))
        return u - g->len < per - u ? AFTER : BEFORE;
    double rho = sqrt(vx * vx + vy * vy), ux, uy;
    if (rho > 0.0) {
        ux = vx / rho;
        uy = vy / rho;
    } else { /* the centre: every point is nearest; take the start */
        ux = ax * ak;
        uy = ay * ak;
        u = 0.0;
    }
    double sg = k > 0.0 ? 1.0 : -1.0; /* N = -sg (ux, uy), T = (N_y, -N_x) */
    set_foot(f, r, i, u, g->cx + ux / ak, g->cy + uy / ak, -sg * uy, sg * ux, k, px, py);
    return IN;
}

/* The nearest point of segment i itself (ends included), if nearer than
 * best. */
static void seg_nearest(const vd_road *r, int i, double px, double py, foot *best)
{
    const vd_road_seg *g = &r->seg[i];
    foot f;
    switch (g->kind) {
    case K_LINE: {
        double u = g_at(px, py, r->x0[i], r->y0[i], g->c, g->sn);
        u = u > 0.0 ? (u < g->len ? u : g->len) : 0.0;
        set_foot(&f, r, i, u, r->x0[i] + u * g->c, r->y0[i] + u * g->sn, g->c, g->sn, 0.0, px,
                 py);
        consider(best, &f);
        return;
    }
    case K_ARC:
        if (arc_local(r, i, px, py, &f) == IN) {
            consider(best, &f);
            return;
        }
        seg_end_foot(r, i, 0, px, py, &f);
        consider(best, &f);
        seg_end_foot(r, i, 1, px, py, &f);
        consider(best, &f);
        return;
    default:
        break;
    }
    /* clothoid: piece by piece between knots; a piece lies within its
     * length of its first knot */
    double gprev = 0.0;
    for (int j = 0; j + 1 < g->nknot; j++) {
        const vd_road_knot *ka = &r->knot[g->knot0 + j], *kb = ka + 1;
        double ua = knot_u(g, j), ub = knot_u(g, j + 1);
        double ga = j ? gprev : g_at(px, py, ka->x, ka->y, ka->c, ka->sn);
        double gb = g_at(px, py, kb->x, kb->y, kb->c, kb->sn);
        gprev = gb;
        double dx = px - ka->x, dy = py - ka->y, lb = sqrt(dx * dx + dy * dy) - (ub - ua);
        if (lb > 0.0 && lb * lb >= best->d2)
            continue;
        if (ga >= 0.0 && gb <= 0.0) {
            clo_root(r, i, px, py, ua, ub, ga, gb, &f);
        } else {
            set_foot(&f, r, i, ua, ka->x, ka->y, ka->c, ka->sn, g->k0 + g->dk * ua, px, py);
            consider(best, &f);
            set_foot(&f, r, i, ub, kb->x, kb->y, kb->c, kb->sn, g->k0 + g->dk * ub, px, py);
        }
        consider(best, &f);
    }
}

/* The foot on segment i if it lies inside, else which way to go. */
static int seg_local(const vd_road *r, int i, double px, double py, foot *f)
{
    const vd_road_seg *g = &r->seg[i];
    if (g->kind == K_LINE) {
        double u = g_at(px, py, r->x0[i], r->y0[i], g->c, g->sn);
        if (u < 0.0)
            return BEFORE;
        if (u > g->len)
            return AFTER;
        set_foot(f, r, i, u, r->x0[i] + u * g->c, r->y0[i] + u * g->sn, g->c, g->sn, 0.0, px,
                 py);
        return IN;
    }
    if (g->kind == K_ARC)
        return arc_local(r, i, px, py, f);
    const vd_road_seg *ge = &r->seg[i + 1];
    double ga = g_at(px, py, r->x0[i], r->y0[i], g->c, g->sn);
    double gb = g_at(px, py, r->x0[i + 1], r->y0[i + 1], ge->c, ge->sn);
    if (ga < 0.0 && gb > 0.0) { /* both ends point outwards: search the segment */
        f->d2 = BIG * BIG;
        seg_nearest(r, i, px, py, f);
        return f->u <= 0.0 ? BEFORE : f->u >= g->len ? AFTER : IN;
    }
    if (ga < 0.0)
        return BEFORE;
    if (gb > 0.0)
        return AFTER;
    /* the bracket: bisect over the knots for the sign change of g */
    int lo = 0, hi = g->nknot - 1;
    double glo = ga, ghi = gb;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        const vd_road_knot *km = &r->knot[g->knot0 + mid];
        double gm = g_at(px, py, km->x, km->y, km->c, km->sn);
        if (gm >= 0.0) {
            lo = mid;
            glo = gm;
        } else {
            hi = mid;
            ghi = gm;
        }
    }
    clo_root(r, i, px, py, knot_u(g, lo), knot_u(g, hi), glo, ghi, f);
    return IN;
}

/* ---- the straight continuations --------------------------------------------------- */
static void ray_foot(const vd_road *r, int after, double px, double py, foot *f)
{
    int e = after ? r->n : 0;
    const vd_road_seg *g = &r->seg[e];
    double u = g_at(px, py, r->x0[e], r->y0[e], g->c, g->sn);
    if (r->n > 0)
        u = after ? (u > 0.0 ? u : 0.0) : (u < 0.0 ? u : 0.0);
    f->s = r->s0[e] + u;
    f->u = u;
    f->x = r->x0[e] + u * g->c;
    f->y = r->y0[e] + u * g->sn;
    f->c = g->c;
    f->sn = g->sn;
    f->k = 0.0;
    f->d2 = (px - f->x) * (px - f->x) + (py - f->y) * (py - f->y);
    f->seg = after && r->n > 0 ? r->n - 1 : 0;
    f->ok = 1;
}

/* ---- the nearest point ---------------------------------------------------------- */
/* Everything that could be nearer than the local answer f (element elem:
 * -1 start, n end continuation, else a segment). */
static void scan(const vd_road *r, double px, double py, int elem, foot *f)
{
    int n = r->n;
    for (int j = 0; j < n; j++) {
        const vd_road_seg *g = &r->seg[j];
        if (j == elem && g->selfok * g->selfok > f->d2 && f->ok)
            continue;
        double dx = px - g->bx, dy = py - g->by, lb = sqrt(dx * dx + dy * dy) - g->br;
        if (lb > 0.0 && lb * lb >= f->d2)
            continue;
        seg_nearest(r, j, px, py, f);
    }
    foot q;
    if (elem != -1) {
        ray_foot(r, 0, px, py, &q);
        consider(f, &q);
    }
    if (elem != n) {
        ray_foot(r, 1, px, py, &q);
        consider(f, &q);
    }
}

static void locate(const vd_road *r, double px, double py, int *hint, foot *f)
{
    int n = r->n;
    if (n == 0) {
        ray_foot(r, 0, px, py, f);
        if (hint)
            *hint = 0;
        return;
    }
    int i = hint ? *hint : 0;
    i = i < 0 ? 0 : i > n - 1 ? n - 1 : i;
    int dir = 0, elem = -2;
    for (int step = 0; step <= n + 1 && elem == -2; step++) {
        int st = seg_local(r, i, px, py, f);
        if (st == IN) {
            elem = i;
        } else if (st == BEFORE) {
            if (dir > 0) { /* turned back: the joint */
                seg_end_foot(r, i, 0, px, py, f);
                elem = i;
            } else if (i == 0) {
                ray_foot(r, 0, px, py, f);
                elem = -1;
            } else {
                i--;
                dir = -1;
            }
        } else {
            if (dir < 0) {
                seg_end_foot(r, i, 1, px, py, f);
                elem = i;
            } else if (i == n - 1) {
                ray_foot(r, 1, px, py, f);
                elem = n;
            } else {
                i++;
                dir = 1;
            }
        }
    }
    if (elem == -2) { /* cannot happen (the walk turns at most once); be safe */
        f->d2 = BIG * BIG;
        f->ok = 0;
    }
    double clear = elem == -1  ? r->clear_before
                   : elem == n ? r->clear_after
                   : elem >= 0 ? r->seg[elem].clear
                               : 0.0;
    if (!(f->ok && f->d2 < clear * clear))
        scan(r, px, py, elem, f);
    if (hint)
        *hint = f->seg;
}

/* ---- init -------------------------------------------------------------------------- */
static double point_ray_dist(double px, double py, double ax, double ay, double ux, double uy)
{
    double t = (px - ax) * ux + (py - ay) * uy;
    if (t < 0.0)
        t = 0.0;
    double dx = px - ax - t * ux, dy = py - ay - t * uy;
    return sqrt(dx * dx + dy * dy);
}

static double ray_ray_dist(const double a[4], const double b[4])
{
    /* a, b: {x, y, ux, uy}; crossing -> 0 */
    double den = a[2] * b[3] - a[3] * b[2];
    if (fabs(den) > 1e-15) {
        double wx = b[0] - a[0], wy = b[1] - a[1];
        double t = (wx * b[3] - wy * b[2]) / den, s = (wx * a[3] - wy * a[2]) / den;
        if (t >= 0.0 && s >= 0.0)
            return 0.0;
    }
    double d1 = point_ray_dist(a[0], a[1], b[0], b[1], b[2], b[3]);
    double d2 = point_ray_dist(b[0], b[1], a[0], a[1], a[2], a[3]);
    return d1 < d2 ? d1 : d2;
}

/* Clearances: element e = 0 (start continuation), 1..n (segments), n + 1
 * (end continuation). A foot on e at distance D is the nearest point of the
 * whole line when D < clear(e): within the window e-1..e+1 (total turning
 * T < pi/2, curvature <= K) a second foot is at least cos(T) / K away, and
 * every other element is at least twice its bounding-circle separation
 * away. */
static void init_clearance(vd_road *r, const double *tau, const double *kmax)
{
    int n = r->n, ne = n + 2;
    double ray[2][4] = {{r->x0[0], r->y0[0], -r->seg[0].c, -r->seg[0].sn},
                        {r->x0[n], r->y0[n], r->seg[n].c, r->seg[n].sn}};
    for (int e = 0; e < ne; e++) {
        double th = 0.0, km = 0.0;
        for (int w = e - 1; w <= e + 1; w++) {
            if (w < 1 || w > n)
                continue;
            th += tau[w - 1];
            km = kmax[w - 1] > km ? kmax[w - 1] : km;
        }
        double cl = th < 0.5 * PI ? (km > 0.0 ? cos(th) / km : BIG) : 0.0;
        for (int f = 0; f < ne; f++) {
            if (f >= e - 1 && f <= e + 1)
                continue;
            double sep;
            int er = e == 0 || e == n + 1, fr = f == 0 || f == n + 1;
            if (er && fr) {
                sep = ray_ray_dist(ray[e != 0], ray[f != 0]);
            } else if (er || fr) {
                const vd_road_seg *g = &r->seg[(er ? f : e) - 1];
                const double *ry = ray[(er ? e : f) != 0];
                sep = point_ray_dist(g->bx, g->by, ry[0], ry[1], ry[2], ry[3]) - g->br;
            } else {
                const vd_road_seg *g = &r->seg[e - 1], *h = &r->seg[f - 1];
                double dx = g->bx - h->bx, dy = g->by - h->by;
                sep = sqrt(dx * dx + dy * dy) - g->br - h->br;
            }
            sep = sep > 0.0 ? 0.5 * sep : 0.0;
            cl = sep < cl ? sep : cl;
        }
        if (e == 0)
            r->clear_before = cl;
        else if (e == n + 1)
            r->clear_after = cl;
        else
            r->seg[e - 1].clear = cl;
    }
}

/* Sample q of clothoid segment i: knots (even q) and piece middles (odd). */
static void clo_sample(const vd_road *r, int i, int q, double *x, double *y)
{
    const vd_road_seg *g = &r->seg[i];
    int j = q / 2;
    if (q % 2 == 0) {
        *x = r->knot[g->knot0 + j].x;
        *y = r->knot[g->knot0 + j].y;
    } else {
        double c, sn;
        clo_eval(r, i, 0.5 * (knot_u(g, j) + knot_u(g, j + 1)), x, y, &c, &sn);
    }
}

/* Bounding circle of clothoid segment i from its knots and piece middles
 * (every point is within a quarter spacing of a sample). */
static void clo_bound(vd_road *r, int i)
{
    vd_road_seg *g = &r->seg[i];
    int ns = 2 * g->nknot - 1;
    double x1 = r->x0[i], x2 = x1, y1 = r->y0[i], y2 = y1, x, y;
    for (int q = 1; q < ns; q++) {
        clo_sample(r, i, q, &x, &y);
        x1 = x < x1 ? x : x1;
        x2 = x > x2 ? x : x2;
        y1 = y < y1 ? y : y1;
        y2 = y > y2 ? y : y2;
    }
    g->bx = 0.5 * (x1 + x2);
    g->by = 0.5 * (y1 + y2);
    double m = 0.0, maxstep = 0.0;
    for (int q = 0; q < ns; q++) {
        clo_sample(r, i, q, &x, &y);
        double dx = x - g->bx, dy = y - g->by, d = sqrt(dx * dx + dy * dy);
        m = d > m ? d : m;
        if (q % 2 == 0 && q + 1 < ns) {
            double st = knot_u(g, q / 2 + 1) - knot_u(g, q / 2);
            maxstep = st > maxstep ? st : maxstep;
        }
    }
    g->br = m + 0.25 * maxstep;
}

void vd_road_init(vd_road *r, const vd_road_params *p)
{
    memset(r, 0, sizeof *r);
    r->p = p;
    r->s0[0] = 0.0;
    r->x0[0] = p ? p->x0 : 0.0;
    r->y0[0] = p ? p->y0 : 0.0;
    r->h0[0] = p ? p->heading : 0.0;
    r->flat = !p || (p->grade == 0.0 && p->crossfall == 0.0 && p->n_bumps <= 0);

    /* the segments as evaluated: kind, curvature, knots wanted */
    int np = p ? p->n_segments : 0;
    np = np < 0 ? 0 : np > VD_MAX_SEGMENTS ? VD_MAX_SEGMENTS : np;
    double want[VD_MAX_SEGMENTS], tau[VD_MAX_SEGMENTS], kmax[VD_MAX_SEGMENTS];
    double wsum = 0.0;
    int n = 0, nclo = 0;
    for (int q = 0; q < np; q++) {
        const vd_road_segment *s = &p->segments[q];
        double L = s->length, k0 = s->curvature_start, k1 = s->curvature_end;
        if (s->type == VD_SEG_LINE)
            k0 = k1 = 0.0;
        else if (s->type == VD_SEG_ARC)
            k1 = k0;
        if (!(L > 0.0 && L < 1e12 && isfinite(k0) && isfinite(k1)))
            continue; /* not a segment (the loader refuses these) */
        vd_road_seg *g = &r->seg[n];
        g->len = L;
        g->k0 = k0;
        g->dk = k1 != k0 ? (k1 - k0) / L : 0.0;
        g->kind = k0 == k1 ? (k0 == 0.0 ? K_LINE : fabs(k0) >= ARC_MIN_K ? K_ARC : K_CLO) : K_CLO;
        double a0 = fabs(k0), a1 = fabs(k1);
        kmax[n] = a0 > a1 ? a0 : a1;
        tau[n] = (k0 >= 0.0) == (k1 >= 0.0) ? 0.5 * (a0 + a1) * L
                                              : 0.5 * (k0 * k0 + k1 * k1) / (a0 + a1) * L;
        want[n] = 0.0;
        if (g->kind == K_CLO) {
            /* pieces m: kmax D / 2 + |dk| D^2 / 4 <= KNOT_PHASE with D = L / m */
            double m = ceil(kmax[n] * L / (2.0 * KNOT_PHASE));
            m = m < 1.0 ? 1.0 : m > 1e6 ? 1e6 : m;
            for (int it = 0; it < 64; it++) {
                double D = L / m;
                if (kmax[n] * D / 2.0 + fabs(g->dk) * D * D / 4.0 <= KNOT_PHASE || m >= 1e6)
                    break;
                m *= 1.25;
                m = ceil(m);
            }
            want[n] = m;
            wsum += m;
            nclo++;
        }
        n++;
    }
    r->n = n;
    /* knot budget: m + 1 knots per clothoid */
    double avail = (double)(VD_ROAD_MAX_KNOTS - 2 * nclo);
    double scale = wsum + nclo > VD_ROAD_MAX_KNOTS ? avail / wsum : 1.0;

    /* poses, knots, bounding circles */
    int nk = 0;
    for (int i = 0; i < n; i++) {
        vd_road_seg *g = &r->seg[i];
        double L = g->len, h = r->h0[i];
        g->c = cos(h);
        g->sn = sin(h);
        r->s0[i + 1] = r->s0[i] + L;
        r->h0[i + 1] = h + L * (g->k0 + 0.5 * g->dk * L);
        g->selfok = BIG;
        double xs = r->x0[i], ys = r->y0[i], xe, ye;
        if (g->kind == K_LINE) {
            xe = xs + L * g->c;
            ye = ys + L * g->sn;
            g->bx = 0.5 * (xs + xe);
            g->by = 0.5 * (ys + ye);
            g->br = 0.5 * L;
        } else if (g->kind == K_ARC) {
            double c, sn, k;
            seg_eval(r, i, L, &xe, &ye, &c, &sn, &k);
            g->cx = xs - g->sn / g->k0;
            g->cy = ys + g->c / g->k0;
            if (fabs(g->k0) * L >= PI) {
                g->bx = g->cx;
                g->by = g->cy;
                g->br = 1.0 / fabs(g->k0);
            } else { /* a minor arc lies in the circle on its chord */
                g->bx = 0.5 * (xs + xe);
                g->by = 0.5 * (ys + ye);
                g->br = 0.5 * sqrt((xe - xs) * (xe - xs) + (ye - ys) * (ye - ys));
            }
        } else {
            int m = (int)(want[i] * scale);
            m = m < 1 ? 1 : m;
            g->knot0 = nk;
            g->nknot = m + 1;
            g->dstep = L / m;
            double kx = xs, ky = ys;
            for (int j = 0; j <= m; j++) {
                double u = knot_u(g, j);
                vd_road_knot *k = &r->knot[nk + j];
                if (j > 0) {
                    double up = knot_u(g, j - 1), fr, fi, er, ei;
                    const vd_road_knot *kp = k - 1;
                    clo_int(g->k0 + g->dk * up, 0.5 * g->dk, u - up, &fr, &fi, &er, &ei);
                    kx = kp->x + kp->c * fr - kp->sn * fi;
                    ky = kp->y + kp->sn * fr + kp->c * fi;
                }
                k->x = kx;
                k->y = ky;
                k->h = j == m ? r->h0[i + 1] : h + u * (g->k0 + 0.5 * g->dk * u);
                k->c = j == 0 ? g->c : cos(k->h);
                k->sn = j == 0 ? g->sn : sin(k->h);
            }
            nk += m + 1;
            xe = kx;
            ye = ky;
            clo_bound(r, i);
            g->selfok = tau[i] < 0.5 * PI ? (kmax[i] > 0.0 ? cos(tau[i]) / kmax[i] : BIG) : 0.0;
        }
        g->br += 1e-9 + 1e-12 * g->br;
        r->x0[i + 1] = xe;
        r->y0[i + 1] = ye;
    }
    r->nknots = nk;
    r->seg[n].c = cos(r->h0[n]);
    r->seg[n].sn = sin(r->h0[n]);
    if (n == 0) {
        r->clear_before = r->clear_after = BIG;
        return;
    }
    init_clearance(r, tau, kmax);
}

/* ---- the public queries ----------------------------------------------------------- */
void vd_road_point(const vd_road *r, double s, double off, double *x, double *y, double *heading,
                   double *kappa)
{
    int n = r->n;
    double cx, cy, c, sn, h, k = 0.0;
    if (n == 0 || s < 0.0 || s > r->s0[n]) {
        int e = n == 0 || s < 0.0 ? 0 : n;
        double u = s - r->s0[e];
        c = r->seg[e].c;
        sn = r->seg[e].sn;
        cx = r->x0[e] + u * c;
        cy = r->y0[e] + u * sn;
        h = r->h0[e];
    } else {
        int lo = 0, hi = n - 1;
        while (lo < hi) {
            int mid = (lo + hi + 1) / 2;
            if (r->s0[mid] <= s)
                lo = mid;
            else
                hi = mid - 1;
        }
        const vd_road_seg *g = &r->seg[lo];
        double u = s - r->s0[lo];
        u = u > g->len ? g->len : u;
        seg_eval(r, lo, u, &cx, &cy, &c, &sn, &k);
        h = r->h0[lo] + u * (g->k0 + 0.5 * g->dk * u);
    }
    *x = cx - off * sn;
    *y = cy + off * c;
    *heading = h;
    *kappa = k;
}

void vd_road_project(const vd_road *r, double x, double y, int *hint, double *s, double *off)
{
    foot f;
    locate(r, x, y, hint, &f);
    *s = f.s;
    *off = (y - f.y) * f.c - (x - f.x) * f.sn;
}

/* raised cosine (1 + cos(2 pi d / e)) / 2 for |d| < e / 2, and its slope */
static void bump_w(double d, double e, double *w, double *dw)
{
    double a = 2.0 * PI * d / e;
    *w = 0.5 * (1.0 + cos(a));
    *dw = -PI / e * sin(a);
}

void vd_road_query(const vd_road *r, double x, double y, int *hint, double *h, double n[3],
                   double *mu, double *s, double *off)
{
    foot f;
    locate(r, x, y, hint, &f);
    double st = f.s, of = (y - f.y) * f.c - (x - f.x) * f.sn;
    if (s)
        *s = st;
    if (off)
        *off = of;
    const vd_road_params *p = r->p;
    if (r->flat) {
        *h = 0.0;
        n[0] = 0.0;
        n[1] = 0.0;
        n[2] = 1.0;
    } else {
        double zs = p->grade, zr = p->crossfall, z = p->grade * st + p->crossfall * of;
        for (int i = 0; i < p->n_bumps && i < VD_MAX_BUMPS; i++) {
            const vd_bump *b = &p->bumps[i];
            double ds = st - b->station, dr = of - b->offset;
            if (!(fabs(ds) < 0.5 * b->length && fabs(dr) < 0.5 * b->width))
                continue;
            double ws, dws, wr, dwr;
            bump_w(ds, b->length, &ws, &dws);
            bump_w(dr, b->width, &wr, &dwr);
            z += b->height * ws * wr;
            zs += b->height * dws * wr;
            zr += b->height * ws * dwr;
        }
        double m = 1.0 - f.k * of; /* |dP/ds| */
        m = m > 1e-3 ? m : 1e-3;
        double a = zs / m;
        double gx = a * f.c - zr * f.sn, gy = a * f.sn + zr * f.c;
        double inv = 1.0 / sqrt(gx * gx + gy * gy + 1.0);
        *h = z;
        n[0] = -gx * inv;
        n[1] = -gy * inv;
        n[2] = inv;
    }
    double m = p ? p->mu : 1.0;
    if (p) {
        for (int i = 0; i < p->n_zones && i < VD_MAX_ZONES; i++) {
            const vd_friction_zone *z = &p->zones[i];
            if (st >= z->from && st < z->to) {
                m = of >= 0.0 ? z->mu_left : z->mu_right;
                break;
            }
        }
    }
    *mu = m;
}
