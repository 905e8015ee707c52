/* vdtest — vd_fmt_double: 7 significant digits, shortest form, no printf.
 *
 * The digits are the correctly rounded (round-half-even on the exact binary
 * value) 7-digit decimal of v, i.e. exactly what "%.7g" prints, so
 * strtod(vd_fmt_double(v)) == strtod(sprintf("%.7g", v)) for every double.
 * Only the notation differs: plain for 1e-4 <= |v| < 1e9 (after rounding),
 * otherwise d.dddddde[+-]XX as %e writes it; trailing zeros dropped.
 *
 * Fast path: scale |v| by a power of ten into [1e6, 1e7) with one or two
 * correctly rounded operations (relative error < 4 * 2^-53, i.e. < 5e-9 in
 * units of the last kept digit) and round. Only when the discarded fraction
 * lies within 1e-6 of one half is the rounding decided exactly, with a small
 * fixed-size big-integer comparison (about one value in 10^6 of random data,
 * and every exact tie such as 1234567.5).
 *
 * vd_fmt_shortest (at the end): the shortest of %.15g..%.17g that reads
 * back, from one printf of 20 digits. */
#include <float.h>
#include <math.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/io.h"

#include "fmt.h"

/* 10^k and 10^-k as the compiler rounds the literals (correctly). */
/* clang-format off */
static const double pow10_pos[309] = {
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7,
    1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15,
    1e16, 1e17, 1e18, 1e19, 1e20, 1e21, 1e22, 1e23,
    1e24, 1e25, 1e26, 1e27, 1e28, 1e29, 1e30, 1e31,
    1e32, 1e33, 1e34, 1e35, 1e36, 1e37, 1e38, 1e39,
    1e40, 1e41, 1e42, 1e43, 1e44, 1e45, 1e46, 1e47,
    1e48, 1e49, 1e50, 1e51, 1e52, 1e53, 1e54, 1e55,
    1e56, 1e57, 1e58, 1e59, 1e60, 1e61, 1e62, 1e63,
    1e64, 1e65, 1e66, 1e67, 1e68, 1e69, 1e70, 1e71,
    1e72, 1e73, 1e74, 1e75, 1e76, 1e77, 1e78, 1e79,
    1e80, 1e81, 1e82, 1e83, 1e84, 1e85, 1e86, 1e87,
    1e88, 1e89, 1e90, 1e91, 1e92, 1e93, 1e94, 1e95,
    1e96, 1e97, 1e98, 1e99, 1e100, 1e101, 1e102, 1e103,
    1e104, 1e105, 1e106, 1e107, 1e108, 1e109, 1e110, 1e111,
    1e112, 1e113, 1e114, 1e115, 1e116, 1e117, 1e118, 1e119,
    1e120, 1e121, 1e122, 1e123, 1e124, 1e125, 1e126, 1e127,
    1e128, 1e129, 1e130, 1e131, 1e132, 1e133, 1e134, 1e135,
    1e136, 1e137, 1e138, 1e139, 1e140, 1e141, 1e142, 1e143,
    1e144, 1e145, 1e146, 1e147, 1e148, 1e149, 1e150, 1e151,
    1e152, 1e153, 1e154, 1e155, 1e156, 1e157, 1e158, 1e159,
    1e160, 1e161, 1e162, 1e163, 1e164, 1e165, 1e166, 1e167,
    1e168, 1e169, 1e170, 1e171, 1e172, 1e173, 1e174, 1e175,
    1e176, 1e177, 1e178, 1e179, 1e180, 1e181, 1e182, 1e183,
    1e184, 1e185, 1e186, 1e187, 1e188, 1e189, 1e190, 1e191,
    1e192, 1e193, 1e194, 1e195, 1e196, 1e197, 1e198, 1e199,
    1e200, 1e201, 1e202, 1e203, 1e204, 1e205, 1e206, 1e207,
    1e208, 1e209, 1e210, 1e211, 1e212, 1e213, 1e214, 1e215,
    1e216, 1e217, 1e218, 1e219, 1e220, 1e221, 1e222, 1e223,
    1e224, 1e225, 1e226, 1e227, 1e228, 1e229, 1e230, 1e231,
    1e232, 1e233, 1e234, 1e235, 1e236, 1e237, 1e238, 1e239,
    1e240, 1e241, 1e242, 1e243, 1e244, 1e245, 1e246, 1e247,
    1e248, 1e249, 1e250, 1e251, 1e252, 1e253, 1e254, 1e255,
    1e256, 1e257, 1e258, 1e259, 1e260, 1e261, 1e262, 1e263,
    1e264, 1e265, 1e266, 1e267, 1e268, 1e269, 1e270, 1e271,
    1e272, 1e273, 1e274, 1e275, 1e276, 1e277, 1e278, 1e279,
    1e280, 1e281, 1e282, 1e283, 1e284, 1e285, 1e286, 1e287,
    1e288, 1e289, 1e290, 1e291, 1e292, 1e293, 1e294, 1e295,
    1e296, 1e297, 1e298, 1e299, 1e300, 1e301, 1e302, 1e303,
    1e304, 1e305, 1e306, 1e307, 1e308,
};
static const double pow10_neg[309] = {
    1e-0, 1e-1, 1e-2, 1e-3, 1e-4, 1e-5, 1e-6, 1e-7,
    1e-8, 1e-9, 1e-10, 1e-11, 1e-12, 1e-13, 1e-14, 1e-15,
    1e-16, 1e-17, 1e-18, 1e-19, 1e-20, 1e-21, 1e-22, 1e-23,
    1e-24, 1e-25, 1e-26, 1e-27, 1e-28, 1e-29, 1e-30, 1e-31,
    1e-32, 1e-33, 1e-34, 1e-35, 1e-36, 1e-37, 1e-38, 1e-39,
    1e-40, 1e-41, 1e-42, 1e-43, 1e-44, 1e-45, 1e-46, 1e-47,
    1e-48, 1e-49, 1e-50, 1e-51, 1e-52, 1e-53, 1e-54, 1e-55,
    1e-56, 1e-57, 1e-58, 1e-59, 1e-60, 1e-61, 1e-62, 1e-63,
    1e-64, 1e-65, 1e-66, 1e-67, 1e-68, 1e-69, 1e-70, 1e-71,
    1e-72, 1e-73, 1e-74, 1e-75, 1e-76, 1e-77, 1e-78, 1e-79,
    1e-80, 1e-81, 1e-82, 1e-83, 1e-84, 1e-85, 1e-86, 1e-87,
    1e-88, 1e-89, 1e-90, 1e-91, 1e-92, 1e-93, 1e-94, 1e-95,
    1e-96, 1e-97, 1e-98, 1e-99, 1e-100, 1e-101, 1e-102, 1e-103,
    1e-104, 1e-105, 1e-106, 1e-107, 1e-108, 1e-109, 1e-110, 1e-111,
    1e-112, 1e-113, 1e-114, 1e-115, 1e-116, 1e-117, 1e-118, 1e-119,
    1e-120, 1e-121, 1e-122, 1e-123, 1e-124, 1e-125, 1e-126, 1e-127,
    1e-128, 1e-129, 1e-130, 1e-131, 1e-132, 1e-133, 1e-134, 1e-135,
    1e-136, 1e-137, 1e-138, 1e-139, 1e-140, 1e-141, 1e-142, 1e-143,
    1e-144, 1e-145, 1e-146, 1e-147, 1e-148, 1e-149, 1e-150, 1e-151,
    1e-152, 1e-153, 1e-154, 1e-155, 1e-156, 1e-157, 1e-158, 1e-159,
    1e-160, 1e-161, 1e-162, 1e-163, 1e-164, 1e-165, 1e-166, 1e-167,
    1e-168, 1e-169, 1e-170, 1e-171, 1e-172, 1e-173, 1e-174, 1e-175,
    1e-176, 1e-177, 1e-178, 1e-179, 1e-180, 1e-181, 1e-182, 1e-183,
    1e-184, 1e-185, 1e-186, 1e-187, 1e-188, 1e-189, 1e-190, 1e-191,
    1e-192, 1e-193, 1e-194, 1e-195, 1e-196, 1e-197, 1e-198, 1e-199,
    1e-200, 1e-201, 1e-202, 1e-203, 1e-204, 1e-205, 1e-206, 1e-207,
    1e-208, 1e-209, 1e-210, 1e-211, 1e-212, 1e-213, 1e-214, 1e-215,
    1e-216, 1e-217, 1e-218, 1e-219, 1e-220, 1e-221, 1e-222, 1e-223,
    1e-224, 1e-225, 1e-226, 1e-227, 1e-228, 1e-229, 1e-230, 1e-231,
    1e-232, 1e-233, 1e-234, 1e-235, 1e-236, 1e-237, 1e-238, 1e-239,
    1e-240, 1e-241, 1e-242, 1e-243, 1e-244, 1e-245, 1e-246, 1e-247,
    1e-248, 1e-249, 1e-250, 1e-251, 1e-252, 1e-253, 1e-254, 1e-255,
    1e-256, 1e-257, 1e-258, 1e-259, 1e-260, 1e-261, 1e-262, 1e-263,
    1e-264, 1e-265, 1e-266, 1e-267, 1e-268, 1e-269, 1e-270, 1e-271,
    1e-272, 1e-273, 1e-274, 1e-275, 1e-276, 1e-277, 1e-278, 1e-279,
    1e-280, 1e-281, 1e-282, 1e-283, 1e-284, 1e-285, 1e-286, 1e-287,
    1e-288, 1e-289, 1e-290, 1e-291, 1e-292, 1e-293, 1e-294, 1e-295,
    1e-296, 1e-297, 1e-298, 1e-299, 1e-300, 1e-301, 1e-302, 1e-303,
    1e-304, 1e-305, 1e-306, 1e-307, 1e-308,
};
/* clang-format on */

const char vd_fmt_digit_pairs[201] = "00010203040506070809"
                                     "10111213141516171819"
                                     "20212223242526272829"
                                     "30313233343536373839"
                                     "40414243444546474849"
                                     "50515253545556575859"
                                     "60616263646566676869"
                                     "70717273747576777879"
                                     "80818283848586878889"
                                     "90919293949596979899";

/* a * 10^k for a > 0 finite, k in [-302, 330], result ~1e6..1e8. */
static double scale10(double a, int k)
{
    if (k >= 0) {
        if (k <= 308)
            return a * pow10_pos[k];
        return (a * 1e300) * pow10_pos[k - 300];
    }
    if (k >= -22)
        return a / pow10_pos[-k]; /* exact divisor: one rounding */
    return a * pow10_neg[-k];
}

/* ---- exact comparison for near-ties -------------------------------------- */

#define BN_WORDS 40 /* 1280 bits; the largest operand needs about 820 */

typedef struct bn {
    int n; /* used words, little endian */
    uint32_t w[BN_WORDS];
} bn;

static void bn_set(bn *b, uint64_t v)
{
    b->w[0] = (uint32_t)v;
    b->w[1] = (uint32_t)(v >> 32);
    b->n = b->w[1] ? 2 : 1;
}

static void bn_mul_small(bn *b, uint32_t m)
{
    uint64_t carry = 0;
    for (int i = 0; i < b->n; i++) {
        uint64_t t = (uint64_t)b->w[i] * m + carry;
        b->w[i] = (uint32_t)t;
        carry = t >> 32;
    }
    if (carry && b->n < BN_WORDS)
        b->w[b->n++] = (uint32_t)carry;
}

static void bn_mul_pow5(bn *b, int e)
{
    for (; e >= 13; e -= 13)
        bn_mul_small(b, 1220703125u); /* 5^13 */
    uint32_t p = 1;
    for (; e > 0; e--)
        p *= 5;
    if (p > 1)
        bn_mul_small(b, p);
}

static void bn_shl(bn *b, int bits)
{
    int words = bits / 32, sh = bits % 32;
    if (words) {
        for (int i = b->n - 1; i >= 0; i--)
            b->w[i + words] = b->w[i];
        for (int i = 0; i < words; i++)
            b->w[i] = 0;
        b->n += words;
    }
    if (sh) {
        uint32_t carry = 0;
        for (int i = words; i < b->n; i++) {
            uint32_t x = b->w[i];
            b->w[i] = (x << sh) | carry;
            carry = x >> (32 - sh);
        }
        if (carry)
            b->w[b->n++] = carry;
    }
}

static int bn_cmp(const bn *a, const bn *b)
{
    int na = a->n, nb = b->n;
    while (na > 1 && a->w[na - 1] == 0)
        na--;
    while (nb > 1 && b->w[nb - 1] == 0)
        nb--;
    if (na != nb)
        return na < nb ? -1 : 1;
    for (int i = na - 1; i >= 0; i--)
        if (a->w[i] != b->w[i])
            return a->w[i] < b->w[i] ? -1 : 1;
    return 0;
}

/* Exact rounding of a * 10^k when r < a * 10^k < r + 1 is known and the
 * fraction is close to 1/2: compare 2 * m * 2^q * 10^k with 2r + 1. */
static uint32_t round_exact(uint64_t m, int q, int k, uint32_t r)
{
    bn lhs, rhs;
    int e2 = 1 + q + k, e5 = k;
    bn_set(&lhs, m);
    bn_set(&rhs, 2 * (uint64_t)r + 1);
    if (e5 > 0)
        bn_mul_pow5(&lhs, e5);
    else if (e5 < 0)
        bn_mul_pow5(&rhs, -e5);
    if (e2 > 0)
        bn_shl(&lhs, e2);
    else if (e2 < 0)
        bn_shl(&rhs, -e2);
    int c = bn_cmp(&lhs, &rhs);
    if (c > 0)
        return r + 1;
    if (c < 0)
        return r;
    return r + (r & 1u); /* exact tie: to even, as printf does */
}

/* floor(e * log10(2)) for |e| <= 1100 without libm. */
static int floor_log10_pow2(int e)
{
    if (e >= 0)
        return (e * 78913) >> 18;
    return -((-e * 78913 + (1 << 18) - 1) >> 18);
}

/* ---- formatting ------------------------------------------------------------ */

/* The 7 significant digits of a = m * 2^q (2^e2 <= a < 2^(e2+1)), rounded
 * to nearest (a tie decided on the exact value), trailing zeros dropped:
 * dig[0..n), the decimal exponent of the first in *xout. Returns n. */
static int seven_digits(uint64_t m, int q, int e2, double a, char dig[8], int *xout)
{
    /* decimal exponent x: 10^x <= a < 10^(x+1); the estimate is x or x-1 */
    int x = floor_log10_pow2(e2);
    double s = scale10(a, 6 - x);
    if (s >= 1e7) {
        x++;
        s = scale10(a, 6 - x);
    } else if (s < 1e6) {
        x--;
        s = scale10(a, 6 - x);
    }
    /* s in [1e6, 1e7] up to rounding; r = floor is exact (s < 2^24) */
    uint32_t r = (uint32_t)s;
    double f = s - (double)r;
    uint32_t d;
    if (f > 0.5 - 1e-6 && f < 0.5 + 1e-6)
        d = round_exact(m, q, 6 - x, r);
    else
        d = r + (f > 0.5);
    if (d >= 10000000u) {
        d /= 10;
        x++;
    }
    uint32_t hi = d / 10000, lo = d % 10000; /* 3 + 4 digits */
    dig[0] = (char)('0' + hi / 100);
    memcpy(dig + 1, vd_fmt_digit_pairs + 2 * (hi % 100), 2);
    memcpy(dig + 3, vd_fmt_digit_pairs + 2 * (lo / 100), 2);
    memcpy(dig + 5, vd_fmt_digit_pairs + 2 * (lo % 100), 2);
    int n = 7;
    while (dig[n - 1] == '0')
        n--;
    *xout = x;
    return n;
}

/* dig[0..n) with decimal exponent x (-4 <= x < 9) in plain notation at p;
 * the end. */
static char *put_plain(char *p, const char *dig, int n, int x)
{
    if (x < 0) {
        *p++ = '0';
        *p++ = '.';
        for (int z = 0; z < -x - 1; z++)
            *p++ = '0';
        memcpy(p, dig, (size_t)n);
        return p + n;
    }
    int ip = x + 1; /* digits before the point */
    if (n <= ip) {
        memcpy(p, dig, (size_t)n);
        p += n;
        for (int z = n; z < ip; z++)
            *p++ = '0';
        return p;
    }
    memcpy(p, dig, (size_t)ip);
    p += ip;
    *p++ = '.';
    memcpy(p, dig + ip, (size_t)(n - ip));
    return p + n - ip;
}

/* d.dddddde+XX at p; the end. */
static char *put_exponent(char *p, const char *dig, int n, int x)
{
    *p++ = dig[0];
    if (n > 1) {
        *p++ = '.';
        memcpy(p, dig + 1, (size_t)(n - 1));
        p += n - 1;
    }
    *p++ = 'e';
    if (x < 0) {
        *p++ = '-';
        x = -x;
    } else {
        *p++ = '+';
    }
    if (x >= 100) {
        *p++ = (char)('0' + x / 100);
        x %= 100;
    }
    *p++ = vd_fmt_digit_pairs[2 * x];
    *p++ = vd_fmt_digit_pairs[2 * x + 1];
    return p;
}

int vd_fmt_double(char *buf, double v)
{
    uint64_t bits;
    memcpy(&bits, &v, sizeof bits);
    char *p = buf;
    int neg = (int)(bits >> 63);
    unsigned expo = (unsigned)(bits >> 52) & 0x7ffu;
    uint64_t frac = bits & ((UINT64_C(1) << 52) - 1);

    if (expo == 0x7ffu) {
        if (frac) {
            memcpy(p, "nan", 3);
            return 3;
        }
        if (neg)
            *p++ = '-';
        memcpy(p, "inf", 3);
        return (int)(p - buf) + 3;
    }
    if (expo == 0 && frac == 0) { /* +0 and -0 both print "0" */
        *p = '0';
        return 1;
    }

    uint64_t m;
    int q, e2; /* a = m * 2^q, 2^e2 <= a < 2^(e2+1) */
    if (expo) {
        m = frac | (UINT64_C(1) << 52);
        q = (int)expo - 1075;
        e2 = (int)expo - 1023;
    } else { /* subnormal */
        m = frac;
        q = -1074;
        int top = 51;
        while (!(frac >> top))
            top--;
        e2 = q + top;
    }
    char dig[8];
    int x, n = seven_digits(m, q, e2, fabs(v), dig, &x);
    if (neg)
        *p++ = '-';
    p = x >= -4 && x < 9 ? put_plain(p, dig, n, x) : put_exponent(p, dig, n, x);
    return (int)(p - buf);
}

/* Fixed-point with `decimals` places, trailing zeros (and a bare point)
 * dropped: the value is rounded to the signal's documented resolution
 * 10^-decimals, so numerical noise far below it prints as "0" and the text
 * stays short. Rounding: v * 10^d, half away from zero (truncating
 * v * 10^d +- 0.5), deterministic for a given double. Where v * 10^d would exceed 2^53, fewer decimals are used (the
 * double has no more digits); beyond 2^53 itself, vd_fmt_double. */
const double vd_fmt_pow10[10] = {1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9};

int vd_fmt_fixed(char *buf, double v, int decimals)
{
    const double *pow10 = vd_fmt_pow10;
    if (decimals < 0 || decimals > 9 || !isfinite(v))
        return vd_fmt_double(buf, v);
    double sv = v * pow10[decimals];
    /* keep the scaled value an exact integer in a double: beyond 2^53 the
     * resolution asked for is finer than the double itself; give up
     * decimals then (the text still carries all of the double's digits) */
    while (!(fabs(sv) < VD_FMT_SCALED_MAX) && decimals > 0)
        sv = v * pow10[--decimals];
    if (!(fabs(sv) < VD_FMT_SCALED_MAX))
        return vd_fmt_double(buf, v);
    return vd_fmt_fixed_scaled(buf, sv, decimals);
}

/* ---- the shortest of %.15g, %.16g, %.17g that reads back ----------------- */
/* Does dig[0..p) x 10^(x - p + 1) (negated if neg) read back as v? Where
 * the digits are an integer up to 2^53 and the power of ten at most 10^22,
 * both are exact doubles and one correctly rounded multiplication or
 * division gives what a correctly rounded strtod gives (Clinger's fast
 * path); otherwise strtod of the text, as the C locale writes it. */
static int reads_back(const char *dig, int p, int x, int neg, double v)
{
    uint64_t m = 0;
    for (int i = 0; i < p; i++)
        m = 10 * m + (uint64_t)(dig[i] - '0');
    int e = x - p + 1;
    double r;
#if FLT_EVAL_METHOD == 0
    if (m <= (UINT64_C(1) << 53) && e >= -22 && e <= 22) {
        r = e >= 0 ? (double)m * pow10_pos[e] : (double)m / pow10_pos[-e];
        return (neg ? -r : r) == v;
    }
#endif
    char t[48];
    *put_exponent(t, dig, p, x) = '\0';
    r = strtod(t, NULL);
    return (neg ? -r : r) == v;
}

/* The 20 correctly rounded digits d20 of a value rounded to p (< 20) digits
 * into out[0..p); *x grows on a carry (9.99... -> 1.00... e+1). -1 where
 * d20 lies exactly half-way at p: the exact value may be either side of
 * the half (d20 is rounded itself), and only printf can tell. Elsewhere
 * the rounding of d20 is the exact value's: its digits beyond d20 move it
 * by less than half a unit of the 20th digit. */
static int round_digits(const char *d20, int p, char *out, int *x)
{
    int up = d20[p] > '5';
    if (d20[p] == '5') {
        int i = p + 1;
        while (i < 20 && d20[i] == '0')
            i++;
        if (i == 20)
            return -1;
        up = 1;
    }
    memcpy(out, d20, (size_t)p);
    if (up) {
        int i = p - 1;
        while (i >= 0 && out[i] == '9')
            out[i--] = '0';
        if (i < 0) {
            out[0] = '1';
            ++*x;
        } else {
            out[i]++;
        }
    }
    return 0;
}

/* The digits and exponent of printf's "%.{n-1}e" of a >= 0: n digits into
 * dig, the exponent returned (the C locale's point or another one byte). */
static int e_digits(double a, int n, char *dig)
{
    char t[48];
    snprintf(t, sizeof t, "%.*e", n - 1, a);
    dig[0] = t[0];
    memcpy(dig + 1, t + 2, (size_t)(n - 1));
    return atoi(t + n + 2);
}

int vd_fmt_shortest(char *buf, double v)
{
    if (!isfinite(v) || v == 0.0) /* "inf", "nan", "0", "-0": the same at every precision */
        return snprintf(buf, VD_FMT_SHORTEST_MAX, "%.15g", v);
    double a = fabs(v);
    int neg = signbit(v) != 0;
    char d20[20], dig[17];
    int x20 = e_digits(a, 20, d20);
    for (int p = 15; p <= 17; p++) {
        int x = x20;
        if (round_digits(d20, p, dig, &x) != 0)
            x = e_digits(a, p, dig);
        if (p < 17 && !reads_back(dig, p, x, neg, v))
            continue; /* 17 digits always read back */
        int n = p;    /* %g: trailing zeros dropped, plain for -4 <= x < p */
        while (n > 1 && dig[n - 1] == '0')
            n--;
        char *o = buf;
        if (neg)
            *o++ = '-';
        o = x >= -4 && x < p ? put_plain(o, dig, n, x) : put_exponent(o, dig, n, x);
        *o = '\0';
        return (int)(o - buf);
    }
    return 0; /* not reached: p = 17 returns */
}
