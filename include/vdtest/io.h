/* vdtest — output: trace writer (CSV / gzip CSV), summary JSON, hashing.
 *
 * Files are written under a temporary name ("PATH.tmp.PID") and renamed
 * onto PATH only by a successful commit, after fsync: a crash or an error
 * never leaves a half file that looks whole. */
#ifndef VDTEST_IO_H
#define VDTEST_IO_H

#include <stddef.h>
#include <stdint.h>

#include "vdtest/status.h"
#include "vdtest/util.h"

/* Trace file format. */
typedef enum vd_format { VD_FMT_CSV_GZ = 0, VD_FMT_CSV = 1 } vd_format;

/* Format v with 7 significant digits in the shortest form ("0", "-12.5",
 * "1.234567e-07"), C locale, deterministic, no printf. Returns the length
 * written (no NUL added); buf needs 24 bytes. NaN -> "nan", Inf -> "inf". */
int vd_fmt_double(char *buf, double v);

/* Fixed-point with `decimals` (0..9) places, trailing zeros dropped
 * ("12.5", "0", "-0.001"); -0 prints "0". decimals < 0, non-finite or huge
 * values fall back to vd_fmt_double. buf needs 32 bytes. */
int vd_fmt_fixed(char *buf, double v, int decimals);

/* v as the shortest of "%.15g", "%.16g", "%.17g" (C locale) that reads
 * back to v by strtod: the text summary.json, results.csv and the
 * parameter echo write, byte for byte what trying the three in turn with
 * snprintf and strtod gives, with one printf of the digits instead of up to
 * three and the reading back done exactly without strtod where it can be.
 * NUL-terminated; returns the length; buf needs VD_FMT_SHORTEST_MAX bytes.
 * Non-finite values as "%.15g" writes them ("inf", "nan"). */
#define VD_FMT_SHORTEST_MAX 32
int vd_fmt_shortest(char *buf, double v);

typedef struct vd_trace vd_trace;

/* Open a trace. Line 1: signal names, line 2: units, then one row per call
 * of vd_trace_row. All allocation happens here. */
vd_status vd_trace_open(vd_trace **t, const char *path, vd_format fmt, int ncols,
                        const char *const *names, const char *const *units, vd_error *err);
/* Give each column a fixed resolution 10^-decimals[i] (see vd_fmt_fixed;
 * -1 keeps 7 significant digits). Call before the first row. */
vd_status vd_trace_set_decimals(vd_trace *t, const int *decimals, vd_error *err);
/* Append one row of ncols values. Buffered; no allocation. */
vd_status vd_trace_row(vd_trace *t, const double *vals, vd_error *err);
/* Flush, close (checking gzclose), fsync, rename onto the final path, free. */
vd_status vd_trace_commit(vd_trace *t, vd_error *err);
/* Close, remove the temporary file, free. Safe on NULL. */
void vd_trace_abort(vd_trace *t);

/* Minimal JSON emitter into a growing buffer (used for summary.json). */
typedef struct vd_json {
    vd_buf out; /* the text (out.p, out.len); out.failed: an allocation
                 * failed or the nesting went too deep */
    int depth;
    int need_comma[32];
    int inline_at; /* depth of the innermost-but-one inline object (0: none) */
} vd_json;

void vd_json_init(vd_json *j);
void vd_json_free(vd_json *j);
void vd_json_begin_object(vd_json *j, const char *key); /* key NULL at top / in arrays */
/* An object written on one line ({"a": 1, "b": [2, 3]}), all it holds too. */
void vd_json_begin_object_inline(vd_json *j, const char *key);
void vd_json_end_object(vd_json *j);
void vd_json_begin_array(vd_json *j, const char *key);
void vd_json_end_array(vd_json *j);
void vd_json_string(vd_json *j, const char *key, const char *value);
void vd_json_number(vd_json *j, const char *key, double value); /* %.17g; non-finite -> null */
void vd_json_int(vd_json *j, const char *key, long long value);
void vd_json_bool(vd_json *j, const char *key, int value);
void vd_json_null(vd_json *j, const char *key);
/* Write j's text to path (vd_write_file_atomic), or fail with "out of
 * memory" when building it failed; j is freed either way. */
vd_status vd_json_write_file(vd_json *j, const char *path, vd_error *err);

/* The valid UTF-8 sequence at s (at most avail bytes): its length 1..4 and
 * code point, or 0 when it is not one (overlong, surrogate, above
 * U+10FFFF, a stray continuation byte, truncated). For NUL-terminated text
 * any avail >= 4 is safe: a NUL is never a continuation byte. */
int vd_utf8_decode(const unsigned char *s, size_t avail, unsigned *cp);

/* str (NULL: "") as XML 1.0 / HTML text, or an attribute value (attr):
 * the five entities; tab, newline and CR kept in text and as character
 * references in attributes (which parsers would normalise); other control
 * characters, DEL and C1 controls (not allowed in HTML, discouraged in
 * XML), U+FFFE, U+FFFF and invalid UTF-8 each as U+FFFD. */
void vd_xml_escape(vd_buf *b, const char *str, int attr);

/* Write data to path atomically (tmp + fsync + rename); on any failure the
 * temporary is removed and nothing is left under path. */
vd_status vd_write_file_atomic(const char *path, const void *data, size_t n, vd_error *err);

/* SHA-256 of a file as 64 lowercase hex chars + NUL. */
vd_status vd_sha256_file(const char *path, char out[65], vd_error *err);
void vd_sha256(const void *data, size_t n, uint8_t out[32]);
/* SHA-256 of a buffer as 64 lowercase hex chars + NUL (embedded files). */
void vd_sha256_hex(const void *data, size_t n, char out[65]);

/* mkdir -p. VD_ERR_OUTPUT when the place is unusable (a component is a
 * regular file, read-only or pseudo file system, no permission), VD_ERR_IO
 * otherwise (no space, I/O error): see output.c for the exit-code policy. */
vd_status vd_mkdir_p(const char *dir, vd_error *err);

/* The status of a creation (mkdir, open, rename) that failed with errno e:
 * VD_ERR_OUTPUT for a place that cannot be used, VD_ERR_IO otherwise. */
vd_status vd_create_status(int e);

/* An output directory before any work: mkdir -p, then create and remove a
 * file in it ("DIR/.vdtest-probe.tmp.PID"), so that a place that takes no
 * files (/proc, a read-only mount) is refused at once with exit 2 rather
 * than after a run. Statuses as vd_mkdir_p. */
vd_status vd_output_dir(const char *dir, vd_error *err);

/* The same for one output file written at the end of a command (a report):
 * PATH is not a directory and its directory takes new files. */
vd_status vd_output_file_check(const char *path, vd_error *err);

#endif
