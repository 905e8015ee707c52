/* vdtest — gzip writer with literal-only deflate blocks; see gzenc.h. */
#include "gzenc.h"

#include <string.h>
#include <zlib.h>

#define NLIT 257    /* literal bytes 0..255 and end-of-block 256; no lengths */
#define NDIST 2     /* two unused 1-bit distance codes (see write_dynamic) */
#define NCL 19      /* code-length alphabet */
#define MAXBITS 15  /* longest literal code deflate allows */
#define MAXCLBITS 7 /* longest code-length code */
#define STORED_MAX 65535u

static const uint8_t cl_order[NCL] = {16, 17, 18, 0, 8,  7, 9,  6, 10, 5,
                                      11, 4,  12, 3, 13, 2, 14, 1, 15};

size_t vd_gzenc_bound(size_t n)
{
    /* a literal-only block is taken only when it is shorter than stored
     * blocks (n + 5 bytes per 64 KiB + 1 for alignment); headers, pending bits
     * and the 8-byte trailer fit in the constant */
    return n + n / 64 + 1024;
}

/* ---- bits ---------------------------------------------------------------------- */

typedef struct {
    uint64_t b;
    int n;
    unsigned char *o;
} bitw;

static void put(bitw *w, uint32_t v, int nbits)
{
    w->b |= (uint64_t)v << w->n;
    w->n += nbits;
    while (w->n >= 8) {
        *w->o++ = (unsigned char)w->b;
        w->b >>= 8;
        w->n -= 8;
    }
}

static void align_byte(bitw *w)
{
    if (w->n > 0) {
        *w->o++ = (unsigned char)w->b;
        w->b = 0;
        w->n = 0;
    }
}

static void put32le(unsigned char *o, uint32_t v)
{
    o[0] = (unsigned char)v;
    o[1] = (unsigned char)(v >> 8);
    o[2] = (unsigned char)(v >> 16);
    o[3] = (unsigned char)(v >> 24);
}

/* One code (its bits in the low 16, its length above) onto the pending
 * bits, and the low 32 pending bits out once there are that many: the
 * writers' inner loops, inlined (the locals stay in registers). */
static inline void put_code(uint64_t *b, int *nb, uint32_t e)
{
    *b |= (uint64_t)(e & 0xffffu) << *nb;
    *nb += (int)(e >> 16);
}

static inline void spill32(uint64_t *b, int *nb, unsigned char **o)
{
    if (*nb >= 32) {
        put32le(*o, (uint32_t)*b);
        *o += 4;
        *b >>= 32;
        *nb -= 32;
    }
}


/* ---- Huffman codes --------------------------------------------------------------- */

/* Optimal code lengths for freq[0..n) (n <= NLIT), no longer than maxbits;
 * unused symbols get 0. Ties are broken by symbol number, so the code is a
 * function of the counts alone. A code that comes out too long is rebuilt
 * from halved counts (each stays >= 1), which ends at worst in a balanced
 * code of ceil(log2 n) <= 9 bits. A lone symbol gets a partner so that the
 * code is complete (inflate rejects incomplete code-length codes). */
static void huff_lengths(const uint32_t *freq_in, int n, int maxbits, uint8_t *len)
{
    uint32_t freq[NLIT];
    int sym[NLIT];
    int m = 0;
    memset(len, 0, (size_t)n);
    for (int i = 0; i < n; i++) {
        freq[i] = freq_in[i];
        if (freq[i])
            sym[m++] = i;
    }
    if (m == 0)
        return;
    if (m == 1) {
        len[sym[0]] = 1;
        len[sym[0] == 0 ? 1 : 0] = 1;
        return;
    }
    for (;;) {
        /* leaves sorted by (count, symbol): insertion sort, m is small */
        for (int i = 1; i < m; i++) {
            int s = sym[i], j = i;
            while (j > 0 && (freq[sym[j - 1]] > freq[s] ||
                             (freq[sym[j - 1]] == freq[s] && sym[j - 1] > s))) {
                sym[j] = sym[j - 1];
                j--;
            }
            sym[j] = s;
        }
        /* two queues: the sorted leaves and the internal nodes in the order
         * made (their weights never decrease) */
        uint64_t w[2 * NLIT];
        int parent[2 * NLIT];
        for (int i = 0; i < m; i++)
            w[i] = freq[sym[i]];
        int leaf = 0, node = m, made = m;
        for (int k = 0; k < m - 1; k++) {
            int pick[2];
            for (int p = 0; p < 2; p++) {
                if (leaf < m && (node >= made || w[leaf] <= w[node]))
                    pick[p] = leaf++;
                else
                    pick[p] = node++;
            }
            w[made] = w[pick[0]] + w[pick[1]];
            parent[pick[0]] = parent[pick[1]] = made;
            made++;
        }
        /* depths from the root (the last node made) down */
        int depth[2 * NLIT];
        int root = made - 1, longest = 0;
        depth[root] = 0;
        for (int i = root - 1; i >= 0; i--) {
            depth[i] = depth[parent[i]] + 1;
            if (i < m && depth[i] > longest)
                longest = depth[i];
        }
        if (longest <= maxbits) {
            for (int i = 0; i < m; i++)
                len[sym[i]] = (uint8_t)depth[i];
            return;
        }
        for (int i = 0; i < m; i++)
            freq[sym[i]] = (freq[sym[i]] + 1) >> 1;
    }
}

/* Canonical codes (RFC 1951 3.2.2), bit-reversed for LSB-first output. */
static void huff_codes(const uint8_t *len, int n, uint16_t *code)
{
    int count[MAXBITS + 1] = {0};
    uint32_t next[MAXBITS + 2];
    for (int i = 0; i < n; i++)
        count[len[i]]++;
    count[0] = 0;
    uint32_t c = 0;
    for (int b = 1; b <= MAXBITS; b++) {
        c = (c + (uint32_t)count[b - 1]) << 1;
        next[b] = c;
    }
    for (int i = 0; i < n; i++) {
        int l = len[i];
        code[i] = 0;
        if (!l)
            continue;
        uint32_t v = next[l]++, r = 0;
        for (int k = 0; k < l; k++) {
            r = (r << 1) | (v & 1);
            v >>= 1;
        }
        code[i] = (uint16_t)r;
    }
}

/* ---- blocks ---------------------------------------------------------------------- */

static void write_stored(bitw *w, const unsigned char *in, size_t n, int last)
{
    do {
        size_t k = n < STORED_MAX ? n : STORED_MAX;
        put(w, (last && k == n) ? 1u : 0u, 1);
        put(w, 0, 2); /* BTYPE 00 */
        align_byte(w);
        w->o[0] = (unsigned char)k;
        w->o[1] = (unsigned char)(k >> 8);
        w->o[2] = (unsigned char)~k;
        w->o[3] = (unsigned char)(~k >> 8);
        memcpy(w->o + 4, in, k);
        w->o += 4 + k;
        in += k;
        n -= k;
    } while (n > 0);
}

/* The code lengths of the literal and distance codes, run-length coded with
 * symbols 16 (repeat the previous 3..6 times), 17 (3..10 zeros) and 18
 * (11..138 zeros) as one sequence. */
typedef struct {
    uint8_t sym[NLIT + NDIST];
    uint8_t extra[NLIT + NDIST];
    int n;
} cl_seq;

static void cl_encode(const uint8_t *lens, int n, cl_seq *s)
{
    s->n = 0;
    for (int i = 0; i < n;) {
        int v = lens[i], r = 1;
        while (i + r < n && lens[i + r] == v)
            r++;
        i += r;
        if (v == 0) {
            while (r >= 11) {
                int k = r < 138 ? r : 138;
                s->sym[s->n] = 18;
                s->extra[s->n++] = (uint8_t)(k - 11);
                r -= k;
            }
            if (r >= 3) {
                s->sym[s->n] = 17;
                s->extra[s->n++] = (uint8_t)(r - 3);
                r = 0;
            }
        } else {
            s->sym[s->n] = (uint8_t)v;
            s->extra[s->n++] = 0;
            r--;
            while (r >= 3) {
                int k = r < 6 ? r : 6;
                s->sym[s->n] = 16;
                s->extra[s->n++] = (uint8_t)(k - 3);
                r -= k;
            }
        }
        while (r-- > 0) {
            s->sym[s->n] = (uint8_t)v;
            s->extra[s->n++] = 0;
        }
    }
}

static const uint8_t cl_extra_bits[NCL] = {0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                                           0, 0, 0, 0, 0, 0, 2, 3, 7};

size_t vd_gzenc_begin(vd_gzenc *z, unsigned char *out)
{
    static const unsigned char hdr[10] = {0x1f, 0x8b, 8, 0, 0, 0, 0, 0, 0, 3};
    memcpy(out, hdr, sizeof hdr); /* deflate, no name, mtime 0, Unix */
    z->bits = 0;
    z->nbits = 0;
    z->crc = (uint32_t)crc32(0L, Z_NULL, 0);
    z->isize = 0;
    return sizeof hdr;
}

/* The byte histogram of in[0..n) (256: the end of block, once); four
 * histograms, so consecutive equal bytes do not wait on each other. */
static void histogram(const unsigned char *in, size_t n, uint32_t freq[NLIT])
{
    uint32_t h4[4][256] = {{0}};
    size_t i4 = 0;
    for (; i4 + 4 <= n; i4 += 4) {
        h4[0][in[i4]]++;
        h4[1][in[i4 + 1]]++;
        h4[2][in[i4 + 2]]++;
        h4[3][in[i4 + 3]]++;
    }
    for (; i4 < n; i4++)
        h4[0][in[i4]]++;
    for (int c = 0; c < 256; c++)
        freq[c] = h4[0][c] + h4[1][c] + h4[2][c] + h4[3][c];
    freq[256] = 1;
}

/* A block's codes: the literals' (lens, code), and the code-length code
 * that transmits them (s, cll, clc, hclen). */
typedef struct {
    uint8_t lens[NLIT + NDIST];
    uint16_t code[NLIT];
    cl_seq s;
    uint8_t cll[NCL];
    uint16_t clc[NCL];
    int hclen;
} block_codes;

static void build_codes(const uint32_t freq[NLIT], block_codes *bc)
{
    huff_lengths(freq, NLIT, MAXBITS, bc->lens);
    huff_codes(bc->lens, NLIT, bc->code);
    /* deflate needs a distance code; two 1-bit codes form a complete
     * one that no decoder can object to, and it is never used */
    bc->lens[NLIT] = bc->lens[NLIT + 1] = 1;
    cl_encode(bc->lens, NLIT + NDIST, &bc->s);
    uint32_t clf[NCL] = {0};
    for (int i = 0; i < bc->s.n; i++)
        clf[bc->s.sym[i]]++;
    huff_lengths(clf, NCL, MAXCLBITS, bc->cll);
    huff_codes(bc->cll, NCL, bc->clc);
    bc->hclen = NCL;
    while (bc->hclen > 4 && bc->cll[cl_order[bc->hclen - 1]] == 0)
        bc->hclen--;
}

/* The exact size in bits of the literal block. */
static uint64_t block_cost(const block_codes *bc, const uint32_t freq[NLIT])
{
    uint64_t cost = 3 + 14 + 3 * (uint64_t)bc->hclen;
    for (int i = 0; i < bc->s.n; i++)
        cost += bc->cll[bc->s.sym[i]] + cl_extra_bits[bc->s.sym[i]];
    for (int i = 0; i < NLIT; i++)
        cost += (uint64_t)freq[i] * bc->lens[i];
    return cost;
}

/* The block header: BFINAL, BTYPE 10 (dynamic Huffman), the code lengths. */
static void write_header(bitw *w, const block_codes *bc, int last)
{
    put(w, last ? 1u : 0u, 1);
    put(w, 2, 2);
    put(w, NLIT - 257, 5);
    put(w, NDIST - 1, 5);
    put(w, (uint32_t)(bc->hclen - 4), 4);
    for (int i = 0; i < bc->hclen; i++)
        put(w, bc->cll[cl_order[i]], 3);
    for (int i = 0; i < bc->s.n; i++) {
        put(w, bc->clc[bc->s.sym[i]], bc->cll[bc->s.sym[i]]);
        if (cl_extra_bits[bc->s.sym[i]])
            put(w, bc->s.extra[i], cl_extra_bits[bc->s.sym[i]]);
    }
}

/* Two bytes per table look-up: when every code is at most 8 bits and at
 * most 32 byte values occur (a trace's digits, sign, point, comma, line
 * end and exponent letters), the pairs of their dense numbers index a
 * table of both codes joined (at most 16 bits) and their length. Two
 * pairs (32 bits) join fewer than 32 pending: 64 bits never overflow.
 * The bits are those of one code at a time, in the same order. Returns
 * the bytes done (0: the block's codes do not allow it). */
static size_t write_pairs(bitw *w, const block_codes *bc, const unsigned char *in, size_t n)
{
    uint8_t dense[256];
    uint8_t used[32];
    int m = 0;
    for (int c = 0; c < 256; c++) {
        dense[c] = 0;
        if (bc->lens[c] > 8)
            return 0;
        if (bc->lens[c]) {
            if (m == 32)
                return 0;
            used[m] = (uint8_t)c;
            dense[c] = (uint8_t)m++;
        }
    }
    uint32_t pair[32 * 32];
    for (int a = 0; a < m; a++) {
        uint32_t ca = bc->code[used[a]], la = bc->lens[used[a]];
        for (int b = 0; b < m; b++) {
            uint32_t cb = bc->code[used[b]], lb = bc->lens[used[b]];
            pair[a << 5 | b] = (ca | cb << la) | (la + lb) << 16;
        }
    }
    uint64_t b = w->b;
    int nb = w->n;
    unsigned char *o = w->o;
    size_t i = 0;
    for (; i + 3 < n; i += 4) {
        uint32_t e0 = pair[dense[in[i]] << 5 | dense[in[i + 1]]];
        uint32_t e1 = pair[dense[in[i + 2]] << 5 | dense[in[i + 3]]];
        put_code(&b, &nb, e0);
        put_code(&b, &nb, e1);
        spill32(&b, &nb, &o);
    }
    w->b = b;
    w->n = nb;
    w->o = o;
    return i;
}

/* The data: code and length in one word per byte value; two codes (at
 * most 30 bits), or four of at most 8 bits, join fewer than 32 pending:
 * 64 bits never overflow. Then the end of block. */
static void write_literals(bitw *w, const block_codes *bc, const unsigned char *in, size_t n)
{
    size_t i = write_pairs(w, bc, in, n);
    uint32_t tab[256];
    for (int c = 0; c < 256; c++)
        tab[c] = (uint32_t)bc->code[c] | (uint32_t)bc->lens[c] << 16;
    uint64_t b = w->b;
    int nb = w->n;
    unsigned char *o = w->o;
    int longest = 0;
    for (int c = 0; c < 256; c++)
        longest = bc->lens[c] > longest ? bc->lens[c] : longest;
    if (longest <= 8) { /* four codes per check */
        for (; i + 3 < n; i += 4) {
            uint32_t e0 = tab[in[i]], e1 = tab[in[i + 1]];
            uint32_t e2 = tab[in[i + 2]], e3 = tab[in[i + 3]];
            put_code(&b, &nb, e0);
            put_code(&b, &nb, e1);
            put_code(&b, &nb, e2);
            put_code(&b, &nb, e3);
            spill32(&b, &nb, &o);
        }
    }
    for (; i + 1 < n; i += 2) { /* two codes (<= 30 bits) per check */
        uint32_t e0 = tab[in[i]], e1 = tab[in[i + 1]];
        put_code(&b, &nb, e0);
        put_code(&b, &nb, e1);
        spill32(&b, &nb, &o);
    }
    if (i < n) {
        uint32_t e = tab[in[i]];
        put_code(&b, &nb, e);
    }
    w->b = b;
    w->n = nb;
    w->o = o;
    put(w, bc->code[256], bc->lens[256]); /* end of block */
}

size_t vd_gzenc_block(vd_gzenc *z, const unsigned char *in, size_t n, int last,
                      unsigned char *out)
{
    bitw w = {z->bits, z->nbits, out};
    if (n > 0) {
        z->crc = (uint32_t)crc32(z->crc, in, (uInt)n);
        z->isize += (uint32_t)n;
        uint32_t freq[NLIT];
        histogram(in, n, freq);
        block_codes bc;
        build_codes(freq, &bc);
        /* the literal block, or stored blocks when those are smaller */
        uint64_t stored = 8 * ((uint64_t)n + 5 * ((n + STORED_MAX - 1) / STORED_MAX)) + 10;
        if (block_cost(&bc, freq) > stored) {
            write_stored(&w, in, n, last);
        } else {
            write_header(&w, &bc, last);
            write_literals(&w, &bc, in, n);
        }
    } else if (last) {
        put(&w, 1, 1);
        put(&w, 1, 2); /* BTYPE 01: fixed code, end of block is 7 zero bits */
        put(&w, 0, 7);
    }
    if (last) {
        align_byte(&w);
        put32le(w.o, z->crc);
        put32le(w.o + 4, z->isize);
        w.o += 8;
    }
    z->bits = w.b;
    z->nbits = w.n;
    return (size_t)(w.o - out);
}
