/* vdtest sweep / vdtest merge — parameter sweeps (src/sweep) from the
 * command line.
 *
 * sweep: load and check the sweep file and every axis against the base
 * scenario (bad input: exit 2, nothing written), write DIR/manifest.json, run
 * the points of the shard in worker processes, and when every point of the
 * shard has a result write DIR/results.csv. merge: join shard directories
 * into one table, byte-identical to the unsharded run's. */
#include <errno.h>
#include <fcntl.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/io.h"
#include "vdtest/sweep.h"
#include "vdtest/version.h"

#define MAX_JOBS 256
#define MAX_SHARDS 4096

static const char sweep_usage[] =
    "usage: vdtest sweep SWEEP.yaml [-o DIR] [-j N] [--shard I/N] [--resume] [--traces]\n"
    "                    [--set PATH=VALUE]...\n"
    "\n"
    "Run a base scenario over a grid of parameter values (a sweep file: see the\n"
    "README, \"Parameter sweeps\"; its grid may come from an OpenSCENARIO\n"
    "ParameterValueDistribution, openscenario: {file: X.xosc, map: {...}}: see\n"
    "docs/sweeps.md). Each point runs in one of N worker processes;\n"
    "its result goes to DIR/points/NNNNNN.json. When every point has a result,\n"
    "DIR/results.csv holds one row per point: point, the swept values (an axis\n"
    "written with units also in SI: PATH[UNIT]), verdict, reason and every KPI.\n"
    "A progress bar is drawn when stderr is a terminal.\n"
    "\n"
    "Options:\n"
    "  -o, --output DIR   output directory (default: out/sweeps/<sweep name>/)\n"
    "  -j, --jobs N       worker processes (default: the number of CPUs)\n"
    "  --shard I/N        run only the I-th of N contiguous slices of the point ids\n"
    "                     (1-based: 1/4 ... 4/4); join the shards with vdtest merge\n"
    "  --resume           skip points whose complete result is already in DIR\n"
    "  --traces           also write DIR/points/NNNNNN/{trace.csv.gz, summary.json}\n"
    "  --set PATH=VALUE   override a parameter for every point (repeatable)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Exit codes: 0 every point has a result (whatever its verdict; a diverged\n"
    "            point is a result with verdict \"error\"), 2 bad input or usage\n"
    "            or DIR cannot be used, 3 points without a result (a worker died,\n"
    "            a write failed: the sweep stops, no results.csv),\n"
    "            130 interrupted by SIGINT (143 SIGTERM): run again with --resume.\n";

static const char merge_usage[] =
    "usage: vdtest merge SHARD_DIR... -o OUT\n"
    "\n"
    "Join the output directories of the shards of one sweep (vdtest sweep --shard)\n"
    "into OUT: OUT/results.csv (byte-identical to the table of an unsharded run),\n"
    "OUT/manifest.json and OUT/points/ (the point files; traces stay in the shards).\n"
    "Refuses shards of different sweeps (another sweep file, base scenario, vehicle,\n"
    "vdtest build or --set), shards that did not finish, points that are missing\n"
    "or given by two shards.\n"
    "\n"
    "Options:\n"
    "  -o, --output OUT   the merged directory (required)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Exit codes: 0 merged, 2 bad input (the shards do not make one complete sweep)\n"
    "            or OUT cannot be used, 3 an output file could not be written\n"
    "            (no results.csv in OUT).\n";

enum { S_OUTPUT, S_JOBS, S_SHARD, S_RESUME, S_TRACES, S_SET, S_HELP };
static const vd_opt sweep_opts[] = {
    [S_OUTPUT] = {"output", 'o', 1}, [S_JOBS] = {"jobs", 'j', 1},
    [S_SHARD] = {"shard", 0, 1},     [S_RESUME] = {"resume", 0, 0},
    [S_TRACES] = {"traces", 0, 0},   [S_SET] = {"set", 0, 1},
    [S_HELP] = {"help", 'h', 0},     {0, 0, 0},
};

typedef struct sweep_args {
    const char *file;
    const char *outdir;
    int jobs;
    int shard_i, shard_n;
    int resume, traces;
    vd_sets sets;
} sweep_args;

static int sweep_opt(void *ctx, int k, const char *arg)
{
    sweep_args *a = ctx;
    switch (k) {
    case VD_OPT_POSITIONAL:
        if (a->file)
            return vd_usage_error("sweep", "one sweep file at a time ('%s' and '%s')", a->file,
                                  arg);
        a->file = arg;
        break;
    case S_OUTPUT:
        if (!arg[0])
            return vd_usage_error("sweep", "-o needs a directory");
        a->outdir = arg;
        break;
    case S_JOBS: {
        char *end;
        long j = strtol(arg, &end, 10);
        if (!arg[0] || *end || j < 1 || j > MAX_JOBS)
            return vd_usage_error("sweep", "-j '%s': expected a number of workers, 1 to %d", arg,
                                  MAX_JOBS);
        a->jobs = (int)j;
        break;
    }
    case S_SHARD:
        if (vd_sweep_parse_shard(arg, &a->shard_i, &a->shard_n) != 0)
            return vd_usage_error("sweep",
                                  "--shard '%s': expected I/N with 1 <= I <= N (1-based, "
                                  "e.g. 1/4 ... 4/4)",
                                  arg);
        break;
    case S_RESUME:
        a->resume = 1;
        break;
    case S_TRACES:
        a->traces = 1;
        break;
    case S_SET:
        return vd_sets_add(&a->sets, "sweep", arg);
    }
    return 0;
}

static int parse_sweep_args(sweep_args *a, int argc, char **argv, int *help)
{
    int rc = vd_opt_each(argc, argv, sweep_opts, S_HELP, help, sweep_opt, a);
    if (rc != 0 || *help)
        return rc;
    if (!a->file)
        return vd_usage_error("sweep",
                              "which sweep file? (e.g. scenarios/sweeps/cg-height-slalom.yaml)");
    return 0;
}

/* Lock DIR/.lock for this sweep (released when the process ends). */
static int lock_dir(const char *dir, int *fd_out)
{
    char p[PATH_MAX];
    int k = snprintf(p, sizeof p, "%s/.lock", dir);
    if (k < 0 || (size_t)k >= sizeof p)
        return -1;
    int fd = open(p, O_RDWR | O_CREAT | O_CLOEXEC, 0666);
    if (fd < 0)
        return -1;
    if (flock(fd, LOCK_EX | LOCK_NB) != 0) {
        close(fd);
        return -2;
    }
    *fd_out = fd;
    return 0;
}

/* The point file of id (its shard's directory when merging). */
static vd_status point_file(char *path, size_t n, const char *const *dirs, const int *dir_of,
                            long long first, long long id, vd_error *err)
{
    const char *dir = dirs[dir_of ? dir_of[id - first] : 0];
    if (vd_sweep_point_path(path, n, dir, id) != 0)
        return vd_error_set(err, VD_ERR_INPUT, dir, 0, 0, "path too long");
    return VD_OK;
}

/* The table's first pass: every point of [first, end) is read and checked,
 * its KPI names and verdict counted (nothing kept per point); the first
 * problem in err. */
static vd_status read_table(vd_sweep_table *t, const char *const *dirs, const int *dir_of,
                            long long first, int need_trace, long long *bad_id, vd_error *err)
{
    for (long long id = t->first; id < t->end; id++) {
        char path[PATH_MAX];
        vd_sweep_point pt;
        vd_status st = point_file(path, sizeof path, dirs, dir_of, first, id, err);
        if (st == VD_OK)
            st = vd_sweep_read_point(t, path, id, need_trace, &pt, err);
        if (st != VD_OK) {
            *bad_id = id;
            return st;
        }
        vd_sweep_table_count(t, &pt);
        vd_sweep_point_free(&pt);
    }
    return VD_OK;
}

/* A sweep's table in one pass (merge's takes two): each point read once,
 * checked, counted and its row written to rows (a scratch file) with the
 * KPI names seen so far; the header, which needs them all (and the SI
 * units), comes after. *again when a name appeared after the first row
 * (the rows so far lack its column, as when the first points did not
 * load): the table then takes the two passes. */
static vd_status rows_one_pass(vd_sweep_table *t, const char *dir, int need_trace, FILE *rows,
                               long long *bad_id, int *again, vd_error *err)
{
    *again = 0;
    for (long long id = t->first; id < t->end; id++) {
        char path[PATH_MAX];
        vd_sweep_point pt;
        int names = t->n_names;
        vd_status st = point_file(path, sizeof path, &dir, NULL, t->first, id, err);
        if (st == VD_OK)
            st = vd_sweep_read_point(t, path, id, need_trace, &pt, err);
        if (st != VD_OK) {
            *bad_id = id;
            return st;
        }
        vd_sweep_table_count(t, &pt);
        size_t len = 0;
        char *text = NULL;
        if (t->n_names != names && id > t->first)
            *again = 1;
        else
            text = vd_sweep_table_csv_row(t, &pt, &len);
        vd_sweep_point_free(&pt);
        if (*again)
            return VD_OK;
        /* the scratch file is a shortcut: out of memory or room for it
         * (a file size limit, a full disk), the two passes say what fails */
        size_t wr = text ? fwrite(text, 1, len, rows) : 0;
        free(text);
        if (!text || wr != len) {
            *again = 1;
            return VD_OK;
        }
    }
    return VD_OK;
}

/* rows (rows_one_pass') after the header in f. */
static int copy_rows(FILE *rows, FILE *f)
{
    char buf[65536];
    size_t n;
    if (fflush(rows) != 0 || fseek(rows, 0, SEEK_SET) != 0)
        return -1;
    while ((n = fread(buf, 1, sizeof buf, rows)) > 0)
        if (fwrite(buf, 1, n, f) != n)
            return -1;
    return ferror(rows) ? -1 : 0;
}

/* DIR/results.csv, to DIR/results.csv.tmp.PID, then fsync and rename (a
 * table under the final name is always whole): the header, then the rows
 * one pass made (rows), or (rows NULL) the second pass, streamed row by row
 * as the points are read again. */
static vd_status write_table(vd_sweep_table *t, const char *const *dirs, const int *dir_of,
                             long long first, const char *dir, FILE *rows, vd_error *err)
{
    char path[PATH_MAX], tmp[PATH_MAX + 32];
    int k = snprintf(path, sizeof path, "%s/results.csv", dir);
    if (k < 0 || (size_t)k >= sizeof path)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "path too long");
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *f = fopen(tmp, "w");
    if (!f)
        return vd_error_set(err, VD_ERR_IO, path, 0, 0, "cannot create %s: %s", tmp,
                            strerror(errno));
    vd_status st = VD_OK;
    size_t len = 0;
    char *text = vd_sweep_table_csv_header(t, &len);
    if (!text || fwrite(text, 1, len, f) != len)
        st = text ? vd_error_set(err, VD_ERR_IO, path, 0, 0, "write failed: %s", strerror(errno))
                  : vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    free(text);
    if (st == VD_OK && rows && copy_rows(rows, f) != 0)
        st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "write failed: %s", strerror(errno));
    for (long long id = t->first; st == VD_OK && !rows && id < t->end; id++) {
        char pp[PATH_MAX];
        vd_sweep_point pt;
        st = point_file(pp, sizeof pp, dirs, dir_of, first, id, err);
        if (st == VD_OK)
            st = vd_sweep_read_point(t, pp, id, 0, &pt, err);
        if (st != VD_OK)
            break;
        text = vd_sweep_table_csv_row(t, &pt, &len);
        vd_sweep_point_free(&pt);
        if (!text)
            st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
        else if (fwrite(text, 1, len, f) != len)
            st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "write failed: %s", strerror(errno));
        free(text);
    }
    if (st == VD_OK && (fflush(f) != 0 || fsync(fileno(f)) != 0))
        st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "write failed: %s", strerror(errno));
    if (fclose(f) != 0 && st == VD_OK)
        st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "close failed: %s", strerror(errno));
    if (st == VD_OK && rename(tmp, path) != 0)
        st = vd_error_set(err, VD_ERR_IO, path, 0, 0, "rename failed: %s", strerror(errno));
    if (st != VD_OK)
        unlink(tmp);
    return st;
}

/* Everything one sweep command owns. */
typedef struct sweep_ctx {
    sweep_args a;
    vd_sweep sw;
    vd_sweep_manifest m;
    vd_sweep_table t;
    vd_errlist *errs;
    vd_scenario *sc;
    vd_vehicle_params *veh;
    int lock_fd;
    char sc_hash[65], veh_hash[65];
    vd_sweep_shard shard;
    char dir[PATH_MAX], points_dir[PATH_MAX], results[PATH_MAX];
    vd_sweep_ident id;
    char hash[65]; /* the manifest hash of this sweep */
} sweep_ctx;

/* The sweep file, its axes against the base scenario, the base inputs
 * (the scenario with the extra --set options only, else as the first
 * point loads it: its vehicle) and their hashes. */
static int load_sweep(sweep_ctx *c)
{
    const sweep_args *a = &c->a;
    vd_status st = vd_sweep_load(a->file, &c->sw, c->errs);
    if (st == VD_OK)
        st = vd_sweep_check_inputs(&c->sw, a->sets.ov, a->sets.n, c->errs);
    if (st != VD_OK) {
        vd_print_errors(c->errs);
        return st == VD_ERR_INTERNAL ? VD_EXIT_INTERNAL : VD_EXIT_USAGE;
    }
    if (c->sw.note) /* what of an OpenSCENARIO file is not used, once */
        fprintf(stderr, "vdtest sweep: note: %s\n", c->sw.note);
    if (vd_config_load(c->sw.scenario, a->sets.ov, a->sets.n, c->sc, c->veh, c->errs) != VD_OK) {
        static vd_sweep_vals vals; /* 16 KiB: not on the stack */
        vd_override ov[VD_MAX_SETS + VD_SWEEP_MAX_AXES];
        vd_sweep_point_values(&c->sw, 0, &vals);
        for (int i = 0; i < a->sets.n; i++)
            ov[i] = a->sets.ov[i];
        for (int i = 0; i < c->sw.n_axes; i++) {
            ov[a->sets.n + i].path = c->sw.axes[i].path;
            ov[a->sets.n + i].value = vals.v[i];
        }
        vd_scenario_free(c->sc); /* the first try's tables */
        if (vd_config_load(c->sw.scenario, ov, a->sets.n + c->sw.n_axes, c->sc, c->veh,
                           c->errs) != VD_OK) {
            vd_print_errors(c->errs);
            return VD_EXIT_USAGE;
        }
    }
    vd_error err;
    if (vd_hash_input(c->sw.scenario, c->sc_hash, &err) != VD_OK ||
        vd_hash_input(c->sc->vehicle_path, c->veh_hash, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    return 0;
}

/* The shard's range, the output paths and the sweep's identity (hash). */
static int plan_sweep(sweep_ctx *c)
{
    const sweep_args *a = &c->a;
    c->shard = (vd_sweep_shard){1, 1, 0, c->sw.n_points};
    if (a->shard_n > 0) {
        c->shard.index = a->shard_i;
        c->shard.count = a->shard_n;
        vd_sweep_shard_range(c->sw.n_points, a->shard_i, a->shard_n, &c->shard.first,
                             &c->shard.end);
    }
    vd_output_dir_name(c->dir, sizeof c->dir, a->outdir, "out/sweeps", c->sw.name, "sweep");
    int k1 = snprintf(c->points_dir, sizeof c->points_dir, "%s/points", c->dir);
    int k2 = snprintf(c->results, sizeof c->results, "%s/results.csv", c->dir);
    if (k1 < 0 || (size_t)k1 >= sizeof c->points_dir || k2 < 0 ||
        (size_t)k2 >= sizeof c->results || strlen(c->dir) + 40 >= sizeof c->dir)
        return vd_usage_error("sweep", "-o '%s': path too long", c->dir);
    c->id = (vd_sweep_ident){&c->sw,      c->sc_hash,   c->sc->vehicle_path,
                             c->veh_hash, a->sets.text, a->sets.n,
                             NULL,        NULL};
    if (vd_sweep_identity(&c->id, NULL, NULL, c->hash) != VD_OK) {
        fprintf(stderr, "vdtest sweep: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    return 0;
}

/* --resume continues the sweep in DIR, never another one. */
static int check_resume(const sweep_ctx *c)
{
    vd_sweep_manifest old;
    vd_error e2;
    char mp[PATH_MAX + 16];
    snprintf(mp, sizeof mp, "%s/manifest.json", c->dir);
    if (access(mp, F_OK) != 0)
        return 0;
    if (vd_sweep_read_manifest(c->dir, &old, &e2) != VD_OK) {
        vd_print_error(&e2);
        fprintf(stderr,
                "vdtest sweep: cannot resume in %s: its manifest is unreadable "
                "(remove the directory or use another -o)\n",
                c->dir);
        return VD_EXIT_USAGE;
    }
    int rc = 0;
    if (strcmp(old.hash, c->hash) != 0) {
        const char *what =
            strcmp(old.sweep_sha256, c->sw.sha256) != 0    ? "the sweep file changed"
            : strcmp(old.scenario_sha256, c->sc_hash) != 0 ? "the base scenario changed"
            : strcmp(old.vehicle_sha256, c->veh_hash) != 0 ? "the vehicle changed"
            : strcmp(old.version, vd_version()) != 0 || strcmp(old.git_hash, vd_git_hash()) != 0
                ? "another vdtest build"
                : "other --set options";
        fprintf(stderr,
                "vdtest sweep: %s holds another sweep (manifest hash %.12s, this one "
                "%.12s: %s); --resume continues only the same sweep: drop --resume to "
                "run it afresh, or use another -o\n",
                c->dir, old.hash, c->hash, what);
        rc = VD_EXIT_USAGE;
    }
    vd_sweep_manifest_free(&old);
    return rc;
}

/* The output directory, only now (exit 2 when it cannot be used, 3 when a
 * write fails: output.c), locked, without the table of an earlier run,
 * with this sweep's manifest. */
static int open_output(sweep_ctx *c)
{
    vd_error err;
    vd_status st;
    if ((st = vd_output_dir(c->dir, &err)) != VD_OK ||
        (st = vd_mkdir_p(c->points_dir, &err)) != VD_OK) {
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    int lr = lock_dir(c->dir, &c->lock_fd);
    if (lr != 0) {
        if (lr == -2)
            fprintf(stderr, "vdtest sweep: %s is in use by another vdtest sweep\n", c->dir);
        else
            fprintf(stderr, "vdtest sweep: %s/.lock: %s\n", c->dir, strerror(errno));
        return lr == -2 ? VD_EXIT_USAGE : VD_EXIT_INTERNAL;
    }
    /* a table of an earlier run would not belong to this one until it is complete */
    if (unlink(c->results) != 0 && errno != ENOENT) {
        fprintf(stderr, "vdtest sweep: %s: cannot remove: %s\n", c->results, strerror(errno));
        return VD_EXIT_INTERNAL;
    }
    vd_sweep_clean_tmp(c->dir);
    if (vd_sweep_write_manifest(c->dir, &c->id, &c->shard, NULL, 0, &err) != VD_OK ||
        vd_sweep_read_manifest(c->dir, &c->m, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_INTERNAL;
    }
    return 0;
}

/* Run the shard's points in worker processes; *jobs: how many. */
static int run_points(sweep_ctx *c, vd_sweep_stats *stats, int *jobs)
{
    vd_sweep_runner runner;
    memset(&runner, 0, sizeof runner);
    runner.sw = &c->sw;
    runner.dir = c->dir;
    runner.hash = c->m.hash;
    runner.sets = c->a.sets.ov;
    runner.set_texts = c->a.sets.text;
    runner.n_sets = c->a.sets.n;
    runner.traces = c->a.traces;
    runner.scenario_sha256 = c->sc_hash;
    runner.vehicle_path = c->sc->vehicle_path;
    runner.vehicle_sha256 = c->veh_hash;
    vd_sweep_exec x;
    memset(&x, 0, sizeof x);
    x.runner = &runner;
    x.m = &c->m;
    x.first = c->shard.first;
    x.end = c->shard.end;
    x.jobs = c->a.jobs > 0 ? c->a.jobs : vd_cpu_count(MAX_JOBS);
    x.resume = c->a.resume;
    x.progress = isatty(2);
    x.lock_fd = c->lock_fd;
    *jobs = x.jobs;
    vd_error err;
    if (vd_sweep_execute(&x, stats, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_INTERNAL;
    }
    return 0;
}

/* A scratch file for the rows in DIR (not /tmp: a tmpfs is memory),
 * unlinked at once: nothing stays after a crash. NULL: none. */
static FILE *scratch_rows(const char *dir)
{
    char p[PATH_MAX + 64];
    snprintf(p, sizeof p, "%s/results.csv.tmp.%ld.rows", dir, (long)getpid());
    int fd = open(p, O_RDWR | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0)
        return NULL;
    unlink(p);
    FILE *f = fdopen(fd, "w+");
    if (!f)
        close(fd);
    return f;
}

/* results.csv from the point files: one pass when the KPI names are known
 * from the first row on, else two; 0 or the exit code (reported). */
static int make_table(sweep_ctx *c, vd_error *err)
{
    const char *dirs[1] = {c->dir};
    long long bad_id = -1;
    int again = 1;
    vd_sweep_table_init(&c->t, &c->m, c->shard.first, c->shard.end);
    FILE *rows = scratch_rows(c->dir);
    vd_status st = VD_OK;
    if (rows)
        st = rows_one_pass(&c->t, c->dir, c->a.traces, rows, &bad_id, &again, err);
    if (st == VD_OK && again) {
        vd_sweep_table_free(&c->t);
        vd_sweep_table_init(&c->t, &c->m, c->shard.first, c->shard.end);
        st = read_table(&c->t, dirs, NULL, c->shard.first, c->a.traces, &bad_id, err);
    }
    if (st != VD_OK) {
        if (rows)
            fclose(rows);
        vd_print_error(err);
        fprintf(stderr, "%s: point %lld has no valid result; no results.csv\n", c->sw.name,
                bad_id);
        return VD_EXIT_INTERNAL;
    }
    st = write_table(&c->t, dirs, NULL, c->shard.first, c->dir, again ? NULL : rows, err);
    if (rows)
        fclose(rows);
    if (st != VD_OK) {
        vd_print_error(err);
        return VD_EXIT_INTERNAL;
    }
    return 0;
}

/* After the run: interrupted, points without a result, or the table and
 * the closing line. */
static int finish_sweep(sweep_ctx *c, const vd_sweep_stats *stats, int jobs)
{
    long long n = c->shard.end - c->shard.first;
    char range[96] = "";
    if (c->a.shard_n > 0)
        snprintf(range, sizeof range, " (shard %d/%d: points %lld-%lld)", c->shard.index,
                 c->shard.count, c->shard.first, c->shard.end - 1);
    if (stats->signal) {
        fprintf(stderr,
                "%s: interrupted by %s after %lld of %lld points%s; finished points are in "
                "%s/points; run again with --resume to finish\n",
                c->sw.name, stats->signal == 2 ? "SIGINT" : "SIGTERM",
                stats->ran + stats->skipped, n, range, c->dir);
        return 128 + stats->signal;
    }
    if (stats->lost > 0) {
        fprintf(stderr,
                "%s: %lld of %lld points have no result%s (first: point %lld: %s)%s; no "
                "results.csv; run again with --resume to retry them\n",
                c->sw.name, stats->lost, n, range, stats->first_lost, stats->lost_reason,
                stats->write_failed ? "; stopped at the first write that failed" : "");
        return VD_EXIT_INTERNAL;
    }
    vd_error err;
    /* the point files (written without an fsync each, also by an earlier,
     * killed run) on disk before a table is built from them */
    if (vd_sweep_sync_dir(c->points_dir, &err) != VD_OK) {
        vd_print_error(&err);
        fprintf(stderr, "%s: the point files could not be synced; no results.csv\n", c->sw.name);
        return VD_EXIT_INTERNAL;
    }
    int rc = make_table(c, &err);
    if (rc != 0)
        return rc;
    char now[96] = "";
    if (stats->skipped > 0)
        snprintf(now, sizeof now, "; %lld run now, %lld already done", stats->ran,
                 stats->skipped);
    /* peak resident sets (ru_maxrss, KiB): this process, which made the
     * table, and the largest worker -- flat in the grid size */
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    getrusage(RUSAGE_SELF, &ru);
    fprintf(stderr,
            "%s: %lld point%s%s: %lld pass, %lld fail, %lld error%s in %.2f s (-j %d;"
            " peak RSS %.1f MiB, workers %.1f MiB) -> %s\n",
            c->sw.name, n, n == 1 ? "" : "s", range, c->t.n_pass, c->t.n_fail, c->t.n_error, now,
            stats->wall_s, jobs, (double)ru.ru_maxrss / 1024.0,
            (double)stats->worker_maxrss_kib / 1024.0, c->results);
    return VD_EXIT_PASS;
}

int vd_cmd_sweep(int argc, char **argv)
{
    sweep_ctx *c = calloc(1, sizeof *c);
    if (c) {
        c->errs = calloc(1, sizeof *c->errs);
        c->sc = calloc(1, sizeof *c->sc); /* zeroed: vd_scenario_free is safe */
        c->veh = malloc(sizeof *c->veh);
        c->lock_fd = -1;
    }
    int help = 0, rc = c ? parse_sweep_args(&c->a, argc, argv, &help) : 0;
    if (rc == 0 && help) {
        fputs(sweep_usage, stdout);
    } else if (rc == 0 && (!c || !c->errs || !c->sc || !c->veh)) {
        fprintf(stderr, "vdtest sweep: out of memory\n");
        rc = VD_EXIT_INTERNAL;
    } else if (rc == 0 && (rc = load_sweep(c)) == 0 && (rc = plan_sweep(c)) == 0 &&
               (!c->a.resume || (rc = check_resume(c)) == 0) && (rc = open_output(c)) == 0) {
        vd_sweep_stats stats;
        int jobs;
        if ((rc = run_points(c, &stats, &jobs)) == 0)
            rc = finish_sweep(c, &stats, jobs);
    }
    if (c) {
        if (c->lock_fd >= 0)
            close(c->lock_fd);
        vd_sweep_table_free(&c->t);
        vd_sweep_manifest_free(&c->m);
        vd_sweep_free(&c->sw);
        vd_sets_free(&c->a.sets);
        free(c->errs);
        if (c->sc)
            vd_scenario_free(c->sc);
        free(c->sc);
        free(c->veh);
        free(c);
    }
    return rc;
}

/* ---- merge ---------------------------------------------------------------------- */

enum { M_OUTPUT, M_HELP };
static const vd_opt merge_opts[] = {
    [M_OUTPUT] = {"output", 'o', 1},
    [M_HELP] = {"help", 'h', 0},
    {0, 0, 0},
};

typedef struct shard_in {
    const char *dir;
    vd_sweep_manifest m;
    char real[PATH_MAX];
} shard_in;

static int cmp_shard(const void *pa, const void *pb)
{
    const shard_in *a = *(const shard_in *const *)pa, *b = *(const shard_in *const *)pb;
    if (a->m.shard.first != b->m.shard.first)
        return a->m.shard.first < b->m.shard.first ? -1 : 1;
    return a->m.shard.end < b->m.shard.end ? -1 : a->m.shard.end > b->m.shard.end;
}

/* Why shard b is not of the same sweep as shard a ("" when it is). */
static const char *mismatch(const vd_sweep_manifest *a, const vd_sweep_manifest *b)
{
    if (strcmp(a->sweep_sha256, b->sweep_sha256) != 0)
        return "it was run from another sweep file (sweep sha256 differs)";
    if (strcmp(a->version, b->version) != 0 || strcmp(a->git_hash, b->git_hash) != 0)
        return "it was run by another vdtest build (version or git hash differs)";
    if (strcmp(a->scenario_sha256, b->scenario_sha256) != 0)
        return "its base scenario differs (sha256)";
    if (strcmp(a->vehicle_sha256, b->vehicle_sha256) != 0)
        return "its vehicle differs (sha256)";
    if (strcmp(a->hash, b->hash) != 0)
        return "it is another sweep (manifest hash differs: other --set options or axes)";
    return "";
}

/* Everything one merge owns. */
typedef struct merge_ctx {
    const char *out;
    shard_in *sh;
    shard_in **order; /* sh sorted by their first point */
    int n;
    long long N; /* points of the sweep */
    int *dir_of; /* the shard of each point */
    const char **dirs;
    vd_sweep_table t;
    vd_sweep sw;
} merge_ctx;

static int merge_opt(void *ctx, int k, const char *arg)
{
    merge_ctx *c = ctx;
    if (k == M_OUTPUT) {
        if (!arg[0])
            return vd_usage_error("merge", "-o needs a directory");
        c->out = arg;
        return 0;
    }
    if (c->n >= MAX_SHARDS)
        return vd_usage_error("merge", "more than %d shard directories", MAX_SHARDS);
    c->sh[c->n++].dir = arg;
    return 0;
}

static int parse_merge_args(merge_ctx *c, int argc, char **argv, int *help)
{
    int rc = vd_opt_each(argc, argv, merge_opts, M_HELP, help, merge_opt, c);
    if (rc != 0 || *help)
        return rc;
    if (c->n == 0)
        return vd_usage_error("merge",
                              "which shard directories? (vdtest merge D1 D2 ... -o OUT)");
    if (!c->out)
        return vd_usage_error("merge", "-o OUT is required (the merged directory)");
    return 0;
}

/* Every shard's manifest: each directory once, OUT none of them, one sweep. */
static int read_shards(merge_ctx *c)
{
    shard_in *sh = c->sh;
    for (int i = 0; i < c->n; i++) {
        vd_error err;
        if (vd_sweep_read_manifest(sh[i].dir, &sh[i].m, &err) != VD_OK) {
            vd_print_error(&err);
            fprintf(stderr, "vdtest merge: %s is not the output of vdtest sweep\n", sh[i].dir);
            return VD_EXIT_USAGE;
        }
        if (!realpath(sh[i].dir, sh[i].real))
            snprintf(sh[i].real, sizeof sh[i].real, "%s", sh[i].dir);
        for (int j = 0; j < i; j++)
            if (strcmp(sh[i].real, sh[j].real) == 0) {
                fprintf(stderr, "vdtest merge: %s is given twice (%s and %s)\n", sh[i].real,
                        sh[j].dir, sh[i].dir);
                return VD_EXIT_USAGE;
            }
        c->order[i] = &sh[i];
    }
    char out_real[PATH_MAX];
    if (realpath(c->out, out_real))
        for (int i = 0; i < c->n; i++)
            if (strcmp(out_real, sh[i].real) == 0) {
                fprintf(stderr,
                        "vdtest merge: -o %s is one of the shards; merge into another "
                        "directory\n",
                        c->out);
                return VD_EXIT_USAGE;
            }
    for (int i = 1; i < c->n; i++) {
        const char *why = mismatch(&sh[0].m, &sh[i].m);
        if (why[0]) {
            fprintf(stderr, "vdtest merge: %s is not a shard of the sweep in %s: %s\n",
                    sh[i].dir, sh[0].dir, why);
            return VD_EXIT_USAGE;
        }
    }
    return 0;
}

/* The shards' ranges: disjoint, covering every point. */
static int check_ranges(merge_ctx *c)
{
    shard_in **order = c->order;
    qsort(order, (size_t)c->n, sizeof *order, cmp_shard);
    long long N = c->sh[0].m.n_points, at = 0;
    for (int i = 0; i < c->n; i++) {
        const shard_in *s = order[i];
        if (s->m.shard.end == s->m.shard.first)
            continue; /* an empty shard (more shards than points) */
        if (s->m.shard.first < at) {
            const shard_in *prev = NULL;
            for (int j = i - 1; j >= 0 && !prev; j--)
                if (order[j]->m.shard.end > s->m.shard.first)
                    prev = order[j];
            fprintf(stderr,
                    "vdtest merge: %s (shard %d/%d, points %lld-%lld) overlaps %s (shard %d/%d, "
                    "points %lld-%lld): points would be given twice\n",
                    s->dir, s->m.shard.index, s->m.shard.count, s->m.shard.first,
                    s->m.shard.end - 1, prev ? prev->dir : "?", prev ? prev->m.shard.index : 0,
                    prev ? prev->m.shard.count : 0, prev ? prev->m.shard.first : 0,
                    prev ? prev->m.shard.end - 1 : 0);
            return VD_EXIT_USAGE;
        }
        if (s->m.shard.first > at) {
            fprintf(stderr,
                    "vdtest merge: points %lld-%lld of %lld are in none of the shards "
                    "given (a shard is missing)\n",
                    at, s->m.shard.first - 1, N);
            return VD_EXIT_USAGE;
        }
        at = s->m.shard.end;
    }
    if (at < N) {
        fprintf(stderr,
                "vdtest merge: points %lld-%lld of %lld are in none of the shards given "
                "(a shard is missing)\n",
                at, N - 1, N);
        return VD_EXIT_USAGE;
    }
    c->N = N;
    return 0;
}

/* Each shard finished (its results.csv) and every point has a valid file. */
static int check_finished(merge_ctx *c)
{
    c->dir_of = malloc((size_t)c->N * sizeof *c->dir_of);
    c->dirs = malloc((size_t)c->n * sizeof *c->dirs);
    if (!c->dir_of || !c->dirs) {
        fprintf(stderr, "vdtest merge: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    for (int i = 0; i < c->n; i++) {
        const shard_in *s = &c->sh[i];
        char rp[PATH_MAX + 16];
        snprintf(rp, sizeof rp, "%s/results.csv", s->dir);
        c->dirs[i] = s->dir;
        if (!vd_file_exists(rp)) {
            fprintf(stderr,
                    "vdtest merge: %s is incomplete (shard %d/%d has no results.csv: "
                    "its sweep did not finish; run it again with --resume)\n",
                    s->dir, s->m.shard.index, s->m.shard.count);
            return VD_EXIT_USAGE;
        }
        for (long long id = s->m.shard.first; id < s->m.shard.end; id++)
            c->dir_of[id] = i;
    }
    vd_sweep_table_init(&c->t, &c->sh[0].m, 0, c->N);
    long long bad_id = -1;
    vd_error err;
    if (read_table(&c->t, c->dirs, c->dir_of, 0, 0, &bad_id, &err) != VD_OK) {
        vd_print_error(&err);
        fprintf(stderr, "vdtest merge: %s is incomplete: point %lld has no valid result\n",
                c->dirs[c->dir_of[bad_id]], bad_id);
        return VD_EXIT_USAGE;
    }
    return 0;
}

/* The merged directory: points, manifest (the same identity: checked by
 * its hash), table. */
static int write_merged(merge_ctx *c)
{
    const vd_sweep_manifest *m0 = &c->sh[0].m;
    if (vd_sweep_from_manifest(m0, &c->sw) != VD_OK) {
        fprintf(stderr, "vdtest merge: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    vd_sweep_ident id = {&c->sw,
                         m0->scenario_sha256,
                         m0->vehicle_path,
                         m0->vehicle_sha256,
                         (const char *const *)m0->sets,
                         m0->n_sets,
                         m0->version,
                         m0->git_hash};
    char hash[65];
    if (vd_sweep_identity(&id, NULL, NULL, hash) != VD_OK || strcmp(hash, m0->hash) != 0) {
        fprintf(stderr,
                "vdtest merge: %s/manifest.json: its identity does not match its "
                "manifest_hash (edited?)\n",
                c->sh[0].dir);
        return VD_EXIT_USAGE;
    }
    char pts[PATH_MAX];
    int kk = snprintf(pts, sizeof pts, "%s/points", c->out);
    if (kk < 0 || (size_t)kk >= sizeof pts - 32)
        return vd_usage_error("merge", "-o '%s': path too long", c->out);
    vd_error err;
    vd_status st;
    if ((st = vd_output_dir(c->out, &err)) != VD_OK || (st = vd_mkdir_p(pts, &err)) != VD_OK) {
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    char results[PATH_MAX + 16];
    snprintf(results, sizeof results, "%s/results.csv", c->out);
    unlink(results);
    for (long long i = 0; i < c->N; i++) {
        char from[PATH_MAX], to[PATH_MAX];
        if (vd_sweep_point_path(from, sizeof from, c->dirs[c->dir_of[i]], i) != 0 ||
            vd_sweep_point_path(to, sizeof to, c->out, i) != 0 ||
            vd_sweep_copy_file(from, to, &err) != VD_OK) {
            vd_print_error(&err);
            return VD_EXIT_INTERNAL;
        }
    }
    vd_sweep_shard whole = {1, 1, 0, c->N};
    if (vd_sweep_write_manifest(c->out, &id, &whole, c->dirs, c->n, &err) != VD_OK ||
        write_table(&c->t, c->dirs, c->dir_of, 0, c->out, NULL, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_INTERNAL;
    }
    fprintf(stderr,
            "%s: merged %d shard%s, %lld points: %lld pass, %lld fail, %lld error -> %s\n",
            m0->name, c->n, c->n == 1 ? "" : "s", c->N, c->t.n_pass, c->t.n_fail, c->t.n_error,
            results);
    return VD_EXIT_PASS;
}

int vd_cmd_merge(int argc, char **argv)
{
    merge_ctx c;
    memset(&c, 0, sizeof c);
    c.sh = calloc(MAX_SHARDS, sizeof *c.sh);
    c.order = calloc(MAX_SHARDS, sizeof *c.order);
    int help = 0, rc = 0;
    if (!c.sh || !c.order) {
        fprintf(stderr, "vdtest merge: out of memory\n");
        rc = VD_EXIT_INTERNAL;
    } else if ((rc = parse_merge_args(&c, argc, argv, &help)) == 0 && help) {
        fputs(merge_usage, stdout);
    } else if (rc == 0 && (rc = read_shards(&c)) == 0 && (rc = check_ranges(&c)) == 0 &&
               (rc = check_finished(&c)) == 0) {
        rc = write_merged(&c);
    }
    vd_sweep_table_free(&c.t);
    vd_sweep_free(&c.sw);
    if (c.sh)
        for (int i = 0; i < c.n; i++)
            vd_sweep_manifest_free(&c.sh[i].m);
    free(c.sh);
    free(c.order);
    free(c.dir_of);
    free(c.dirs);
    return rc;
}
