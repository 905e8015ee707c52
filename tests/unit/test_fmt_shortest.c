/* vd_fmt_shortest against the reference it replaces: "%.15g", "%.16g",
 * "%.17g" tried in turn with snprintf, the first that strtod reads back
 * (libc's correctly rounded conversions, independent of the digit rounding
 * and the exact read-back in src/io/fmt.c). The text must be the same byte
 * for byte, since summary.json, results.csv and the goldens' KPI text come
 * from it. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "vdtest/io.h"

static void reference(char *b, size_t n, double v)
{
    for (int prec = 15; prec <= 17; prec++) {
        snprintf(b, n, "%.*g", prec, v);
        if (strtod(b, NULL) == v)
            return;
    }
}

/* 1 when vd_fmt_shortest(v) is the reference's text (a failure names v) */
static int same(double v)
{
    char want[64], got[VD_FMT_SHORTEST_MAX + 8];
    reference(want, sizeof want, v);
    int n = vd_fmt_shortest(got, v);
    if (strcmp(want, got) == 0 && n == (int)strlen(got) && n < VD_FMT_SHORTEST_MAX)
        return 1;
    vd_test_fail(__FILE__, __LINE__, "v=%a: '%s', reference '%s'", v, got, want);
    return 0;
}

static uint64_t next(uint64_t *s) /* xorshift64*: the same sequence everywhere */
{
    *s ^= *s >> 12;
    *s ^= *s << 25;
    *s ^= *s >> 27;
    return *s * UINT64_C(2685821657736338717);
}

TEST(io_fmt_shortest_cases)
{
    static const double v[] = {0.0,
                               -0.0,
                               1.0,
                               -1.0,
                               0.1,
                               0.5,
                               1.5,
                               2.5,
                               1e-5,
                               1e-4,
                               9.9999e-5,
                               1.0001e-4,
                               123456789012345.0,
                               1e15,
                               1e16,
                               1e17,
                               9.999999999999999e14,
                               999999999999999.9,
                               1e22,
                               1e23,
                               1e-22,
                               1e-23,
                               9007199254740992.0,
                               9007199254740993.0,
                               9007199254740994.0,
                               4503599627370496.5,
                               DBL_MAX,
                               -DBL_MAX,
                               DBL_MIN,
                               DBL_TRUE_MIN,
                               4.9406564584124654e-324,
                               2.2250738585072009e-308,
                               1.7976931348623157e308,
                               5e-324,
                               1e308,
                               1e-308,
                               0.30000000000000004,
                               1.0 / 3.0,
                               2.0 / 3.0,
                               42.08040250507558,
                               77960.06042597831,
                               0.253392,
                               100.028,
                               9.5,
                               0.95,
                               0.095,
                               95e-7,
                               123.45,
                               1e100,
                               1.5e-300,
                               8.5,
                               0.000123456789012345678,
                               12345678901234567890.0,
                               HUGE_VAL,
                               -HUGE_VAL};
    for (size_t i = 0; i < sizeof v / sizeof v[0]; i++)
        CHECK(same(v[i]));
    char b[VD_FMT_SHORTEST_MAX];
    vd_fmt_shortest(b, NAN);
    CHECK(strcmp(b, "nan") == 0 || strcmp(b, "-nan") == 0);
    /* the longest texts fit: 17 digits, a sign, a point and a 3-digit exponent */
    CHECK(vd_fmt_shortest(b, -1.2345678901234567e-300) < VD_FMT_SHORTEST_MAX);
    CHECK(vd_fmt_shortest(b, -0.00012345678901234567) < VD_FMT_SHORTEST_MAX);
}

/* Random bit patterns (every exponent, subnormals), random decimals of 1 to
 * 17 digits (the values whose 15- or 16-digit form reads back, and the
 * digit strings whose 20-digit rounding ends in 5 or 50...0, the case the
 * writer asks printf again), and the neighbours of each (one ulp away:
 * where a shorter form stops reading back). */
TEST(io_fmt_shortest_random)
{
    uint64_t s = UINT64_C(0x9e3779b97f4a7c15);
    int bad = 0;
    for (int i = 0; i < 300000 && bad < 5; i++) {
        uint64_t bits = next(&s);
        double v;
        memcpy(&v, &bits, sizeof v);
        if (isfinite(v))
            bad += !same(v);
        /* d digits x 10^e */
        int d = 1 + (int)(next(&s) % 17), e = (int)(next(&s) % 80) - 40;
        uint64_t m = next(&s) % UINT64_C(100000000000000000);
        char t[64];
        snprintf(t, sizeof t, "%.*llue%d", d, (unsigned long long)(m % (uint64_t)pow(10, d)), e);
        double w = strtod(t, NULL);
        if (next(&s) & 1)
            w = -w;
        bad += !same(w) + !same(nextafter(w, INFINITY)) + !same(nextafter(w, -INFINITY));
    }
    CHECK(bad == 0);
}

/* The KPI-like values of a run: moderate magnitudes whose digits end in
 * ...5 at the 16th place (the printf fallback of the writer) */
TEST(io_fmt_shortest_ties)
{
    int bad = 0;
    for (int k = 1; k < 20000 && bad < 5; k++) {
        char t[64];
        snprintf(t, sizeof t, "%d.%015d5", k % 97, k);
        double v = strtod(t, NULL);
        bad += !same(v) + !same(v * 1e-3) + !same(v * 1e5);
    }
    CHECK(bad == 0);
}
