/* vdtest — courses: ISO slalom (VEDYNA paper), ISO 3888-1 double lane
 * change, ISO 3888-2 obstacle avoidance; cones from the standard's section
 * lengths and the vehicle's width (REFERENCE.md s.3), or listed. */
#include <math.h>
#include <string.h>

#include "course.h"
#include "vdtest/vmath.h"

#define PI 3.14159265358979323846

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

static void add_cone(vd_course *c, double s, double r)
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
static void add_lane(vd_course *c, double s0, double s1, double rc, double w, double rad)
{
    int n = (int)ceil((s1 - s0) / 3.0);
    if (n < 1)
        n = 1;
    for (int i = 0; i <= n; i++) {
        double s = s0 + (s1 - s0) * i / n;
        add_cone(c, s, rc + 0.5 * w + rad);
        add_cone(c, s, rc - 0.5 * w - rad);
    }
}

static void add_hold(vd_course *c, double s0, double s1, double r)
{
    if (c->n_holds < VD_COURSE_MAX_PIECES) {
        c->hs0[c->n_holds] = s0;
        c->hs1[c->n_holds] = s1;
        c->hr[c->n_holds] = r;
        c->n_holds++;
    }
}

void vd_course_build(const vd_scenario *sc, const vd_vehicle_params *veh, const vd_road *road,
                     vd_course *c)
{
    const vd_maneuver_params *mp = &sc->maneuver;
    memset(c, 0, sizeof *c);
    double w = veh->dimensions.width;
    double s0 = mp->start_station;
    switch (mp->type) {
    case VD_MAN_SLALOM: {
        /* cones: the standard's (equidistant on the centre line) or the
         * scenario's list; either way the set point goes through them */
        c->slalom = 1;
        int n = mp->n_cones > 0 ? mp->n_cones : mp->n_slalom_cones;
        for (int i = 0; i < n && i < VD_MAX_CONES; i++) {
            double cs = mp->n_cones > 0 ? mp->cones[i].s : s0 + i * mp->cone_spacing;
            double cr = mp->n_cones > 0 ? mp->cones[i].r : 0.0;
            /* insertion by station (a list need not be in order) */
            int k = c->n_path;
            while (k > 0 && c->ps[k - 1] > cs) {
                c->ps[k] = c->ps[k - 1];
                c->pr[k] = c->pr[k - 1];
                k--;
            }
            c->ps[k] = cs;
            c->pr[k] = cr;
            c->n_path++;
        }
        for (int i = 0; i < c->n_path; i++)
            c->pr[i] += (i % 2 ? -1.0 : 1.0) * mp->amplitude;
        double first = c->n_path > 1 ? c->ps[1] - c->ps[0] : mp->cone_spacing;
        double last = c->n_path > 1 ? c->ps[c->n_path - 1] - c->ps[c->n_path - 2] : mp->cone_spacing;
        c->s_begin = c->ps[0] - first;
        c->s_end = c->ps[c->n_path - 1] + last;
        if (mp->n_cones == 0)
            for (int i = 0; i < c->n_path; i++)
                add_cone(c, c->ps[i], 0.0);
        break;
    }
    case VD_MAN_ISO3888_1: {
        /* sections 15 / 30 / 25 / 25 / 15 / 15 m; lane widths 1.1 w + 0.25,
         * 1.2 w + 0.25, 1.3 w + 0.25; the avoidance lane's centre is
         * lane_offset to the left of the entry lane's */
        double w1 = 1.1 * w + 0.25, w3 = 1.2 * w + 0.25, w5 = 1.3 * w + 0.25;
        double a = s0, b = a + 15.0, c3 = b + 30.0, d3 = c3 + 25.0, e5 = d3 + 25.0,
               f5 = e5 + 30.0;
        double off = mp->lane_offset;
        add_lane(c, a, b, 0.0, w1, mp->cone_radius);
        add_lane(c, c3, d3, off, w3, mp->cone_radius);
        add_lane(c, e5, f5, 0.0, w5, mp->cone_radius);
        /* the set point keeps the lane centres and changes lane with quintic
         * transitions that start and end inside the lanes, where the
         * lanes leave room: 60 % of the free half width at the gates */
        add_hold(c, -1e9, b - 0.2 * 30.0, 0.0);
        add_hold(c, c3 + 0.2 * 30.0, d3 - 0.2 * 25.0, off);
        add_hold(c, e5 + 0.2 * 25.0, 1e9, 0.0);
        c->s_begin = a;
        c->s_end = f5;
        break;
    }
    case VD_MAN_ISO3888_2: {
        /* 12 m (1.1 w + 0.25) / 13.5 m / 11 m (w + 1; its right edge 1 m
         * left of lane 1's left edge) / 12.5 m / 12 m (1.3 w + 0.25, >= 3 m) */
        double w1 = 1.1 * w + 0.25, w3 = w + 1.0, w5 = fmax(1.3 * w + 0.25, 3.0);
        double a = s0, b = a + 12.0, c3 = b + 13.5, d3 = c3 + 11.0, e5 = d3 + 12.5,
               f5 = e5 + 12.0;
        double r3 = 0.5 * w1 + 1.0 + 0.5 * w3; /* centre of the avoidance lane */
        /* lane 5's right edge in line with lane 1's right edge */
        double r5 = -0.5 * w1 + 0.5 * w5;
        add_lane(c, a, b, 0.0, w1, mp->cone_radius);
        add_lane(c, c3, d3, r3, w3, mp->cone_radius);
        add_lane(c, e5, f5, r5, w5, mp->cone_radius);
        /* the set point swerves from lane 1's right half to the avoidance
         * lane's centre, starting 3 m before lane 1 ends and arriving 4.5 m
         * into lane 3 (the corners just clear the gates at a car's yaw
         * angle of ~4 deg), then back to lane 5's centre */
        add_hold(c, -1e9, b - 3.0, -0.1);
        add_hold(c, c3 + 4.5, d3 - 3.5, r3);
        add_hold(c, e5 + 5.0, 1e9, r5);
        c->s_begin = a;
        c->s_end = f5;
        break;
    }
    case VD_MAN_PATH:
        if (mp->path_offset.n > 0)
            c->table = &mp->path_offset;
        c->lap = road->closed ? road->lap : 0.0; /* the same offsets every lap */
        c->s_begin = s0;
        c->s_end = 1e30;
        break;
    default:
        c->s_begin = s0;
        c->s_end = 1e30;
        break;
    }
    if (mp->n_cones > 0) { /* listed cones replace the generated ones */
        c->n_cones = 0;
        for (int i = 0; i < mp->n_cones; i++)
            add_cone(c, mp->cones[i].s, mp->cones[i].r);
    }
    for (int i = 0; i < c->n_cones; i++) {
        double h, k;
        vd_road_point(road, c->cones[i].s, c->cones[i].r, &c->cx[i], &c->cy[i], &h, &k);
    }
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
            double L = ps[hi] - ps[lo], D = pr[hi] - pr[lo], k = PI / L;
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
            end_c = 0.5 * (pr[1] - pr[0]) * (PI / L) * (PI / L);
        } else {
            L = ps[n - 1] - ps[n - 2];
            tau = (ps[n - 1] + L - s) / L; /* mirrored: 1 at the last cone */
            sign = -1.0;
            end_r = pr[n - 1];
            end_c = -0.5 * (pr[n - 1] - pr[n - 2]) * (PI / L) * (PI / L);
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
