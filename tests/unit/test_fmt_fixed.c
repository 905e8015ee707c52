/* Fixed-resolution trace numbers: rounded to 10^-d, shortest text. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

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

/* ---- the digit writer against an independent one --------------------------
 * vd_fmt_fixed writes |q| = |trunc(v 10^d +- 0.5)| with blocks of eight
 * digits from a pair table. The reference below takes the same q (that
 * rounding is the format's definition, io.h) but prints it with
 * snprintf("%llu") and places the point, pads and trims with plain string
 * code: any difference is the digit writer's. The fall-backs (non-finite,
 * |v| >= 2^53) are checked against "%.7g" read back (vd_fmt_double's
 * promise). */
static int ref_fixed(char *buf, double v, int d)
{
    static const double p10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    double sv = v * p10[d];
    while (!(fabs(sv) < 9007199254740992.0) && d > 0)
        sv = v * p10[--d];
    if (!(fabs(sv) < 9007199254740992.0))
        return -1; /* the 7-digit fall-back */
    long long q = (long long)(sv >= 0.0 ? sv + 0.5 : sv - 0.5);
    if (q == 0)
        return snprintf(buf, 64, "0");
    char digits[40];
    unsigned long long u = q < 0 ? 0ULL - (unsigned long long)q : (unsigned long long)q;
    int nd = snprintf(digits, sizeof digits, "%llu", u);
    char padded[64];
    int pad = nd <= d ? d + 1 - nd : 0; /* "0.005": one integer digit at least */
    memset(padded, '0', (size_t)pad);
    memcpy(padded + pad, digits, (size_t)nd + 1);
    int len = pad + nd, ni = len - d;
    char *o = buf;
    if (q < 0)
        *o++ = '-';
    memcpy(o, padded, (size_t)ni);
    o += ni;
    int nf = d;
    while (nf > 0 && padded[ni + nf - 1] == '0')
        nf--;
    if (nf > 0) {
        *o++ = '.';
        memcpy(o, padded + ni, (size_t)nf);
        o += nf;
    }
    *o = '\0';
    return (int)(o - buf);
}

/* One value at every resolution: the same text as the reference, and
 * nothing written past the 32 bytes io.h allows. Returns 1 when it agreed. */
static int same_as_ref(double v)
{
    for (int d = 0; d <= 9; d++) {
        char got[64], want[64];
        memset(got, 'X', sizeof got);
        int n = vd_fmt_fixed(got, v, d);
        int guard_ok = 1;
        for (int i = 32; i < 64; i++)
            guard_ok &= got[i] == 'X';
        got[n] = '\0';
        int m = ref_fixed(want, v, d);
        int ok;
        if (m >= 0) {
            ok = n == m && strcmp(got, want) == 0;
        } else if (isnan(v)) {
            ok = strcmp(got, "nan") == 0;
        } else { /* 7 significant digits: reads back as %.7g does */
            snprintf(want, sizeof want, "%.7g", v);
            ok = strtod(got, NULL) == strtod(want, NULL);
        }
        if (!ok || !guard_ok) {
            vd_test_fail(__FILE__, __LINE__, "v=%.17g d=%d: '%s', reference '%s'%s", v, d, got,
                         want, guard_ok ? "" : " (wrote past 32 bytes)");
            return 0;
        }
    }
    return 1;
}

TEST(io_fmt_fixed_vs_reference)
{
    static const double p10[] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};
    int bad = 0, n = 0;
    /* edge values: zeros, the smallest and largest, non-finite, the 2^53
     * limit and its neighbours, powers of ten and their neighbours */
    const double edge[] = {0.0,
                           -0.0,
                           5e-324,
                           -5e-324,
                           2.2250738585072014e-308,
                           1.7976931348623157e308,
                           -1.7976931348623157e308,
                           INFINITY,
                           -INFINITY,
                           NAN,
                           9007199254740991.0,
                           9007199254740992.0,
                           9007199254740993.0,
                           4503599627370495.5,
                           0.5,
                           -0.5,
                           1.5,
                           2.5,
                           0.49999999999999994,
                           99999999.5,
                           100000000.0,
                           99999999.49999999,
                           1e15,
                           9.999999999999999e15,
                           1e16};
    for (size_t i = 0; i < sizeof edge / sizeof edge[0]; i++, n++)
        bad += !same_as_ref(edge[i]);
    for (int k = -12; k <= 17 && bad < 5; k++) {
        double x = pow(10.0, k);
        const double around[] = {x, nextafter(x, 0.0), nextafter(x, INFINITY), x - 0.5, x + 0.5};
        for (int j = 0; j < 5; j++, n++)
            bad += !same_as_ref(around[j]) + !same_as_ref(-around[j]);
    }
    /* halfway cases at every resolution: (m + 1/2) 10^-d, whose scaled
     * value is a tie or within an ulp of one; and integers with trailing
     * zeros */
    srand(4242);
    for (int i = 0; i < 30000 && bad < 5; i++, n++) {
        int d = rand() % 10, e = rand() % 16;
        double m = floor((double)rand() / RAND_MAX * pow(10.0, e));
        double v = (m + 0.5) / p10[d];
        bad += !same_as_ref(rand() & 1 ? v : -v);
        bad += !same_as_ref(m * p10[rand() % 8]);
    }
    /* random bit patterns: every exponent, sign and mantissa */
    uint64_t x = 0x9e3779b97f4a7c15ULL;
    for (int i = 0; i < 50000 && bad < 5; i++, n++) {
        x ^= x << 13, x ^= x >> 7, x ^= x << 17; /* xorshift64 */
        double v;
        memcpy(&v, &x, sizeof v);
        bad += !same_as_ref(v);
    }
    /* random values of every magnitude a trace has */
    for (int i = 0; i < 50000 && bad < 5; i++, n++) {
        double v = ((double)rand() / RAND_MAX - 0.5) * pow(10.0, (rand() % 200) / 10.0 - 6.0);
        bad += !same_as_ref(v);
    }
    vd_test_report("values compared at 10 resolutions each = %d", n);
    CHECK(bad == 0);
}

/* The trace writer's rows take a fast entry to the same formatter
 * (src/io/fmt.h: one bound test per value); its fields must be exactly
 * vd_fmt_fixed's at every resolution, the fall-backs (NaN, inf, beyond
 * 2^53, a column of 7 significant digits) included. A CSV trace of 11
 * columns (decimals 0..9 and -1), read back field by field. */
TEST(io_fmt_fixed_trace_rows_same)
{
    enum { NC = 11, NR = 3000 };
    const char *names[NC] = {"d0", "d1", "d2", "d3", "d4", "d5", "d6", "d7", "d8", "d9", "g"};
    int dec[NC] = {0, 1, 2, 3, 4, 5, 6, 7, 8, 9, -1};
    char path[512];
    snprintf(path, sizeof path, "%s/rows.csv", vd_test_tmpdir());
    vd_trace *t = NULL;
    vd_error err;
    CHECK(vd_trace_open(&t, path, VD_FMT_CSV, NC, names, NULL, &err) == VD_OK);
    CHECK(t && vd_trace_set_decimals(t, dec, &err) == VD_OK);
    if (!t)
        return;
    static double vals[NR][NC];
    uint64_t x = 0x853c49e6748fea9bULL;
    const double edge[] = {
        0.0,   -0.0, NAN,  INFINITY, -INFINITY, 9007199254740991.0, 9007199254740992.0,
        1e300, -2.5, 0.05, 5e-324,   123456.5};
    for (int r = 0; r < NR; r++) {
        for (int c = 0; c < NC; c++) {
            x ^= x << 13, x ^= x >> 7, x ^= x << 17;
            double v;
            if (r < 12) {
                v = edge[r];
            } else if (r % 3 == 0) { /* any bit pattern */
                memcpy(&v, &x, sizeof v);
            } else { /* trace magnitudes, ties at the column's resolution */
                v = (double)(int64_t)(x >> 20) * 1e-6;
                if (r % 3 == 2)
                    v = (floor(v) + 0.5) / pow(10.0, dec[c] < 0 ? 0 : dec[c]);
            }
            vals[r][c] = v;
        }
        CHECK(vd_trace_row(t, vals[r], &err) == VD_OK);
    }
    CHECK(vd_trace_commit(t, &err) == VD_OK);
    FILE *f = fopen(path, "r");
    CHECK(f != NULL);
    if (!f)
        return;
    static char line[NC * 40];
    int bad = 0;
    CHECK(fgets(line, sizeof line, f) && fgets(line, sizeof line, f)); /* names, units */
    for (int r = 0; r < NR && bad < 5 && fgets(line, sizeof line, f); r++) {
        char *s = line;
        for (int c = 0; c < NC; c++) {
            char want[64];
            int n = c < NC - 1 ? vd_fmt_fixed(want, vals[r][c], dec[c])
                               : vd_fmt_double(want, vals[r][c]);
            want[n] = '\0';
            size_t len = strcspn(s, ",\n");
            if (len != (size_t)n || strncmp(s, want, len) != 0) {
                vd_test_fail(__FILE__, __LINE__, "row %d col %d: '%.*s', vd_fmt_fixed '%s'", r,
                             c, (int)len, s, want);
                bad++;
            }
            s += len + 1;
        }
    }
    fclose(f);
    remove(path);
    rmdir(vd_test_tmpdir());
    CHECK(bad == 0);
}
