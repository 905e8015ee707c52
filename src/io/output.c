/* vdtest — files: trace writer (CSV / gzip CSV), atomic whole-file writes,
 * mkdir -p.
 *
 * Every file is written as "PATH.tmp.PID", fsync'ed, renamed onto PATH and
 * the directory fsync'ed, so a crash or error never leaves a half file under
 * the final name. Every error message is prefixed with the path concerned. */
#include <errno.h>
#include <stdint.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zlib.h>

#include "vdtest/io.h"

/* ---- helpers ----------------------------------------------------------------- */

static vd_status tmp_name(char *buf, size_t n, const char *path, vd_error *err)
{
    int w = snprintf(buf, n, "%s.tmp.%ld", path, (long)getpid());
    if (w < 0 || (size_t)w >= n)
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "path too long");
    return VD_OK;
}

/* write all of data to fd, retrying short writes and EINTR */
static int write_all(int fd, const char *data, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, data, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        data += w;
        n -= (size_t)w;
    }
    return 0;
}

/* fsync the directory holding path so the rename itself is durable.
 * Failure to open the directory for reading is not fatal (some file systems
 * refuse); a failing fsync is. */
static int fsync_parent(const char *path)
{
    char dir[4096];
    const char *slash = strrchr(path, '/');
    if (!slash) {
        strcpy(dir, ".");
    } else if (slash == path) {
        strcpy(dir, "/");
    } else {
        size_t len = (size_t)(slash - path);
        if (len >= sizeof dir)
            return 0;
        memcpy(dir, path, len);
        dir[len] = '\0';
    }
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return 0;
    int rc = fsync(fd);
    int e = errno;
    close(fd);
    if (rc != 0 && (e == EINVAL || e == EROFS || e == ENOTSUP))
        rc = 0; /* directory fsync not supported here */
    errno = e;
    return rc;
}

/* ---- whole files ------------------------------------------------------------- */

vd_status vd_write_file_atomic(const char *path, const void *data, size_t n, vd_error *err)
{
    char tmp[4096];
    vd_status st = tmp_name(tmp, sizeof tmp, path, err);
    if (st != VD_OK)
        return st;
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0)
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "cannot create %s: %s", tmp,
                            strerror(errno));
    const char *what = "write";
    if (write_all(fd, data, n) != 0)
        goto fail;
    what = "fsync";
    if (fsync(fd) != 0)
        goto fail;
    what = "close";
    if (close(fd) != 0) {
        fd = -1;
        goto fail;
    }
    fd = -1;
    what = "rename";
    if (rename(tmp, path) != 0)
        goto fail;
    what = "fsync of the directory";
    if (fsync_parent(path) != 0)
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "%s: %s", what, strerror(errno));
    return VD_OK;
fail:;
    int e = errno;
    if (fd >= 0)
        close(fd);
    unlink(tmp);
    return vd_error_set(err, VD_ERR_IO, path, 0, 0, "%s failed: %s", what, strerror(e));
}

vd_status vd_mkdir_p(const char *dir, vd_error *err)
{
    char buf[4096];
    size_t len = strlen(dir);
    if (len == 0)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "empty directory name");
    if (len >= sizeof buf)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "path too long");
    memcpy(buf, dir, len + 1);
    /* create each prefix ending before a '/', then the whole path */
    for (size_t i = 1; i <= len; i++) {
        if (buf[i] != '/' && buf[i] != '\0')
            continue;
        if (buf[i - 1] == '/')
            continue; /* "a//b" or trailing '/' */
        char c = buf[i];
        buf[i] = '\0';
        if (mkdir(buf, 0777) != 0) {
            int e = errno;
            struct stat sb;
            if (e != EEXIST || stat(buf, &sb) != 0 || !S_ISDIR(sb.st_mode)) {
                if (e == EEXIST)
                    e = ENOTDIR;
                return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "cannot create directory %s: %s",
                                    buf, strerror(e));
            }
        }
        buf[i] = c;
    }
    return VD_OK;
}

/* ---- trace --------------------------------------------------------------------- */

/* Rows are formatted into buf and handed to write(2) / gzwrite() in chunks
 * of about TRACE_CHUNK bytes. With the fixed per-signal resolutions of the
 * simulator's traces (vd_trace_set_decimals) the text is shorter (-46 %)
 * and gzip level 1 with the run-length strategy ("wb1R") compresses a
 * 40-column trace at ~125 MB/s vs ~70 MB/s for the default strategy
 * (ratio 2.3 vs 3.7; measured on accel-full-throttle, 4000 rows): the
 * cheaper stream wins, golden traces are decimated anyway.
 * Earlier measurements with 7-significant-digit text, which is nearly random:
 * string matching finds little and the entropy coding does most of the
 * work, so gzip level 1 with the Huffman-only strategy ("wb1h") is the
 * cheapest gzip that still halves the file. Measured with `vdtest bench`
 * (step-steer-80, 601 rows of 58 columns, ~575 bytes per row as CSV), extra
 * CPU per run for the trace including open, fsync and rename:
 *   gzip level 1, Huffman only, 32 KiB chunks   ~3.9 ms   ~275 bytes/row
 *   gzip level 1, Huffman only, 256 KiB chunks  ~4.9 ms
 *   gzip level 1 (default strategy)             ~5.6 ms   ~225 bytes/row
 *   gzip level 2                                ~6.3 ms   ~220 bytes/row
 * (level 6: ~5x level 1; raw deflate() with our own buffers instead of
 * gzwrite: no faster; a 512-byte window: much slower.) Small chunks keep the
 * buffers in the heap that is reused from run to run instead of fresh
 * mmap'ed pages. */
#ifndef TRACE_CHUNK /* overridable for measurements only */
#define TRACE_CHUNK (32 * 1024)
#endif
/* zlib deflate, gzip wrapper, level 1, Z_RLE, full 32 KiB window (a small
 * window makes zlib slide it every few hundred bytes: 3x slower); its
 * memory (~270 KiB) comes from an arena touched at open. Measured on the
 * 40-column accel-full-throttle trace: 0.7 us per row to format, 1.7 us
 * to compress. */
#define TRACE_ZWBITS 15
#define TRACE_ZMEM 8
#define TRACE_ZOUT (32 * 1024)
#define TRACE_ZARENA (384 * 1024)

struct vd_trace {
    char *path;     /* final name */
    char *tmp;      /* PATH.tmp.PID */
    vd_format fmt;
    int ncols;
    int fd;         /* the temporary file (kept open for fsync) */
    z_stream *zs;   /* gzip stream (csv.gz only) */
    unsigned char *zout; /* compressed output buffer */
    char *arena;    /* zlib's memory, allocated and touched at open */
    size_t arena_cap, arena_used;
    char *buf;
    size_t len;     /* bytes pending in buf */
    size_t cap;
    size_t row_max; /* worst-case bytes of one row */
    int failed;     /* sticky: a write failed, the trace can only be aborted */
    int *decimals;  /* per column, NULL: 7 significant digits everywhere */
};

/* zlib allocates from the trace's arena: one block made and touched (page
 * faults taken) when the trace opens, so the run loop pays none. */
static voidpf arena_alloc(voidpf opaque, uInt items, uInt size)
{
    vd_trace *t = opaque;
    size_t n = ((size_t)items * size + 63) & ~(size_t)63;
    if (t->arena_used + n > t->arena_cap)
        return Z_NULL;
    void *p = t->arena + t->arena_used;
    t->arena_used += n;
    return p;
}

static void arena_free(voidpf opaque, voidpf p)
{
    (void)opaque;
    (void)p; /* the arena goes as a whole */
}

/* Run deflate over `in` (n bytes; NULL with Z_FINISH) and write what it
 * produces. */
static int z_push(vd_trace *t, const char *in, size_t n, int flush)
{
    z_stream *zs = t->zs;
    zs->next_in = (Bytef *)(uintptr_t)in;
    zs->avail_in = (uInt)n;
    for (;;) {
        zs->next_out = t->zout;
        zs->avail_out = TRACE_ZOUT;
        int rc = deflate(zs, flush);
        if (rc == Z_STREAM_ERROR)
            return -1;
        size_t have = TRACE_ZOUT - zs->avail_out;
        if (have && write_all(t->fd, (const char *)t->zout, have) != 0)
            return -2;
        if (flush == Z_FINISH ? rc == Z_STREAM_END : zs->avail_in == 0 && zs->avail_out != 0)
            return 0;
    }
}

static vd_status trace_flush(vd_trace *t, vd_error *err)
{
    if (t->failed)
        return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "an earlier write failed");
    if (t->len == 0)
        return VD_OK;
    if (t->zs) {
        int rc = z_push(t, t->buf, t->len, Z_NO_FLUSH);
        if (rc != 0) {
            t->failed = 1;
            return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "%s",
                                rc == -2 ? strerror(errno) : "deflate failed");
        }
    } else if (write_all(t->fd, t->buf, t->len) != 0) {
        t->failed = 1;
        return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "write failed: %s", strerror(errno));
    }
    t->len = 0;
    return VD_OK;
}

/* one CSV field, quoted when it holds a comma, quote or line break */
static void put_field(vd_trace *t, const char *s)
{
    if (!s)
        s = "";
    if (strpbrk(s, ",\"\r\n")) {
        t->buf[t->len++] = '"';
        for (; *s; s++) {
            if (*s == '"')
                t->buf[t->len++] = '"';
            t->buf[t->len++] = *s;
        }
        t->buf[t->len++] = '"';
    } else {
        size_t n = strlen(s);
        memcpy(t->buf + t->len, s, n);
        t->len += n;
    }
}

static void trace_free(vd_trace *t)
{
    if (t->zs)
        deflateEnd(t->zs);
    free(t->zs);
    free(t->zout);
    free(t->arena);
    free(t->decimals);
    free(t->buf);
    free(t->tmp);
    free(t->path);
    free(t);
}

vd_status vd_trace_open(vd_trace **out, const char *path, vd_format fmt, int ncols,
                        const char *const *names, const char *const *units, vd_error *err)
{
    *out = NULL;
    if (ncols <= 0 || !names)
        return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "trace needs at least one column");
    vd_trace *t = calloc(1, sizeof *t);
    if (!t)
        return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    t->fd = -1;
    t->fmt = fmt;
    t->ncols = ncols;
    /* header size: every name/unit fully quoted in the worst case */
    size_t header = 2;
    for (int i = 0; i < ncols; i++) {
        header += 2 * strlen(names[i] ? names[i] : "") + 3;
        header += 2 * strlen(units && units[i] ? units[i] : "") + 3;
    }
    t->row_max = (size_t)ncols * 25 + 1; /* 24 bytes per value + separator */
    t->cap = TRACE_CHUNK + t->row_max;
    if (t->cap < header)
        t->cap = header;
    size_t plen = strlen(path);
    t->path = malloc(plen + 1);
    t->tmp = malloc(plen + 32);
    t->buf = malloc(t->cap);
    if (!t->path || !t->tmp || !t->buf) {
        trace_free(t);
        return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    }
    memcpy(t->path, path, plen + 1);
    vd_status st = tmp_name(t->tmp, plen + 32, path, err);
    if (st != VD_OK) {
        trace_free(t);
        return st;
    }
    t->fd = open(t->tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (t->fd < 0) {
        st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "cannot create %s: %s", t->tmp,
                          strerror(errno));
        trace_free(t);
        return st;
    }
    /* the row buffer is touched now, not in the run loop */
    memset(t->buf, 0, t->cap);
    if (fmt == VD_FMT_CSV_GZ) {
        t->arena_cap = TRACE_ZARENA;
        t->zs = calloc(1, sizeof *t->zs);
        t->zout = malloc(TRACE_ZOUT);
        t->arena = malloc(t->arena_cap);
        if (!t->zs || !t->zout || !t->arena) {
            st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
            vd_trace_abort(t);
            return st;
        }
        memset(t->arena, 0, t->arena_cap);
        memset(t->zout, 0, TRACE_ZOUT);
        t->zs->zalloc = arena_alloc;
        t->zs->zfree = arena_free;
        t->zs->opaque = t;
        /* gzip wrapper (windowBits + 16), level 1, run-length strategy */
        if (deflateInit2(t->zs, 1, Z_DEFLATED, TRACE_ZWBITS + 16, TRACE_ZMEM, Z_RLE) != Z_OK) {
            free(t->zs);
            t->zs = NULL;
            st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0,
                              "cannot start gzip stream: zlib out of memory");
            vd_trace_abort(t);
            return st;
        }
    }
    for (int i = 0; i < ncols; i++) {
        if (i)
            t->buf[t->len++] = ',';
        put_field(t, names[i]);
    }
    t->buf[t->len++] = '\n';
    for (int i = 0; i < ncols; i++) {
        if (i)
            t->buf[t->len++] = ',';
        put_field(t, units ? units[i] : NULL);
    }
    t->buf[t->len++] = '\n';
    if (t->len + t->row_max > TRACE_CHUNK && (st = trace_flush(t, err)) != VD_OK) {
        vd_trace_abort(t);
        return st;
    }
    *out = t;
    return VD_OK;
}

vd_status vd_trace_set_decimals(vd_trace *t, const int *decimals, vd_error *err)
{
    free(t->decimals);
    t->decimals = malloc((size_t)t->ncols * sizeof *t->decimals);
    if (!t->decimals)
        return vd_error_set(err, VD_ERR_INTERNAL, t->path, 0, 0, "out of memory");
    memcpy(t->decimals, decimals, (size_t)t->ncols * sizeof *t->decimals);
    return VD_OK;
}

vd_status vd_trace_row(vd_trace *t, const double *vals, vd_error *err)
{
    if (t->failed)
        return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "an earlier write failed");
    char *p = t->buf + t->len;
    if (t->decimals) {
        for (int i = 0; i < t->ncols; i++) {
            p += vd_fmt_fixed(p, vals[i], t->decimals[i]);
            *p++ = ',';
        }
    } else {
        for (int i = 0; i < t->ncols; i++) {
            p += vd_fmt_double(p, vals[i]);
            *p++ = ',';
        }
    }
    p[-1] = '\n';
    t->len = (size_t)(p - t->buf);
    if (t->len + t->row_max > TRACE_CHUNK)
        return trace_flush(t, err);
    return VD_OK;
}

vd_status vd_trace_commit(vd_trace *t, vd_error *err)
{
    vd_status st = trace_flush(t, err);
    if (st != VD_OK) {
        vd_trace_abort(t);
        return st;
    }
    if (t->zs) {
        int rc = z_push(t, NULL, 0, Z_FINISH); /* end of the deflate stream + gzip trailer */
        if (rc != 0) {
            st = vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "%s",
                              rc == -2 ? strerror(errno) : "deflate failed");
            vd_trace_abort(t);
            return st;
        }
    }
    const char *what = "fsync";
    if (fsync(t->fd) != 0)
        goto fail;
    what = "close";
    int rc = close(t->fd);
    t->fd = -1;
    if (rc != 0)
        goto fail;
    what = "rename";
    if (rename(t->tmp, t->path) != 0)
        goto fail;
    what = "fsync of the directory";
    if (fsync_parent(t->path) != 0) {
        st = vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "%s: %s", what, strerror(errno));
        trace_free(t);
        return st;
    }
    trace_free(t);
    return VD_OK;
fail:
    st = vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "%s failed: %s", what, strerror(errno));
    vd_trace_abort(t);
    return st;
}

void vd_trace_abort(vd_trace *t)
{
    if (!t)
        return;
    if (t->fd >= 0)
        close(t->fd);
    unlink(t->tmp);
    trace_free(t);
}
