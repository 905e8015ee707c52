/* vdtest — files: trace writer (CSV / gzip CSV), atomic whole-file writes,
 * mkdir -p, the output-directory check.
 *
 * Every file is written as "PATH.tmp.PID", fsync'ed, renamed onto PATH and
 * the directory fsync'ed, so a crash or error never leaves a half file under
 * the final name; on an error the temporary is removed. Every write, fsync
 * and close is checked (a full disk or a file size limit, RLIMIT_FSIZE, may
 * show first at any of them). Every error message is prefixed with the path
 * concerned.
 *
 * Exit-code policy for output (README "Exit codes"), decided here by errno:
 * - VD_ERR_OUTPUT (exit 2): the location cannot be used at all — a
 *   directory or a file cannot be created there because a path component is
 *   a regular file, the file system is read-only or a pseudo file system
 *   (/proc, /sys), or permission is denied. The user named a bad place (or
 *   the default one is bad); the commands find this out with vd_output_dir /
 *   vd_output_file_check before any work is done.
 * - VD_ERR_IO (exit 3): a write fails while results are written — no space
 *   (ENOSPC), file too large (EFBIG), quota, I/O error — at any step,
 *   creation included. */
#include <errno.h>
#include <math.h>
#include <stdint.h>
#include <fcntl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "vdtest/io.h"

#include "fmt.h"
#include "gzenc.h"

/* ---- helpers ----------------------------------------------------------------- */

/* The status of a failed creation (mkdir, open, rename) with errno e: see
 * the policy above. */
vd_status vd_create_status(int e)
{
    switch (e) {
    case ENOENT:
    case ENOTDIR:
    case EACCES:
    case EPERM:
    case EROFS:
    case EISDIR:
    case EEXIST:
    case ENAMETOOLONG:
    case ELOOP:
    case EXDEV:
    case EINVAL:
        return VD_ERR_OUTPUT;
    default:
        return VD_ERR_IO;
    }
}

static vd_status tmp_name(char *buf, size_t n, const char *path, vd_error *err)
{
    int w = snprintf(buf, n, "%s.tmp.%ld", path, (long)getpid());
    if (w < 0 || (size_t)w >= n)
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "path too long");
    return VD_OK;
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
    if (fd < 0) {
        int e = errno;
        return vd_error_set(err, vd_create_status(e), path, 0, 0, "cannot create %s: %s", tmp,
                            strerror(e));
    }
    const char *what = "write";
    if (vd_write_all(fd, data, n) != 0)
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
    if (rename(tmp, path) != 0) {
        int e = errno;
        unlink(tmp);
        return vd_error_set(err, vd_create_status(e), path, 0, 0, "rename from %s failed: %s",
                            tmp, strerror(e));
    }
    if (fsync_parent(path) != 0) {
        /* the caller reports a failure: the file must not stay as if whole */
        int e = errno;
        unlink(path);
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "fsync of the directory failed: %s",
                            strerror(e));
    }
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
                return vd_error_set(err, vd_create_status(e), dir, 0, 0,
                                    "cannot create directory %s: %s", buf, strerror(e));
            }
        }
        buf[i] = c;
    }
    return VD_OK;
}

/* Create and remove one file next to where `name` would go: does the
 * directory take new files? */
static vd_status probe_create(const char *where, const char *name, const char *what,
                              vd_error *err)
{
    char p[4096];
    int w = snprintf(p, sizeof p, "%s.tmp.%ld", name, (long)getpid());
    if (w < 0 || (size_t)w >= sizeof p)
        return vd_error_set(err, VD_ERR_OUTPUT, where, 0, 0, "path too long");
    int fd = open(p, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0666);
    if (fd < 0) {
        int e = errno;
        return vd_error_set(err, vd_create_status(e), where, 0, 0, "cannot create %s: %s", what,
                            strerror(e));
    }
    int rc = close(fd);
    int e = errno;
    unlink(p);
    if (rc != 0)
        return vd_error_set(err, VD_ERR_IO, where, 0, 0, "cannot create %s: %s", what,
                            strerror(e));
    return VD_OK;
}

vd_status vd_output_dir(const char *dir, vd_error *err)
{
    vd_status st = vd_mkdir_p(dir, err);
    if (st != VD_OK)
        return st;
    char name[4096];
    int w = snprintf(name, sizeof name, "%s/.vdtest-probe", dir);
    if (w < 0 || (size_t)w >= sizeof name)
        return vd_error_set(err, VD_ERR_OUTPUT, dir, 0, 0, "path too long");
    return probe_create(dir, name, "files in this directory", err);
}

vd_status vd_output_file_check(const char *path, vd_error *err)
{
    struct stat sb;
    if (stat(path, &sb) == 0 && S_ISDIR(sb.st_mode))
        return vd_error_set(err, VD_ERR_OUTPUT, path, 0, 0, "cannot write: %s", strerror(EISDIR));
    return probe_create(path, path, "the file", err);
}

/* ---- trace --------------------------------------------------------------------- */

/* Rows are formatted into buf and handed to write(2) — or, for csv.gz, to
 * the literal-only gzip coder (gzenc.h) — in chunks of about TRACE_CHUNK
 * bytes, one deflate block each. With the fixed per-signal resolutions of
 * the simulator's traces (vd_trace_set_decimals) the text is short and its
 * digits nearly random: entropy coding is what compresses it. Measured with
 * callgrind on the iso-slalom-55 trace (1794 rows, 264 bytes per row):
 *   zlib deflate level 1, Z_RLE          ~23,600 instructions/row, 45.1 %
 *   gzenc (literal-only dynamic blocks)   ~3,000 instructions/row, 45.0 %
 * (earlier: zlib level 1 default strategy ~1.8x slower than Z_RLE, level 6
 * ~5x.) Small chunks keep the buffers in the heap that is reused from run to
 * run instead of fresh mmap'ed pages. */
#ifndef TRACE_CHUNK /* overridable for measurements only */
#define TRACE_CHUNK (32 * 1024)
#endif

struct vd_trace {
    char *path; /* final name */
    char *tmp;  /* PATH.tmp.PID */
    vd_format fmt;
    int ncols;
    int fd;              /* the temporary file (kept open for fsync) */
    vd_gzenc gz;         /* csv.gz: the coder's state */
    unsigned char *zout; /* csv.gz: compressed output of one chunk */
    char *buf;
    size_t len; /* bytes pending in buf */
    size_t cap;
    size_t row_max; /* worst-case bytes of one row */
    int failed;     /* sticky: a write failed, the trace can only be aborted */
    int *decimals;  /* per column, NULL: 7 significant digits everywhere */
    double *scale;  /* per column 10^decimals, NaN where decimals is not 0..9 */
};

/* Hand buf to the file: as it is, or as one gzip block (`last` ends the
 * gzip member). */
static vd_status trace_flush(vd_trace *t, int last, vd_error *err)
{
    if (t->failed)
        return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "an earlier write failed");
    const char *data = t->buf;
    size_t n = t->len;
    if (t->zout) {
        n = vd_gzenc_block(&t->gz, (const unsigned char *)t->buf, t->len, last, t->zout);
        data = (const char *)t->zout;
    }
    if (n > 0 && vd_write_all(t->fd, data, n) != 0) {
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
    free(t->zout);
    free(t->decimals);
    free(t->scale);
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
        int e = errno;
        st = vd_error_set(err, vd_create_status(e), path, 0, 0, "cannot create %s: %s", t->tmp,
                          strerror(e));
        trace_free(t);
        return st;
    }
    /* the row buffer is touched now, not in the run loop */
    memset(t->buf, 0, t->cap);
    if (fmt == VD_FMT_CSV_GZ) {
        t->zout = malloc(vd_gzenc_bound(t->cap));
        if (!t->zout) {
            st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
            vd_trace_abort(t);
            return st;
        }
        memset(t->zout, 0, vd_gzenc_bound(t->cap));
        size_t h = vd_gzenc_begin(&t->gz, t->zout);
        if (vd_write_all(t->fd, (const char *)t->zout, h) != 0) {
            st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "write failed: %s", strerror(errno));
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
    if (t->len + t->row_max > TRACE_CHUNK && (st = trace_flush(t, 0, err)) != VD_OK) {
        vd_trace_abort(t);
        return st;
    }
    *out = t;
    return VD_OK;
}

vd_status vd_trace_set_decimals(vd_trace *t, const int *decimals, vd_error *err)
{
    free(t->decimals);
    free(t->scale);
    t->decimals = malloc((size_t)t->ncols * sizeof *t->decimals);
    t->scale = malloc((size_t)t->ncols * sizeof *t->scale);
    if (!t->decimals || !t->scale) {
        free(t->decimals);
        free(t->scale);
        t->decimals = NULL;
        t->scale = NULL;
        return vd_error_set(err, VD_ERR_INTERNAL, t->path, 0, 0, "out of memory");
    }
    memcpy(t->decimals, decimals, (size_t)t->ncols * sizeof *t->decimals);
    for (int i = 0; i < t->ncols; i++)
        t->scale[i] = decimals[i] >= 0 && decimals[i] <= 9 ? vd_fmt_pow10[decimals[i]] : NAN;
    return VD_OK;
}

vd_status vd_trace_row(vd_trace *t, const double *vals, vd_error *err)
{
    if (t->failed)
        return vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "an earlier write failed");
    char *p = t->buf + t->len;
    if (t->decimals) {
        /* one test per value for the usual case (fmt.h); the rest, and a
         * NaN scale, through vd_fmt_fixed's own checks */
        for (int i = 0; i < t->ncols; i++) {
            double sv = vals[i] * t->scale[i];
            p += fabs(sv) < VD_FMT_SCALED_MAX ? vd_fmt_fixed_scaled(p, sv, t->decimals[i])
                                              : vd_fmt_fixed(p, vals[i], t->decimals[i]);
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
        return trace_flush(t, 0, err);
    return VD_OK;
}

vd_status vd_trace_commit(vd_trace *t, vd_error *err)
{
    vd_status st = trace_flush(t, 1, err);
    if (st != VD_OK) {
        vd_trace_abort(t);
        return st;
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
    if (fsync_parent(t->path) != 0) {
        /* reported as a failure: the trace must not stay as if whole */
        int e = errno;
        unlink(t->path);
        st = vd_error_set(err, VD_ERR_IO, t->path, 0, 0, "fsync of the directory failed: %s",
                          strerror(e));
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
