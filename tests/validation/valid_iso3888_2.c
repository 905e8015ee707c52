/* ISO 3888-2 with the planned line (src/maneuver/line.c; docs/model.md,
 * "The ISO 3888-2 line"): the line's geometry against the standard's
 * lanes, independent of the driver (the body clear of every cone, its peak
 * curvature below the old line's, its curvature continuous), and the
 * closed-loop runs of the entry-speed procedure for both cars. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../../src/maneuver/course.h"
#include "../test.h"
#include "valid_util.h"
#include "vdtest/config.h"
#include "vdtest/golden.h"

#define A0 60.0        /* the shipped scenario's start station [m] */
#define RAD 0.15       /* cone radius [m] (the default) */
#define MARGIN 0.05    /* the default line_margin [m] */
#define DS 0.005       /* sampling of the line [m] */
#define TRANSITION 8.0 /* the default line_transition [m] */

/* The standard's cones, written again from its numbers (docs/model.md):
 * section lengths 12 / 13.5 / 11 / 12.5 / 12 m, lane widths 1.1 w + 0.25,
 * w + 1 (its right edge 1 m left of lane 1's left edge), 1.3 w + 0.25 but
 * >= 3 m (its right edge in line with lane 1's), cone pairs at each lane's
 * ends and at most 3 m apart between, centres a radius outside the lane. */
typedef struct iso_cone {
    double s, r;
    int left;
} iso_cone;

static int iso_cones(double w, iso_cone *k)
{
    double len[3] = {12.0, 11.0, 12.0}, st[3] = {A0, A0 + 25.5, A0 + 49.0};
    double w1 = 1.1 * w + 0.25,
           wl[3] = {w1, w + 1.0, 1.3 * w + 0.25 < 3.0 ? 3.0 : 1.3 * w + 0.25};
    double lo[3] = {-w1 / 2, w1 / 2 + 1.0, -w1 / 2};
    int n = 0;
    for (int l = 0; l < 3; l++) {
        int gaps = (int)ceil(len[l] / 3.0);
        for (int g = 0; g <= gaps; g++) {
            double s = st[l] + len[l] * g / gaps;
            k[n++] = (iso_cone){s, lo[l] + wl[l] + RAD, 1};
            k[n++] = (iso_cone){s, lo[l] - RAD, 0};
        }
    }
    return n;
}

/* Smallest distance between the body (a rectangle hw either side of the
 * CG, xf ahead, xr behind, on the line's tangent) and a cone centre,
 * minus the cone's radius: the clearance the line leaves. */
static double clearance(const vd_course *c, const iso_cone *k, int nk, double hw, double xf,
                        double xr, double *at_s)
{
    double worst = 1e9;
    for (double s = A0 - 10.0; s < A0 + 75.0; s += DS) {
        double r, dr, ddr;
        vd_course_offset(c, s, &r, &dr, &ddr);
        double th = atan(dr), cs = cos(th), sn = sin(th);
        for (int i = 0; i < nk; i++) {
            double dx = k[i].s - s, dy = k[i].r - r;
            double xl = dx * cs + dy * sn, yl = -dx * sn + dy * cs;
            double ex = xl > xf ? xl - xf : (xl < -xr ? -xr - xl : 0.0);
            double ey = fabs(yl) > hw ? fabs(yl) - hw : 0.0;
            int beside = xl >= -xr - RAD && xl <= xf + RAD;
            if ((ex == 0.0 && ey == 0.0) || (beside && (k[i].left ? yl < 0 : yl > 0)))
                ey = -1.0; /* inside the body, or passed on the wrong side */
            double d = sqrt(ex * ex + ey * ey) * (ey < 0 ? -1.0 : 1.0) - RAD;
            if (d < worst) {
                worst = d;
                *at_s = s;
            }
        }
    }
    return worst;
}

/* The peak curvature of the old line (lane 1's right half, -0.1 m, to lane
 * 3's centre from 3 m before lane 1's end to 4.5 m into lane 3; then to
 * lane 5's centre from 3.5 m before lane 3's end to 5 m into lane 5; quintic
 * smoothsteps): A max|p''| / L^2, max|p''| = 10/sqrt(3) at x = (3 -+ sqrt 3)/6. */
static double old_peak(double w)
{
    double w1 = 1.1 * w + 0.25, r3 = w1 / 2 + 1.0 + (w + 1.0) / 2;
    double w5 = 1.3 * w + 0.25 < 3.0 ? 3.0 : 1.3 * w + 0.25, r5 = -w1 / 2 + w5 / 2;
    double k1 = fabs(r3 + 0.1) * 10.0 / sqrt(3.0) / (21.0 * 21.0);
    double k2 = fabs(r3 - r5) * 10.0 / sqrt(3.0) / (21.0 * 21.0);
    return k1 > k2 ? k1 : k2;
}

static void line_stats(const vd_course *c, double *kmax, double *jump)
{
    double prev = NAN;
    *kmax = 0.0;
    *jump = 0.0;
    for (double s = A0 - 10.0; s < A0 + 90.0; s += DS) {
        double r, dr, ddr;
        vd_course_offset(c, s, &r, &dr, &ddr);
        double k = ddr / pow(1.0 + dr * dr, 1.5);
        if (fabs(k) > *kmax)
            *kmax = fabs(k);
        if (!isnan(prev) && fabs(k - prev) > *jump)
            *jump = fabs(k - prev);
        prev = k;
    }
}

/* The line for each shipped car: every cone at least the margin from the
 * body (less 1 mm: the line's constraints take the body's edge at 16
 * stations per cone and the square root from the previous pass, each off by
 * well under a millimetre); the peak curvature below the old line's; no
 * step in the curvature: between samples DS apart it changes by at most
 * |dk/ds| DS, and |dk/ds| <= 4 k_max / h over a knot span h = 1 m of the
 * piecewise-linear r'' (a step would show as a change of the size of k). */
TEST(valid_iso3888_2_line)
{
    for (int v = 0; v < VALID_NVEH; v++) {
        vd_vehicle_params p;
        if (valid_vehicle(v, &p) != 0)
            return;
        vd_course *c = calloc(1, sizeof *c);
        vd_iso3888_2_course(c, &p, A0, RAD, MARGIN, TRANSITION);
        CHECK_MSG(c->n_knots > 0, "%s: the line did not converge", valid_vehicle_names[v]);
        iso_cone k[64];
        int nk = iso_cones(p.dimensions.width, k);
        CHECK(nk == c->n_cones);
        for (int i = 0; i < nk && i < c->n_cones; i++) {
            CHECK_NEAR(c->cones[i].s, k[i].s, 1e-9);
            CHECK_NEAR(c->cones[i].r, k[i].r, 1e-9);
        }
        double hw = 0.5 * p.dimensions.width,
               xf = p.cg_to_front_axle + p.dimensions.front_overhang;
        double xr = p.wheelbase - p.cg_to_front_axle + p.dimensions.rear_overhang, at = 0.0;
        double cl = clearance(c, k, nk, hw, xf, xr, &at);
        CHECK_MSG(cl >= MARGIN - 1e-3, "%s: clearance %.4f m at station %.2f m",
                  valid_vehicle_names[v], cl, at);
        double kmax, jump, kold = old_peak(p.dimensions.width);
        line_stats(c, &kmax, &jump);
        CHECK(kmax < kold);
        CHECK(jump <= 4.0 * kmax / c->k_h * DS * 1.01);
        /* the least peak curvature without the transition bound: the
         * course's own limit on any line (reported) */
        vd_course *c0 = calloc(1, sizeof *c0);
        double k0 = NAN, j0;
        vd_iso3888_2_course(c0, &p, A0, RAD, MARGIN, 0.5);
        if (c0->n_knots > 0)
            line_stats(c0, &k0, &j0);
        free(c0);
        vd_test_report("%s: without the transition bound peak curvature %.5f 1/m",
                       valid_vehicle_names[v], k0);
        vd_test_report("%s: clearance %.4f m (station %.2f), peak curvature %.5f 1/m (R %.1f m) "
                       "vs the old line's %.5f (R %.1f m), largest change over %.3f m %.2e 1/m",
                       valid_vehicle_names[v], cl, at, kmax, 1.0 / kmax, kold, 1.0 / kold, DS,
                       jump);
        if (getenv("VD_DUMP_LINE"))
            for (double s = A0 - 5; s < A0 + 80; s += 0.5) {
                double r, dr, ddr;
                vd_course_offset(c, s, &r, &dr, &ddr);
                printf("%.2f %.4f %.4f %.5f\n", s, r, dr, ddr);
            }
        free(c);
    }
}

/* The shipped scenario's cars: production cars of the class, ESC on. */
static const char *const esc_cars[VALID_NVEH] = {"sedan-1600-esc", "suv-1600-esc"};

/* The shipped scenario with vehicles/CAR.yaml and one more override (path
 * NULL: none), run with a 100 Hz CSV trace to TRACE (NULL: none). */
static int avoid_run(const char *car, const char *path, const char *value, const char *trace,
                     vd_scenario *sc, vd_vehicle_params *p, vd_result *res)
{
    char file[2048], veh[2048];
    snprintf(file, sizeof file, "%s/scenarios/iso3888-2-avoidance.yaml", vd_test_srcdir());
    snprintf(veh, sizeof veh, "%s/vehicles/%s.yaml", vd_test_srcdir(), car);
    vd_override ov[2] = {{"vehicle", veh}, {path, value}};
    static vd_errlist errs;
    memset(&errs, 0, sizeof errs);
    if (vd_config_load(file, ov, path ? 2 : 1, sc, p, &errs) != VD_OK) {
        CHECK_MSG(0, "%s: %s", car, errs.n ? errs.e[0].msg : "did not load");
        return -1;
    }
    vd_run_options opt = {.trace_path = trace, .format = VD_FMT_CSV, .output_rate = 100.0};
    vd_error err;
    memset(&err, 0, sizeof err);
    if (vd_run(sc, p, &opt, res, &err) != VD_OK) {
        CHECK_MSG(0, "%s: %s", car, err.msg);
        return -1;
    }
    return 0;
}

/* The station of the line's peak curvature. */
static double peak_station(const vd_course *c)
{
    double best = 0.0, at = A0;
    for (double s = A0; s < A0 + 75.0; s += DS) {
        double r, dr, ddr;
        vd_course_offset(c, s, &r, &dr, &ddr);
        double k = fabs(ddr) / pow(1.0 + dr * dr, 1.5);
        if (k > best) {
            best = k;
            at = s;
        }
    }
    return at;
}

/* The traced run's speed where its station first reaches s [m/s] (the
 * trace read back by the golden suite's reader, vd_tracefile). */
static double speed_at(const char *trace, double s)
{
    vd_tracefile t;
    vd_error err;
    if (vd_tracefile_read(trace, &t, &err) != VD_OK)
        return NAN;
    const double *st = vd_tracefile_col(&t, vd_tracefile_find(&t, "s"));
    const double *vx = vd_tracefile_col(&t, vd_tracefile_find(&t, "vx"));
    double v = NAN;
    for (size_t r = 0; st && vx && r < t.nrows && isnan(v); r++)
        if (st[r] >= s)
            v = vx[r];
    vd_tracefile_free(&t);
    return v;
}

/* The entry-speed procedure of the shipped scenario (ESC on, as production
 * cars are tested) for each car: the traced run (at max_pass_speed_kmh)
 * hits no cone and is a pass. The friction bounds it: a car that follows the
 * line needs v^2 k_max of lateral acceleration where the line peaks, at the
 * speed it has left there (coasting, and the ESC's braking), and neither
 * that nor the run's own largest a_y can exceed mu g (within 2 %: the
 * tires' peak friction at the run's loads is within 2 % of the road's mu).
 * The ESC raises the pass speed: with it switched off the same car passes
 * at a lower entry speed (its yaw overshoots at the reversal into lane 3).
 * The sedan reaches the 65-70 km/h credited to cars of its class. */
TEST(valid_iso3888_2_pass_speed)
{
    for (int v = 0; v < VALID_NVEH; v++) {
        static vd_scenario sc;
        static vd_vehicle_params p;
        static vd_result res;
        char trace[512];
        snprintf(trace, sizeof trace, "%s/vd_iso3888_2_%d.csv", vd_test_tmpdir(), v);
        if (avoid_run(esc_cars[v], NULL, NULL, trace, &sc, &p, &res) != 0)
            return;
        double vp = valid_kpi(&res, "max_pass_speed_kmh") / 3.6;
        CHECK_MSG(!isnan(vp), "%s: no speed passes", esc_cars[v]);
        CHECK(res.verdict == VD_PASS);
        CHECK(valid_kpi(&res, "cone_hits") == 0.0);
        CHECK_NEAR(valid_kpi(&res, "entry_speed_kmh") / 3.6, vp, 0.1); /* the traced run */
        vd_course *c = calloc(1, sizeof *c);
        vd_iso3888_2_course(c, &p, A0, RAD, MARGIN, TRANSITION);
        double kmax, jump, mug = sc.road.mu * VG, s_pk = peak_station(c);
        line_stats(c, &kmax, &jump);
        free(c);
        double v_pk = speed_at(trace, s_pk), ay_max = valid_kpi(&res, "max_ay_mps2");
        remove(trace);
        CHECK_MSG(v_pk * v_pk * kmax <= 1.02 * mug, "%s: %.2f m/s^2", esc_cars[v],
                  v_pk * v_pk * kmax);
        CHECK(ay_max <= 1.02 * mug);
        if (v == 0)
            CHECK_MSG(vp * 3.6 >= 65.0 - 1e-6, "sedan: %.0f km/h", vp * 3.6);
        if (avoid_run(esc_cars[v], "control", "{esc: off}", NULL, &sc, &p, &res) != 0)
            return;
        double v_off = valid_kpi(&res, "max_pass_speed_kmh") / 3.6;
        CHECK_MSG(v_off < vp, "%s: ESC off %.0f km/h, on %.0f", esc_cars[v], v_off * 3.6,
                  vp * 3.6);
        vd_test_report("%s: max pass speed %.0f km/h (ESC off %.0f); at the line's peak (station "
                       "%.1f m, k_max %.5f 1/m) %.1f km/h, demand v^2 k_max %.2f m/s^2; run's "
                       "max a_y %.2f, mu g %.2f",
                       esc_cars[v], vp * 3.6, v_off * 3.6, s_pk, kmax, v_pk * 3.6,
                       v_pk * v_pk * kmax, ay_max, mug);
    }
}
