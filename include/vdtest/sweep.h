/* vdtest — parameter sweeps: a base scenario run over a grid of --set values.
 *
 * A sweep file (YAML, strict like every input) names the base scenario and
 * the axes: each axis is a --set path with its values (a list as written,
 * {from, to, step} or {from, to, count}). The grid axes make a Cartesian
 * product in file order, the first axis slowest (row-major); each zip group
 * (axes of equal length that advance together) is one more dimension after
 * the grid axes. A point is a row-major index into that product (its id);
 * its values are the --set options of one run.
 *
 *   grid.c      sweep file -> axes and values; ids -> values; shards
 *   osc.c       an OpenSCENARIO ParameterValueDistribution (.xosc) -> axes
 *   rng.c       the seeded generator of its stochastic distributions
 *   inputs.c    up-front validation of every axis against the base scenario
 *   manifest.c  the sweep's identity (and its hash), manifest.json
 *   point.c     running one point in-process, the point files, results.csv
 *   pool.c      worker processes, dispatch, progress, SIGINT/SIGTERM */
#ifndef VDTEST_SWEEP_H
#define VDTEST_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "vdtest/config.h"
#include "vdtest/sim.h"
#include "vdtest/status.h"
#include "vdtest/yaml.h"

#define VD_SWEEP_MAX_AXES 32
#define VD_SWEEP_MAX_POINTS 1000000LL /* ids print as 6 digits: points/NNNNNN.json */

/* The values of a range axis ({from, to, step} or {from, to, count}),
 * generated when asked for, never held: value i is from + i*inc (the last,
 * i = count - 1, `to` itself when counted), printed rounded to decimals
 * places (vd_sweep_format_number; -1: 15 significant digits), then the
 * unit (after a blank when space). A 10^6-value axis costs what a 2-value
 * one does, in the sweep, its manifest and its master. */
typedef struct vd_sweep_range {
    int on; /* the axis is a range (its values are NULL) */
    long long count;
    double from, inc, to;
    int counted;
    int decimals;
    char unit[48];
    int space;
} vd_sweep_range;

/* The longest value text a range prints (the number and its unit). */
#define VD_SWEEP_VALUE_MAX 512

/* Value i of range r into buf (VD_SWEEP_VALUE_MAX bytes): its length, or -1
 * when it cannot be printed. */
int vd_sweep_range_text(const vd_sweep_range *r, long long i, char *buf, size_t n);

/* One swept path. */
typedef struct vd_sweep_axis {
    char *path;                /* --set path, "vehicle.cg_height" */
    int n;                     /* number of values */
    char **values;             /* --set values as text ("0.67", "45 km/h"); NULL: range */
    vd_sweep_range range;      /* range.on: the values are generated */
    int dim;                   /* the product dimension (a zip group's axes share one) */
    int line, col;             /* the axis' key in the sweep file */
    int values_osc;            /* its values (first_/last_ positions) are in sw->osc_path */
    int first_line, first_col; /* where its first value is written */
    int last_line, last_col;   /* ... and its last (the `to` of a range) */
} vd_sweep_axis;

typedef struct vd_sweep {
    char *path;     /* the sweep file as given */
    char *name;     /* `name:` */
    char *scenario; /* `scenario:` resolved against the sweep file's directory */
    int scenario_line, scenario_col;
    char sha256[65]; /* of the sweep file's bytes */
    int n_axes;
    vd_sweep_axis axes[VD_SWEEP_MAX_AXES]; /* grid axes, then the zip groups' */
    int n_dims;
    int dim_len[VD_SWEEP_MAX_AXES]; /* values per dimension, slowest first */
    long long n_points;             /* product of dim_len */
    char *osc_path;                 /* `openscenario.file` resolved, NULL: none */
    char *note;                     /* what of the .xosc is not used, NULL: nothing */
} vd_sweep;

/* Parse sweep text (path for messages and to resolve the scenario). Every
 * problem is an error "PATH:LINE:COL: message" in errs (VD_ERR_INPUT);
 * VD_ERR_INTERNAL when memory ran out. On error *sw is empty. */
vd_status vd_sweep_parse(const char *text, size_t len, const char *path, vd_sweep *sw,
                         vd_errlist *errs);
/* Read the file (at most 1 MiB) and parse it; sets sw->sha256. */
vd_status vd_sweep_load(const char *path, vd_sweep *sw, vd_errlist *errs);
void vd_sweep_free(vd_sweep *sw);

/* Index of point id along each dimension (idx[n_dims]). */
void vd_sweep_point_index(const vd_sweep *sw, long long id, int *idx);
/* Value i of axis a: a->values[i], or a range's printed into buf
 * (VD_SWEEP_VALUE_MAX bytes; "" when it cannot be printed, which the sweep
 * file's reading rules out). */
const char *vd_sweep_axis_value(const vd_sweep_axis *a, long long i, char *buf);
/* The value of every axis at one point: v[a] points into the sweep or buf. */
typedef struct vd_sweep_vals {
    const char *v[VD_SWEEP_MAX_AXES];
    char buf[VD_SWEEP_MAX_AXES][VD_SWEEP_VALUE_MAX];
} vd_sweep_vals;
void vd_sweep_point_values(const vd_sweep *sw, long long id, vd_sweep_vals *out);

/* Load the base scenario with the first point's and the last point's
 * values (plus the extra --set options) through vd_config_load: a wrong
 * path or value is an error at the sweep file's line that gives it. An
 * axis that repeats or conflicts with an extra --set is an error too.
 * VD_OK or VD_ERR_INPUT with errs. */
vd_status vd_sweep_check_inputs(const vd_sweep *sw, const vd_override *extra, int n_extra,
                                vd_errlist *errs);

/* "I/N", 1-based I of N (1 <= I <= N <= 1000000). 0 or -1. */
int vd_sweep_parse_shard(const char *text, int *index, int *count);
/* The contiguous id range [*first, *end) of shard index (1-based) of count:
 * floor(P (I-1) / N) up to floor(P I / N). Sizes differ by at most one. */
void vd_sweep_shard_range(long long n_points, int index, int count, long long *first,
                          long long *end);

/* A range value: v rounded to `decimals` places (0..17), trailing zeros
 * and a trailing point dropped, "-0" -> "0" ("0.95", "45", "-1.5"). Returns
 * the length, or -1 when it does not fit. */
int vd_sweep_format_number(char *buf, size_t n, double v, int decimals);

/* ---- OpenSCENARIO parameter value distributions (osc.c, rng.c) ---------------- */

/* One distributed parameter of an OpenSCENARIO 1.1-1.3
 * ParameterValueDistribution file: its values as --set text, in id order
 * along its dimension. */
typedef struct vd_osc_param {
    char *name;                /* parameterName / parameterRef */
    int line, col;             /* the element that names it */
    int dim;                   /* its dimension (a value set's parameters, or the
                                * stochastic runs', share one) */
    int n;                     /* values along the dimension */
    char **values;             /* as written (sets), printed from the range
                                * (DistributionRange), drawn (stochastic) */
    int first_line, first_col; /* where its first value is written */
    int last_line, last_col;   /* ... and its last */
} vd_osc_param;

typedef struct vd_osc {
    char *path;
    int stochastic;   /* a Stochastic distribution (else Deterministic) */
    long long n_runs; /* numberOfTestRuns */
    uint64_t seed;    /* randomSeed (0 when not given) */
    int has_seed;
    int n_params;
    vd_osc_param params[VD_SWEEP_MAX_AXES]; /* in document order */
    int n_dims;
    int dim_len[VD_SWEEP_MAX_AXES]; /* slowest first, in document order */
    long long n_points;
    int rev_minor;       /* FileHeader revMinor (revMajor is 1) */
    int header_line;     /* the FileHeader */
    char *scenario_file; /* ScenarioFile filepath as written, NULL: none */
    int scenario_line;
} vd_osc;

/* Parse the text of a .xosc (path for messages) into *o; every problem is
 * an error "PATH:LINE:COL: message" in errs under file index fi. 0, or -1
 * with *o empty. */
int vd_osc_parse(const char *data, size_t len, const char *path, vd_osc *o, cfg_errs *errs,
                 int fi);
/* Read (at most 16 MiB) and parse the file: VD_OK, VD_ERR_INPUT (errs). */
vd_status vd_osc_load(const char *path, vd_osc *o, vd_errlist *errs);
void vd_osc_free(vd_osc *o);

/* The stochastic distributions' generator: xoshiro256** seeded by
 * splitmix64, a uniform in [0, 1) from the top 53 bits, a standard normal
 * by the polar method with vd_sweep_log: the same numbers on every machine
 * with IEEE 754 doubles (rng.c). */
typedef struct vd_sweep_rng {
    uint64_t s[4];
} vd_sweep_rng;

uint64_t vd_sweep_splitmix64(uint64_t *state);
void vd_sweep_rng_seed(vd_sweep_rng *r, uint64_t seed);
uint64_t vd_sweep_rng_next(vd_sweep_rng *r);
double vd_sweep_rng_uniform(vd_sweep_rng *r);
double vd_sweep_rng_normal(vd_sweep_rng *r);
/* ln x (finite x > 0) with + - * / only, within 2 ulp of the exact value. */
double vd_sweep_log(double x);

/* ---- the sweep's identity (manifest.c) --------------------------------------- */

/* What identifies a sweep: the sweep file's and the base inputs' SHA-256,
 * the build, the extra --set options, every axis and value, the point
 * count. Equal for every shard of one sweep; its SHA-256 is the manifest
 * hash that every point file carries. */
typedef struct vd_sweep_ident {
    const vd_sweep *sw;
    const char *scenario_sha256;
    const char *vehicle_path;
    const char *vehicle_sha256;
    const char *const *sets; /* extra "PATH=VALUE" options */
    int n_sets;
    const char *version, *git_hash; /* the build that ran it; NULL: this one */
} vd_sweep_ident;

/* The canonical identity JSON (malloc'd, NUL-terminated) and its hash. */
vd_status vd_sweep_identity(const vd_sweep_ident *id, char **json, size_t *len, char hash[65]);

/* DIR/manifest.json: {"manifest_hash", "identity": {...}, "sweep": {path,
 * sha256}, "scenario": {path, sha256}, "vehicle": {...}, "shard": {index,
 * count, first, end}, "merged_from": [...]}; written atomically. */
typedef struct vd_sweep_shard {
    int index, count;     /* 1-based */
    long long first, end; /* id range [first, end) */
} vd_sweep_shard;

vd_status vd_sweep_write_manifest(const char *dir, const vd_sweep_ident *id,
                                  const vd_sweep_shard *shard, const char *const *merged_from,
                                  int n_merged, vd_error *err);

/* A manifest read back (for --resume and merge). */
typedef struct vd_sweep_manifest {
    char hash[65];
    char sweep_sha256[65];
    char scenario_sha256[65];
    char vehicle_sha256[65];
    char version[64];
    char git_hash[64];
    char name[256];
    char *sweep_path, *scenario_path, *vehicle_path;
    int n_sets;
    char **sets; /* the extra --set options, "PATH=VALUE" */
    long long n_points;
    vd_sweep_shard shard;
    int n_axes, n_dims;
    char **axis_paths;          /* n_axes */
    int *axis_n;                /* values per axis */
    int *axis_dim;              /* the product dimension of each axis */
    char ***axis_values;        /* a listed axis's values; NULL for a range */
    vd_sweep_range *axis_range; /* a range axis's generator (on) */
} vd_sweep_manifest;

/* Read DIR/manifest.json; errors "DIR/manifest.json: ..." (VD_ERR_INPUT). */
vd_status vd_sweep_read_manifest(const char *dir, vd_sweep_manifest *m, vd_error *err);
void vd_sweep_manifest_free(vd_sweep_manifest *m);
/* A sweep rebuilt from a manifest (for merge: its identity is written again). */
vd_status vd_sweep_from_manifest(const vd_sweep_manifest *m, vd_sweep *sw);
/* The value of axis a at point id, from a manifest's axes (a range's
 * printed into buf, VD_SWEEP_VALUE_MAX bytes). */
const char *vd_sweep_manifest_value(const vd_sweep_manifest *m, int a, long long id, char *buf);

/* ---- points and the table (point.c) ------------------------------------------- */

/* Runs points in-process (one per worker process). */
typedef struct vd_sweep_runner {
    /* set by the caller */
    const vd_sweep *sw;
    const char *dir;              /* the sweep's output directory */
    const char *hash;             /* the manifest hash */
    const vd_override *sets;      /* the extra --set options, for every point */
    const char *const *set_texts; /* ... as "PATH=VALUE" */
    int n_sets;
    int traces; /* also DIR/points/NNNNNN/{trace, summary.json} */
    const char *scenario_sha256;
    const char *vehicle_path, *vehicle_sha256; /* the base scenario's vehicle */
    /* scratch, vd_sweep_runner_init */
    vd_scenario *sc;
    vd_vehicle_params *veh;
    vd_result *res;
    vd_errlist *errs;
    vd_override *ov;
    const char **ov_text;
    char **ov_buf;
    vd_config_cache *cache;  /* the base scenario and vehicle parsed once */
    const char **axis_paths; /* the parameters listed for values_si */
    vd_sweep_vals *vals;     /* the point's values */
} vd_sweep_runner;

vd_status vd_sweep_runner_init(vd_sweep_runner *r);
void vd_sweep_runner_free(vd_sweep_runner *r);
/* Run point id and write its file(s). VD_OK: the point has a result
 * (*verdict 0 pass, 1 fail, 2 error: inputs that do not load, a divergence);
 * else no result was written (err says why). */
vd_status vd_sweep_run_point(vd_sweep_runner *r, long long id, int *verdict, vd_error *err);

/* ---- worker processes (pool.c) -------------------------------------------------- */

typedef struct vd_sweep_exec {
    vd_sweep_runner *runner;
    const vd_sweep_manifest *m; /* for --resume's checks */
    long long first, end;       /* the ids to run */
    int jobs;                   /* worker processes */
    int resume;                 /* skip points whose file is complete */
    int progress;               /* draw a progress bar on stderr */
    int lock_fd;                /* the master's lock on DIR, closed in the workers (-1: none) */
} vd_sweep_exec;

typedef struct vd_sweep_stats {
    long long ran, skipped;      /* points run now, points found complete */
    long long pass, fail, error; /* verdicts of the points run now */
    long long lost;              /* points without a result (a worker died, a write failed) */
    long long first_lost;
    char lost_reason[512];
    int signal;       /* SIGINT/SIGTERM that stopped the sweep, or 0 */
    int write_failed; /* a point's files could not be written (disk full,
                                 * file size limit): no more points were started */
    double wall_s;
    double cpu_s;           /* simulation CPU time of the points run now */
    long worker_maxrss_kib; /* peak resident set of the largest worker [KiB] */
} vd_sweep_stats;

/* Fork x->jobs workers, hand them the ids of [first, end) one at a time
 * (lowest first), collect their results. SIGINT/SIGTERM stop the
 * dispatch, kill the workers and remove their unfinished files;
 * stats->signal tells. A point whose files cannot be written stops the
 * dispatch too (the points running finish; the rest count as lost):
 * stats->write_failed. VD_OK unless the workers could not be started. */
vd_status vd_sweep_execute(const vd_sweep_exec *x, vd_sweep_stats *stats, vd_error *err);

/* Remove the temporaries ("NAME.tmp.PID") under DIR/points, and those of
 * DIR's results.csv and manifest.json, whose writer is gone: their lock can
 * be taken (src/sweep/tmplock.c). One still locked belongs to a live writer
 * (a worker of a killed sweep, dying): waited for a few seconds, then left
 * in place with a note on stderr. Call it holding DIR's lock. */
void vd_sweep_clean_tmp(const char *dir);

/* The point files reach the disk: syncfs of DIR's file system (sync()
 * where there is none). The workers write their point files without an
 * fsync each (a point costs a few syscalls, not a disk flush); the sweep
 * calls this once before results.csv, so that a table on disk is only ever
 * built from point files on disk. */
vd_status vd_sweep_sync_dir(const char *dir, vd_error *err);

/* "DIR/points/NNNNNN.json" into buf; -1 when it does not fit. */
int vd_sweep_point_path(char *buf, size_t n, const char *dir, long long id);

/* One parsed point file. */
typedef struct vd_sweep_point {
    long long id;
    char verdict[8]; /* "pass", "fail", "error" */
    char *reason;
    int n_kpis;
    int *kpi;      /* index into the table's KPI names */
    double *value; /* NaN for null */
    int has_trace;
    double si[VD_SWEEP_MAX_AXES]; /* each axis's value in SI (values_si), NaN: none */
} vd_sweep_point;

/* The results table being built: KPI names in order of first appearance
 * and the verdict counts. It holds nothing per point, so a sweep's master
 * stays flat in the grid size: the table is made in two passes over the
 * point files, the first collects the names (the header), the second
 * writes the rows (vd_sweep_table_csv_row) as it reads them again. */
typedef struct vd_sweep_table {
    const vd_sweep_manifest *m;
    long long first, end;
    long long n_pass, n_fail, n_error; /* points counted (vd_sweep_table_count) */
    int n_names, cap_names;
    char **names;
    int frozen; /* the header is written: a KPI name not seen before is an error */
    /* An axis written with units ("45 km/h") gets a numeric column of its
     * values in SI after its own, "PATH[UNIT]": si_col[a], and the unit
     * from the first point file that gives it (values_si; "1" for a plain
     * number, "SI" when no point does). */
    int si_col[VD_SWEEP_MAX_AXES];
    char si_unit[VD_SWEEP_MAX_AXES][32];
} vd_sweep_table;

/* Read point file `path` into *pt (names interned into t). Checks the id,
 * the manifest hash and the values against the manifest; a missing,
 * truncated or foreign file is an error (VD_ERR_INPUT, message in err).
 * need_trace: also require its trace (--traces). Free *pt with
 * vd_sweep_point_free. */
vd_status vd_sweep_read_point(vd_sweep_table *t, const char *path, long long id, int need_trace,
                              vd_sweep_point *pt, vd_error *err);
void vd_sweep_point_free(vd_sweep_point *pt);
/* First pass: count the point's verdict (its names are interned already). */
void vd_sweep_table_count(vd_sweep_table *t, const vd_sweep_point *pt);
/* Is the point file complete and of this sweep? (--resume) */
int vd_sweep_point_done(const vd_sweep_manifest *m, const char *dir, long long id,
                        int need_trace);

void vd_sweep_table_init(vd_sweep_table *t, const vd_sweep_manifest *m, long long first,
                         long long end);
void vd_sweep_table_free(vd_sweep_table *t);
/* The table as CSV text: header "point,<axis paths>,verdict,reason,<KPI
 * names>", each axis with units followed by its SI column "PATH[UNIT]"
 * (after the first pass; it freezes the names), then one row per
 * point in id order; KPIs in the shortest form that reads back to the same
 * double, empty for null; fields quoted as RFC 4180 asks. Each returns
 * malloc'd text (NUL-terminated, *len bytes) or NULL (out of memory). */
char *vd_sweep_table_csv_header(vd_sweep_table *t, size_t *len);
char *vd_sweep_table_csv_row(const vd_sweep_table *t, const vd_sweep_point *pt, size_t *len);

/* Copy a point file (tmp + fsync + rename). */
vd_status vd_sweep_copy_file(const char *from, const char *to, vd_error *err);

#endif
