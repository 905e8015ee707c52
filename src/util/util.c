/* vdtest — the helpers of vdtest/util.h: strings, a growing text buffer,
 * whole-file reads, full writes, CPUs and clocks. */
#ifdef __linux__
#define _GNU_SOURCE /* sched_getaffinity: the CPUs this process may use */
#include <math.h>
#include <sched.h>
#endif
#include <errno.h>
#include <fcntl.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "vdtest/util.h"

/* ---- strings ---------------------------------------------------------------- */
void vd_copy_trunc(char *dst, size_t n, const char *src)
{
    size_t len = strlen(src);
    if (len >= n)
        len = n - 1;
    memcpy(dst, src, len);
    dst[len] = '\0';
}

char *vd_strndup(const char *s, size_t n)
{
    char *p = malloc(n + 1);
    if (p) {
        memcpy(p, s, n);
        p[n] = '\0';
    }
    return p;
}

char *vd_strdup(const char *s)
{
    return vd_strndup(s, strlen(s));
}

void vd_base_name(const char *path, char *out, size_t n)
{
    size_t len = strlen(path);
    while (len > 1 && path[len - 1] == '/')
        len--;
    size_t b = len;
    while (b > 0 && path[b - 1] != '/')
        b--;
    size_t m = len - b;
    if (m >= n)
        m = n - 1;
    memcpy(out, path + b, m);
    out[m] = '\0';
}

/* ---- text buffer ------------------------------------------------------------ */
static int buf_reserve(vd_buf *b, size_t extra)
{
    if (b->failed)
        return -1;
    if (b->len + extra + 1 <= b->cap)
        return 0;
    size_t cap = b->cap ? b->cap : 1024;
    while (b->len + extra + 1 > cap) {
        if (cap > SIZE_MAX / 2) {
            b->failed = 1;
            return -1;
        }
        cap *= 2;
    }
    char *p = realloc(b->p, cap);
    if (!p) {
        b->failed = 1;
        return -1;
    }
    b->p = p;
    b->cap = cap;
    return 0;
}

void vd_buf_put(vd_buf *b, const char *s, size_t n)
{
    if (buf_reserve(b, n) != 0)
        return;
    memcpy(b->p + b->len, s, n);
    b->len += n;
    b->p[b->len] = '\0';
}

void vd_buf_puts(vd_buf *b, const char *s)
{
    vd_buf_put(b, s, strlen(s));
}

void vd_buf_printf(vd_buf *b, const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    int need = vsnprintf(NULL, 0, fmt, ap);
    va_end(ap);
    if (need < 0) {
        b->failed = 1;
        return;
    }
    if (buf_reserve(b, (size_t)need) != 0)
        return;
    va_start(ap, fmt);
    vsnprintf(b->p + b->len, (size_t)need + 1, fmt, ap);
    va_end(ap);
    b->len += (size_t)need;
}

char *vd_buf_take(vd_buf *b)
{
    if (b->failed) {
        vd_buf_free(b);
        return NULL;
    }
    if (!b->p)
        return vd_strdup("");
    char *p = b->p;
    b->p = NULL;
    b->len = b->cap = 0;
    return p;
}

void vd_buf_free(vd_buf *b)
{
    free(b->p);
    memset(b, 0, sizeof *b);
}

/* ---- files ------------------------------------------------------------------ */
static vd_read_result read_fail(vd_file *f, int fd, char *buf, vd_read_result r, int e)
{
    free(buf);
    if (fd >= 0)
        close(fd);
    f->data = NULL;
    f->len = 0;
    f->err_no = e;
    return r;
}

/* Read fd to its end (at most limit bytes) into a buffer of cap + 1 bytes
 * to start with, growing it. */
static vd_read_result read_fd(vd_file *f, int fd, size_t cap, size_t limit)
{
    char *buf = malloc(cap + 1);
    size_t len = 0;
    if (!buf)
        return read_fail(f, fd, NULL, VD_READ_NOMEM, ENOMEM);
    for (;;) {
        if (len == cap) {
            if (cap >= limit)
                break;
            size_t ncap = cap > limit / 2 ? limit : 2 * cap;
            char *nb = realloc(buf, ncap + 1);
            if (!nb)
                return read_fail(f, fd, buf, VD_READ_NOMEM, ENOMEM);
            buf = nb;
            cap = ncap;
        }
        ssize_t r = read(fd, buf + len, cap - len);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return read_fail(f, fd, buf, VD_READ_ERROR, errno);
        }
        if (r == 0)
            break;
        len += (size_t)r;
    }
    close(fd);
    buf[len] = '\0';
    f->data = buf;
    f->len = len;
    return VD_READ_OK;
}

vd_read_result vd_read_file(const char *path, size_t max, vd_file *f)
{
    memset(f, 0, sizeof *f);
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOCTTY);
    if (fd < 0)
        return read_fail(f, -1, NULL, VD_READ_OPEN, errno);
    struct stat st;
    if (fstat(fd, &st) != 0)
        return read_fail(f, fd, NULL, VD_READ_STAT, errno);
    if (S_ISDIR(st.st_mode))
        return read_fail(f, fd, NULL, VD_READ_DIR, EISDIR);
    if (S_ISREG(st.st_mode) && (unsigned long long)st.st_size > max) {
        f->size = (long long)st.st_size;
        return read_fail(f, fd, NULL, VD_READ_TOO_LARGE, 0);
    }
    /* Read at most max + 1 bytes whatever fstat said (the file may grow, or
     * not be a regular file). */
    size_t limit = max < SIZE_MAX - 1 ? max + 1 : SIZE_MAX - 1;
    size_t cap = S_ISREG(st.st_mode) ? (size_t)st.st_size + 1 : 65536;
    if (cap > limit)
        cap = limit;
    vd_read_result r = read_fd(f, fd, cap, limit);
    if (r == VD_READ_OK && f->len > max) {
        f->size = (long long)f->len;
        free(f->data);
        f->data = NULL;
        f->len = 0;
        return VD_READ_TOO_LARGE;
    }
    return r;
}

int vd_write_all(int fd, const void *data, size_t n)
{
    const char *p = data;
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

/* ---- the machine ------------------------------------------------------------ */
int vd_cpu_count(int max)
{
    long n = 0;
#ifdef __linux__
    cpu_set_t set;
    if (sched_getaffinity(0, sizeof set, &set) == 0)
        n = CPU_COUNT(&set);
#endif
    if (n < 1)
        n = sysconf(_SC_NPROCESSORS_ONLN);
    return n < 1 ? 1 : (n > max ? max : (int)n);
}

static double clock_s(clockid_t id)
{
    struct timespec t;
    clock_gettime(id, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double vd_mono_now(void)
{
    return clock_s(CLOCK_MONOTONIC);
}

double vd_cpu_now(void)
{
    return clock_s(CLOCK_PROCESS_CPUTIME_ID);
}

int vd_whole_steps(double x, double dt)
{
    long long n = llround(x / dt);
    return n >= 1 && fabs((double)n * dt - x) <= 1e-9 * x;
}
