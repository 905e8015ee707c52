/* vdtest — command-line interface, private to src/cli and src/main.c.
 *
 * Every subcommand is `int vd_cmd_X(int argc, char **argv)` with argv[0]
 * the subcommand's name; it parses its own options, prints its usage on
 * --help (stdout, exit 0) and returns the process exit code. */
#ifndef VDTEST_CLI_H
#define VDTEST_CLI_H

#include <stddef.h>

#include "vdtest/config.h"
#include "vdtest/io.h"
#include "vdtest/status.h"
#include "vdtest/util.h"

/* Exit codes (README "Exit codes"). */
enum {
    VD_EXIT_PASS = 0,    /* success; the verdict is pass */
    VD_EXIT_FAIL = 1,    /* the maneuver's verdict is fail */
    VD_EXIT_USAGE = 2,   /* bad input or usage; an output location that cannot
                           * be used (no directory or file can be created) */
    VD_EXIT_INTERNAL = 3 /* internal error, a write that failed (disk full,
                           * file size limit), simulation diverged */
};

int vd_cmd_run(int argc, char **argv);
int vd_cmd_validate(int argc, char **argv);
int vd_cmd_show(int argc, char **argv);
int vd_cmd_signals(int argc, char **argv);
int vd_cmd_bench(int argc, char **argv);
int vd_cmd_compare(int argc, char **argv);
int vd_cmd_check(int argc, char **argv);
int vd_cmd_golden(int argc, char **argv);
int vd_cmd_sweep(int argc, char **argv);
int vd_cmd_merge(int argc, char **argv);
int vd_cmd_plot(int argc, char **argv);
int vd_cmd_report(int argc, char **argv);
int vd_cmd_tire(int argc, char **argv);
int vd_cmd_road(int argc, char **argv);
/* `vdtest help TOPIC ...` for the topics that are not commands (argv[0] the
 * topic): maneuvers [TYPE], keys. -1 when argv[0] is no such topic. */
int vd_help_topic(int argc, char **argv);

/* ---- option parsing (opt.c) ---------------------------------------------- */
typedef struct vd_opt {
    const char *name; /* long name without "--" */
    char key;         /* short letter, 0 if none */
    int has_arg;      /* takes a value: "--name V", "--name=V", "-k V", "-kV" */
} vd_opt;

typedef struct vd_optparse {
    int argc;
    char **argv;
    int i;           /* next argv index */
    int no_options;  /* after "--" */
    const char *arg; /* the option's value or the positional argument */
} vd_optparse;

enum { VD_OPT_END = -1, VD_OPT_POSITIONAL = -2, VD_OPT_ERROR = -3 };

void vd_opt_init(vd_optparse *p, int argc, char **argv);
/* Index into opts (terminated by a zero entry) of the next option, or
 * VD_OPT_POSITIONAL (p->arg), VD_OPT_END, VD_OPT_ERROR (message printed to
 * stderr as "vdtest CMD: ..."). */
int vd_opt_next(vd_optparse *p, const vd_opt *opts);

/* Every option and positional argument of argv through fn(ctx, k, arg)
 * (k: the index into opts, or VD_OPT_POSITIONAL), in order, until fn
 * returns nonzero (returned: an exit code after its message). A bad option
 * is VD_EXIT_USAGE (message printed); opts[help_key] sets *help and ends
 * the parse with 0. */
typedef int vd_opt_fn(void *ctx, int k, const char *arg);
int vd_opt_each(int argc, char **argv, const vd_opt *opts, int help_key, int *help,
                vd_opt_fn *fn, void *ctx);

/* The options of a command whose only option is -h/--help: -1 to go on
 * (*npos: the positional arguments, if npos), else the exit code: 0 after
 * printing usage (--help anywhere wins), 2 after a bad option or, unless
 * positional_ok, at the first positional argument. */
int vd_opt_help_only(const char *cmd, int argc, char **argv, const char *usage,
                     int positional_ok, int *npos);

/* "vdtest CMD: message" and "Try 'vdtest CMD --help'." on stderr;
 * returns VD_EXIT_USAGE. */
int vd_usage_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* ---- helpers (util.c) ------------------------------------------------------ */
/* Print every error of errs to stderr, one "FILE:LINE:COL: message" each. */
void vd_print_errors(const vd_errlist *errs);
void vd_print_error(const vd_error *err);
/* SHA-256 hex of a file or of an embedded file ("embedded:..."). */
vd_status vd_hash_input(const char *path, char out[65], vd_error *err);
/* 3 significant digits, plain notation, "n/a" for NaN ("36.2", "9.81", "1520"). */
void vd_fmt_short(char *buf, size_t n, double v);
/* A table (vdtest tire, vdtest road) to OUT atomically, or to stdout when
 * OUT is NULL: 0, or the exit code of the failure (reported) */
int vd_write_table(const char *out, const vd_buf *b);
/* The --set PATH=VALUE options of a command (run, sweep, check). */
#define VD_MAX_SETS 64
typedef struct vd_sets {
    vd_override ov[VD_MAX_SETS];   /* path: buf[i]; value points into argv */
    char *buf[VD_MAX_SETS];        /* malloc'd "PATH" copies */
    const char *text[VD_MAX_SETS]; /* the original "PATH=VALUE" */
    int n;
} vd_sets;
/* Add one --set of command cmd: 0, or the exit code after a message (more
 * than VD_MAX_SETS, not PATH=VALUE, out of memory). */
int vd_sets_add(vd_sets *s, const char *cmd, const char *arg);
void vd_sets_free(vd_sets *s);
/* name as one safe path component (other characters than [A-Za-z0-9._-]
 * become '_'); fallback when that leaves "", "." or "..". */
void vd_safe_component(char *out, size_t n, const char *name, const char *fallback);
/* A command's output directory: -o GIVEN as written, else PARENT/NAME (NAME
 * made a safe file name, FALLBACK when nothing of it is left); trailing
 * slashes dropped. */
void vd_output_dir_name(char *dir, size_t n, const char *given, const char *parent,
                        const char *name, const char *fallback);
/* The exit code for a failed status: bad input, bad usage and an unusable
 * output location (VD_ERR_OUTPUT) are 2, everything else (a write that
 * failed, I/O, divergence, internal) is 3. */
int vd_exit_code(vd_status st);
/* Does a regular file exist at path? */
int vd_file_exists(const char *path);
/* A report file (--junit, --json; "-" is stdout) may name directories that
 * do not exist yet: they are made when it is written. The check, before any
 * work: can path be written, its missing parents included (made, probed and
 * removed again: nothing is left)? 0, or the exit code after the message (2
 * a place that cannot be used). */
int vd_report_path_check(const char *path);
/* Write a report file, its missing parent directories first; the exit code
 * (0; 2 a place that takes no files; 3 a write that failed, nothing left). */
int vd_report_write(const char *path, const char *text);

/* ---- gnuplot (plot.c) ------------------------------------------------------ */
/* gnuplot's path (from PATH) and the directory of the plot scripts (as
 * vdtest plot finds them): 0, or -1 after a message. */
int vd_plot_tools(char *gnuplot, size_t ng, char *scripts, size_t ns);
/* Is the picture at path (fmt "png" or "svg") complete? 0, or -1 with the
 * reason in why. */
int vd_plot_complete(const char *path, const char *fmt, char *why, size_t n);

/* ---- vdtest tire (tire.c, tire_plot.c) --------------------------------------- */
/* Where the plot cuts the table: Fy(alpha) and Mz(alpha) at slip ratio
 * kappa0 (na slip angles there), Fx(kappa) at slip angle alpha0 (nk). */
typedef struct vd_tire_cut {
    double kappa0, alpha0;
    int na, nk;
} vd_tire_cut;
/* The characteristic table (vdtest tire's CSV text, n bytes) drawn into png
 * by plots/tire.gp on the cut, one curve per load of fz (nfz), titled
 * title. Written under a temporary name and renamed; 0 or an exit code
 * after the message (nothing left under png). */
/* gnuplot (tire_plot.c): name='value' for -e, a quote in value doubled;
 * run gnuplot -d -e VARS SCRIPT, its output on our stderr: 0 or -1
 * (message as "vdtest CMD: ..."). */
void vd_gp_str(vd_buf *b, const char *name, const char *value);
int vd_gnuplot_run(const char *cmd, const char *gnuplot, const char *script, const char *vars);
/* vdtest road --plot (road_plot.c): the road r from above, the title
 * names the file; 0 or an exit code */
struct vd_road;
int vd_road_plot(const char *png, const struct vd_road *r, const char *title);

int vd_tire_plot(const char *png, const char *csv, size_t n, const char *title, const double *fz,
                 int nfz, const vd_tire_cut *cut);

/* ---- CSV tables (csv.c) ---------------------------------------------------- */
/* A CSV table read whole: RFC 4180 fields (quoted fields may hold commas,
 * doubled quotes and newlines), unquoted in place; blank lines skipped. */
typedef struct vd_csv {
    char *text;
    char ***rows; /* rows[r][c], r = 0 the header */
    int *ncols;
    int nrows;
} vd_csv;
/* Read path (at most max bytes): 0, or -1 after a message on stderr
 * ("PATH: cannot open: ...", a quoted field not closed, out of memory). */
int vd_csv_read(const char *path, size_t max, vd_csv *t);
void vd_csv_free(vd_csv *t);
/* A sweep's results.csv read and its shape checked: point, parameters...,
 * verdict, reason, KPIs..., every row as wide as the header, at least one
 * row. 0 with the verdict and reason columns, or 2 after a message. */
int vd_sweep_csv_read(const char *path, size_t max, vd_csv *t, int *cverdict, int *creason);
/* A number, possibly followed by a unit ("0.9", "55 km/h", "-3e-2 m"):
 * 1 and the unit (trimmed) in *unit, else 0. */
int vd_number_unit(const char *s, double *x, const char **unit);

#endif
