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
 * where about 10 terms reach 1e-16; no trig in the series. Longer
 * stretches (init, or a road with more clothoid than VD_ROAD_MAX_KNOTS
 * covers) are marched in chunks of at most CHUNK rad.
 *
 * Projection (x, y) -> (s, r). From the hinted segment: lines in closed
 * form, arcs by the angle around their centre, clothoids by Newton on the
 * tangent condition g(u) = (P - C(u)).T(u) = 0 in the bracket between two
 * knots where g changes sign (g >= 0 before, <= 0 after), from the foot on
 * the osculating circle at the nearer knot: one series evaluation and a
 * Taylor step usually end it. A segment without a sign change says "before"
 * or "after" and the walk moves on (turning back at a joint means the joint
 * is the foot); before the first and after the last segment the line goes
 * on straight. The answer is the nearest point of the whole centre line when
 * its distance is below the clearance of its piece (init_clearance: the
 * turning and curvature of the pieces around it, the distance to all
 * others); otherwise every segment whose bounding circle comes nearer is
 * searched (the "scan"), so a far or wrong hint, a hairpin or a loop still
 * give the nearest point. A moving point costs one segment: O(1), no
 * allocation, no I/O.
 *
 * Closed course (a lap). The centre line is stored once and has no straight
 * continuations: the walk goes on from the last segment to the first and
 * back, the clearances see the pieces on both sides of the lap joint as
 * neighbours, the scan has no rays, and stations wrap modulo the lap length
 * (the projection answers in [0, lap); vd_road_unwrap makes that continuous
 * over the laps). Nothing grows with the laps driven.
 *
 * Surface. z = grade s + crossfall r + bumps (raised cosine in s and r).
 * dP/ds = T (1 - kappa r), dP/dr = N, so the inertial gradient is
 * T z_s / (1 - kappa r) + N z_r and the normal normalise(-grad z, 1). */
#include <math.h>
#include <stddef.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/road.h"
#include "odr.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

#define K_LINE 0
#define K_ARC 1
#define K_CLO 2
#define ARC_MIN_K 1e-6 /* |kappa| below: an arc is evaluated as a clothoid (no far centre) */
#define KNOT_PHASE 0.2 /* bound of |a d| + |2 b d^2| at half a knot spacing [rad] */
#define ARC_PIECE 0.25 /* turning of an arc's pieces (for the clearances) [rad] */
#define SERIES_MAX 0.6 /* beyond: march in chunks of at most CHUNK */
#define CHUNK 0.5
#define NEWTON_TOL 1e-10 /* station step at convergence [m] */
#define NEWTON_MAX 60
#define TOL_FINE 1e-16 /* series: two terms in a row below this (|E| = 1) */
#define BIG 1e150      /* "no bound": squares stay finite */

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
    0.0,      1.0,      1.0 / 2,  1.0 / 3,  1.0 / 4,  1.0 / 5,  1.0 / 6,  1.0 / 7,
    1.0 / 8,  1.0 / 9,  1.0 / 10, 1.0 / 11, 1.0 / 12, 1.0 / 13, 1.0 / 14, 1.0 / 15,
    1.0 / 16, 1.0 / 17, 1.0 / 18, 1.0 / 19, 1.0 / 20, 1.0 / 21, 1.0 / 22, 1.0 / 23,
    1.0 / 24, 1.0 / 25, 1.0 / 26, 1.0 / 27, 1.0 / 28, 1.0 / 29, 1.0 / 30, 1.0 / 31,
    1.0 / 32, 1.0 / 33, 1.0 / 34, 1.0 / 35, 1.0 / 36, 1.0 / 37, 1.0 / 38, 1.0 / 39,
    1.0 / 40, 1.0 / 41, 1.0 / 42, 1.0 / 43, 1.0 / 44, 1.0 / 45, 1.0 / 46, 1.0 / 47};

/* F = integral_0^d exp(i (a t + b t^2)) dt and E = exp(i (a d + b d^2)) for
 * |a d| + |2 b d^2| <= SERIES_MAX. Y[n] = y[n] d^n: Y[0] = 1, Y[1] = i A,
 * Y[n+1] = i (A Y[n] + B Y[n-1]) / (n + 1) with A = a d, B = 2 b d^2;
 * E = sum Y[n], F = d sum Y[n] / (n + 1). Stops when two terms in a row
 * are below tol (relative to |E| = 1). */
static void series(double a, double b, double d, double tol, double *fr, double *fi, double *er,
                   double *ei)
{
    double A = a * d, B = 2.0 * b * d * d;
    double pr = 1.0, pi = 0.0, cr = 0.0, ci = A;
    double sr = 1.0, si = A, ir = 1.0, ii = 0.5 * A;
    for (int n = 1; n < SERIES_TERMS; n++) {
        double an = A * inv_n[n + 1], bn = B * inv_n[n + 1]; /* off the dependency chain */
        double nr = -(an * ci + bn * pi), ni = an * cr + bn * pr;
        sr += nr;
        si += ni;
        ir += nr * inv_n[n + 2];
        ii += ni * inv_n[n + 2];
        pr = cr;
        pi = ci;
        cr = nr;
        ci = ni;
        if (fabs(cr) + fabs(ci) + fabs(pr) + fabs(pi) < tol)
            break;
    }
    *er = sr;
    *ei = si;
    *fr = d * ir;
    *fi = d * ii;
}

/* The same for any d: chunks of at most CHUNK rad, each started from the
 * exact phase (cos/sin) so nothing drifts. */
static void clo_int(double a, double b, double d, double tol, double *fr, double *fi, double *er,
                    double *ei)
{
    double w = (fabs(a) + 2.0 * fabs(b * d)) * fabs(d) + 2.0 * fabs(b) * d * d;
    if (!(w > SERIES_MAX)) {
        series(a, b, d, tol, fr, fi, er, ei);
        return;
    }
    double qd = ceil(w / CHUNK);
    long q = qd < 1e8 ? (long)qd : 100000000L;
    double h = d / (double)q, Fr = 0.0, Fi = 0.0;
    for (long j = 0; j < q; j++) {
        double t = (double)j * h, ph = t * (a + b * t);
        double c = vd_cos(ph), s = vd_sin(ph), f1, f2, e1, e2;
        series(a + 2.0 * b * t, b, h, TOL_FINE, &f1, &f2, &e1, &e2);
        Fr += c * f1 - s * f2;
        Fi += s * f1 + c * f2;
    }
    double ph = d * (a + b * d);
    *fr = Fr;
    *fi = Fi;
    *er = vd_cos(ph);
    *ei = vd_sin(ph);
}

/* ---- evaluation along a segment -------------------------------------------------- */
static double knot_u(const vd_road_seg *g, int j)
{
    return j == g->nknot - 1 ? g->len : (double)j * g->dstep;
}

/* Clothoid segment i at local station u (clamped to the segment). */
static void clo_eval(const vd_road *r, int i, double u, double tol, double *x, double *y,
                     double *c, double *sn)
{
    const vd_road_seg *g = &r->seg[i];
    double uc = u >= 0.0 ? (u <= g->len ? u : g->len) : 0.0; /* NaN -> 0 */
    int j = (int)(uc * g->idstep + 0.5);
    if (j > g->nknot - 1)
        j = g->nknot - 1;
    double uj = knot_u(g, j), d = u - uj;
    const vd_road_knot *k = &r->knot[g->knot0 + j];
    double fr, fi, er, ei;
    clo_int(g->k0 + g->dk * uj, 0.5 * g->dk, d, tol, &fr, &fi, &er, &ei);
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
        double hm = 0.5 * g->k0 * u, sh = vd_sin(hm), chh = vd_cos(hm);
        double chord = hm != 0.0 ? sh / (0.5 * g->k0) : u;
        double mc = g->c * chh - g->sn * sh, ms = g->sn * chh + g->c * sh; /* h0 + hm */
        double c2 = chh * chh - sh * sh, s2 = 2.0 * sh * chh;              /* 2 hm */
        *x = r->x0[i] + chord * mc;
        *y = r->y0[i] + chord * ms;
        *c = g->c * c2 - g->sn * s2;
        *sn = g->sn * c2 + g->c * s2;
        *k = g->k0;
        return;
    }
    default:
        clo_eval(r, i, u, TOL_FINE, x, y, c, sn);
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
/* First guess of the foot from knot kn (curvature k, rate dk): the foot on
 * the osculating circle, atan(k t) / k by its series (|k t| is small within
 * a piece), moved by the clothoid's turning: g gains dk d^2 / 2 times the
 * offset r ~ eta - k xi^2 / 2, so the root moves by about
 * dk d^2 r / (2 (1 - k eta)). */
static double circle_guess(const vd_road_knot *kn, double k, double dk, double px, double py)
{
    double dx = px - kn->x, dy = py - kn->y;
    double xi = dx * kn->c + dy * kn->sn, eta = dy * kn->c - dx * kn->sn;
    double den = 1.0 - k * eta;
    if (!(den > 0.2))
        return xi;
    double id = 1.0 / den, t = xi * id, x = k * t, x2 = x * x;
    double d = t * (1.0 - x2 * (1.0 / 3 - x2 * (1.0 / 5 - x2 * (1.0 / 7 - x2 / 9))));
    double off = eta - 0.5 * k * xi * xi;
    return d + 0.5 * dk * d * d * off * id;
}

/* Newton on g(u) = (P - C).T between knots j and j + 1 of clothoid i, where
 * g(knot j) = glo >= 0 >= ghi = g(knot j + 1). From a close first guess one
 * evaluation usually ends it with a Taylor step d (C + T (d - k^2 d^3 / 6)
 * + N (k d^2 / 2 + k' d^3 / 6)): g'' = k' r at the root, so the step leaves
 * |k' r| d^2 / 2 behind. Otherwise Newton goes on inside the bracket
 * (bisection when a step leaves it). */
static void clo_root(const vd_road *r, int i, double px, double py, int j, double glo,
                     double ghi, foot *f)
{
    const vd_road_seg *g = &r->seg[i];
    double lo = knot_u(g, j), hi = knot_u(g, j + 1);
    double u = glo <= -ghi /* nearer knot j (g about linear) */
                   ? lo + circle_guess(&r->knot[g->knot0 + j], g->k0 + g->dk * lo, g->dk, px, py)
                   : hi + circle_guess(&r->knot[g->knot0 + j + 1], g->k0 + g->dk * hi, g->dk, px,
                                       py);
    if (!(u > lo && u < hi))
        u = glo - ghi > 0.0 ? lo + (hi - lo) * (glo / (glo - ghi)) : 0.5 * (lo + hi);
    for (int it = 0;; it++) {
        double x, y, c, sn;
        clo_eval(r, i, u, TOL_FINE, &x, &y, &c, &sn);
        double k = g->k0 + g->dk * u;
        double dx = px - x, dy = py - y;
        double gg = dx * c + dy * sn, off = dy * c - dx * sn;
        double dn = 1.0 - k * off; /* -g'(u) */
        double d = dn > 1e-9 ? gg / dn : 0.0, d2 = d * d;
        if (dn > 1e-9 && u + d >= lo && u + d <= hi && fabs(g->dk * off) * d2 < 2e-10 &&
            (k * k + fabs(g->dk)) * d2 < 1e-6) {
            double ph = d * (k + 0.5 * g->dk * d);
            double at = d - k * k * d2 * d / 6.0, an = d2 * (0.5 * k + g->dk * d / 6.0);
            double cp = 1.0 - 0.5 * ph * ph, sp = ph - ph * ph * ph / 6.0;
            set_foot(f, r, i, u + d, x + at * c - an * sn, y + at * sn + an * c,
                     c * cp - sn * sp, sn * cp + c * sp, k + g->dk * d, px, py);
            return;
        }
        if (gg > 0.0)
            lo = u;
        else
            hi = u;
        double un = dn > 1e-9 ? u + d : 0.5 * (lo + hi);
        if (!(un >= lo && un <= hi))
            un = 0.5 * (lo + hi);
        if (it == NEWTON_MAX || fabs(un - u) < NEWTON_TOL) {
            set_foot(f, r, i, u, x, y, c, sn, k, px, py);
            f->ok = it < NEWTON_MAX;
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
    double phi = vd_atan2(ax * vy - ay * vx, ax * vx + ay * vy);
    double u = phi / k, per = 2.0 * VD_PI / ak;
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
            clo_root(r, i, px, py, j, ga, gb, &f);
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
        set_foot(f, r, i, u, r->x0[i] + u * g->c, r->y0[i] + u * g->sn, g->c, g->sn, 0.0, px, py);
        return IN;
    }
    if (g->kind == K_ARC)
        return arc_local(r, i, px, py, f);
    const vd_road_seg *ge = &r->seg[i + 1];
    double ga = g_at(px, py, r->x0[i], r->y0[i], g->c, g->sn);
    double gb = g_at(px, py, r->x0[i + 1], r->y0[i + 1], ge->c, ge->sn);
    if (ga < 0.0 && gb > 0.0) { /* both ends point outwards: search the segment */
        seg_end_foot(r, i, 0, px, py, f);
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
    clo_root(r, i, px, py, lo, glo, ghi, f);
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
        if (j == elem && g->kind != K_CLO && f->ok)
            continue; /* a line's or an arc's own foot is its nearest point */
        double dx = px - g->bx, dy = py - g->by, lb = sqrt(dx * dx + dy * dy) - g->br;
        if (lb > 0.0 && lb * lb >= f->d2)
            continue;
        seg_nearest(r, j, px, py, f);
    }
    foot q;
    if (r->closed)
        return; /* a lap has no straight continuations */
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
            } else if (i == 0 && !r->closed) {
                ray_foot(r, 0, px, py, f);
                elem = -1;
            } else { /* a lap: from the first segment back to the last */
                i = i == 0 ? n - 1 : i - 1;
                dir = -1;
            }
        } else {
            if (dir < 0) {
                seg_end_foot(r, i, 1, px, py, f);
                elem = i;
            } else if (i == n - 1 && !r->closed) {
                ray_foot(r, 1, px, py, f);
                elem = n;
            } else { /* a lap: from the last segment on to the first */
                i = i == n - 1 ? 0 : i + 1;
                dir = 1;
            }
        }
    }
    if (elem == -2) { /* cannot happen (the walk turns at most once); be safe */
        if (r->closed) {
            seg_end_foot(r, 0, 0, px, py, f);
            elem = 0;
        } else {
            ray_foot(r, 0, px, py, f);
        }
        f->ok = 0;
    }
    double clear = elem == -1 ? r->clear_before : elem == n ? r->clear_after : 0.0;
    if (elem >= 0 && elem < n) {
        const vd_road_seg *g = &r->seg[elem];
        if (g->kind == K_LINE) {
            clear = g->clear;
        } else {
            double q = f->u * g->idstep;
            int j = q > 0.0 ? (q < g->nknot - 1 ? (int)q : g->nknot - 2) : 0;
            clear = r->knot[g->knot0 + j].clear;
        }
    }
    if (!(f->ok && f->d2 < clear * clear))
        scan(r, px, py, elem, f);
    if (r->closed && f->s >= r->lap)
        f->s -= r->lap; /* the end of the last segment is the lap's start */
    if (hint)
        *hint = f->seg;
}

/* ---- init -------------------------------------------------------------------------- */
/* A piece of the centre line for the clearances: within rho of the segment
 * A + t u, t in [0, len] (a ray: t >= 0), turning tau, curvature <= kmax. */
typedef struct piece {
    double ax, ay, ux, uy, len, rho, tau, kmax;
    int ray;
    double *clear; /* where its clearance goes */
} piece;

static double pt_piece(double px, double py, const piece *l)
{
    double t = (px - l->ax) * l->ux + (py - l->ay) * l->uy;
    t = t > 0.0 ? (l->ray || t < l->len ? t : l->len) : 0.0;
    double dx = px - l->ax - t * l->ux, dy = py - l->ay - t * l->uy;
    return sqrt(dx * dx + dy * dy);
}

/* Distance between the two segments (rays): 0 when they cross, else the
 * least from an end of one to the other. */
static double piece_dist(const piece *a, const piece *b)
{
    double den = a->ux * b->uy - a->uy * b->ux;
    if (fabs(den) > 1e-14) {
        double wx = b->ax - a->ax, wy = b->ay - a->ay;
        double t = (wx * b->uy - wy * b->ux) / den, s = (wx * a->uy - wy * a->ux) / den;
        if (t >= 0.0 && (a->ray || t <= a->len) && s >= 0.0 && (b->ray || s <= b->len))
            return 0.0;
    }
    double d = pt_piece(a->ax, a->ay, b), e = pt_piece(b->ax, b->ay, a);
    d = e < d ? e : d;
    if (!a->ray) {
        e = pt_piece(a->ax + a->len * a->ux, a->ay + a->len * a->uy, b);
        d = e < d ? e : d;
    }
    if (!b->ray) {
        e = pt_piece(b->ax + b->len * b->ux, b->ay + b->len * b->uy, a);
        d = e < d ? e : d;
    }
    return d;
}

/* A curve piece of arc length L from (xa, ya) to (xb, yb): every point has
 * |P - A| + |P - B| <= L, so it lies within sqrt(L^2 - c^2) / 2 of the
 * chord c. */
static void curve_piece(piece *q, double xa, double ya, double xb, double yb, double L)
{
    double cx = xb - xa, cy = yb - ya, c = sqrt(cx * cx + cy * cy);
    q->ax = xa;
    q->ay = ya;
    q->ux = c > 0.0 ? cx / c : 1.0;
    q->uy = c > 0.0 ? cy / c : 0.0;
    q->len = c;
    double w = L * L - c * c;
    q->rho = 0.5 * sqrt(w > 0.0 ? w : 0.0) + 1e-9 * (1.0 + L);
    q->ray = 0;
}

#define MAX_PIECES (VD_ROAD_MAX_KNOTS + VD_MAX_SEGMENTS + 2)

/* Clearances. A foot on piece p at distance D is the nearest point of the
 * whole line when, for some window of pieces around p with total turning
 * T < pi/2 and curvature <= K, D < cos(T) / K (a second foot inside the
 * window would be at least that far: (C2 - C1).T1 >= ds cos T against
 * |sin(h2 - h1)| <= K ds) and D is less than half the distance from p to
 * every piece outside the window. The best window of each piece is kept.
 * On a closed course the pieces are taken in lap order around p (position
 * j holds piece (base + j) mod np, p in the middle), so a window may reach
 * across the lap joint. */
static void init_clearance(piece *pc, int np, int closed, double *work)
{
    static const int MAXW = 64;
    double *dist = work, *pre = work + np, *suf = work + 2 * np; /* 3 np */
    for (int p = 0; p < np; p++) {
        int base = closed ? p - np / 2 : 0;
#define AT(j) (&pc[((base) + (j) + np) % np])
        for (int j = 0; j < np; j++) {
            const piece *q = AT(j);
            double d = q == &pc[p] ? BIG : piece_dist(&pc[p], q) - pc[p].rho - q->rho;
            dist[j] = d > 0.0 ? d : 0.0;
        }
        for (int q = 0; q < np; q++)
            pre[q] = q && pre[q - 1] < dist[q] ? pre[q - 1] : dist[q];
        for (int q = np - 1; q >= 0; q--)
            suf[q] = q < np - 1 && suf[q + 1] < dist[q] ? suf[q + 1] : dist[q];
        double best = 0.0, th = pc[p].tau, km = pc[p].kmax;
        int a = p - base, b = a;
        for (int w = 0; w < MAXW && th < 0.5 * VD_PI; w++) {
            double adj = km > 0.0 ? vd_cos(th) / km : BIG;
            double out = BIG;
            if (a > 0)
                out = pre[a - 1];
            if (b < np - 1 && suf[b + 1] < out)
                out = suf[b + 1];
            double cand = adj < 0.5 * out ? adj : 0.5 * out;
            best = cand > best ? cand : best;
            if (a == 0 && b == np - 1)
                break;
            if (a > 0) {
                a--;
                th += AT(a)->tau;
                km = AT(a)->kmax > km ? AT(a)->kmax : km;
            }
            if (b < np - 1) {
                b++;
                th += AT(b)->tau;
                km = AT(b)->kmax > km ? AT(b)->kmax : km;
            }
        }
#undef AT
        *pc[p].clear = best;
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
        clo_eval(r, i, 0.5 * (knot_u(g, j) + knot_u(g, j + 1)), TOL_FINE, x, y, &c, &sn);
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

/* turning integral of |k0 + dk u| over [ua, ub] */
static double turning(double k0, double dk, double ua, double ub)
{
    double ka = k0 + dk * ua, kb = k0 + dk * ub, L = ub - ua;
    double a0 = fabs(ka), a1 = fabs(kb);
    if ((ka >= 0.0) == (kb >= 0.0))
        return 0.5 * (a0 + a1) * L;
    return 0.5 * (ka * ka + kb * kb) / (a0 + a1) * L;
}

/* The segments as evaluated: kind, curvature, and the pieces each arc or
 * clothoid wants (want[i]; wsum their sum, ncurved how many). The count. */
static int plan_segments(vd_road *r, const vd_road_segment *segs, int np, double *want,
                         double *wsum, int *ncurved)
{
    int n = 0;
    for (int q = 0; q < np; q++) {
        const vd_road_segment *s = &segs[q];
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
        g->kind = k0 == k1 ? (k0 == 0.0               ? K_LINE
                              : fabs(k0) >= ARC_MIN_K ? K_ARC
                                                      : K_CLO)
                           : K_CLO;
        double a0 = fabs(k0), a1 = fabs(k1), km = a0 > a1 ? a0 : a1, m = 0.0;
        if (g->kind == K_ARC) {
            m = ceil(a0 * L / ARC_PIECE);
        } else if (g->kind == K_CLO) {
            /* kmax D / 2 + |dk| D^2 / 4 <= KNOT_PHASE with D = L / m */
            m = ceil(km * L / (2.0 * KNOT_PHASE));
            m = m < 1.0 ? 1.0 : m;
            for (int it = 0; it < 64 && m < 1e6; it++) {
                double D = L / m;
                if (km * D / 2.0 + fabs(g->dk) * D * D / 4.0 <= KNOT_PHASE)
                    break;
                m = ceil(m * 1.25);
            }
        }
        if (g->kind != K_LINE) {
            m = m < 1.0 ? 1.0 : m > 1e6 ? 1e6 : m;
            want[n] = m;
            *wsum += m;
            (*ncurved)++;
        }
        n++;
    }
    return n;
}

/* The knots of arc or clothoid i (m pieces from knot nk on, heading h at
 * its start) and their pieces. */
static void place_knots(vd_road *r, int i, int m, int nk, double h, piece *pc, int *npc)
{
    vd_road_seg *g = &r->seg[i];
    double xs = r->x0[i], ys = r->y0[i];
    for (int j = 0; j <= m; j++) {
        double u = knot_u(g, j);
        vd_road_knot *k = &r->knot[nk + j];
        k->h = j == m ? r->h0[i + 1] : h + u * (g->k0 + 0.5 * g->dk * u);
        k->c = j == 0 ? g->c : vd_cos(k->h);
        k->sn = j == 0 ? g->sn : vd_sin(k->h);
        if (j == 0) {
            k->x = xs;
            k->y = ys;
        } else if (g->kind == K_ARC) {
            double c, sn, kk;
            seg_eval(r, i, u, &k->x, &k->y, &c, &sn, &kk);
        } else {
            double up = knot_u(g, j - 1), fr, fi, er, ei;
            const vd_road_knot *kp = k - 1;
            clo_int(g->k0 + g->dk * up, 0.5 * g->dk, u - up, TOL_FINE, &fr, &fi, &er, &ei);
            k->x = kp->x + kp->c * fr - kp->sn * fi;
            k->y = kp->y + kp->sn * fr + kp->c * fi;
        }
        if (j > 0) {
            double up = knot_u(g, j - 1);
            piece *q = &pc[(*npc)++];
            curve_piece(q, (k - 1)->x, (k - 1)->y, k->x, k->y, u - up);
            q->tau = turning(g->k0, g->dk, up, u);
            double ka = fabs(g->k0 + g->dk * up), kb = fabs(g->k0 + g->dk * u);
            q->kmax = ka > kb ? ka : kb;
            q->clear = &(k - 1)->clear;
        }
    }
}

/* Segment i's end pose, its bounding circle and its pieces (a curve gets
 * m = want * scale pieces from knot *nk on). */
static void place_segment(vd_road *r, int i, double want, double scale, int *nk, piece *pc,
                          int *npc)
{
    vd_road_seg *g = &r->seg[i];
    double L = g->len, h = r->h0[i];
    g->c = vd_cos(h);
    g->sn = vd_sin(h);
    r->s0[i + 1] = r->s0[i] + L;
    r->h0[i + 1] = h + L * (g->k0 + 0.5 * g->dk * L);
    double xs = r->x0[i], ys = r->y0[i], xe, ye;
    if (g->kind == K_LINE) {
        xe = xs + L * g->c;
        ye = ys + L * g->sn;
        g->bx = 0.5 * (xs + xe);
        g->by = 0.5 * (ys + ye);
        g->br = 0.5 * L;
        piece *q = &pc[(*npc)++];
        *q = (piece){xs, ys, g->c, g->sn, L, 0.0, 0.0, 0.0, 0, &g->clear};
    } else {
        int m = (int)(want * scale);
        m = m < 1 ? 1 : m;
        g->knot0 = *nk;
        g->nknot = m + 1;
        g->dstep = L / m;
        g->idstep = m / L;
        if (g->kind == K_ARC) {
            g->cx = xs - g->sn / g->k0;
            g->cy = ys + g->c / g->k0;
        }
        place_knots(r, i, m, *nk, h, pc, npc);
        *nk += m + 1;
        xe = r->knot[*nk - 1].x;
        ye = r->knot[*nk - 1].y;
        if (g->kind == K_ARC) {
            if (fabs(g->k0) * L >= VD_PI) {
                g->bx = g->cx;
                g->by = g->cy;
                g->br = 1.0 / fabs(g->k0);
            } else { /* a minor arc lies in the circle on its chord */
                g->bx = 0.5 * (xs + xe);
                g->by = 0.5 * (ys + ye);
                g->br = 0.5 * sqrt((xe - xs) * (xe - xs) + (ye - ys) * (ye - ys));
            }
        } else {
            clo_bound(r, i);
        }
    }
    g->br += 1e-9 + 1e-12 * g->br;
    r->x0[i + 1] = xe;
    r->y0[i + 1] = ye;
}

/* The segments the road is made of: the YAML centre line or an OpenDRIVE
 * road's driven lane (odr_ext_segments). */
static const vd_road_segment *road_segments(const vd_road_params *p, int *np)
{
    if (p && p->ext)
        return odr_ext_segments(p->ext, np);
    int n = p ? p->n_segments : 0;
    *np = n < 0 ? 0 : n > VD_MAX_SEGMENTS ? VD_MAX_SEGMENTS : n;
    return p ? p->segments : NULL;
}

/* The arrays: the struct's buffers when they hold the road, else the heap
 * (OpenDRIVE). 0, or -1 when memory runs out. */
static int road_storage(vd_road *r, int nseg, int nknot)
{
    if (nseg <= VD_MAX_SEGMENTS && nknot <= VD_ROAD_MAX_KNOTS) {
        r->s0 = r->b_s0;
        r->x0 = r->b_x0;
        r->y0 = r->b_y0;
        r->h0 = r->b_h0;
        r->seg = r->b_seg;
        r->knot = r->b_knot;
        return 0;
    }
    size_t n = (size_t)nseg + 1;
    r->heap = 1;
    r->s0 = calloc(4 * n, sizeof(double));
    r->seg = calloc(n, sizeof *r->seg);
    r->knot = calloc((size_t)nknot, sizeof *r->knot);
    if (!r->s0 || !r->seg || !r->knot)
        return -1;
    r->x0 = r->s0 + n;
    r->y0 = r->s0 + 2 * n;
    r->h0 = r->s0 + 3 * n;
    return 0;
}

void vd_road_free(vd_road *r)
{
    if (r->heap) {
        free(r->s0);
        free(r->seg);
        free(r->knot);
    }
    r->heap = 0;
    r->s0 = r->x0 = r->y0 = r->h0 = NULL;
    r->seg = NULL;
    r->knot = NULL;
}

/* Knot budget: m + 1 per arc or clothoid; a YAML road's is
 * VD_ROAD_MAX_KNOTS (so its evaluation never changes), a longer road gets
 * 16 per segment more. */
static int knot_budget(int nseg)
{
    return nseg <= VD_MAX_SEGMENTS ? VD_ROAD_MAX_KNOTS : VD_ROAD_MAX_KNOTS + 16 * nseg;
}

/* Scratch of init: the pieces and the clearances' work arrays. */
typedef struct init_work {
    double *want;
    piece *pc;
    double *cw;
} init_work;

static void free_work(init_work *w)
{
    free(w->want);
    free(w->pc);
    free(w->cw);
}

static void set_start(vd_road *r, const vd_road_params *p);

static void road_reset(vd_road *r, const vd_road_params *p)
{
    memset(r, 0, sizeof *r);
    r->p = p;
    road_storage(r, 0, 0);
    set_start(r, p);
}

static void set_start(vd_road *r, const vd_road_params *p)
{
    r->s0[0] = 0.0;
    r->x0[0] = p ? p->x0 : 0.0;
    r->y0[0] = p ? p->y0 : 0.0;
    r->h0[0] = p ? p->heading : 0.0;
    if (p && p->ext)
        odr_ext_start(p->ext, &r->x0[0], &r->y0[0], &r->h0[0]);
    r->flat = !p || (!p->ext && p->grade == 0.0 && p->crossfall == 0.0 && p->n_bumps <= 0);
}

static vd_status init_fail(vd_road *r, const vd_road_params *p, init_work *w)
{
    free_work(w);
    vd_road_free(r);
    road_reset(r, NULL);
    r->p = p;
    return VD_ERR_INTERNAL;
}

/* poses, knots, bounding circles, pieces; the clearances */
static void init_place(vd_road *r, const vd_road_params *p, int n, double scale, init_work *w)
{
    static const double pinf = BIG;
    piece *pc = w->pc;
    int npc = 1, nk = 0; /* pc[0]: the start continuation, below */
    for (int i = 0; i < n; i++)
        place_segment(r, i, r->seg[i].kind == K_LINE ? 0.0 : w->want[i], scale, &nk, pc, &npc);
    r->nknots = nk;
    r->seg[n].c = vd_cos(r->h0[n]);
    r->seg[n].sn = vd_sin(r->h0[n]);
    if (n == 0) {
        r->clear_before = r->clear_after = BIG;
        return;
    }
    if (p->closed) { /* a lap: no continuations, the joint is inside the line */
        r->closed = 1;
        r->lap = r->s0[n];
        memmove(pc, pc + 1, (size_t)(npc - 1) * sizeof pc[0]);
        init_clearance(pc, npc - 1, 1, w->cw);
        return;
    }
    pc[0] = (piece){r->x0[0], r->y0[0], -r->seg[0].c,    -r->seg[0].sn, pinf, 0.0, 0.0,
                    0.0,      1,        &r->clear_before};
    pc[npc++] = (piece){r->x0[n], r->y0[n], r->seg[n].c, r->seg[n].sn,   pinf, 0.0,
                        0.0,      0.0,      1,           &r->clear_after};
    init_clearance(pc, npc, 0, w->cw);
}

vd_status vd_road_init(vd_road *r, const vd_road_params *p)
{
    road_reset(r, p);
    int np = 0;
    const vd_road_segment *segs = road_segments(p, &np);
    int budget = knot_budget(np);
    init_work w = {NULL, NULL, NULL};
    double want_b[VD_MAX_SEGMENTS];
    piece pc_b[MAX_PIECES];
    double cw_b[3 * MAX_PIECES];
    size_t maxpc = (size_t)budget + (size_t)np + 2;
    if (np > VD_MAX_SEGMENTS) {
        w.want = calloc((size_t)np, sizeof *w.want);
        w.pc = calloc(maxpc, sizeof *w.pc);
        w.cw = calloc(3 * maxpc, sizeof *w.cw);
        if (!w.want || !w.pc || !w.cw || road_storage(r, np, budget) != 0)
            return init_fail(r, p, &w);
        set_start(r, p);
    }
    init_work use = {w.want ? w.want : want_b, w.pc ? w.pc : pc_b, w.cw ? w.cw : cw_b};
    double wsum = 0.0;
    int ncurved = 0;
    int n = plan_segments(r, segs, np, use.want, &wsum, &ncurved);
    r->n = n;
    double scale = wsum + ncurved > budget ? (double)(budget - 2 * ncurved) / wsum : 1.0;
    init_place(r, p, n, scale, &use);
    free_work(&w);
    return VD_OK;
}

/* ---- the public queries ----------------------------------------------------------- */
void vd_road_point(const vd_road *r, double s, double off, double *x, double *y, double *heading,
                   double *kappa)
{
    int n = r->n;
    double cx, cy, c, sn, h, k = 0.0;
    if (r->closed) { /* any lap's station: the first lap's (NaN stays NaN) */
        s = fmod(s, r->lap);
        s = s < 0.0 ? s + r->lap : s;
        s = s >= r->lap ? 0.0 : s;
    }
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

double vd_road_unwrap(const vd_road *r, double s, double near)
{
    if (!r->closed)
        return s;
    return s + floor((near - s) / r->lap + 0.5) * r->lap;
}

/* raised cosine (1 + cos(2 pi d / e)) / 2 for |d| < e / 2, and its slope */
static void bump_w(double d, double e, double *w, double *dw)
{
    double a = 2.0 * VD_PI * d / e;
    *w = 0.5 * (1.0 + vd_cos(a));
    *dw = -VD_PI / e * vd_sin(a);
}

void vd_road_query(const vd_road *r, double x, double y, int *hint, double *h, double n[3],
                   double *mu, double *s, double *off)
{
    /* a level road with one friction: nothing depends on where the point
     * is, unless the caller asks for the track coordinates */
    if (r->flat && !s && !off && (!r->p || r->p->n_zones == 0)) {
        *h = 0.0;
        n[0] = 0.0;
        n[1] = 0.0;
        n[2] = 1.0;
        *mu = r->p ? r->p->mu : 1.0;
        return;
    }
    foot f;
    locate(r, x, y, hint, &f);
    double st = f.s, of = (y - f.y) * f.c - (x - f.x) * f.sn;
    if (s)
        *s = st;
    if (off)
        *off = of;
    const vd_road_params *p = r->p;
    if (p && p->ext) {
        odr_ext_surface(p->ext, p->mu, st, of, f.k, f.c, f.sn, h, n, mu);
        return;
    }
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

void vd_road_edges(const vd_road *r, double s, double *left, double *right)
{
    const vd_road_params *p = r->p;
    if (p && p->ext) {
        odr_ext_edges(p->ext, s, left, right);
        return;
    }
    double hw = p ? p->half_width : 1e4;
    *left = hw;
    *right = -hw;
}
