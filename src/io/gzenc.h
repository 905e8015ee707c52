/* vdtest — a gzip (RFC 1952) writer whose deflate stream (RFC 1951) codes
 * literals only, each chunk one block with its own Huffman code.
 *
 * Why not zlib's deflate(): a trace is decimal text whose digits are close
 * to random; string matching finds almost nothing, and the entropy coding
 * does nearly all of the compression. zlib level 1 with the run-length
 * strategy spends ~80 instructions per byte to get there (callgrind on the
 * slalom trace, 264 bytes per row); counting the bytes and emitting their
 * codes takes ~10, and the file comes out the same size. zlib still does
 * the CRC-32 (crc32()) and all reading (gzread, zcat, the comparison).
 *
 * The stream is standard: zcat, gzip -t, Python's gzip and zlib's inflate
 * read it. Deterministic: same input, same bytes. */
#ifndef VDTEST_IO_GZENC_H
#define VDTEST_IO_GZENC_H

#include <stddef.h>
#include <stdint.h>

typedef struct vd_gzenc {
    uint64_t bits;  /* pending output bits, LSB first */
    int nbits;      /* how many of them */
    uint32_t crc;   /* CRC-32 of the uncompressed data so far */
    uint32_t isize; /* uncompressed length mod 2^32 */
} vd_gzenc;

/* Worst-case output of vd_gzenc_block for n input bytes (any data). */
size_t vd_gzenc_bound(size_t n);

/* Write the 10-byte gzip header into out and start the stream. */
size_t vd_gzenc_begin(vd_gzenc *z, unsigned char *out);

/* Code n bytes (n <= 1 MiB) as one block; `last` ends the deflate stream and
 * appends the gzip trailer. Returns the bytes written to out, which must hold
 * vd_gzenc_bound(n). Whole bytes only leave; up to 7 bits stay pending until
 * the next block. No allocation. */
size_t vd_gzenc_block(vd_gzenc *z, const unsigned char *in, size_t n, int last,
                      unsigned char *out);

#endif
