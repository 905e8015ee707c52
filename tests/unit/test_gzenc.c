/* vdtest — unit tests of the literal-only gzip coder (src/io/gzenc.c).
 *
 * The decoder is zlib's inflate (gzip wrapper): it checks the block
 * structure, the Huffman codes' completeness, the CRC-32 and the length, so
 * "decodes to the input" is an independent check of the whole stream. The
 * size is checked against Shannon's bound: a Huffman code costs less than
 * one bit per symbol above the entropy of the bytes (Huffman 1952), plus the
 * block headers. */
#include <math.h>
#include <stdint.h>
#include <stdlib.h>
#include <string.h>
#include <zlib.h>

#include "../test.h"
#include "../../src/io/gzenc.h"

static uint64_t gz_rng(uint64_t *s)
{
    *s ^= *s << 13;
    *s ^= *s >> 7;
    *s ^= *s << 17;
    return *s;
}

/* Code `in` in chunks of `chunk` bytes; returns the gzip stream (malloc'ed). */
static unsigned char *gz_code(const unsigned char *in, size_t n, size_t chunk, size_t *outn)
{
    size_t nblk = n / chunk + 1, cap = 16 + nblk * vd_gzenc_bound(chunk);
    unsigned char *out = malloc(cap), *o = out;
    if (!out)
        return NULL;
    vd_gzenc z;
    o += vd_gzenc_begin(&z, o);
    size_t done = 0;
    do {
        size_t k = n - done < chunk ? n - done : chunk;
        int last = done + k == n;
        o += vd_gzenc_block(&z, in + done, k, last, o);
        done += k;
    } while (done < n);
    *outn = (size_t)(o - out);
    return out;
}

/* zlib's gzip decoder: 0 and the data on success, -1 on any error. */
static int gz_inflate(const unsigned char *gz, size_t n, unsigned char *out, size_t cap,
                      size_t *outn)
{
    z_stream s;
    memset(&s, 0, sizeof s);
    if (inflateInit2(&s, 16 + 15) != Z_OK)
        return -1;
    s.next_in = (Bytef *)(uintptr_t)gz;
    s.avail_in = (uInt)n;
    s.next_out = out;
    s.avail_out = (uInt)cap;
    int rc = inflate(&s, Z_FINISH);
    *outn = cap - s.avail_out;
    int trailing = s.avail_in != 0;
    inflateEnd(&s);
    return rc == Z_STREAM_END && !trailing ? 0 : -1;
}

/* entropy of the byte histogram of in, bits per byte */
static double gz_entropy(const unsigned char *in, size_t n)
{
    double f[256] = {0}, h = 0.0;
    for (size_t i = 0; i < n; i++)
        f[in[i]] += 1.0;
    for (int i = 0; i < 256; i++)
        if (f[i] > 0.0)
            h -= f[i] / (double)n * log2(f[i] / (double)n);
    return h;
}

static void gz_round_trip(const char *what, const unsigned char *in, size_t n, size_t chunk,
                          double *ratio)
{
    size_t gzn = 0, got = 0;
    unsigned char *gz = gz_code(in, n, chunk, &gzn);
    unsigned char *back = malloc(n + 1);
    CHECK(gz && back);
    if (!gz || !back) {
        free(gz);
        free(back);
        return;
    }
    int rc = gz_inflate(gz, gzn, back, n + 1, &got);
    CHECK_MSG(rc == 0, "%s: zlib cannot decode the stream (%zu bytes in, %zu out)", what, n, gzn);
    CHECK_MSG(got == n && (n == 0 || memcmp(back, in, n) == 0),
              "%s: decoded %zu bytes of %zu, %s", what, got, n,
              got == n ? "different" : "length differs");
    if (ratio)
        *ratio = n ? (double)gzn / (double)n : 0.0;
    free(gz);
    free(back);
}

TEST(gzenc_decodes_edge_cases)
{
    unsigned char one = 'x';
    gz_round_trip("empty", NULL, 0, 32768, NULL);
    gz_round_trip("one byte", &one, 1, 32768, NULL);
    /* one byte value only: literal + end of block, a two-symbol code */
    unsigned char *same = malloc(100000);
    CHECK(same != NULL);
    if (!same)
        return;
    memset(same, '7', 100000);
    double r = 0.0;
    gz_round_trip("one value", same, 100000, 32768, &r);
    /* 1 bit per byte is the floor of a literal-only code */
    CHECK_MSG(r < 1.0 / 8.0 + 0.01, "one-value data coded at %.3f of its size", r);
    /* every byte value, uniform random: incompressible, stored blocks; the
     * output may exceed the input only by block and gzip framing */
    uint64_t seed = 0x9e3779b97f4a7c15ULL;
    for (int i = 0; i < 100000; i++)
        same[i] = (unsigned char)(gz_rng(&seed) >> 56);
    gz_round_trip("random bytes", same, 100000, 32768, &r);
    vd_test_report("random bytes: %.4f of the input", r);
    CHECK(r <= 1.0 + 64.0 / 100000.0);
    /* chunk sizes around the stored-block limit (65535) */
    gz_round_trip("random, 70000-byte chunks", same, 100000, 70000, NULL);
    free(same);
}

/* Fibonacci counts make the optimal Huffman code as deep as it gets (depth
 * n - 1 for n symbols): 30 symbols need the 15-bit limit to act. */
TEST(gzenc_length_limit)
{
    size_t n = 0;
    uint64_t f[30], a = 1, b = 1;
    for (int i = 0; i < 30; i++) {
        f[i] = a;
        n += (size_t)a;
        uint64_t c = a + b;
        a = b;
        b = c;
    }
    CHECK(n < 4000000);
    unsigned char *in = malloc(n);
    CHECK(in != NULL);
    if (!in)
        return;
    size_t k = 0;
    uint64_t seed = 12345;
    for (int i = 0; i < 30; i++)
        for (uint64_t j = 0; j < f[i]; j++)
            in[k++] = (unsigned char)('A' + i);
    /* shuffle, so blocks see mixed data */
    for (size_t i = n - 1; i > 0; i--) {
        size_t j = (size_t)(gz_rng(&seed) % (i + 1));
        unsigned char t = in[i];
        in[i] = in[j];
        in[j] = t;
    }
    double r = 0.0;
    /* one block for the whole input: the full Fibonacci histogram */
    gz_round_trip("Fibonacci counts, one block", in, n, n, &r);
    double h = gz_entropy(in, n);
    vd_test_report("Fibonacci histogram, %zu bytes: entropy %.4f bits/byte, coded %.4f", n, h,
                   8.0 * r);
    /* the length limit costs a little over the unconstrained code, which is
     * within 1 bit of the entropy */
    CHECK(8.0 * r < h + 1.0);
    free(in);
}

/* Trace-like text: the coder must stay within a Huffman code's bound of the
 * entropy of each block (1 bit per byte) plus ~100 bytes of header per
 * 32 KiB block, and must decode. */
TEST(gzenc_csv_text_near_entropy)
{
    size_t cap = 2000000, n = 0;
    char *txt = malloc(cap);
    CHECK(txt != NULL);
    if (!txt)
        return;
    uint64_t seed = 777;
    while (n + 128 < cap) { /* a row is at most 8 x 10 bytes */
        for (int c = 0; c < 8; c++) {
            double v = ((double)(gz_rng(&seed) >> 11) / 9007199254740992.0 - 0.5) * 2000.0;
            n += (size_t)snprintf(txt + n, cap - n, "%.3f%c", v, c == 7 ? '\n' : ',');
        }
    }
    double r = 0.0;
    gz_round_trip("csv text", (const unsigned char *)txt, n, 32768, &r);
    double h = 0.0;
    size_t blocks = 0;
    for (size_t o = 0; o < n; o += 32768, blocks++) {
        size_t k = n - o < 32768 ? n - o : 32768;
        h += gz_entropy((const unsigned char *)txt + o, k) * (double)k;
    }
    double bound = (h + (double)n) / 8.0 + 100.0 * (double)blocks + 18.0;
    vd_test_report("csv text %zu bytes: coded %.4f of the size, entropy %.4f, bound %.4f", n, r,
                   h / 8.0 / (double)n, bound / (double)n);
    CHECK(r * (double)n <= bound);
    CHECK(8.0 * r * (double)n >= h - 1e-9); /* nothing beats the entropy of literals */
    free(txt);
}

/* The two-codes-per-look-up writer takes blocks whose codes are all at most
 * 8 bits and whose byte values number at most 32; the others, and the last
 * 0..3 bytes of every block, go one code at a time. Alphabets of 31, 32
 * and 33 values with near-uniform counts (5- and 6-bit codes), one value
 * far more frequent (a short code beside long ones), and every block
 * length mod 4, each decoded by zlib: both paths and their hand-over. */
TEST(gzenc_pair_writer_boundaries)
{
    const size_t n = 50000;
    unsigned char *buf = malloc(n);
    CHECK(buf != NULL);
    if (!buf)
        return;
    uint64_t seed = 0x2545f4914f6cdd1dULL;
    const int alphabets[] = {2, 31, 32, 33, 40};
    for (size_t a = 0; a < sizeof alphabets / sizeof alphabets[0]; a++) {
        int k = alphabets[a];
        for (size_t i = 0; i < n; i++) /* values 40..40+k-1 (any, not 0..k-1) */
            buf[i] = (unsigned char)(40 + (int)(gz_rng(&seed) % (uint64_t)k));
        for (size_t len = n - 7; len <= n; len++) {
            char what[64];
            snprintf(what, sizeof what, "%d values, %zu bytes", k, len);
            gz_round_trip(what, buf, len, 4096 + len % 4, NULL);
        }
    }
    /* skewed: '0' at ~90 %, 20 others rare: codes of 1 bit up to > 8 bits */
    for (size_t i = 0; i < n; i++) {
        uint64_t r = gz_rng(&seed);
        buf[i] = r % 10 ? '0' : (unsigned char)('A' + (r >> 8) % 20);
    }
    gz_round_trip("skewed", buf, n, 32768, NULL);
    free(buf);
}
