/* vdtest bench — real-time factor of the full model: each scenario runs N
 * times with a 100 Hz csv.gz trace (into a temporary directory, removed
 * afterwards) and N times without a trace, so the output's share is
 * visible. The real-time factor uses the CPU time of the simulation loop
 * (vd_result.cpu_time_s: model, driver, monitors, formatting and
 * compressing the trace rows); the CPU time of the whole vd_run call (also
 * model set-up and the trace file's open/fsync/rename) is printed beside it. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/config.h"
#include "vdtest/sim.h"
#include "vdtest/tire.h"
#include "vdtest/util.h"

#define MAX_SCENARIOS 32
#define MAX_RUNS 100000
#define BENCH_RATE 100.0 /* Hz */

static const char usage_text[] =
    "usage: vdtest bench [-n N] [--scenario FILE]...\n"
    "\n"
    "Run each scenario N times with a 100 Hz csv.gz trace (written to a temporary\n"
    "directory that is removed afterwards) and N times without a trace, and print\n"
    "per scenario: simulated time, median CPU time per run with min and max,\n"
    "median real-time factor (simulated s / CPU s), CPU ns per integration step,\n"
    "the trace's share of the CPU time, and the set-up cost (loading and validating\n"
    "the YAML files; model set-up and the trace file's open/close). Then the cost\n"
    "of one tire evaluation (the step makes four) for TMeasy and for the Magic\n"
    "Formula of tires/205-60R15-mf61.tir (when found from the current directory).\n"
    "Single-threaded; pins nothing.\n"
    "\n"
    "Options:\n"
    "  -n, --runs N       runs per scenario and variant (default 20)\n"
    "  --scenario FILE    scenario to time (repeatable; default\n"
    "                     scenarios/step-steer-80.yaml, braking-100-0-abs.yaml,\n"
    "                     iso-slalom-55.yaml, iso3888-1-dlc-80.yaml and\n"
    "                     accel-full-throttle.yaml, or the\n"
    "                     embedded copies when those are not found from the\n"
    "                     current directory)\n"
    "  -h, --help         show this help\n";

enum { O_N, O_SCENARIO, O_HELP };
static const vd_opt opts[] = {
    [O_N] = {"runs", 'n', 1},
    [O_SCENARIO] = {"scenario", 0, 1},
    [O_HELP] = {"help", 'h', 0},
    {0, 0, 0},
};

static const char *const default_scenarios[] = {"scenarios/step-steer-80.yaml",
                                                "scenarios/braking-100-0-abs.yaml",
                                                "scenarios/iso-slalom-55.yaml",
                                                "scenarios/iso3888-1-dlc-80.yaml",
                                                "scenarios/accel-full-throttle.yaml"};
#define N_DEFAULT ((int)(sizeof default_scenarios / sizeof default_scenarios[0]))

typedef struct stats {
    double median, min, max;
} stats;

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

static stats stats_of(double *v, int n)
{
    qsort(v, (size_t)n, sizeof v[0], cmp_double);
    stats s = {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v[0], v[n - 1]};
    return s;
}

/* n timed runs; cpu[i] the loop's CPU per run, whole[i] the whole call's
 * (may be NULL). Returns VD_OK or the first failure. */
static vd_status time_runs(const vd_scenario *sc, const vd_vehicle_params *veh,
                           const vd_run_options *ro, int n, double *cpu, double *whole,
                           vd_result *res, vd_error *err)
{
    for (int i = 0; i < n; i++) {
        double c0 = vd_cpu_now();
        vd_status st = vd_run(sc, veh, ro, res, err);
        if (whole)
            whole[i] = vd_cpu_now() - c0;
        cpu[i] = res->cpu_time_s;
        if (st != VD_OK)
            return st;
    }
    return VD_OK;
}

static void print_row(const char *label, double sim, long long steps, stats s)
{
    printf("%-28s %8.3f %8lld %10.3f %10.3f %10.3f %9.0fx %8.0f\n", label, sim, steps,
           s.median * 1e3, s.min * 1e3, s.max * 1e3, s.median > 0 ? sim / s.median : 0.0,
           steps > 0 ? s.median / (double)steps * 1e9 : 0.0);
}

/* What one bench owns. */
typedef struct bench {
    int nruns, nsc;
    const char *scen[MAX_SCENARIOS];
    char embedded[N_DEFAULT][128];
    char tmpdir[1024], trace[1100];
    double *cpu_tr, *cpu_no, *cpu_whole;
    vd_scenario *sc;
    vd_vehicle_params *veh;
    vd_errlist *errs;
    vd_result *res;
    double tot_sim, tot_cpu;
} bench;

static int bench_opt(void *ctx, int k, const char *arg)
{
    bench *b = ctx;
    switch (k) {
    case VD_OPT_POSITIONAL:
        return vd_usage_error("bench", "unexpected argument '%s' (use --scenario FILE)", arg);
    case O_N: {
        char *end;
        errno = 0;
        long n = strtol(arg, &end, 10);
        if (errno || end == arg || *end || n < 1 || n > MAX_RUNS)
            return vd_usage_error("bench", "-n '%s': expected a whole number 1..%d", arg,
                                  MAX_RUNS);
        b->nruns = (int)n;
        break;
    }
    case O_SCENARIO:
        if (b->nsc >= MAX_SCENARIOS)
            return vd_usage_error("bench", "more than %d scenarios", MAX_SCENARIOS);
        b->scen[b->nsc++] = arg;
        break;
    }
    return 0;
}

static int parse_bench_args(bench *b, int argc, char **argv, int *help)
{
    int rc = vd_opt_each(argc, argv, opts, O_HELP, help, bench_opt, b);
    if (rc != 0 || *help)
        return rc;
    if (b->nsc == 0) {
        for (int i = 0; i < N_DEFAULT; i++) {
            if (vd_file_exists(default_scenarios[i])) {
                b->scen[b->nsc++] = default_scenarios[i];
            } else {
                snprintf(b->embedded[i], sizeof b->embedded[i], "embedded:%s",
                         default_scenarios[i]);
                b->scen[b->nsc++] = b->embedded[i];
            }
        }
    }
    return 0;
}

/* scen into b->sc, whose earlier scenario's tables are released first. */
static vd_status load_scenario(bench *b, const char *scen)
{
    vd_scenario_free(b->sc);
    return vd_config_load(scen, NULL, 0, b->sc, b->veh, b->errs);
}

/* The buffers, every scenario validated before anything is timed, the
 * temporary directory for the trace. */
static int prepare_bench(bench *b)
{
    size_t n = (size_t)b->nruns;
    b->cpu_tr = malloc(n * sizeof *b->cpu_tr);
    b->cpu_no = malloc(n * sizeof *b->cpu_no);
    b->cpu_whole = malloc(n * sizeof *b->cpu_whole);
    b->sc = calloc(1, sizeof *b->sc); /* zeroed: vd_scenario_free before a load */
    b->veh = malloc(sizeof *b->veh);
    b->errs = malloc(sizeof *b->errs);
    b->res = malloc(sizeof *b->res);
    if (!b->cpu_tr || !b->cpu_no || !b->cpu_whole || !b->sc || !b->veh || !b->errs || !b->res) {
        fprintf(stderr, "vdtest bench: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    for (int i = 0; i < b->nsc; i++) {
        if (load_scenario(b, b->scen[i]) != VD_OK) {
            vd_print_errors(b->errs);
            return VD_EXIT_USAGE;
        }
    }
    const char *base = getenv("TMPDIR");
    snprintf(b->tmpdir, sizeof b->tmpdir, "%s/vdtest-bench-XXXXXX",
             base && *base ? base : "/tmp");
    if (!mkdtemp(b->tmpdir)) {
        fprintf(stderr, "%s: cannot create temporary directory: %s\n", b->tmpdir,
                strerror(errno));
        b->tmpdir[0] = '\0';
        return VD_EXIT_INTERNAL;
    }
    snprintf(b->trace, sizeof b->trace, "%s/trace.csv.gz", b->tmpdir);
    return 0;
}

/* The set-up cost: parse + validate the scenario and its vehicle, nruns
 * times (cpu_no). */
static int time_loading(bench *b, const char *scen, stats *load_s)
{
    if (load_scenario(b, scen) != VD_OK) {
        vd_print_errors(b->errs);
        return VD_EXIT_USAGE;
    }
    for (int r = 0; r < b->nruns; r++) {
        double c0 = vd_cpu_now();
        if (load_scenario(b, scen) != VD_OK) {
            vd_print_errors(b->errs);
            return VD_EXIT_USAGE;
        }
        b->cpu_no[r] = vd_cpu_now() - c0;
    }
    *load_s = stats_of(b->cpu_no, b->nruns);
    return 0;
}

/* One scenario's rows: with and without the trace, the whole call. */
static int bench_scenario(bench *b, const char *scen)
{
    stats load_s;
    int rc = time_loading(b, scen, &load_s);
    if (rc != 0)
        return rc;
    const vd_scenario *sc = b->sc;
    double rate = BENCH_RATE;
    if (rate * sc->simulation.dt > 1.0)
        rate = 1.0 / sc->simulation.dt;
    vd_run_options with = {b->trace, VD_FMT_CSV_GZ, rate, sc->simulation.dt, NULL, NULL};
    vd_run_options without = {NULL, VD_FMT_CSV_GZ, rate, sc->simulation.dt, NULL, NULL};
    vd_status st;
    vd_error err;
    double warm;
    /* one untimed warm-up run (page faults, caches) */
    if ((st = time_runs(sc, b->veh, &without, 1, &warm, NULL, b->res, &err)) != VD_OK ||
        (st = time_runs(sc, b->veh, &with, b->nruns, b->cpu_tr, b->cpu_whole, b->res, &err)) !=
            VD_OK) {
        vd_print_error(&err);
        return st == VD_ERR_INPUT ? VD_EXIT_USAGE : VD_EXIT_INTERNAL;
    }
    double sim = b->res->sim_time_s;
    long long steps = b->res->steps;
    if ((st = time_runs(sc, b->veh, &without, b->nruns, b->cpu_no, NULL, b->res, &err)) != VD_OK) {
        vd_print_error(&err);
        return st == VD_ERR_INPUT ? VD_EXIT_USAGE : VD_EXIT_INTERNAL;
    }
    stats with_s = stats_of(b->cpu_tr, b->nruns), without_s = stats_of(b->cpu_no, b->nruns);
    print_row(sc->name, sim, steps, with_s);
    print_row("  without trace", sim, steps, without_s);
    stats whole_s = stats_of(b->cpu_whole, b->nruns);
    print_row("  whole call, with trace", sim, steps, whole_s);
    printf("  set-up: load + validate YAML %.3f ms, model set-up + trace open/close "
           "%.3f ms\n",
           load_s.median * 1e3, (whole_s.median - with_s.median) * 1e3);
    printf("  trace share of CPU: %.0f %%\n",
           with_s.median > 0 ? 100.0 * (with_s.median - without_s.median) / with_s.median : 0.0);
    b->tot_sim += sim;
    b->tot_cpu += with_s.median;
    return 0;
}

/* CPU ns of one eval of t over a grid of 400 operating points (loads,
 * slips, camber as a car sees them), median of 7 timings of 250 sweeps. */
static double eval_ns(const vd_tire *t)
{
    double v[7], sink = 0.0;
    for (int r = 0; r < 7; r++) {
        double c0 = vd_cpu_now();
        for (int k = 0; k < 250; k++)
            for (int i = 0; i < 400; i++) {
                double fz = 2000.0 + 15.0 * (i % 20), vx = 20.0;
                double kap = -0.2 + 0.02 * (i % 21), al = -0.1 + 0.01 * (i / 20);
                vd_tire_in in = {.fz = fz, .camber = 0.01, .vstar = vx, .mu = 1.0, .side = 1};
                in.vx = vx;
                in.vy = vx * al;
                in.vr = vx * (1.0 + kap);
                in.sx = (in.vr - in.vx) / vx;
                in.sy = -in.vy / vx;
                vd_tire_out o;
                vd_tire_eval(t, &in, &o);
                sink += o.fx + o.fy;
            }
        v[r] = (vd_cpu_now() - c0) / (250.0 * 400.0) * 1e9;
    }
    qsort(v, 7, sizeof v[0], cmp_double);
    return isfinite(sink) ? v[3] : NAN;
}

static void bench_tires(void)
{
    static vd_vehicle_params p;
    static vd_tire t;
    vd_vehicle_defaults(&p);
    vd_tire_init(&t, &p.tire[0]);
    printf("\ntire eval [ns per call, 4 per step]: tmeasy %.0f", eval_ns(&t));
    static vd_errlist errs;
    memset(&errs, 0, sizeof errs);
    if (vd_tir_load("tires/205-60R15-mf61.tir", &p.tire[1], &errs, NULL) == VD_OK) {
        vd_tire_init(&t, &p.tire[1]);
        printf(", mf (tires/205-60R15-mf61.tir) %.0f", eval_ns(&t));
    }
    printf("\n");
}

static int run_bench(bench *b)
{
    printf("vdtest bench: %d runs per scenario and variant; trace %g Hz csv.gz; CPU time per "
           "run\n\n",
           b->nruns, BENCH_RATE);
    printf("%-28s %8s %8s %10s %10s %10s %10s %8s\n", "scenario", "sim [s]", "steps", "med [ms]",
           "min [ms]", "max [ms]", "RT factor", "ns/step");
    for (int i = 0; i < b->nsc; i++) {
        int rc = bench_scenario(b, b->scen[i]);
        if (rc != 0)
            return rc;
    }
    if (b->tot_cpu > 0)
        printf("\nall scenarios with trace: %.0fx real time (%.3f s simulated in %.2f ms CPU "
               "per set)\n",
               b->tot_sim / b->tot_cpu, b->tot_sim, b->tot_cpu * 1e3);
    bench_tires();
    return VD_EXIT_PASS;
}

int vd_cmd_bench(int argc, char **argv)
{
    bench *b = calloc(1, sizeof *b);
    if (!b) {
        fprintf(stderr, "vdtest bench: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    b->nruns = 20;
    int help = 0, rc = parse_bench_args(b, argc, argv, &help);
    if (rc == 0 && help)
        fputs(usage_text, stdout);
    else if (rc == 0 && (rc = prepare_bench(b)) == 0)
        rc = run_bench(b);
    if (b->trace[0])
        unlink(b->trace);
    if (b->tmpdir[0] && rmdir(b->tmpdir) != 0)
        fprintf(stderr, "%s: cannot remove: %s\n", b->tmpdir, strerror(errno));
    free(b->cpu_tr);
    free(b->cpu_no);
    free(b->cpu_whole);
    if (b->sc)
        vd_scenario_free(b->sc);
    free(b->sc);
    free(b->veh);
    free(b->errs);
    free(b->res);
    free(b);
    return rc;
}
