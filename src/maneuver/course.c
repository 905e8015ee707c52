/* vdtest — the course of a closed-loop maneuver: cones and the CG set-point
 * offset r_d(s) (see course.h); the types build theirs (slalom.c,
 * iso3888-1.c, iso3888-2.c, path.c) from these pieces. */
#include <math.h>
#include <string.h>

#include "course.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"


/* quintic smoothstep and its derivatives on [0, 1] */
static void smooth(double x, double *p, double *dp, double *ddp)
{
    if (x <= 0.0) {
        *p = *dp = *ddp = 0.0;
        return;
    }
    if (x >= 1.0) {
        *p = 1.0;
        *dp = *ddp = 0.0;
        return;
    }
    double x2 = x * x, x3 = x2 * x;
    *p = x3 * (10.0 - 15.0 * x + 6.0 * x2);
    *dp = 30.0 * x2 * (1.0 - x) * (1.0 - x);
    *ddp = 60.0 * x * (1.0 - x) * (1.0 - 2.0 * x);
}

void vd_course_add_cone(vd_course *c, double s, double r)
{
    if (c->n_cones < VD_MAX_CONES) {
        c->cones[c->n_cones].s = s;
        c->cones[c->n_cones].r = r;
        c->n_cones++;
    }
}

/* A gated lane [s0, s1] centred at rc, width w between the cones' inner
 * edges (cones of radius rad): cone pairs at both ends and about every 3 m
 * between. */
int vd_course_lane_gates(double s0, double s1)
{
    int n = (int)ceil((s1 - s0) / 3.0);
    return n < 1 ? 1 : n;
}

void vd_course_add_lane(vd_course *c, double s0, double s1, double rc, double w, double rad)
{
    int n = vd_course_lane_gates(s0, s1);
    for (int i = 0; i <= n; i++) {
        double s = s0 + (s1 - s0) * i / n;
        vd_course_add_cone(c, s, rc + 0.5 * w + rad);
        vd_course_add_cone(c, s, rc - 0.5 * w - rad);
    }
}

void vd_course_add_hold(vd_course *c, double s0, double s1, double r)
{
    if (c->n_holds < VD_COURSE_MAX_PIECES) {
        c->hs0[c->n_holds] = s0;
        c->hs1[c->n_holds] = s1;
        c->hr[c->n_holds] = r;
        c->n_holds++;
    }
}

/* The by-station index of the cones (course.h: by_s, s_sorted, last_of). */
static void vd_course_sort_cones(vd_course *c)
{
    /* insertion sort by (station, index): at most VD_MAX_CONES, once */
    for (int i = 0; i < c->n_cones; i++) {
        int j = i;
        while (j > 0 && c->s_sorted[j - 1] > c->cones[i].s) {
            c->by_s[j] = c->by_s[j - 1];
            c->s_sorted[j] = c->s_sorted[j - 1];
            j--;
        }
        c->by_s[j] = i;
        c->s_sorted[j] = c->cones[i].s;
    }
    for (int j = 0; j < c->n_cones; j++)
        c->last_of[j] = j > 0 && c->last_of[j - 1] > c->by_s[j] ? c->last_of[j - 1] : c->by_s[j];
}

void vd_course_place(vd_course *c, int n_listed, const vd_cone *listed, const vd_road *road)
{
    if (n_listed > 0) { /* listed cones replace the generated ones */
        c->n_cones = 0;
        for (int i = 0; i < n_listed; i++)
            vd_course_add_cone(c, listed[i].s, listed[i].r);
    }
    for (int i = 0; i < c->n_cones; i++) {
        double h, k;
        vd_road_point(road, c->cones[i].s, c->cones[i].r, &c->cx[i], &c->cy[i], &h, &k);
    }
    vd_course_sort_cones(c);
}


void vd_course_offset(const vd_course *c, double s, double *r, double *dr, double *ddr)
{
    *r = *dr = *ddr = 0.0;
    if (c->slalom) {
        /* between cones i and i+1 (spacing L, tau = (s - s_i)/L):
         *   r = p_i + (p_i+1 - p_i) (1 - cos(pi tau))/2,
         * zero slope at the cones and curvature (p_i+1 - p_i)/2 (pi/L)^2
         * there; for equidistant cones on the centre line this is the sine
         * A cos(pi (s - s_0)/L). Entry over one spacing before the first
         * cone and exit after the last by quintic Hermite curves that match
         * offset, slope (0) and curvature at the cone and are straight and
         * level at their far ends: no jump in the demand anywhere, the full
         * lateral acceleration at the first cone. */
        int n = c->n_path;
        if (n < 2)
            return;
        const double *ps = c->ps, *pr = c->pr;
        if (s >= ps[0] && s <= ps[n - 1]) {
            int lo = 0, hi = n - 1; /* ps[lo] <= s <= ps[hi] */
            while (hi - lo > 1) {
                int mid = (lo + hi) / 2;
                if (ps[mid] <= s)
                    lo = mid;
                else
                    hi = mid;
            }
            double L = ps[hi] - ps[lo], D = pr[hi] - pr[lo], k = VD_PI / L;
            double ph = k * (s - ps[lo]), cs, sn;
            vd_sincos(ph, &sn, &cs);
            *r = pr[lo] + 0.5 * D * (1.0 - cs);
            *dr = 0.5 * D * k * sn;
            *ddr = 0.5 * D * k * k * cs;
            return;
        }
        double L, tau, sign, end_r, end_c;
        if (s < ps[0]) {
            L = ps[1] - ps[0];
            tau = (s - (ps[0] - L)) / L; /* 0 at the entry, 1 at the first cone */
            sign = 1.0;
            end_r = pr[0];
            end_c = 0.5 * (pr[1] - pr[0]) * (VD_PI / L) * (VD_PI / L);
        } else {
            L = ps[n - 1] - ps[n - 2];
            tau = (ps[n - 1] + L - s) / L; /* mirrored: 1 at the last cone */
            sign = -1.0;
            end_r = pr[n - 1];
            end_c = -0.5 * (pr[n - 1] - pr[n - 2]) * (VD_PI / L) * (VD_PI / L);
        }
        if (tau <= 0.0)
            return;
        double t2 = tau * tau, t3 = t2 * tau, t4 = t3 * tau, t5 = t4 * tau;
        double h, dh, ddh; /* offset basis: the quintic smoothstep */
        smooth(tau, &h, &dh, &ddh);
        /* curvature basis: g(0) = g'(0) = g''(0) = g(1) = g'(1) = 0, g''(1) = 1 */
        double gg = 0.5 * t3 - t4 + 0.5 * t5, dg = 1.5 * t2 - 4 * t3 + 2.5 * t4,
               ddg = 3 * tau - 12 * t2 + 10 * t3;
        double cl2 = end_c * L * L;
        *r = end_r * h + cl2 * gg;
        *dr = sign * (end_r * dh + cl2 * dg) / L;
        *ddr = (end_r * ddh + cl2 * ddg) / (L * L);
        return;
    }
    if (c->n_knots > 0) {
        int i0;
        double w[4], dw[4], ddw[4];
        if (!vd_course_spline_basis(c, s, &i0, w, dw, ddw)) {
            *r = s < c->k_s0 + c->k_h ? c->kc[1] : c->kc[c->n_knots - 2];
            return;
        }
        for (int k = 0; k < 4; k++) {
            *r += w[k] * c->kc[i0 + k];
            *dr += dw[k] * c->kc[i0 + k];
            *ddr += ddw[k] * c->kc[i0 + k];
        }
        return;
    }
    if (c->table) {
        double d;
        if (c->lap > 0.0) {
            s = fmod(s, c->lap);
            s = s < 0.0 ? s + c->lap : s;
        }
        *r = vd_curve_eval_d(c->table, s, &d);
        *dr = d;
        return;
    }
    for (int i = 0; i < c->n_holds; i++) {
        if (s <= c->hs1[i]) {
            if (s >= c->hs0[i] || i == 0) {
                *r = c->hr[i];
                return;
            }
            /* transition from hold i-1 to hold i */
            double L = c->hs0[i] - c->hs1[i - 1];
            double x = (s - c->hs1[i - 1]) / L, p, dp, ddp;
            smooth(x, &p, &dp, &ddp);
            double A = c->hr[i] - c->hr[i - 1];
            *r = c->hr[i - 1] + A * p;
            *dr = A * dp / L;
            *ddr = A * ddp / (L * L);
            return;
        }
    }
    if (c->n_holds > 0)
        *r = c->hr[c->n_holds - 1];
}

/* Uniform cubic B-spline: on [s_i, s_i+1] (t in [0, 1]) the control points
 * i-1 .. i+2 with the weights (1-t)^3/6, (3t^3 - 6t^2 + 4)/6,
 * (-3t^3 + 3t^2 + 3t + 1)/6, t^3/6: C2 everywhere, r'' piecewise linear
 * between the knots (de Boor, A Practical Guide to Splines). */
int vd_course_spline_basis(const vd_course *c, double s, int *i0, double w[4], double dw[4],
                           double ddw[4])
{
    int n = c->n_knots;
    double h = c->k_h, u = (s - c->k_s0) / h;
    if (n < 4 || !(u >= 1.0) || u > (double)(n - 2))
        return 0;
    int i = (int)floor(u);
    if (i > n - 3)
        i = n - 3;
    double t = u - i, t2 = t * t, t3 = t2 * t, m = 1.0 - t;
    w[0] = m * m * m / 6.0;
    w[1] = (3.0 * t3 - 6.0 * t2 + 4.0) / 6.0;
    w[2] = (-3.0 * t3 + 3.0 * t2 + 3.0 * t + 1.0) / 6.0;
    w[3] = t3 / 6.0;
    dw[0] = -0.5 * m * m / h;
    dw[1] = (1.5 * t2 - 2.0 * t) / h;
    dw[2] = (-1.5 * t2 + t + 0.5) / h;
    dw[3] = 0.5 * t2 / h;
    ddw[0] = m / (h * h);
    ddw[1] = (3.0 * t - 2.0) / (h * h);
    ddw[2] = (1.0 - 3.0 * t) / (h * h);
    ddw[3] = t / (h * h);
    *i0 = i - 1;
    return 1;
}
