/* vdtest — the trace writer's fast entry to vd_fmt_fixed (io.h). */
#ifndef VDTEST_IO_FMT_H
#define VDTEST_IO_FMT_H

#include <string.h>

/* "00" "01" ... "99" */
extern const char vd_fmt_digit_pairs[201];
/* 10^0 .. 10^9: the scales of vd_fmt_fixed's decimals */
extern const double vd_fmt_pow10[10];

/* vd_fmt_fixed(buf, v, decimals) for sv = v * 10^decimals (the same
 * double product vd_fmt_fixed forms) when |sv| < 2^53 and 0 <= decimals
 * <= 9: there vd_fmt_fixed's checks all pass (a non-finite v fails the
 * bound) and it writes exactly this. The trace writer keeps 10^decimals
 * per column and makes the one test itself. */
static inline int vd_fmt_fixed_scaled(char *buf, double sv, int decimals);

/* 2^53: below it vd_fmt_fixed keeps all the decimals asked for */
#define VD_FMT_SCALED_MAX 9007199254740992.0

/* Inline: the trace writer calls it for every value of a row (out of line
 * the call cost ~5 instructions a value, more than the test saved). */
static inline int vd_fmt_fixed_scaled(char *buf, double sv, int decimals)
{
    /* round half away from zero (as llround, without the libm call) */
    long long q = (long long)(sv >= 0.0 ? sv + 0.5 : sv - 0.5);
    if (q == 0) { /* what the digits below give for it (zeros trimmed, no sign) */
        buf[0] = '0';
        return 1;
    }
    int neg = q < 0;
    unsigned long long u = neg ? 0ULL - (unsigned long long)q : (unsigned long long)q;
    /* all digits of |q|, two at a time from the end (division by the
     * constant 100 only: no division by a variable power of ten) */
    char tmp[48];
    char *e = tmp + 32, *w = e;
    memset(e, '0', 16); /* read (not used) by the fixed-size copies below */
    while (u >= 100) {
        unsigned d = (unsigned)(u % 100);
        u /= 100;
        w -= 2;
        memcpy(w, vd_fmt_digit_pairs + 2 * d, 2);
    }
    if (u >= 10) {
        w -= 2;
        memcpy(w, vd_fmt_digit_pairs + 2 * u, 2);
    } else {
        *--w = (char)('0' + (int)u);
    }
    /* at least one integer digit: "0.005" */
    while (e - w <= decimals)
        *--w = '0';
    int nd = (int)(e - w), ni = nd - decimals, nf = decimals;
    while (nf > 0 && w[ni + nf - 1] == '0') /* trailing zeros of the fraction */
        nf--;
    char *p = buf;
    if (neg)
        *p++ = '-'; /* q != 0 here: a value that rounds to 0 prints "0" */
    /* copies of a fixed size (no library call per number): |q| < 2^53 has
     * at most 16 digits, so ni <= 16 and nf <= decimals <= 9; they write at
     * most 1 + 16 + 1 + 9 bytes, within the 32 buf has (io.h) */
    memcpy(p, w, 16);
    p += ni;
    if (nf > 0) {
        *p++ = '.';
        memcpy(p, w + ni, 9);
        p += nf;
    }
    return (int)(p - buf);
}

#endif
