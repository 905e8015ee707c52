/* vdtest — vd_sincos (include/vdtest/vmath.h) against libm.
 *
 * glibc's sin and cos are accurate to < 1 ulp (correctly rounded in most
 * cases), so they serve as the reference; vd_sincos is allowed 2 ulp of the
 * result's magnitude (its Taylor truncation is < 1e-19, the rest is the
 * rounding of ~20 operations). Near a zero of sin or cos the absolute error
 * is what matters for a rotation matrix: there the bound is 2 ulp of 1
 * (4.4e-16) plus the reduction's |k| * 1e-32. */
#include <float.h>
#include <math.h>
#include <stdint.h>

#include "../test.h"
#include "vdtest/vmath.h"

static uint64_t vm_rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* worst error of vd_sincos over n points uniform in [-a, a], in ulp of
 * max(|reference|, 2^-1022); and the worst absolute error */
static void vm_scan(double a, int n, uint64_t seed, double *ulp_worst, double *abs_worst)
{
    *ulp_worst = 0.0;
    *abs_worst = 0.0;
    for (int i = 0; i < n; i++) {
        double u = (double)(vm_rng(&seed) >> 11) / 9007199254740992.0;
        double x = (2.0 * u - 1.0) * a, s, c;
        vd_sincos(x, &s, &c);
        double rs = sin(x), rc = cos(x);
        double es = fabs(s - rs), ec = fabs(c - rc);
        double us = es / (DBL_EPSILON * fmax(fabs(rs), 0x1p-1022));
        double uc = ec / (DBL_EPSILON * fmax(fabs(rc), 0x1p-1022));
        /* a result near a zero crossing is judged by its absolute error */
        if (fabs(rs) < 1e-3)
            us = es / DBL_EPSILON;
        if (fabs(rc) < 1e-3)
            uc = ec / DBL_EPSILON;
        *ulp_worst = fmax(*ulp_worst, fmax(us, uc));
        *abs_worst = fmax(*abs_worst, fmax(es, ec));
    }
}

TEST(vmath_sincos_vs_libm)
{
    static const double range[] = {0.785, 3.2, 40.0, 2500.0, 99999.0};
    for (int k = 0; k < 5; k++) {
        double ulp, abs_err;
        vm_scan(range[k], 200000, 0x2545f4914f6cdd1dULL + (uint64_t)k, &ulp, &abs_err);
        vd_test_report("|x| <= %-7g: worst %.2f ulp, worst absolute error %.2g", range[k], ulp,
                       abs_err);
        CHECK_MSG(ulp <= 2.0, "|x| <= %g: %.2f ulp", range[k], ulp);
        CHECK(abs_err <= 4.5e-16);
    }
}

TEST(vmath_sincos_special_points)
{
    /* quadrant boundaries and exact values: sin 0 = 0 (sign kept), cos 0 = 1,
     * the multiples of pi/2 (the double nearest to them), and the libm
     * fallback for huge and non-finite arguments */
    double s, c;
    vd_sincos(0.0, &s, &c);
    CHECK(s == 0.0 && !signbit(s) && c == 1.0);
    vd_sincos(-0.0, &s, &c);
    CHECK(s == 0.0 && signbit(s) && c == 1.0);
    for (int k = -8; k <= 8; k++) {
        double x = k * (3.14159265358979323846 / 2.0);
        vd_sincos(x, &s, &c);
        CHECK_NEAR(s, sin(x), 2.0 * DBL_EPSILON);
        CHECK_NEAR(c, cos(x), 2.0 * DBL_EPSILON);
        for (int d = -2; d <= 2; d++) { /* either side of the reduction's switch */
            double y = nextafter(x, d < 0 ? -INFINITY : INFINITY);
            vd_sincos(y, &s, &c);
            CHECK_NEAR(s, sin(y), 2.0 * DBL_EPSILON);
            CHECK_NEAR(c, cos(y), 2.0 * DBL_EPSILON);
        }
    }
    double edge = 0x1.921fb54442d18p-1; /* pi/4: the reduction starts above */
    for (int d = -1; d <= 1; d += 2) {
        double y = nextafter(edge, d < 0 ? 0.0 : 1.0);
        vd_sincos(y, &s, &c);
        CHECK_NEAR(s, sin(y), 2.0 * DBL_EPSILON * fabs(sin(y)));
        CHECK_NEAR(c, cos(y), 2.0 * DBL_EPSILON * fabs(cos(y)));
    }
    vd_sincos(1e7, &s, &c);
    CHECK(s == sin(1e7) && c == cos(1e7));
    vd_sincos(NAN, &s, &c);
    CHECK(isnan(s) && isnan(c));
    vd_sincos(INFINITY, &s, &c);
    CHECK(isnan(s) && isnan(c));
    /* the Pythagorean identity, a check independent of libm */
    uint64_t seed = 99;
    double worst = 0.0;
    for (int i = 0; i < 100000; i++) {
        double x = ((double)(vm_rng(&seed) >> 11) / 9007199254740992.0 - 0.5) * 200.0;
        vd_sincos(x, &s, &c);
        worst = fmax(worst, fabs(s * s + c * c - 1.0));
    }
    vd_test_report("max |sin^2 + cos^2 - 1| over |x| <= 100: %.2g", worst);
    CHECK(worst <= 4.0 * DBL_EPSILON);
}

/* vd_atan2 against libm's atan2 (< 1 ulp in glibc): 2 ulp of the result,
 * over ratios from 1e-6 to 1e6 in all four quadrants, the octant and
 * sub-interval boundaries (y/x = k/8 and 1) and the signed zeros. */
TEST(vmath_atan2_vs_libm)
{
    uint64_t seed = 0x9e3779b97f4a7c15ULL;
    double worst = 0.0, wy = 0.0, wx = 0.0;
    for (int i = 0; i < 400000; i++) {
        double a = (double)(vm_rng(&seed) >> 11) / 9007199254740992.0;
        double b = (double)(vm_rng(&seed) >> 11) / 9007199254740992.0;
        double mag = pow(10.0, 12.0 * a - 6.0); /* |y/x| from 1e-6 to 1e6 */
        double ang = 2.0 * 3.141592653589793 * b;
        double x = cos(ang), y = mag * sin(ang);
        if (i % 7 == 0) { /* exactly on the sub-interval splits */
            int k = (int)(vm_rng(&seed) % 9);
            x = (i & 8) ? -8.0 : 8.0;
            y = (i & 16) ? -k : k;
        }
        double r = atan2(y, x), v = vd_atan2(y, x);
        double u = fabs(v - r) / (DBL_EPSILON * fmax(fabs(r), 0x1p-1022));
        if (u > worst) {
            worst = u;
            wy = y;
            wx = x;
        }
    }
    vd_test_report("worst %.2f ulp (at y = %.17g, x = %.17g)", worst, wy, wx);
    CHECK(worst <= 2.0);
    /* signed zeros and the axes, as C's atan2 defines them */
    CHECK(vd_atan2(0.0, 1.0) == 0.0 && !signbit(vd_atan2(0.0, 1.0)));
    CHECK(vd_atan2(-0.0, 1.0) == 0.0 && signbit(vd_atan2(-0.0, 1.0)));
    CHECK(vd_atan2(0.0, -1.0) == atan2(0.0, -1.0));
    CHECK(vd_atan2(-0.0, -1.0) == atan2(-0.0, -1.0));
    CHECK(vd_atan2(1.0, 0.0) == atan2(1.0, 0.0));
    CHECK(vd_atan2(-1.0, 0.0) == atan2(-1.0, 0.0));
    CHECK(vd_atan2(0.0, 0.0) == atan2(0.0, 0.0));
    CHECK(isnan(vd_atan2(NAN, 1.0)));
    CHECK(vd_atan2(1.0, INFINITY) == 0.0);
}
