/* vdtest — unit tests of the OpenDRIVE reader and geometry (src/road/odr*.c)
 * on the shipped roads/country-road.xodr and on records made here:
 * every record of the file ends where the next one states it starts; spiral
 * end points against the Fresnel series (k0 = 0) or Simpson's rule (k0 != 0),
 * arcs against the closed form, paramPoly3 against direct evaluation of its
 * cubics (both pRange kinds); the driven lane against the exact offset of
 * the reference line; friction, edges and height from the lanes and
 * profiles. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../../src/road/odr.h"
#include "../test.h"
#include "vdtest/road.h"

#define PI 3.14159265358979323846

static void country_path(char *buf, size_t n)
{
    snprintf(buf, n, "%s/roads/country-road.xodr", vd_test_srcdir());
}

static int load_country(odr_file *f)
{
    char path[1024], notes[600];
    vd_error err;
    country_path(path, sizeof path);
    vd_status st = odr_parse(path, NULL, 0, f, &err, notes, sizeof notes);
    CHECK_MSG(st == VD_OK, "%s:%d: %s", err.file, err.line, err.msg);
    return st == VD_OK ? 0 : -1;
}

/* The acceptance: for every geometry record, the previous record
 * evaluated to its end lands on the record's stated start: x, y within
 * 1e-6 m, hdg within 1e-9 rad. (roads/mkroads.py wrote the starts from
 * mpmath at 30 digits, printed to 17: the file itself is good to ~1e-13 m,
 * so what is measured is the evaluation.) */
TEST(odr_country_records_chain)
{
    odr_file f;
    if (load_country(&f))
        return;
    CHECK(f.nroad == 1);
    const odr_road *rd = &f.road[0];
    CHECK(rd->ngeo == 10);
    double worst_p = 0.0, worst_h = 0.0;
    for (int i = 1; i < rd->ngeo; i++) {
        const odr_geo *p = &rd->geo[i - 1], *g = &rd->geo[i];
        double x, y, h, k;
        odr_geo_eval(p, p->len, &x, &y, &h, &k);
        CHECK_NEAR(x, g->x, 1e-6);
        CHECK_NEAR(y, g->y, 1e-6);
        CHECK_NEAR(h, g->hdg, 1e-9);
        worst_p = fmax(worst_p, hypot(x - g->x, y - g->y));
        worst_h = fmax(worst_h, fabs(h - g->hdg));
    }
    printf("  country-road.xodr: worst record joint %.3g m, %.3g rad\n", worst_p, worst_h);
    odr_file_free(&f);
}

/* int_0^L cos, sin (c u^2) du by the Fresnel series (an independent method:
 * the code integrates by Gauss-Legendre panels) */
static void fresnel_series(double c, double L, double *fx, double *fy)
{
    double sx = 0.0, sy = 0.0, t = c * L * L; /* the phase at L */
    double term = L;                          /* L t^n / n! */
    for (int n = 0; n < 40; n++) {
        double v = term / (2 * n + 1);
        switch (n % 4) {
        case 0:
            sx += v;
            break;
        case 1:
            sy += v;
            break;
        case 2:
            sx -= v;
            break;
        default:
            sy -= v;
            break;
        }
        term *= t / (n + 1);
    }
    *fx = sx;
    *fy = sy;
}

/* Simpson's rule, 200000 intervals: error ~ L^5 max|f''''| / (180 N^4),
 * below 1e-12 m for the road's spirals (phase derivatives <= 0.01 / m) */
static void simpson(double h0, double k0, double dk, double L, double *fx, double *fy)
{
    const int N = 200000;
    double sx = 0.0, sy = 0.0, hh = L / N;
    for (int i = 0; i <= N; i++) {
        double u = i * hh, ph = h0 + k0 * u + 0.5 * dk * u * u;
        double w = i == 0 || i == N ? 1.0 : i % 2 ? 4.0 : 2.0;
        sx += w * cos(ph);
        sy += w * sin(ph);
    }
    *fx = sx * hh / 3.0;
    *fy = sy * hh / 3.0;
}

/* Spirals and arcs of the file: the end point from the record's start by
 * an independent formula, within 1e-9 m (both sides are good to ~1e-12 m;
 * 1e-9 leaves room for the rounding of 17-digit starts). */
TEST(odr_spiral_arc_end_points)
{
    odr_file f;
    if (load_country(&f))
        return;
    const odr_road *rd = &f.road[0];
    int nsp = 0, narc = 0;
    for (int i = 0; i < rd->ngeo; i++) {
        const odr_geo *g = &rd->geo[i];
        double x, y, h, k, ex, ey;
        odr_geo_eval(g, g->len, &x, &y, &h, &k);
        if (g->kind == ODR_ARC) {
            ex = g->x + (sin(g->hdg + g->k0 * g->len) - sin(g->hdg)) / g->k0;
            ey = g->y - (cos(g->hdg + g->k0 * g->len) - cos(g->hdg)) / g->k0;
            narc++;
        } else if (g->kind == ODR_SPIRAL) {
            double dk = (g->k1 - g->k0) / g->len, fx, fy;
            if (g->k0 == 0.0) { /* the series in the record's own frame */
                fresnel_series(0.5 * dk, g->len, &fx, &fy);
                ex = g->x + fx * cos(g->hdg) - fy * sin(g->hdg);
                ey = g->y + fx * sin(g->hdg) + fy * cos(g->hdg);
            } else {
                simpson(g->hdg, g->k0, dk, g->len, &fx, &fy);
                ex = g->x + fx;
                ey = g->y + fy;
            }
            CHECK_NEAR(h, g->hdg + g->len * (g->k0 + 0.5 * dk * g->len), 1e-12);
            CHECK_NEAR(k, g->k1, 1e-15);
            nsp++;
        } else {
            continue;
        }
        CHECK_NEAR(x, ex, 1e-9);
        CHECK_NEAR(y, ey, 1e-9);
    }
    CHECK(nsp == 4 && narc == 2);
    odr_file_free(&f);
}

/* the station of a paramPoly3 at parameter p, independently: Simpson on
 * the speed, scaled to the stated length */
static double pp_station(const odr_geo *g, double p, double pmax)
{
    const int N = 20000;
    double total = 0.0, part = 0.0;
    for (int pass = 0; pass < 2; pass++) {
        double b = pass ? p : pmax, hh = b / N, s = 0.0;
        for (int i = 0; i <= N; i++) {
            double q = i * hh, du = g->c[1] + q * (2 * g->c[2] + 3 * q * g->c[3]);
            double dv = g->c[5] + q * (2 * g->c[6] + 3 * q * g->c[7]);
            s += (i == 0 || i == N ? 1.0 : i % 2 ? 4.0 : 2.0) * hypot(du, dv);
        }
        *(pass ? &part : &total) = s * hh / 3.0;
    }
    return part / total * g->len;
}

static void pp_direct(const odr_geo *g, double p, double *x, double *y)
{
    double u = g->c[0] + p * (g->c[1] + p * (g->c[2] + p * g->c[3]));
    double v = g->c[4] + p * (g->c[5] + p * (g->c[6] + p * g->c[7]));
    *x = g->x + u * cos(g->hdg) - v * sin(g->hdg);
    *y = g->y + u * sin(g->hdg) + v * cos(g->hdg);
}

/* paramPoly3 (the file's, pRange arcLength; and the same curve written
 * with pRange normalized): at parameters p the direct cubic evaluation
 * against the code at the station of p (Simpson's arc length; the code
 * inverts Gauss-Legendre arc lengths by Newton): 1e-8 m (Simpson's error
 * with 20000 intervals is ~1e-13 of the length; the rest is the inversion) */
TEST(odr_parampoly3_direct)
{
    odr_file f;
    if (load_country(&f))
        return;
    const odr_geo *g = &f.road[0].geo[9];
    CHECK(g->kind == ODR_PPOLY3 && !g->normalized);
    odr_geo n = *g; /* p' = p / len: the cubics' coefficients scaled */
    double L = g->len;
    n.normalized = 1;
    for (int a = 0; a < 2; a++)
        for (int j = 1; j < 4; j++)
            n.c[4 * a + j] = g->c[4 * a + j] * pow(L, j);
    odr_geo_prepare(&n);
    for (int i = 0; i <= 8; i++) {
        double p = L * i / 8.0, ds = pp_station(g, p, L), x, y, h, k, ex, ey;
        pp_direct(g, p, &ex, &ey);
        odr_geo_eval(g, ds, &x, &y, &h, &k);
        CHECK_NEAR(x, ex, 1e-8);
        CHECK_NEAR(y, ey, 1e-8);
        double du = g->c[1] + p * (2 * g->c[2] + 3 * p * g->c[3]);
        double dv = g->c[5] + p * (2 * g->c[6] + 3 * p * g->c[7]);
        CHECK_NEAR(h, g->hdg + atan2(dv, du), 1e-9);
        odr_geo_eval(&n, ds, &x, &y, &h, &k);
        CHECK_NEAR(x, ex, 1e-8);
        CHECK_NEAR(y, ey, 1e-8);
    }
    odr_file_free(&f);
}

static const vd_road_ext *country_lane(int lane)
{
    char path[1024], note[1400];
    vd_error err;
    const vd_road_ext *e = NULL;
    country_path(path, sizeof path);
    vd_status st = vd_odr_load(path, NULL, 0, "10", lane, &e, &err, note, sizeof note);
    CHECK_MSG(st == VD_OK, "%s:%d: %s", err.file, err.line, err.msg);
    return e;
}

/* The country road's lane `lane` as a scenario's road (mu 0.7 off the
 * lanes) in r; NULL when it did not load */
static const vd_road_ext *country_road(int lane, vd_road_params *p, vd_road *r)
{
    const vd_road_ext *e = country_lane(lane);
    if (!e)
        return NULL;
    memset(p, 0, sizeof *p);
    p->mu = 0.7;
    p->ext = e;
    CHECK(vd_road_init(r, p) == VD_OK);
    return e;
}

/* The driven lane -1 (1.625 m right of the reference line) as road.c
 * evaluates it against the exact offset of the exact reference line at
 * the mapped station, every 5 m: within 1e-4 m (the pieces' heading is
 * exact at every node and each piece's end within ~1e-7 m of the curve,
 * so the chain drifts by sums of those: measured 4.1e-5 m at 920 m; a
 * wrong offset, station map or heading is centimetres to metres off) */
TEST(odr_lane_centre_follows_offset)
{
    static vd_road_params p;
    static vd_road r;
    const vd_road_ext *e = country_road(-1, &p, &r);
    if (!e)
        return;
    double worst = 0.0, L = r.s0[r.n];
    for (double s = 0.0; s <= L; s += 5.0) {
        double x, y, h, k, rx, ry, rz, rh, rk, sup, w;
        vd_road_point(&r, s, 0.0, &x, &y, &h, &k);
        double sr = vd_road_ext_ref_station(e, s);
        vd_road_ext_reference(e, sr, &rx, &ry, &rz, &rh, &rk, &sup, &w);
        double ex = rx + 1.625 * sin(rh), ey = ry - 1.625 * cos(rh);
        worst = fmax(worst, hypot(x - ex, y - ey));
        CHECK_NEAR(x, ex, 1e-4);
        CHECK_NEAR(y, ey, 1e-4);
    }
    printf("  lane -1 against the exact offset: worst %.3g m over %.0f m\n", worst, L);
    vd_road_free(&r);
}

/* Friction by the lane a point is on, edges from the driving lanes, height
 * from elevation + t tan(superelevation) */
TEST(odr_surface_friction_edges)
{
    static vd_road_params p;
    static vd_road r;
    const vd_road_ext *e = country_road(-1, &p, &r);
    if (!e)
        return;
    double s = 270.0, x, y, h, k, z, n[3], mu, ls, lo;
    int hint = 0;
    double offs[] = {0.0, -2.0, 2.0, 5.0, -3.0}, mus[] = {0.95, 0.6, 0.95, 0.6, 0.7};
    for (int i = 0; i < 5; i++) { /* own lane, shoulder, other lane, far shoulder, off */
        vd_road_point(&r, s, offs[i], &x, &y, &h, &k);
        vd_road_query(&r, x, y, &hint, &z, n, &mu, &ls, &lo);
        CHECK_NEAR(mu, mus[i], 0.0);
        CHECK_NEAR(lo, offs[i], 1e-9);
    }
    /* in the left-hander's arc: superelevation -0.04 rad, t = d + r */
    vd_road_point(&r, s, 0.0, &x, &y, &h, &k);
    vd_road_query(&r, x, y, &hint, &z, n, &mu, &ls, &lo);
    double sr = vd_road_ext_ref_station(e, s), rx, ry, rz, rh, rk, sup, w;
    vd_road_ext_reference(e, sr, &rx, &ry, &rz, &rh, &rk, &sup, &w);
    CHECK_NEAR(sup, -0.04, 1e-15);
    CHECK_NEAR(z, rz + (-1.625) * tan(-0.04), 1e-12);
    CHECK(n[2] > 0.99 && n[2] < 1.0);
    double el, er;
    vd_road_edges(&r, s, &el, &er);
    CHECK_NEAR(el, 3.25 + 1.625, 1e-12);
    CHECK_NEAR(er, -3.25 + 1.625, 1e-12);
    vd_road_free(&r);
}

/* A route through a junction (tests/data/road/route.xodr): road 1 (100 m
 * straight), junction 100's connecting road 2 (an arc, R 100 m, 50 m),
 * road 3 entered at its end and driven against its s. Lane -1 continues
 * by the lane links onto road 2's lane -1 and, road 3 being reversed, its
 * lane +1. Closed forms: lane -1 on the arc is an arc of radius 101.75 m
 * (length 50 (1 + 0.0175)), so the route is 100 + 50.875 + 80 m long and
 * ends 1.75 m right (driver's view) of road 3's start, heading 0.5 rad. */
TEST(odr_route_through_junction)
{
    char path[1024], note[1400];
    vd_error err;
    const vd_road_ext *e = NULL;
    snprintf(path, sizeof path, "%s/tests/data/road/route.xodr", vd_test_srcdir());
    vd_status st = vd_odr_load(path, NULL, 0, "1\n2\n3", -1, &e, &err, note, sizeof note);
    CHECK_MSG(st == VD_OK, "%s:%d: %s", err.file, err.line, err.msg);
    if (st != VD_OK)
        return;
    vd_road_params p;
    memset(&p, 0, sizeof p);
    p.mu = 1.0;
    p.ext = e;
    static vd_road r;
    CHECK(vd_road_init(&r, &p) == VD_OK);
    double L = r.s0[r.n];
    CHECK_NEAR(L, 100.0 + 50.875 + 80.0, 1e-9); /* Gauss-Legendre of a constant speed */
    double x, y, h, k;
    vd_road_point(&r, L, 0.0, &x, &y, &h, &k);
    double px = 100.0 + sin(0.5) / 0.01, py = (1.0 - cos(0.5)) / 0.01; /* road 2's end */
    double sx = px + 80.0 * cos(0.5), sy = py + 80.0 * sin(0.5);       /* road 3's start */
    /* the heading is exact at every node; positions within ~1e-7 m a piece */
    CHECK_NEAR(x, sx + 1.75 * sin(0.5), 1e-6);
    CHECK_NEAR(y, sy - 1.75 * cos(0.5), 1e-6);
    CHECK_NEAR(h, 0.5, 1e-12);
    /* on road 3's lane +1: the edges are its outer border (1.75 m to the
     * driver's right) and road 3's lane -1's (5.25 m to the left) */
    double el, er;
    vd_road_edges(&r, L - 40.0, &el, &er);
    CHECK_NEAR(el, 5.25, 1e-12);
    CHECK_NEAR(er, -1.75, 1e-12);
    vd_road_free(&r);
    /* not linked: 1 -> 3 */
    st = vd_odr_load(path, NULL, 0, "1\n3", -1, &e, &err, note, sizeof note);
    CHECK(st == VD_ERR_INPUT);
    CHECK(strstr(err.msg, "road '1' does not lead to road '3' at its end") != NULL);
}

/* Every lane of the shipped road has a width >= 0 everywhere in its
 * section, every metre (a width cubic left running past its intended end
 * goes negative: the shoulders' widening of s = 600-700 m did, to -16 m at
 * the road's end, until it got its closing record) */
TEST(odr_country_widths_never_negative)
{
    odr_file f;
    memset(&f, 0, sizeof f);
    if (load_country(&f) != 0)
        return;
    for (int r = 0; r < f.nroad; r++) {
        const odr_road *rd = &f.road[r];
        for (int i = 0; i < rd->nsec; i++) {
            const odr_section *sec = &rd->sec[i];
            double end = i + 1 < rd->nsec ? rd->sec[i + 1].s : rd->length;
            for (int j = 0; j < sec->nlane; j++)
                for (double s = sec->s; s <= end && sec->lane[j].id != 0; s += 1.0) {
                    int id = sec->lane[j].id, sg = id > 0 ? 1 : -1;
                    double w = sg * (odr_lane_outer(rd, sec, s, id, NULL) -
                                     odr_lane_outer(rd, sec, s, id - sg, NULL));
                    CHECK_MSG(w >= 0.0, "road %s lane %d: width %g at s = %g", rd->id,
                              sec->lane[j].id, w, s);
                    if (w < 0.0)
                        break;
                }
        }
    }
    odr_file_free(&f);
}

/* The lane borders of vdtest road --plot, as offsets from the driven lane
 * -1's centre (1.625 m right of the reference line), at s = 50 m: the
 * centre lane +1.625, lane -1's outer border -1.625, the right shoulder's
 * -1.625 - 0.75, lane 1's +1.625 + 3.25, the left shoulder's + 0.75 more;
 * no lane 3. At s = 800 m (shoulders widened to 1.25 m) the shoulders'
 * borders are 0.5 m further out. */
TEST(odr_lane_borders_from_the_driven_lane)
{
    const vd_road_ext *e = country_lane(-1);
    if (!e)
        return;
    const int ids[5] = {0, -1, -2, 1, 2};
    const double at50[5] = {1.625, -1.625, -2.375, 4.875, 5.625};
    for (int i = 0; i < 5; i++) {
        double off = NAN;
        CHECK(vd_road_ext_lane_border(e, 50.0, ids[i], &off) == 1);
        CHECK_NEAR(off, at50[i], 1e-12);
        /* lane stations 50 and 800 are on straights of the reference line */
        CHECK(vd_road_ext_lane_border(e, 800.0, ids[i], &off) == 1);
        double widen = ids[i] == 2 ? 0.5 : ids[i] == -2 ? -0.5 : 0.0;
        CHECK_NEAR(off, at50[i] + widen, 1e-9);
    }
    double off;
    CHECK(vd_road_ext_lane_border(e, 50.0, 3, &off) == 0);
    CHECK(vd_road_ext_lane_border(e, 50.0, -3, &off) == 0);
}
