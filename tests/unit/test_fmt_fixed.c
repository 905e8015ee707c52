/* Fixed-resolution trace numbers: rounded to 10^-d, shortest text. */
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "vdtest/io.h"

static const char *fx(double v, int d)
{
    static char buf[64];
    int n = vd_fmt_fixed(buf, v, d);
    buf[n] = '\0';
    return buf;
}

TEST(io_fmt_fixed_cases)
{
    CHECK(strcmp(fx(12.5, 3), "12.5") == 0);
    CHECK(strcmp(fx(0.0, 4), "0") == 0);
    CHECK(strcmp(fx(-0.0, 4), "0") == 0);
    CHECK(strcmp(fx(-1e-15, 5), "0") == 0); /* noise below the resolution */
    CHECK(strcmp(fx(-0.005, 3), "-0.005") == 0);
    CHECK(strcmp(fx(27.777777777, 5), "27.77778") == 0);
    CHECK(strcmp(fx(1234.0, 2), "1234") == 0);
    CHECK(strcmp(fx(-6965.0449, 2), "-6965.04") == 0);
    CHECK(strcmp(fx(5.0, 0), "5") == 0);
    CHECK(strcmp(fx(0.1, 1), "0.1") == 0);
    CHECK(strcmp(fx(-0.06, 1), "-0.1") == 0);
    /* non-finite and huge fall back to the 7-digit form */
    CHECK(strcmp(fx(1.0 / 0.0, 3), "inf") == 0);
    CHECK(strcmp(fx(1e300, 3), "1e+300") == 0);
}

/* Random values: the text reads back within half a resolution step, never
 * ends in a zero after a decimal point, and never has "-0". */
TEST(io_fmt_fixed_random)
{
    srand(12345);
    int bad = 0;
    for (int i = 0; i < 200000 && bad < 5; i++) {
        double mag = pow(10.0, (rand() % 160) / 10.0 - 8.0);
        double v = ((double)rand() / RAND_MAX - 0.5) * 2.0 * mag;
        int d = rand() % 10;
        const char *s = fx(v, d);
        double back = strtod(s, NULL);
        double step = pow(10.0, -d);
        /* half a step plus the rounding of v * 10^d; where |v| 10^d passes
         * 2^53 the writer drops decimals: up to 10 x 2^-53 relative */
        double tol = 0.5 * step * (1.0 + 1e-9) + fabs(v) * 2e-15;
        const char *dot = strchr(s, '.');
        size_t n = strlen(s);
        if (fabs(back - v) > tol || (dot && s[n - 1] == '0') || strcmp(s, "-0") == 0 ||
            (dot && (int)(n - (size_t)(dot - s) - 1) > d)) {
            vd_test_fail(__FILE__, __LINE__, "v=%.17g d=%d -> '%s'", v, d, s);
            bad++;
        }
    }
}
