/* vdtest — small helpers and constants shared by every module (the lowest
 * layer: it includes nothing of vdtest's). The functions are src/util/. */
#ifndef VDTEST_UTIL_H
#define VDTEST_UTIL_H

#include <stddef.h>

#define VD_PI 3.14159265358979323846
#define VD_G 9.80665                            /* standard gravity [m/s^2] (ISO 80000-3) */
#define VD_DEG (180.0 / 3.14159265358979323846) /* degrees per radian */
#define VD_KMH 3.6                              /* km/h per m/s */

/* x is n dt for a whole n >= 1 (to 1e-9 of x): a period, a delay or a
 * sample time the fixed step can keep. */
int vd_whole_steps(double x, double dt);

static inline double vd_clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

/* x half an interval on, on the line through x_prev and x one interval
 * apart: the midpoint step's extrapolations by half a step */
static inline double vd_half_ahead(double x_prev, double x)
{
    return x + 0.5 * (x - x_prev);
}

/* A law run every step as an approximation of a continuous one (the
 * maneuvers' speed control, the PI ABS): the model's step applies the mean
 * of its inputs over the step, the law's value at the midpoint, its output
 * u of the step's start extrapolated by half its last change. *u_prev
 * keeps u for the next call, *have says there was a last one (0: u as it
 * is; then set). */
static inline double vd_mid_output(double u, double *u_prev, int *have)
{
    double m = *have ? vd_half_ahead(*u_prev, u) : u;
    *u_prev = u;
    *have = 1;
    return m;
}

/* vd_mid_output of a command on [0, 1] (a throttle, a valve share): u
 * clamped before, the extrapolated midpoint value after */
static inline double vd_mid_command(double u, double *u_prev, int *have)
{
    return vd_clamp(vd_mid_output(vd_clamp(u, 0.0, 1.0), u_prev, have), 0.0, 1.0);
}

/* ---- strings ---------------------------------------------------------------- */
/* Copy src into dst[n] (n > 0), always terminated, truncating. */
void vd_copy_trunc(char *dst, size_t n, const char *src);
/* malloc'd copies (NULL when out of memory); vd_strndup copies s[0..n) and
 * terminates it. */
char *vd_strdup(const char *s);
char *vd_strndup(const char *s, size_t n);
/* The last component of path, trailing slashes ignored ("a/b/" -> "b"),
 * into out[n], truncated. */
void vd_base_name(const char *path, char *out, size_t n);

/* A growing text buffer, always NUL-terminated once something is in it;
 * after a failed allocation every call is a no-op and failed is set.
 * Zero-initialise ({0}) to start. */
typedef struct vd_buf {
    char *p;
    size_t len, cap;
    int failed;
} vd_buf;

void vd_buf_put(vd_buf *b, const char *s, size_t n);
void vd_buf_puts(vd_buf *b, const char *s);
void vd_buf_printf(vd_buf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));
/* The text (NUL-terminated, "" when empty), ownership to the caller; NULL
 * when an allocation failed. The buffer is empty afterwards. */
char *vd_buf_take(vd_buf *b);
void vd_buf_free(vd_buf *b);

/* ---- files ------------------------------------------------------------------ */
/* How vd_read_file ended. */
typedef enum vd_read_result {
    VD_READ_OK = 0,
    VD_READ_OPEN,     /* open failed (err_no) */
    VD_READ_STAT,     /* fstat failed (err_no) */
    VD_READ_DIR,      /* a directory (err_no EISDIR) */
    VD_READ_ERROR,    /* read failed (err_no) */
    VD_READ_NOMEM,    /* out of memory (err_no ENOMEM) */
    VD_READ_TOO_LARGE /* more than max bytes (size: the file's size, or the
                        * max + 1 bytes read from a pipe or a growing file) */
} vd_read_result;

typedef struct vd_file {
    char *data; /* malloc'd, a NUL after the data */
    size_t len;
    int err_no;     /* on failure */
    long long size; /* VD_READ_TOO_LARGE */
} vd_file;

/* Read the whole file at path, at most max bytes (SIZE_MAX: no limit). On
 * failure f->data is NULL and nothing is left open. */
vd_read_result vd_read_file(const char *path, size_t max, vd_file *f);

/* Write all of data to fd, retrying short writes and EINTR; 0 or -1 (errno). */
int vd_write_all(int fd, const void *data, size_t n);

/* ---- the machine ------------------------------------------------------------ */
/* The CPUs this process may run on (taskset, a Slurm or container CPU set),
 * else the CPUs online; 1..max. */
int vd_cpu_count(int max);
/* A monotonic clock [s] (wall time, for durations). */
double vd_mono_now(void);
/* CPU time of the process [s]. */
double vd_cpu_now(void);

#endif
