/* vdtest — the generated bad-input suite (issue 6).
 *
 * Walks every real input file (the YAML files of vehicles/, scenarios/
 * and scenarios/sweeps/) with libyaml and derives hostile variants of it:
 *
 *   every scalar value    wrong type (string / list / mapping for a number;
 *                         number / list / mapping for a string), non-physical
 *                         (negative, zero, 1e30, with the original unit), .nan,
 *                         .inf, -.inf, an unknown unit, empty and 5000-char
 *                         strings
 *   every mapping entry   removed, duplicated, its key misspelt
 *   every mapping         an unknown key added
 *   every list item       removed, duplicated
 *   every file            truncated at several offsets, invalid UTF-8 (four
 *                         kinds), NUL bytes, binary garbage, an alias bomb
 *                         (billion laughs) inside a value and as a key, a
 *                         100 MB file (sparse, and real text)
 *
 * Each variant goes through the real CLI ($VDTEST): vehicle and scenario
 * files through `vdtest validate` (many files per process: starting a
 * process costs more than loading a file; a batch that crashes, hangs or
 * answers inconsistently is replayed file by file), sweeps through `vdtest
 * sweep`. The contract, per case:
 *
 *   rejected  exit 2, the mutated file's first error is "FILE:LINE:COL: "
 *             with that file's name (a vehicle run through a scenario: the
 *             vehicle's), and for the mutations that must be refused an error
 *             at the mutated line; `vdtest run`/`sweep` writes nothing;
 *   legal     (validate says ok) a completed `vdtest run` — exit 0 or 1, or 3
 *             with a "diverged"/"step" message and an error verdict — whose
 *             trace and summary.json hold only finite numbers. Vehicles run
 *             in scenarios/braking-in-turn.yaml shortened with --set.
 *
 * Some mutations can never be legal and must be rejected: NaN/Inf, a string
 * or a container where a number was, an unknown unit, an unknown, misspelt
 * or duplicated key, and every whole-file mutation but truncation. The
 * others (removed keys, extreme values, strings) may be legal when the
 * schema says so; then the run must be sane. Nothing may crash (a signal,
 * exit >= 128) or hang (a per-process timeout).
 *
 * Usage: VDTEST=build/vdtest badinput SRCDIR [-v] [-k] [-f SUBSTR]
 *   -v          print every case;  -k  keep the scratch directory
 *   -f SUBSTR   only cases whose description contains SUBSTR
 * Environment:
 *   VDTEST               the binary under test (required)
 *   VDTEST_WRAP          a prefix for every invocation, split at spaces, e.g.
 *                        "valgrind -q --error-exitcode=99 --leak-check=full
 *                        --errors-for-leak-kinds=definite": an exit 99 is a
 *                        failure like any other unexpected code
 *   BADINPUT_TIMEOUT     seconds per process (default 20; raise under
 *                        valgrind); a batch gets four times that
 *   BADINPUT_RUN_EVERY   which cases also go through `vdtest run` besides
 *                        `validate`: every legal vehicle case runs; of the
 *                        legal scenario cases the first per file and
 *                        mutation and every Nth (default 8); of the rejected
 *                        cases (does the run write nothing on exit 2?) the
 *                        first per file kind and mutation and every Nth
 *                        (default 128). 1: run every case (slow).
 *   BADINPUT_SAMPLE      N: legal vehicle cases and sweep cases run only the
 *                        first per file and mutation and every Nth (make
 *                        valgrind: 16); all cases are still validated
 *   BADINPUT_VALIDATE_ONLY  1: vehicle and scenario cases are validated, not
 *                        run (make valgrind, where a process costs 0.5 s)
 *   TMPDIR               where the scratch directory goes (default /dev/shm
 *                        if writable: a run fsyncs its trace, which on a
 *                        disk costs more than the run; else /tmp)
 * The last line is the summary: cases per file kind and per mutation,
 * rejected vs legal. Exit 0 when every case kept the contract, 1 otherwise. */
#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <math.h>
#include <signal.h>
#include <stdarg.h>
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/types.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#include <yaml.h>
#include <zlib.h>

#include "vdtest/util.h"

#define MAX_ITEMS 4096
#define BATCH 96
#define MAX_FAIL_SHOWN 100000
#define HUGE_BYTES (100L * 1024 * 1024)
/* simulated time of a legal run: past the braking-in-turn's brake step,
 * a braking scenario's stop, a slalom's first cones */
#define RUN_DURATION "3s"

/* ---- small helpers ------------------------------------------------------- */
static void die(const char *fmt, ...) __attribute__((format(printf, 1, 2), noreturn));
static void die(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    fputs("badinput: ", stderr);
    vfprintf(stderr, fmt, ap);
    fputc('\n', stderr);
    va_end(ap);
    exit(2);
}

static void *xmalloc(size_t n)
{
    void *p = malloc(n ? n : 1);
    if (!p)
        die("out of memory");
    return p;
}

static char *xstrdup(const char *s)
{
    size_t n = strlen(s) + 1;
    return memcpy(xmalloc(n), s, n);
}

static char *xasprintf(const char *fmt, ...) __attribute__((format(printf, 1, 2)));
static char *xasprintf(const char *fmt, ...)
{
    va_list ap;
    va_start(ap, fmt);
    char probe[1];
    int n = vsnprintf(probe, sizeof probe, fmt, ap);
    va_end(ap);
    char *s = xmalloc((size_t)n + 1);
    va_start(ap, fmt);
    vsnprintf(s, (size_t)n + 1, fmt, ap);
    va_end(ap);
    return s;
}

/* Whole file into memory (NUL-terminated); NULL if it cannot be read. */
static char *read_all(const char *path, size_t *len)
{
    vd_file f;
    if (vd_read_file(path, SIZE_MAX, &f) == VD_READ_NOMEM)
        die("out of memory");
    if (len)
        *len = f.len;
    return f.data;
}

static void write_all(const char *path, const char *data, size_t len)
{
    FILE *f = fopen(path, "wb");
    if (!f || fwrite(data, 1, len, f) != len || fclose(f) != 0)
        die("cannot write %s: %s", path, strerror(errno));
}

static int exists(const char *path)
{
    struct stat st;
    return lstat(path, &st) == 0;
}

static void rm_rf(const char *path)
{
    struct stat st;
    if (lstat(path, &st) != 0)
        return;
    if (S_ISDIR(st.st_mode)) {
        DIR *d = opendir(path);
        struct dirent *e;
        while (d && (e = readdir(d))) {
            if (!strcmp(e->d_name, ".") || !strcmp(e->d_name, ".."))
                continue;
            char *p = xasprintf("%s/%s", path, e->d_name);
            rm_rf(p);
            free(p);
        }
        if (d)
            closedir(d);
        rmdir(path);
    } else {
        unlink(path);
    }
}

/* Number of entries in a directory (-1: not a directory). */
static int dir_count(const char *path)
{
    DIR *d = opendir(path);
    if (!d)
        return -1;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)))
        if (strcmp(e->d_name, ".") && strcmp(e->d_name, ".."))
            n++;
    closedir(d);
    return n;
}

/* ---- running the binary ---------------------------------------------------- */
static char **wrap_argv;
static int wrap_n;
static const char *vdtest_bin;
static double timeout_s = 20;
static char *scratch;

typedef struct proc {
    int status; /* exit code; 128 + signal; -1 timeout */
    char *out, *err;
    double secs;
} proc;

static void proc_free(proc *p)
{
    free(p->out);
    free(p->err);
    memset(p, 0, sizeof *p);
}

/* Run $VDTEST_WRAP $VDTEST args... in cwd with stdout/stderr captured. */
static void run_vdtest(char *const *args, int nargs, double tmo, proc *p)
{
    memset(p, 0, sizeof *p);
    int n = 0;
    char **argv = xmalloc(sizeof *argv * (size_t)(wrap_n + nargs + 2));
    for (int i = 0; i < wrap_n; i++)
        argv[n++] = wrap_argv[i];
    argv[n++] = (char *)vdtest_bin;
    for (int i = 0; i < nargs; i++)
        argv[n++] = args[i];
    argv[n] = NULL;
    char *of = xasprintf("%s/.stdout", scratch), *ef = xasprintf("%s/.stderr", scratch);
    sigset_t chld, old;
    sigemptyset(&chld);
    sigaddset(&chld, SIGCHLD);
    sigprocmask(SIG_BLOCK, &chld, &old);
    double t0 = vd_mono_now();
    pid_t pid = fork();
    if (pid < 0)
        die("fork: %s", strerror(errno));
    if (pid == 0) {
        setpgid(0, 0);
        sigprocmask(SIG_SETMASK, &old, NULL);
        int o = open(of, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int e = open(ef, O_WRONLY | O_CREAT | O_TRUNC, 0644);
        int in = open("/dev/null", O_RDONLY);
        if (o < 0 || e < 0 || in < 0)
            _exit(126);
        dup2(o, 1);
        dup2(e, 2);
        dup2(in, 0);
        execvp(argv[0], argv);
        _exit(127);
    }
    int st = 0, done = 0;
    while (!done) {
        double left = tmo - (vd_mono_now() - t0);
        if (left <= 0)
            break;
        struct timespec ts = {(time_t)left, (long)((left - (double)(time_t)left) * 1e9)};
        int sig = sigtimedwait(&chld, NULL, &ts);
        if (sig < 0 && errno != EAGAIN && errno != EINTR)
            die("sigtimedwait: %s", strerror(errno));
        pid_t w = waitpid(pid, &st, WNOHANG);
        if (w == pid)
            done = 1;
    }
    if (!done) {
        kill(-pid, SIGKILL);
        kill(pid, SIGKILL);
        waitpid(pid, &st, 0);
        p->status = -1;
    } else if (WIFEXITED(st)) {
        p->status = WEXITSTATUS(st);
    } else {
        p->status = 128 + (WIFSIGNALED(st) ? WTERMSIG(st) : 0);
    }
    sigprocmask(SIG_SETMASK, &old, NULL);
    p->secs = vd_mono_now() - t0;
    p->out = read_all(of, NULL);
    p->err = read_all(ef, NULL);
    if (!p->out)
        p->out = xstrdup("");
    if (!p->err)
        p->err = xstrdup("");
    free(of);
    free(ef);
    free(argv);
}

/* ---- the source files ---------------------------------------------------- */
enum fkind { K_VEHICLE, K_SCENARIO, K_SWEEP, N_KINDS };
static const char *const kind_name[N_KINDS] = {"vehicle", "scenario", "sweep"};

typedef struct srcfile {
    char *rel;  /* vehicles/x.yaml */
    char *abs;  /* scratch copy */
    char *dir;  /* its directory in the scratch tree */
    char *stem; /* x */
    int kind;
    char *data;
    size_t len;
    size_t *lines; /* byte offset of each line start */
    int nlines;
} srcfile;

/* One node of the walked file: a scalar or alias value, a collection, with
 * its key when it is a mapping entry. Offsets are bytes. */
enum vtype { V_SCALAR, V_ALIAS, V_MAP, V_SEQ };
typedef struct item {
    int vtype;
    int parent;      /* index of the containing collection item, -1 root */
    int in_map;      /* entry of a mapping (has a key) */
    int flow;        /* the parent collection is in flow style */
    int own_flow;    /* this collection is in flow style */
    size_t ks, ke;   /* key span */
    int kline, kcol; /* 1-based */
    size_t vs, ve;   /* value span; collections: first to last content byte */
    int vline, vcol;
    int plain;  /* plain scalar */
    char *text; /* scalar text */
    char path[256];
    int nchild;
    int last_child;
} item;

static size_t mark_off(const srcfile *f, yaml_mark_t m)
{
    if ((int)m.line >= f->nlines)
        return f->len;
    size_t o = f->lines[m.line];
    for (size_t c = 0; c < m.column && o < f->len; c++) {
        unsigned char b = (unsigned char)f->data[o++];
        if (b >= 0xc0)
            while (o < f->len && ((unsigned char)f->data[o] & 0xc0) == 0x80)
                o++;
    }
    return o;
}

static void index_lines(srcfile *f)
{
    int cap = 64;
    f->lines = xmalloc(sizeof *f->lines * (size_t)cap);
    f->nlines = 0;
    f->lines[f->nlines++] = 0;
    for (size_t i = 0; i < f->len; i++)
        if (f->data[i] == '\n') {
            if (f->nlines == cap) {
                cap *= 2;
                f->lines = realloc(f->lines, sizeof *f->lines * (size_t)cap);
                if (!f->lines)
                    die("out of memory");
            }
            f->lines[f->nlines++] = i + 1;
        }
}

static int line_of(const srcfile *f, size_t off)
{
    int lo = 0, hi = f->nlines - 1;
    while (lo < hi) {
        int mid = (lo + hi + 1) / 2;
        if (f->lines[mid] <= off)
            lo = mid;
        else
            hi = mid - 1;
    }
    return lo + 1;
}

typedef struct frame {
    int item; /* the collection's item (-1 root) */
    int is_map;
    int want_key;
    int flow;
    int seq_i;
    size_t ks, ke;
    int kline, kcol;
    char key[128];
    int key_ok;
} frame;

static item items[MAX_ITEMS];
static int n_items;

static void extend(frame *st, int depth, size_t end)
{
    for (int i = 0; i < depth; i++)
        if (st[i].item >= 0 && items[st[i].item].ve < end)
            items[st[i].item].ve = end;
}

/* Walk f with libyaml's event parser into items[]. */
static void walk(const srcfile *f)
{
    for (int i = 0; i < n_items; i++)
        free(items[i].text);
    n_items = 0;
    yaml_parser_t p;
    yaml_event_t ev;
    if (!yaml_parser_initialize(&p))
        die("libyaml init");
    yaml_parser_set_input_string(&p, (const unsigned char *)f->data, f->len);
    frame st[64];
    int depth = 0;
    for (;;) {
        if (!yaml_parser_parse(&p, &ev))
            die("%s: does not parse (%s at %zu:%zu)", f->rel, p.problem ? p.problem : "?",
                p.problem_mark.line + 1, p.problem_mark.column + 1);
        yaml_event_type_t t = ev.type;
        if (t == YAML_STREAM_END_EVENT) {
            yaml_event_delete(&ev);
            break;
        }
        if (t == YAML_MAPPING_END_EVENT || t == YAML_SEQUENCE_END_EVENT) {
            frame *fr = &st[depth - 1];
            if (fr->flow)
                extend(st, depth, mark_off(f, ev.end_mark));
            depth--;
            yaml_event_delete(&ev);
            continue;
        }
        int node = t == YAML_SCALAR_EVENT || t == YAML_ALIAS_EVENT ||
                   t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT;
        if (!node) {
            yaml_event_delete(&ev);
            continue;
        }
        frame *fr = depth > 0 ? &st[depth - 1] : NULL;
        if (fr && fr->is_map && fr->want_key) {
            /* a key: only plain names are keys the schema can have */
            fr->want_key = 0;
            fr->key_ok = t == YAML_SCALAR_EVENT;
            fr->ks = mark_off(f, ev.start_mark);
            fr->ke = mark_off(f, ev.end_mark);
            fr->kline = (int)ev.start_mark.line + 1;
            fr->kcol = (int)ev.start_mark.column + 1;
            snprintf(fr->key, sizeof fr->key, "%s",
                     t == YAML_SCALAR_EVENT ? (const char *)ev.data.scalar.value : "?");
            extend(st, depth, fr->ke);
            if (t == YAML_MAPPING_START_EVENT || t == YAML_SEQUENCE_START_EVENT)
                die("%s:%d:%d: a complex key", f->rel, fr->kline, fr->kcol);
            yaml_event_delete(&ev);
            continue;
        }
        if (n_items == MAX_ITEMS)
            die("%s: more than %d nodes", f->rel, MAX_ITEMS);
        item *it = &items[n_items];
        memset(it, 0, sizeof *it);
        it->parent = fr ? fr->item : -1;
        it->flow = fr ? fr->flow : 0;
        it->vs = mark_off(f, ev.start_mark);
        it->ve = mark_off(f, ev.end_mark);
        it->vline = (int)ev.start_mark.line + 1;
        it->vcol = (int)ev.start_mark.column + 1;
        const char *ppath = it->parent >= 0 ? items[it->parent].path : "";
        if (fr && fr->is_map) {
            it->in_map = 1;
            it->ks = fr->ks;
            it->ke = fr->ke;
            it->kline = fr->kline;
            it->kcol = fr->kcol;
            snprintf(it->path, sizeof it->path, "%.120s%s%.120s", ppath, *ppath ? "." : "",
                     fr->key);
            fr->want_key = 1;
            if (!fr->key_ok)
                it->in_map = 0; /* no mutations of odd keys */
        } else if (fr) {
            snprintf(it->path, sizeof it->path, "%.200s[%d]", ppath, fr->seq_i++);
        } else {
            snprintf(it->path, sizeof it->path, "%s", "");
        }
        if (it->parent >= 0) {
            items[it->parent].nchild++;
            items[it->parent].last_child = n_items;
        }
        if (t == YAML_SCALAR_EVENT) {
            it->vtype = V_SCALAR;
            it->plain = ev.data.scalar.style == YAML_PLAIN_SCALAR_STYLE;
            it->text = xstrdup((const char *)ev.data.scalar.value);
        } else if (t == YAML_ALIAS_EVENT) {
            it->vtype = V_ALIAS;
        } else {
            int is_map = t == YAML_MAPPING_START_EVENT;
            it->vtype = is_map ? V_MAP : V_SEQ;
            it->own_flow = is_map ? ev.data.mapping_start.style == YAML_FLOW_MAPPING_STYLE
                                  : ev.data.sequence_start.style == YAML_FLOW_SEQUENCE_STYLE;
            it->ve = it->vs;
            if (depth == 64)
                die("%s: too deep", f->rel);
            frame *nf = &st[depth++];
            memset(nf, 0, sizeof *nf);
            nf->item = n_items;
            nf->is_map = is_map;
            nf->want_key = 1;
            nf->flow = it->own_flow;
        }
        n_items++;
        if (t == YAML_SCALAR_EVENT || t == YAML_ALIAS_EVENT)
            extend(st, depth, mark_off(f, ev.end_mark));
        yaml_event_delete(&ev);
    }
    yaml_parser_delete(&p);
}

/* ---- cases ------------------------------------------------------------------ */
enum mut {
    M_TYPE,
    M_NONPHYS,
    M_NONFINITE,
    M_BADUNIT,
    M_STRING,
    M_REMOVED,
    M_DUPLICATED,
    M_MISSPELT,
    M_UNKNOWN,
    M_TRUNCATED,
    M_UTF8,
    M_GARBAGE,
    M_ALIAS_BOMB,
    M_HUGE,
    N_MUTS
};
static const char *const mut_name[N_MUTS] = {
    "wrong-type", "non-physical", "nan/inf",   "bad-unit", "string",  "removed",    "duplicated",
    "misspelt",   "unknown-key",  "truncated", "bad-utf8", "garbage", "alias-bomb", "100MB"};

enum { R_PENDING, R_REJECTED, R_LEGAL, R_FAILED, R_SKIPPED /* sampled out (BADINPUT_SAMPLE) */ };

typedef struct bcase {
    int file, mut;
    int must_reject;
    int expect_line; /* an error must point at this line (0: any) */
    char *what;      /* description for messages */
    const char *key; /* the key path mutated ("" for whole files) */
    /* the variant: the source with [off, off+del) replaced by ins[0..inslen) */
    size_t off, del;
    char *ins;
    size_t inslen;
    int special; /* whole-file contents made at write time */
    char *path;  /* the variant's file while it exists */
    int result;
    int runs; /* went through `vdtest run`/`sweep` */
    int run_status;
} bcase;

static bcase *cases;
static int n_cases, cap_cases;
static srcfile *files;
static int n_files;
static const char *filter;
static const char *cur_key = ""; /* the key path add_case records */

static bcase *add_case(int file, int mut, int must, int line, size_t off, size_t del,
                       const char *ins, size_t inslen, char *what)
{
    if (filter && !strstr(what, filter)) {
        free(what);
        return NULL;
    }
    if (n_cases == cap_cases) {
        cap_cases = cap_cases ? 2 * cap_cases : 1024;
        cases = realloc(cases, sizeof *cases * (size_t)cap_cases);
        if (!cases)
            die("out of memory");
    }
    bcase *c = &cases[n_cases++];
    memset(c, 0, sizeof *c);
    c->file = file;
    c->mut = mut;
    c->must_reject = must;
    c->expect_line = line;
    c->off = off;
    c->del = del;
    c->ins = xmalloc(inslen + 1);
    memcpy(c->ins, ins, inslen);
    c->ins[inslen] = '\0';
    c->inslen = inslen;
    c->what = what;
    c->key = cur_key;
    return c;
}

static void replace_value(int fi, const item *it, int mut, int must, const char *with)
{
    const srcfile *f = &files[fi];
    add_case(fi, mut, must, must ? it->vline : 0, it->vs, it->ve - it->vs, with, strlen(with),
             xasprintf("%s:%d:%d: %s: %s '%.*s' -> '%.60s'", f->rel, it->vline, it->vcol,
                       mut_name[mut], it->path, (int)(it->ve - it->vs > 60 ? 60 : it->ve - it->vs),
                       f->data + it->vs, with));
}

static int is_bool(const char *s)
{
    static const char *const b[] = {"true", "false", "yes", "no", "on", "off"};
    for (size_t i = 0; i < sizeof b / sizeof b[0]; i++)
        if (!strcasecmp(s, b[i]))
            return 1;
    return 0;
}

/* "1600 kg" -> value 1600, unit " kg"; 0 when the text is no number. */
static int split_number(const char *s, double *v, const char **unit)
{
    if (!(isdigit((unsigned char)s[0]) || ((s[0] == '-' || s[0] == '+' || s[0] == '.') &&
                                           (isdigit((unsigned char)s[1]) || s[1] == '.'))))
        return 0;
    char *end;
    *v = strtod(s, &end);
    if (end == s || !isfinite(*v))
        return 0;
    /* a unit is one short token ("kg", "km/h", "kg*m^2") or two ("N m"):
     * "1 h of laps of a 1988 m course" is text that starts with a number */
    const char *u = end;
    while (*u == ' ')
        u++;
    int tokens = 0;
    for (const char *q = u; *q;) {
        tokens++;
        while (*q && *q != ' ')
            q++;
        while (*q == ' ')
            q++;
    }
    if (tokens > 2 || strlen(u) > 12)
        return 0;
    *unit = end;
    return 1;
}

static void scalar_cases(int fi, const item *it)
{
    double v;
    const char *unit;
    char buf[256];
    if (it->vtype == V_ALIAS) {
        replace_value(fi, it, M_TYPE, 1, "5");
        replace_value(fi, it, M_TYPE, 1, "[1, 2]");
        return;
    }
    if (it->plain && split_number(it->text, &v, &unit)) {
        replace_value(fi, it, M_TYPE, 1, "not_a_number");
        replace_value(fi, it, M_TYPE, 1, "[1, 2]");
        replace_value(fi, it, M_TYPE, 1, "{value: 1}");
        if (v > 0)
            snprintf(buf, sizeof buf, "-%.40s%s", it->text, unit);
        else
            snprintf(buf, sizeof buf, "%s%s", v == 0 ? "-1" : "-1e30", unit);
        replace_value(fi, it, M_NONPHYS, 0, buf);
        if (v != 0) {
            snprintf(buf, sizeof buf, "0%s", unit);
            replace_value(fi, it, M_NONPHYS, 0, buf);
        }
        snprintf(buf, sizeof buf, "1e30%s", unit);
        replace_value(fi, it, M_NONPHYS, 0, buf);
        replace_value(fi, it, M_NONFINITE, 1, ".nan");
        replace_value(fi, it, M_NONFINITE, 1, ".inf");
        replace_value(fi, it, M_NONFINITE, 1, "-.inf");
        snprintf(buf, sizeof buf, "%.*s furlong", (int)(unit - it->text), it->text);
        replace_value(fi, it, M_BADUNIT, 1, buf);
        return;
    }
    if (it->plain && is_bool(it->text)) {
        replace_value(fi, it, M_TYPE, 1, "sometimes");
        replace_value(fi, it, M_TYPE, 1, "2");
        replace_value(fi, it, M_TYPE, 1, "{value: true}");
        return;
    }
    /* a string */
    replace_value(fi, it, M_TYPE, 0, "12345");
    replace_value(fi, it, M_TYPE, 0, "[a, b]");
    replace_value(fi, it, M_TYPE, 0, "{x: 1}");
    replace_value(fi, it, M_STRING, 0, "''");
    static char longs[5003];
    if (!longs[0]) {
        memset(longs, 'x', 5000);
        longs[5000] = '\0';
    }
    replace_value(fi, it, M_STRING, 0, longs);
}

static int only_spaces(const srcfile *f, size_t from, size_t to)
{
    for (size_t i = from; i < to; i++)
        if (f->data[i] != ' ')
            return 0;
    return 1;
}

static size_t line_start(const srcfile *f, size_t off)
{
    return f->lines[line_of(f, off) - 1];
}

static size_t line_end(const srcfile *f, size_t off) /* after the '\n' */
{
    while (off < f->len && f->data[off] != '\n')
        off++;
    return off < f->len ? off + 1 : off;
}

/* Removal and duplication of an entry (a mapping's key: value, a list's
 * item). */
static void entry_cases(int fi, const item *it)
{
    const srcfile *f = &files[fi];
    size_t s = it->in_map ? it->ks : it->vs, e = it->ve;
    int line = it->in_map ? it->kline : it->vline, col = it->in_map ? it->kcol : it->vcol;
    const char *what = it->in_map ? "key" : "item";
    if (!it->flow) {
        size_t ls = line_start(f, s);
        if (!only_spaces(f, ls, s))
            return; /* "- key: v": the first key of a mapping in a list */
        size_t le = line_end(f, e);
        add_case(fi, M_REMOVED, 0, 0, ls, le - ls, "", 0,
                 xasprintf("%s:%d:%d: removed: %s %s", f->rel, line, col, what, it->path));
        if (it->in_map)
            add_case(fi, M_DUPLICATED, 1, line_of(f, le - 1) + 1, le, 0, f->data + ls, le - ls,
                     xasprintf("%s:%d:%d: duplicated: key %s", f->rel, line, col, it->path));
        else
            add_case(fi, M_DUPLICATED, 0, 0, le, 0, f->data + ls, le - ls,
                     xasprintf("%s:%d:%d: duplicated: item %s", f->rel, line, col, it->path));
    } else {
        /* in flow style: take a neighbouring comma with it */
        size_t rs = s, re = e;
        size_t j = e;
        while (j < f->len && f->data[j] == ' ')
            j++;
        if (j < f->len && f->data[j] == ',') {
            re = j + 1;
            while (re < f->len && f->data[re] == ' ')
                re++;
        } else {
            size_t k = s;
            while (k > 0 && f->data[k - 1] == ' ')
                k--;
            if (k > 0 && f->data[k - 1] == ',')
                rs = k - 1;
        }
        add_case(fi, M_REMOVED, 0, 0, rs, re - rs, "", 0,
                 xasprintf("%s:%d:%d: removed: %s %s", f->rel, line, col, what, it->path));
        char *dup = xasprintf(", %.*s", (int)(e - s), f->data + s);
        add_case(fi, M_DUPLICATED, it->in_map, it->in_map ? line : 0, e, 0, dup, strlen(dup),
                 xasprintf("%s:%d:%d: duplicated: %s %s", f->rel, line, col, what, it->path));
        free(dup);
    }
    if (it->in_map) {
        /* a misspelt key: one letter doubled */
        char *k = xasprintf("%.*s%c", (int)(it->ke - it->ks), f->data + it->ks,
                            f->data[it->ke - 1]);
        add_case(fi, M_MISSPELT, 1, it->kline, it->ks, it->ke - it->ks, k, strlen(k),
                 xasprintf("%s:%d:%d: misspelt: key %s -> %s", f->rel, it->kline, it->kcol,
                           it->path, k));
        free(k);
    }
}

/* An unknown key in the mapping m (-1: the top level). */
static void unknown_case(int fi, int m)
{
    const srcfile *f = &files[fi];
    int last = -1;
    for (int i = 0; i < n_items; i++)
        if (items[i].parent == m && items[i].in_map)
            last = i;
    if (last < 0)
        return;
    const item *it = &items[last];
    const char *where = m >= 0 ? items[m].path : "(top level)";
    int flow = m >= 0 && items[m].own_flow;
    if (!flow) {
        size_t le = line_end(f, it->ve);
        char *ins = xasprintf("%s%*szz_unknown_key: 1\n",
                              (le == f->len && f->len && f->data[f->len - 1] != '\n') ? "\n" : "",
                              it->kcol - 1, "");
        add_case(fi, M_UNKNOWN, 1, line_of(f, le - 1) + 1, le, 0, ins, strlen(ins),
                 xasprintf("%s:%d:%d: unknown-key: zz_unknown_key in %s", f->rel,
                           line_of(f, le - 1) + 1, it->kcol, where));
        free(ins);
    } else {
        const char *ins = ", zz_unknown_key: 1";
        add_case(fi, M_UNKNOWN, 1, line_of(f, it->ve), it->ve, 0, ins, strlen(ins),
                 xasprintf("%s:%d: unknown-key: zz_unknown_key in %s", f->rel,
                           line_of(f, it->ve), where));
    }
}

/* Whole-file mutations whose text depends only on the source: the special
 * ones (garbage, 100 MB) are made when written. */
enum { SP_NONE, SP_GARBAGE, SP_HUGE_SPARSE, SP_HUGE_TEXT };

static void file_cases(int fi)
{
    const srcfile *f = &files[fi];
    /* truncated */
    size_t offs[10];
    int no = 0;
    offs[no++] = 0;
    offs[no++] = 1;
    for (int k = 1; k <= 7; k++)
        offs[no++] = f->len * (size_t)k / 8;
    offs[no++] = f->len - 1;
    for (int i = 0; i < no; i++)
        add_case(fi, M_TRUNCATED, 0, 0, offs[i], f->len - offs[i], "", 0,
                 xasprintf("%s: truncated: to %zu of %zu bytes", f->rel, offs[i], f->len));
    /* invalid UTF-8: in the first value, a lone continuation byte in the
     * middle, a surrogate in the first comment or line, a cut sequence at
     * the end */
    size_t first_val = 0;
    for (int i = 0; i < n_items; i++)
        if (items[i].vtype == V_SCALAR) {
            first_val = items[i].vs + 1;
            break;
        }
    size_t mid = line_start(f, f->len / 2);
    struct {
        size_t at;
        const char *bytes;
        const char *name;
    } u[] = {{first_val, "\xff", "0xff in the first value"},
             {mid, "\x80", "lone continuation byte 0x80"},
             {2 < f->len ? 2 : 0, "\xed\xa0\x80", "UTF-16 surrogate ED A0 80"},
             {f->len, "\xc3", "sequence cut at the end (C3)"},
             {first_val, "\xc0\xaf", "overlong encoding C0 AF"}};
    for (size_t i = 0; i < sizeof u / sizeof u[0]; i++)
        add_case(fi, M_UTF8, 1, 0, u[i].at, 0, u[i].bytes, strlen(u[i].bytes),
                 xasprintf("%s:%d: bad-utf8: %s", f->rel, line_of(f, u[i].at), u[i].name));
    add_case(fi, M_GARBAGE, 1, 0, first_val, 0, "\0\0", 2,
             xasprintf("%s:%d: garbage: NUL bytes in the first value", f->rel,
                       line_of(f, first_val)));
    add_case(fi, M_GARBAGE, 1, 0, f->len / 2, 0, "\x01\x1b[2J\x7f", 6,
             xasprintf("%s:%d: garbage: control characters", f->rel, line_of(f, f->len / 2)));
    bcase *c = add_case(fi, M_GARBAGE, 1, 0, 0, f->len, "", 0,
                        xasprintf("%s: garbage: 4 KiB of random bytes", f->rel));
    if (c)
        c->special = SP_GARBAGE;
    c = add_case(fi, M_GARBAGE, 1, 0, f->len, 0, "", 0,
                 xasprintf("%s: garbage: random bytes appended", f->rel));
    if (c)
        c->special = SP_GARBAGE;
    /* alias bombs: ten levels of ten, 10^10 nodes if expanded */
    char bomb[2048];
    int bl = snprintf(bomb, sizeof bomb,
                      "[&a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]");
    for (int i = 1; i < 10; i++) {
        bl += snprintf(bomb + bl, sizeof bomb - (size_t)bl, ", &a%d [", i);
        for (int j = 0; j < 10; j++)
            bl += snprintf(bomb + bl, sizeof bomb - (size_t)bl, "%s*a%d", j ? ", " : "", i - 1);
        bl += snprintf(bomb + bl, sizeof bomb - (size_t)bl, "]");
    }
    bl += snprintf(bomb + bl, sizeof bomb - (size_t)bl, "]");
    for (int i = 0; i < n_items; i++)
        if (items[i].vtype == V_SCALAR && items[i].in_map) {
            add_case(fi, M_ALIAS_BOMB, 1, 0, items[i].vs, items[i].ve - items[i].vs, bomb,
                     (size_t)bl,
                     xasprintf("%s:%d:%d: alias-bomb: as the value of %s", f->rel,
                               items[i].vline, items[i].vcol, items[i].path));
            break;
        }
    char *top = xasprintf("%szz_bomb: %s\n", f->len && f->data[f->len - 1] != '\n' ? "\n" : "",
                          bomb);
    add_case(fi, M_ALIAS_BOMB, 1, 0, f->len, 0, top, strlen(top),
             xasprintf("%s: alias-bomb: as a top-level key at the end", f->rel));
    free(top);
    c = add_case(fi, M_HUGE, 1, 0, f->len, 0, "", 0,
                 xasprintf("%s: 100MB: the file padded to 100 MB with NULs (sparse)", f->rel));
    if (c)
        c->special = SP_HUGE_SPARSE;
    if (fi == 0) {
        c = add_case(fi, M_HUGE, 1, 0, f->len, 0, "", 0,
                     xasprintf("%s: 100MB: the file followed by 100 MB of YAML comments", f->rel));
        if (c)
            c->special = SP_HUGE_TEXT;
    }
}

static void generate(int fi)
{
    walk(&files[fi]);
    for (int i = 0; i < n_items; i++) {
        const item *it = &items[i];
        cur_key = xstrdup(it->path);
        if (it->vtype == V_SCALAR || it->vtype == V_ALIAS)
            scalar_cases(fi, it);
        if (it->parent >= 0 || it->in_map)
            entry_cases(fi, it);
        if (it->vtype == V_MAP)
            unknown_case(fi, i);
    }
    cur_key = "";
    unknown_case(fi, -1);
    file_cases(fi);
}

/* ---- writing a variant ---------------------------------------------------- */
static uint64_t rng_state = 0x9e3779b97f4a7c15ull;
static uint64_t rng(void)
{
    rng_state ^= rng_state << 13;
    rng_state ^= rng_state >> 7;
    rng_state ^= rng_state << 17;
    return rng_state;
}

static void write_case(bcase *c, int idx)
{
    const srcfile *f = &files[c->file];
    c->path = xasprintf("%s/%s.bi%05d.yaml", f->dir, f->stem, idx);
    if (c->special == SP_HUGE_SPARSE || c->special == SP_HUGE_TEXT) {
        FILE *o = fopen(c->path, "wb");
        if (!o || fwrite(f->data, 1, f->len, o) != f->len)
            die("cannot write %s", c->path);
        if (c->special == SP_HUGE_TEXT) {
            static char pad[1 << 16];
            for (size_t i = 0; i < sizeof pad; i += 64) {
                memset(pad + i, ' ', 64);
                memcpy(pad + i, "# padding", 9);
                pad[i + 63] = '\n';
            }
            for (long w = (long)f->len; w < HUGE_BYTES; w += (long)sizeof pad)
                if (fwrite(pad, 1, sizeof pad, o) != sizeof pad)
                    die("cannot write %s", c->path);
        }
        if (fclose(o) != 0 || (c->special == SP_HUGE_SPARSE && truncate(c->path, HUGE_BYTES)))
            die("cannot write %s: %s", c->path, strerror(errno));
        return;
    }
    size_t extra = c->special == SP_GARBAGE ? 4096 : 0;
    size_t n = f->len - c->del + c->inslen + extra;
    char *b = xmalloc(n);
    memcpy(b, f->data, c->off);
    memcpy(b + c->off, c->ins, c->inslen);
    for (size_t i = 0; i < extra; i++)
        b[c->off + c->inslen + i] = (char)(rng() >> 56);
    memcpy(b + c->off + c->inslen + extra, f->data + c->off + c->del, f->len - c->off - c->del);
    write_all(c->path, b, n);
    free(b);
}

/* ---- judging ------------------------------------------------------------------ */
static int n_failed;
static int verbose;

static void fail(bcase *c, const char *cmd, const proc *p, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
static void fail(bcase *c, const char *cmd, const proc *p, const char *fmt, ...)
{
    c->result = R_FAILED;
    if (++n_failed > MAX_FAIL_SHOWN)
        return;
    va_list ap;
    va_start(ap, fmt);
    printf("FAIL %s\n     ", c->what);
    vprintf(fmt, ap);
    printf("\n");
    va_end(ap);
    if (cmd)
        printf("     command: %s\n", cmd);
    if (p) {
        printf("     exit %d%s\n", p->status, p->status == -1 ? " (timeout)" : "");
        const char *e = p->err;
        for (int i = 0; i < 4 && *e; i++) {
            const char *nl = strchr(e, '\n');
            int l = nl ? (int)(nl - e) : (int)strlen(e);
            printf("     stderr: %.*s\n", l > 300 ? 300 : l, e);
            e += l + (nl ? 1 : 0);
        }
    }
}

/* "PATH:LINE:COL: " at s: 1 and the line number, else 0. */
static int positioned(const char *s, const char *path, int *line)
{
    size_t pl = strlen(path);
    if (strncmp(s, path, pl) != 0 || s[pl] != ':')
        return 0;
    const char *q = s + pl + 1;
    char *end;
    long l = strtol(q, &end, 10);
    if (end == q || *end != ':' || l < 1)
        return 0;
    q = end + 1;
    long col = strtol(q, &end, 10);
    if (end == q || *end != ':' || end[1] != ' ' || col < 1)
        return 0;
    *line = (int)l;
    return 1;
}

/* The lines of err that belong to path ("path:" prefix). Checks: the first
 * is positioned; expect_line (if any) is among them. 0 ok, else why. */
static const char *check_errors(const bcase *c, const char *err, const char *path, int *nlines)
{
    int first = 1, hit = 0;
    *nlines = 0;
    size_t pl = strlen(path);
    for (const char *s = err; *s;) {
        const char *nl = strchr(s, '\n');
        if (strncmp(s, path, pl) == 0 && s[pl] == ':') {
            int line = 0;
            int pos = positioned(s, path, &line);
            if (first && !pos)
                return "its first error line is not FILE:LINE:COL: ";
            first = 0;
            (*nlines)++;
            if (pos && line == c->expect_line)
                hit = 1;
        }
        if (!nl)
            break;
        s = nl + 1;
    }
    if (*nlines == 0)
        return "no error line names the file";
    if (c->expect_line > 0 && !hit)
        return "no error points at the mutated line";
    return NULL;
}

/* Text that is a finite number (the trace's fields). */
static int finite_field(const char *s, size_t n)
{
    if (n == 0)
        return 1; /* an empty field */
    char buf[64];
    if (n >= sizeof buf)
        return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    char *end;
    double v = strtod(buf, &end);
    return *end == '\0' && isfinite(v);
}

/* Every data field of the trace is a finite number. */
static const char *check_trace(const char *path)
{
    gzFile g = gzopen(path, "rb");
    if (!g)
        return "cannot open the trace";
    static char line[1 << 16];
    int ln = 0;
    const char *bad = NULL;
    while (!bad && gzgets(g, line, sizeof line)) {
        if (++ln <= 2)
            continue;
        size_t n = strlen(line);
        while (n && (line[n - 1] == '\n' || line[n - 1] == '\r'))
            line[--n] = '\0';
        for (char *s = line;;) {
            char *comma = strchr(s, ',');
            size_t fl = comma ? (size_t)(comma - s) : strlen(s);
            if (!finite_field(s, fl))
                bad = "a trace field is not a finite number";
            if (!comma)
                break;
            s = comma + 1;
        }
    }
    gzclose(g);
    if (!bad && ln < 3)
        bad = "the trace has no data rows";
    return bad;
}

/* summary.json: outside strings, only numbers, true, false, null and
 * punctuation (no NaN, Infinity); numbers finite. */
static const char *check_summary(const char *path, int want_error)
{
    size_t n;
    char *s = read_all(path, &n);
    if (!s)
        return "no summary.json";
    const char *bad = NULL;
    for (size_t i = 0; i < n && !bad;) {
        char ch = s[i];
        if (ch == '"') {
            for (i++; i < n && s[i] != '"'; i++)
                if (s[i] == '\\')
                    i++;
            i++;
        } else if (isalpha((unsigned char)ch)) {
            size_t j = i;
            while (j < n && isalpha((unsigned char)s[j]))
                j++;
            if (!((j - i == 4 && (!strncmp(s + i, "true", 4) || !strncmp(s + i, "null", 4))) ||
                  (j - i == 5 && !strncmp(s + i, "false", 5))))
                bad = "summary.json has a bare word (NaN/Infinity?)";
            i = j;
        } else if (ch == '-' || isdigit((unsigned char)ch)) {
            char *end;
            double v = strtod(s + i, &end);
            if (end == s + i || !isfinite(v))
                bad = "summary.json has a number that is not finite";
            i = (size_t)(end - s) > i ? (size_t)(end - s) : i + 1;
        } else {
            i++;
        }
    }
    if (!bad && want_error && !strstr(s, "\"verdict\": \"error\"") &&
        !strstr(s, "\"verdict\":\"error\""))
        bad = "exit 3 but the summary's verdict is not \"error\"";
    free(s);
    return bad;
}

static char *join_cmd(char *const *a, int n)
{
    size_t len = strlen(vdtest_bin) + 1;
    for (int i = 0; i < n; i++)
        len += strlen(a[i]) + 3;
    char *s = xmalloc(len + 1);
    strcpy(s, vdtest_bin);
    for (int i = 0; i < n; i++) {
        strcat(s, " ");
        strcat(s, strlen(a[i]) > 200 ? "..." : a[i]);
    }
    return s;
}

static int rejected_runs_every = 128, legal_runs_every = 8;
/* BADINPUT_SAMPLE=N (make valgrind: each process costs 0.5 s of start-up
 * there): legal vehicle cases and sweep cases run the first per file and
 * mutation and every Nth, not all; every case is still validated */
static int sample_every = 1;
/* BADINPUT_VALIDATE_ONLY=1 (make valgrind): vehicle and scenario cases are
 * only validated, not run; the run path is the CLI and regression suites'
 * (sweep cases still run, sampled: a sweep has no validate) */
static int validate_only;
static long vehicle_seen, sweep_seen;
static const char *vehicle_base; /* the scenario vehicles run in */
static int n_runs, n_exit3;
static double secs_validate, secs_run, secs_sweep; /* wall time in the binary */
static int n_validate_procs;

/* `vdtest run` (or sweep) of case c; legal: validate said ok. */
/* Every field of results.csv that reads as a number is finite. */
static const char *check_results(const char *path)
{
    size_t n;
    char *s = read_all(path, &n);
    if (!s)
        return "no results.csv";
    const char *bad = NULL;
    for (char *f = s; *f && !bad;) {
        size_t l = strcspn(f, ",\n");
        char save = f[l];
        f[l] = '\0';
        char *end;
        double v = strtod(f, &end);
        if (end != f && *end == '\0' && !isfinite(v))
            bad = "results.csv has a value that is not finite";
        f[l] = save;
        f += l + (save ? 1 : 0);
    }
    free(s);
    return bad;
}

enum { RUN_LEGAL, RUN_REJECTED, RUN_SWEEP };

/* `vdtest run` of case c (a vehicle: in the base scenario, shortened), or
 * `vdtest sweep` of a sweep case; mode: what validate said, or RUN_SWEEP
 * (no validate: this run decides). */
static void run_case(bcase *c, int mode)
{
    const srcfile *f = &files[c->file];
    char *out = xasprintf("%s/run-out", scratch);
    rm_rf(out);
    char *args[16];
    int na = 0;
    char *setv = NULL;
    if (f->kind == K_SWEEP) {
        args[na++] = "sweep";
        args[na++] = c->path;
        args[na++] = "-j";
        args[na++] = "1";
        args[na++] = "--shard";
        args[na++] = "1/8";
        args[na++] = "--set";
        args[na++] = "simulation.duration=0.3s";
    } else if (f->kind == K_VEHICLE) {
        setv = xasprintf("vehicle=%s", c->path);
        args[na++] = "run";
        args[na++] = (char *)vehicle_base;
        args[na++] = "--set";
        args[na++] = setv;
        args[na++] = "--set";
        args[na++] = "maneuver.brake_start=0.5s";
        args[na++] = "--set";
        args[na++] = "simulation.duration=" RUN_DURATION;
    } else {
        args[na++] = "run";
        args[na++] = c->path;
        /* shorten, unless the case is about the duration itself */
        if (strcmp(c->key, "simulation") && strcmp(c->key, "simulation.duration")) {
            args[na++] = "--set";
            args[na++] = "simulation.duration=" RUN_DURATION;
        }
    }
    args[na++] = "-o";
    args[na++] = out;
    char *cmd = join_cmd(args, na);
    proc p;
    int before = dir_count(scratch);
    run_vdtest(args, na, timeout_s, &p);
    *(f->kind == K_SWEEP ? &secs_sweep : &secs_run) += p.secs;
    c->runs = 1;
    c->run_status = p.status;
    n_runs++;
    int after = dir_count(scratch);
    int wrote = exists(out);
    const char *why = NULL;
    if (p.status == 2) {
        int nl;
        if (mode == RUN_LEGAL)
            why = "validate said ok, but run refused it (exit 2)";
        else if ((why = check_errors(c, p.err, c->path, &nl)))
            ;
        else if (wrote || after != before)
            why = wrote ? "exit 2 but the output directory was created"
                        : "exit 2 but a file was left next to the output directory";
        else if (mode == RUN_SWEEP)
            c->result = R_REJECTED;
    } else if (mode == RUN_REJECTED) {
        why = "validate refused it, but run did not (exit 0/1/3 or worse)";
    } else if (mode == RUN_SWEEP) {
        if (p.status != 0)
            why = "a sweep of a file it did not refuse: not exit 0";
        else if (c->must_reject)
            why = "accepted, but this mutation can never be legal";
        else {
            /* the table, not the directory: a directory reads as nothing */
            char *res = xasprintf("%s/results.csv", out);
            if (!(why = check_results(res)))
                c->result = R_LEGAL;
            free(res);
        }
    } else if (p.status == 0 || p.status == 1 || p.status == 3) {
        char *tr = xasprintf("%s/trace.csv.gz", out), *tr2 = xasprintf("%s/trace.csv", out);
        char *sm = xasprintf("%s/summary.json", out);
        const char *trace = exists(tr) ? tr : exists(tr2) ? tr2 : NULL;
        if (p.status == 3) {
            n_exit3++;
            if (!strstr(p.err, "diverged") && !strstr(p.err, "dt"))
                why = "exit 3 without a divergence message";
            else if (trace)
                why = "exit 3 left a trace";
            else
                why = check_summary(sm, 1);
        } else if (!(why = check_summary(sm, 0))) {
            /* a run may end without a trace (a sine with dwell whose
             * slowly increasing steer never reaches 0.3 g): then its
             * summary says so, and no trace may be there */
            char *text = read_all(sm, NULL);
            int none = text &&
                       (strstr(text, "\"trace\": null") || strstr(text, "\"trace\":null"));
            free(text);
            if (none && trace)
                why = "the summary says \"trace\": null, but there is a trace";
            else if (!none && !trace)
                why = "the summary names a trace that is not there";
            else if (trace)
                why = check_trace(trace);
        }
        free(tr);
        free(tr2);
        free(sm);
    } else {
        why = "a run of a legal file: not exit 0, 1 or 3";
    }
    if (why)
        fail(c, cmd, &p, "%s", why);
    if (verbose)
        printf("     %s exit %d (%.0f ms)\n", args[0], p.status, 1e3 * p.secs);
    proc_free(&p);
    rm_rf(out);
    free(out);
    free(cmd);
    free(setv);
}

/* Judge case c from one `vdtest validate` answer: sets c->result to
 * R_LEGAL or R_REJECTED and returns NULL, or returns why it broke the
 * contract (c->result unchanged). */
static const char *judge_validate(bcase *c, const proc *p)
{
    char *ok = xasprintf("%s: ok\n", c->path);
    int is_ok = strstr(p->out, ok) != NULL;
    free(ok);
    int nl = 0;
    const char *why = check_errors(c, p->err, c->path, &nl);
    if (is_ok && nl > 0)
        return "both 'ok' and errors";
    if (is_ok && c->must_reject)
        return "accepted, but this mutation can never be legal";
    if (is_ok) {
        c->result = R_LEGAL;
        return NULL;
    }
    if (why)
        return why;
    c->result = R_REJECTED;
    return NULL;
}

static void validate_one(bcase *c)
{
    char *args[] = {"validate", c->path};
    const char *cmd = "vdtest validate FILE";
    proc p;
    run_vdtest(args, 2, timeout_s, &p);
    secs_validate += p.secs;
    n_validate_procs++;
    const char *why;
    if (p.status != 0 && p.status != 2)
        fail(c, cmd, &p, "exit %d (expected 0 or 2)", p.status);
    else if ((why = judge_validate(c, &p)))
        fail(c, cmd, &p, "%s", why);
    else if (c->result == R_LEGAL && p.status != 0)
        fail(c, cmd, &p, "ok but exit %d", p.status);
    else if (c->result == R_REJECTED && p.status != 2)
        fail(c, cmd, &p, "errors but exit %d", p.status);
    proc_free(&p);
}

/* Validate the cases idx[0..n) in one process. Anything doubtful (a crash,
 * a timeout, a line that belongs to no file, a file the contract fails
 * for, an exit code that does not fit) is replayed file by file, so that
 * every report names one file and one command. */
static void validate_batch(int *idx, int n)
{
    char **args = xmalloc(sizeof *args * (size_t)(n + 1));
    args[0] = "validate";
    for (int i = 0; i < n; i++)
        args[i + 1] = cases[idx[i]].path;
    proc p;
    run_vdtest(args, n + 1, 4 * timeout_s, &p);
    secs_validate += p.secs;
    n_validate_procs++;
    free(args);
    int trust = p.status == 0 || p.status == 2;
    for (const char *s = p.err; *s && trust;) {
        const char *nl = strchr(s, '\n');
        int owned = 0;
        for (int i = 0; i < n && !owned; i++) {
            size_t pl = strlen(cases[idx[i]].path);
            owned = strncmp(s, cases[idx[i]].path, pl) == 0 && s[pl] == ':';
        }
        trust = owned;
        s = nl ? nl + 1 : s + strlen(s);
    }
    int any_rejected = 0, any_replayed = 0;
    for (int i = 0; i < n && trust; i++) {
        bcase *c = &cases[idx[i]];
        if (judge_validate(c, &p) != NULL) {
            validate_one(c);
            any_replayed = 1;
        }
        any_rejected |= c->result == R_REJECTED;
    }
    /* the exit code must fit the answers (a replayed file explains itself) */
    if (!trust || (!any_replayed && (p.status == 2) != any_rejected))
        for (int i = 0; i < n; i++) {
            cases[idx[i]].result = R_PENDING;
            validate_one(&cases[idx[i]]);
        }
    proc_free(&p);
}

/* ---- main ---------------------------------------------------------------------- */
static void add_files(const char *src, const char *sub, int kind)
{
    char *dir = xasprintf("%s/%s", src, sub);
    DIR *d = opendir(dir);
    if (!d)
        die("cannot open %s", dir);
    char *names[256];
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) && n < 256) {
        size_t l = strlen(e->d_name);
        if (l > 5 && !strcmp(e->d_name + l - 5, ".yaml"))
            names[n++] = xstrdup(e->d_name);
    }
    closedir(d);
    for (int i = 0; i < n; i++) /* sorted: a stable case numbering */
        for (int j = i + 1; j < n; j++)
            if (strcmp(names[j], names[i]) < 0) {
                char *t = names[i];
                names[i] = names[j];
                names[j] = t;
            }
    char *sdir = xasprintf("%s/tree/%s", scratch, sub);
    for (int i = 0; i < n; i++) {
        files = realloc(files, sizeof *files * (size_t)(n_files + 1));
        if (!files)
            die("out of memory");
        srcfile *f = &files[n_files++];
        memset(f, 0, sizeof *f);
        f->kind = kind;
        f->rel = xasprintf("%s/%s", sub, names[i]);
        char *from = xasprintf("%s/%s", dir, names[i]);
        f->data = read_all(from, &f->len);
        if (!f->data)
            die("cannot read %s", from);
        free(from);
        f->abs = xasprintf("%s/%s", sdir, names[i]);
        f->dir = xstrdup(sdir);
        f->stem = xasprintf("%.*s", (int)(strlen(names[i]) - 5), names[i]);
        write_all(f->abs, f->data, f->len);
        index_lines(f);
        free(names[i]);
    }
    free(sdir);
    free(dir);
}

static void parse_args(int argc, char **argv, const char **src, int *keep)
{
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "-v"))
            verbose = 1;
        else if (!strcmp(argv[i], "-k"))
            *keep = 1;
        else if (!strcmp(argv[i], "-f") && i + 1 < argc)
            filter = argv[++i];
        else if (argv[i][0] != '-' && !*src)
            *src = argv[i];
        else
            die("usage: VDTEST=BIN badinput SRCDIR [-v] [-k] [-f SUBSTR]");
    }
    if (!*src)
        die("usage: VDTEST=BIN badinput SRCDIR [-v] [-k] [-f SUBSTR]");
}

/* VDTEST, VDTEST_WRAP and the BADINPUT_* knobs (see the head comment). */
static void read_env(void)
{
    vdtest_bin = getenv("VDTEST");
    if (!vdtest_bin || !*vdtest_bin)
        die("set VDTEST to the vdtest binary");
    if (vdtest_bin[0] != '/') {
        char cwd[4096];
        if (!getcwd(cwd, sizeof cwd))
            die("getcwd");
        vdtest_bin = xasprintf("%s/%s", cwd, vdtest_bin);
    }
    const char *w = getenv("VDTEST_WRAP");
    if (w && *w) {
        char *ws = xstrdup(w);
        wrap_argv = xmalloc(sizeof *wrap_argv * (strlen(w) + 1));
        for (char *t = strtok(ws, " \t"); t; t = strtok(NULL, " \t"))
            wrap_argv[wrap_n++] = t;
    }
    const char *t = getenv("BADINPUT_TIMEOUT");
    if (t && atof(t) > 0)
        timeout_s = atof(t);
    t = getenv("BADINPUT_VALIDATE_ONLY");
    validate_only = t && *t && strcmp(t, "0") != 0;
    t = getenv("BADINPUT_SAMPLE");
    if (t && atoi(t) > 0)
        sample_every = atoi(t);
    t = getenv("BADINPUT_RUN_EVERY");
    if (t && atoi(t) > 0)
        rejected_runs_every = legal_runs_every = atoi(t);
}

/* The .tir files the vehicles name (tires/), the .xodr roads the
 * scenarios name (roads/) and the OpenSCENARIO distributions the sweeps
 * read (the .xosc files of scenarios/sweeps), copied as they are: they are data, not
 * YAML to mutate (their readers have their own tests). The directory is
 * made unless the YAML copies made it already. */
static void copy_data(const char *src, const char *sub, const char *ext)
{
    char *dir = xasprintf("%s/%s", src, sub), *to = xasprintf("%s/tree/%s", scratch, sub);
    size_t el = strlen(ext);
    DIR *d = opendir(dir);
    if (d && mkdir(to, 0755) != 0 && errno != EEXIST)
        die("mkdir %s: %s", to, strerror(errno));
    struct dirent *e;
    while (d && (e = readdir(d))) {
        size_t l = strlen(e->d_name), len;
        if (l <= el || strcmp(e->d_name + l - el, ext) != 0)
            continue;
        char *from = xasprintf("%s/%s", dir, e->d_name), *dst = xasprintf("%s/%s", to, e->d_name);
        char *data = read_all(from, &len);
        if (!data)
            die("cannot read %s", from);
        write_all(dst, data, len);
        free(data);
        free(from);
        free(dst);
    }
    if (d)
        closedir(d);
    free(dir);
    free(to);
}

/* The scratch tree with copies of the shipped files; the originals must
 * validate, or every verdict below means nothing. */
static void make_tree(const char *src)
{
    /* a run fsyncs its trace: on a disk that costs more than the run */
    const char *tmp = getenv("TMPDIR");
    if (!tmp || !*tmp)
        tmp = access("/dev/shm", W_OK) == 0 ? "/dev/shm" : "/tmp";
    char *tmpl = xasprintf("%s/vdtest-badinput-XXXXXX", tmp);
    if (!mkdtemp(tmpl))
        die("mkdtemp %s: %s", tmpl, strerror(errno));
    scratch = tmpl;
    char *d1 = xasprintf("%s/tree", scratch), *d2 = xasprintf("%s/tree/vehicles", scratch),
         *d3 = xasprintf("%s/tree/scenarios", scratch),
         *d4 = xasprintf("%s/tree/scenarios/sweeps", scratch);
    if (mkdir(d1, 0755) || mkdir(d2, 0755) || mkdir(d3, 0755) || mkdir(d4, 0755))
        die("mkdir: %s", strerror(errno));
    add_files(src, "vehicles", K_VEHICLE);
    add_files(src, "scenarios", K_SCENARIO);
    add_files(src, "scenarios/sweeps", K_SWEEP);
    copy_data(src, "scenarios/sweeps", ".xosc");
    copy_data(src, "tires", ".tir");
    copy_data(src, "roads", ".xodr");
    int have[N_KINDS] = {0};
    for (int i = 0; i < n_files; i++) {
        have[files[i].kind]++;
        if (!strcmp(files[i].rel, "scenarios/braking-in-turn.yaml"))
            vehicle_base = files[i].abs;
    }
    for (int k = 0; k < N_KINDS; k++)
        if (!have[k])
            die("no %s files under %s", kind_name[k], src);
    if (!vehicle_base)
        die("scenarios/braking-in-turn.yaml (the scenario vehicles run in) is missing");
    for (int i = 0; i < n_files; i++) {
        if (files[i].kind == K_SWEEP)
            continue;
        char *args[] = {"validate", files[i].abs};
        proc p;
        run_vdtest(args, 2, timeout_s, &p);
        if (p.status != 0)
            die("%s does not validate (exit %d): %s", files[i].rel, p.status, p.err);
        proc_free(&p);
    }
}

/* Which cases also run (see the head comment): the first of each file (or
 * kind) and mutation, and every Nth. */
typedef struct sampling {
    int first_of[N_KINDS * 64][N_MUTS];
    int first_rej[N_KINDS][N_MUTS];
    int rej_seen, legal_seen;
} sampling;

/* The cases of one file (cases[b..b+n)): written, validated, some run. */
static void judge_batch(int b, int n, int *idx, sampling *sm)
{
    int fi = cases[b].file;
    for (int i = 0; i < n; i++) {
        idx[i] = b + i;
        write_case(&cases[b + i], b + i);
    }
    if (files[fi].kind == K_SWEEP) {
        /* no `validate` for sweeps: the sweep itself, one point or a few */
        for (int i = 0; i < n; i++) {
            int *first = &sm->first_of[fi][cases[b + i].mut];
            if (!*first || ++sweep_seen % sample_every == 0) {
                *first = 1;
                run_case(&cases[b + i], RUN_SWEEP);
            } else {
                cases[b + i].result = R_SKIPPED;
            }
        }
        return;
    }
    validate_batch(idx, n);
    for (int i = 0; i < n && !validate_only; i++) {
        bcase *c = &cases[b + i];
        if (c->result == R_LEGAL) {
            int *first = &sm->first_of[fi][c->mut];
            if (files[fi].kind == K_VEHICLE
                    ? !*first || ++vehicle_seen % sample_every == 0
                    : !*first || ++sm->legal_seen % legal_runs_every == 0) {
                *first = 1;
                run_case(c, RUN_LEGAL);
            }
        } else if (c->result == R_REJECTED) {
            int *first = &sm->first_rej[files[fi].kind][c->mut];
            if (!*first || ++sm->rej_seen % rejected_runs_every == 0) {
                *first = 1;
                run_case(c, RUN_REJECTED);
            }
        }
    }
}

/* Every case, in batches of one file's cases: write, validate, run, delete. */
static void judge_all(int keep)
{
    int *idx = xmalloc(sizeof *idx * BATCH);
    sampling *sm = calloc(1, sizeof *sm);
    if (!sm)
        die("out of memory");
    for (int b = 0; b < n_cases;) {
        int n = 0, fi = cases[b].file;
        while (b + n < n_cases && n < BATCH && cases[b + n].file == fi)
            n++;
        judge_batch(b, n, idx, sm);
        for (int i = 0; i < n; i++) {
            bcase *c = &cases[b + i];
            if (verbose)
                printf("%-8s %s\n",
                       c->result == R_LEGAL      ? "legal"
                       : c->result == R_REJECTED ? "rejected"
                       : c->result == R_SKIPPED  ? "skipped"
                                                 : "FAILED",
                       c->what);
            if (!keep || c->special == SP_HUGE_SPARSE || c->special == SP_HUGE_TEXT)
                unlink(c->path);
        }
        b += n;
    }
    free(sm);
    free(idx);
}

/* The closing lines: cases per mutation and per file kind, runs, time. */
static void print_summary(double t0)
{
    int per_kind[N_KINDS] = {0}, per_mut[N_MUTS] = {0}, rej_mut[N_MUTS] = {0};
    int legal_mut[N_MUTS] = {0}, n_rej = 0, n_legal = 0, n_skipped = 0;
    for (int i = 0; i < n_cases; i++) {
        bcase *c = &cases[i];
        per_kind[files[c->file].kind]++;
        per_mut[c->mut]++;
        if (c->result == R_REJECTED) {
            n_rej++;
            rej_mut[c->mut]++;
        } else if (c->result == R_LEGAL) {
            n_legal++;
            legal_mut[c->mut]++;
        } else if (c->result == R_SKIPPED) {
            n_skipped++;
        } else if (c->result == R_PENDING) {
            fail(c, NULL, NULL, "never judged (a bug in the suite)");
        }
    }
    printf("badinput: by mutation (cases: rejected/legal):");
    for (int m = 0; m < N_MUTS; m++)
        printf("%s %s %d: %d/%d", m ? "," : "", mut_name[m], per_mut[m], rej_mut[m],
               legal_mut[m]);
    printf("\n");
    if (n_failed > MAX_FAIL_SHOWN)
        printf("badinput: ... and %d more failures\n", n_failed - MAX_FAIL_SHOWN);
    printf("badinput: %d cases from %d files (vehicle %d, scenario %d, sweep %d): %d rejected "
           "(exit 2), %d legal, %d sampled out; %d runs (%d exit 3), %d failed, %.1f s\n",
           n_cases, n_files, per_kind[K_VEHICLE], per_kind[K_SCENARIO], per_kind[K_SWEEP], n_rej,
           n_legal, n_skipped, n_runs, n_exit3, n_failed, vd_mono_now() - t0);
    printf("badinput: time in vdtest: %.1f s validate (%d processes), %.1f s run, %.1f s "
           "sweep\n",
           secs_validate, n_validate_procs, secs_run, secs_sweep);
}

int main(int argc, char **argv)
{
    const char *src = NULL;
    int keep = 0;
    parse_args(argc, argv, &src, &keep);
    read_env();
    double t0 = vd_mono_now();
    make_tree(src);
    for (int i = 0; i < n_files; i++)
        generate(i);
    for (int i = 0; i < n_items; i++)
        free(items[i].text);
    judge_all(keep);
    print_summary(t0);
    if (keep)
        printf("badinput: kept %s\n", scratch);
    else
        rm_rf(scratch);
    return n_failed ? 1 : 0;
}
