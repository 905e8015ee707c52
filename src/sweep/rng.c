/* vdtest — sweeps: the seeded generator of OpenSCENARIO stochastic
 * distributions, the same numbers on every machine.
 *
 * xoshiro256** (Blackman and Vigna, "Scrambled linear pseudorandom number
 * generators", ACM TOMS 47(4), 2021) seeded by four outputs of splitmix64
 * (Steele, Lea and Flood, "Fast splittable pseudorandom number generators",
 * OOPSLA 2014), as those authors recommend. Both are integer arithmetic modulo
 * 2^64, defined by C on every machine. A uniform double takes the top 53
 * bits (exact). The normal is Marsaglia's polar method (Marsaglia and Bray,
 * SIAM Review 6(3), 1964): + - * / and sqrt, which IEEE 754 rounds
 * correctly, and a natural logarithm written here with the same operations,
 * so no libm difference between machines can change a point. */
#include <math.h>
#include <stdint.h>

#include "vdtest/sweep.h"

uint64_t vd_sweep_splitmix64(uint64_t *state)
{
    uint64_t z = (*state += 0x9e3779b97f4a7c15ULL);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

void vd_sweep_rng_seed(vd_sweep_rng *r, uint64_t seed)
{
    uint64_t st = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = vd_sweep_splitmix64(&st);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t vd_sweep_rng_next(vd_sweep_rng *r)
{
    uint64_t *s = r->s;
    uint64_t out = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return out;
}

double vd_sweep_rng_uniform(vd_sweep_rng *r)
{
    return (double)(vd_sweep_rng_next(r) >> 11) * 0x1.0p-53;
}

/* ln x for finite x > 0: x = m 2^e with m in [1/sqrt 2, sqrt 2) (frexp is
 * exact), ln m = 2 atanh s = 2 (s + s^3/3 + s^5/5 + ...) with s = (m-1)/(m+1),
 * |s| <= 0.1716: s^2 <= 0.0295, and 13 terms leave < 1e-19 relative.
 * ln 2 in two parts (the high one with its last 32 bits zero) keeps e ln 2
 * exact to the last bit for every exponent. */
double vd_sweep_log(double x)
{
    int e;
    double m = frexp(x, &e);
    if (m < 0.70710678118654752440) {
        m *= 2;
        e--;
    }
    double s = (m - 1) / (m + 1), z = s * s;
    double sum = 1.0 / 25.0;
    for (int k = 11; k >= 0; k--)
        sum = sum * z + 1.0 / (double)(2 * k + 1);
    const double ln2_hi = 6.93147180369123816490e-01, ln2_lo = 1.90821492927058770002e-10;
    return (double)e * ln2_hi + ((double)e * ln2_lo + 2.0 * s * sum);
}

double vd_sweep_rng_normal(vd_sweep_rng *r)
{
    double u, v, q;
    do {
        u = 2.0 * vd_sweep_rng_uniform(r) - 1.0;
        v = 2.0 * vd_sweep_rng_uniform(r) - 1.0;
        q = u * u + v * v;
    } while (q >= 1.0 || q == 0.0);
    return u * sqrt(-2.0 * vd_sweep_log(q) / q);
}
