/* vdtest — OpenDRIVE reference-line geometry, exact: each planView record
 * from its stated start. line and arc in closed form (the arc by its chord
 * 2 sin(k u / 2) / k in the direction hdg + k u / 2), spiral by composite
 * 8-point Gauss-Legendre quadrature of (cos, sin) of the heading
 * hdg + k0 u + k' u^2 / 2 on panels over which the heading turns at most
 * 0.25 rad (error far below 1e-12 m per metre), poly3 and paramPoly3 by
 * direct polynomial evaluation at the parameter whose arc length (the same
 * quadrature of the speed) is the station. paramPoly3 with pRange
 * arcLength runs p over [0, length], normalized over [0, 1]; in both the
 * station is the curve's true arc length scaled so that the record ends at
 * its stated length (a file's p is rarely the exact arc length). */
#include <math.h>
#include <stddef.h>

#include "odr.h"

#define PANEL_TURN 0.25
#define ARCLEN_PANELS 32

static const double gl_x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290,
                               -0.1834346424956498, 0.1834346424956498,  0.5255324099163290,
                               0.7966664774136267,  0.9602898564975363};
static const double gl_w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873,
                               0.3626837833783620, 0.3626837833783620, 0.3137066458778873,
                               0.2223810344533745, 0.1012285362903763};

static void spiral_pos(const odr_geo *g, double u, double *x, double *y)
{
    double dk = (g->k1 - g->k0) / g->len;
    double turn = fabs(g->k0) * u + 0.5 * fabs(dk) * u * u;
    int np = (int)ceil(turn / PANEL_TURN);
    np = np < 1 ? 1 : np > 1000000 ? 1000000 : np;
    double h = u / np, sx = 0.0, sy = 0.0;
    for (int i = 0; i < np; i++) {
        double m = (i + 0.5) * h;
        for (int q = 0; q < 8; q++) {
            double t = m + 0.5 * h * gl_x[q];
            double ph = g->hdg + t * (g->k0 + 0.5 * dk * t);
            sx += gl_w[q] * cos(ph);
            sy += gl_w[q] * sin(ph);
        }
    }
    *x = g->x + 0.5 * h * sx;
    *y = g->y + 0.5 * h * sy;
}

/* local (U, V) of poly3 / paramPoly3 at parameter p and its derivatives */
static void poly_uv(const odr_geo *g, double p, double uv[2], double d1[2], double d2[2])
{
    if (g->kind == ODR_POLY3) {
        const double *c = g->c;
        uv[0] = p;
        uv[1] = c[0] + p * (c[1] + p * (c[2] + p * c[3]));
        d1[0] = 1.0;
        d1[1] = c[1] + p * (2.0 * c[2] + 3.0 * p * c[3]);
        d2[0] = 0.0;
        d2[1] = 2.0 * c[2] + 6.0 * p * c[3];
        return;
    }
    for (int a = 0; a < 2; a++) {
        const double *c = g->c + 4 * a;
        uv[a] = c[0] + p * (c[1] + p * (c[2] + p * c[3]));
        d1[a] = c[1] + p * (2.0 * c[2] + 3.0 * p * c[3]);
        d2[a] = 2.0 * c[2] + 6.0 * p * c[3];
    }
}

static double speed(const odr_geo *g, double p)
{
    double uv[2], d1[2], d2[2];
    poly_uv(g, p, uv, d1, d2);
    return hypot(d1[0], d1[1]);
}

static double gl_len(const odr_geo *g, double a, double b)
{
    double m = 0.5 * (a + b), h = 0.5 * (b - a), s = 0.0;
    for (int q = 0; q < 8; q++)
        s += gl_w[q] * speed(g, m + h * gl_x[q]);
    return h * s;
}

/* arc length from 0 to p (panels of pmax / ARCLEN_PANELS) */
static double arclen(const odr_geo *g, double p)
{
    double w = g->pmax / ARCLEN_PANELS, s = 0.0;
    int k = 0;
    for (; k < ARCLEN_PANELS && (k + 1) * w <= p; k++)
        s += gl_len(g, k * w, (k + 1) * w);
    double a = k * w;
    return p > a ? s + gl_len(g, a, p) : s;
}

static double find_p(const odr_geo *g, double target)
{
    double p = g->plen > 0.0 ? target / g->plen * g->pmax : 0.0;
    for (int it = 0; it < 40; it++) {
        double v = speed(g, p);
        if (!(v > 0.0))
            break;
        double d = (arclen(g, p) - target) / v;
        p -= d;
        if (fabs(d) < 1e-14 * (1.0 + g->pmax))
            break;
    }
    return p;
}

void odr_geo_prepare(odr_geo *g)
{
    if (g->kind == ODR_POLY3) {
        /* u at the end: where the arc length is the stated length */
        g->pmax = g->len;
        g->plen = g->len;
        double target = g->len;
        for (int it = 0; it < 3; it++) { /* widen pmax until the panels cover the record */
            g->plen = arclen(g, g->pmax);
            g->pmax = find_p(g, target);
        }
        g->plen = arclen(g, g->pmax);
    } else if (g->kind == ODR_PPOLY3) {
        g->pmax = g->normalized ? 1.0 : g->len;
        g->plen = arclen(g, g->pmax);
    }
}

static void poly_eval(const odr_geo *g, double ds, double *x, double *y, double *h, double *k)
{
    double p = ds <= 0.0 ? 0.0 : ds >= g->len ? g->pmax : find_p(g, ds / g->len * g->plen);
    double uv[2], d1[2], d2[2];
    poly_uv(g, p, uv, d1, d2);
    double c = cos(g->hdg), sn = sin(g->hdg);
    *x = g->x + c * uv[0] - sn * uv[1];
    *y = g->y + sn * uv[0] + c * uv[1];
    *h = g->hdg + atan2(d1[1], d1[0]);
    double v2 = d1[0] * d1[0] + d1[1] * d1[1];
    *k = v2 > 0.0 ? (d1[0] * d2[1] - d1[1] * d2[0]) / (v2 * sqrt(v2)) : 0.0;
}

void odr_geo_eval(const odr_geo *g, double ds, double *x, double *y, double *h, double *k)
{
    switch (g->kind) {
    case ODR_ARC:
    case ODR_LINE:
        if (g->kind == ODR_ARC && g->k0 != 0.0) {
            double hm = 0.5 * g->k0 * ds, chord = sin(hm) / (0.5 * g->k0);
            *x = g->x + chord * cos(g->hdg + hm);
            *y = g->y + chord * sin(g->hdg + hm);
            *h = g->hdg + g->k0 * ds;
            *k = g->k0;
            return;
        }
        *x = g->x + ds * cos(g->hdg);
        *y = g->y + ds * sin(g->hdg);
        *h = g->hdg;
        *k = 0.0;
        return;
    case ODR_SPIRAL: {
        double dk = (g->k1 - g->k0) / g->len;
        spiral_pos(g, ds, x, y);
        *h = g->hdg + ds * (g->k0 + 0.5 * dk * ds);
        *k = g->k0 + dk * ds;
        return;
    }
    default:
        poly_eval(g, ds, x, y, h, k);
        return;
    }
}

double odr_polys_eval(const odr_polys *ps, double s, double *deriv)
{
    if (ps->n == 0) {
        if (deriv)
            *deriv = 0.0;
        return 0.0;
    }
    int lo = 0, hi = ps->n - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (ps->p[mid].s <= s)
            lo = mid;
        else
            hi = mid - 1;
    }
    const odr_poly *q = &ps->p[lo];
    double d = s - q->s;
    d = d > 0.0 ? d : 0.0;
    if (deriv)
        *deriv = q->b + d * (2.0 * q->c + 3.0 * d * q->d);
    return q->a + d * (q->b + d * (q->c + d * q->d));
}

void odr_ref_eval(const odr_road *rd, double s, double *x, double *y, double *h, double *k)
{
    int lo = 0, hi = rd->ngeo - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (rd->geo[mid].s <= s)
            lo = mid;
        else
            hi = mid - 1;
    }
    const odr_geo *g = &rd->geo[lo];
    double ds = s - g->s;
    ds = ds > 0.0 ? (ds < g->len ? ds : g->len) : 0.0;
    odr_geo_eval(g, ds, x, y, h, k);
}

int odr_section_at(const odr_road *rd, double s)
{
    int i = 0;
    while (i + 1 < rd->nsec && rd->sec[i + 1].s <= s)
        i++;
    return i;
}

const odr_lane *odr_lane_find(const odr_section *sec, int id)
{
    for (int i = 0; i < sec->nlane; i++)
        if (sec->lane[i].id == id)
            return &sec->lane[i];
    return NULL;
}

double odr_lane_outer(const odr_road *rd, const odr_section *sec, double s, int id, double *dt)
{
    double dd, t = odr_polys_eval(&rd->offset, s, &dd);
    int sg = id > 0 ? 1 : -1;
    for (int j = sg; id != 0 && j != id + sg; j += sg) {
        const odr_lane *ln = odr_lane_find(sec, j);
        double d = 0.0;
        if (ln && ln->width.n == 0 && ln->border.n > 0) {
            t = odr_polys_eval(&ln->border, s - sec->s, &d);
            dd = d;
        } else if (ln) {
            t += sg * odr_polys_eval(&ln->width, s - sec->s, &d);
            dd += sg * d;
        }
    }
    if (dt)
        *dt = dd;
    return t;
}
