/* vdtest run — one scenario: load and validate, run, write the trace and
 * summary.json, print one line, exit with the verdict.
 *
 * Nothing is created before the inputs validated: bad input exits 2 with
 * no output directory. Then the output directory is made and checked
 * (vd_output_dir: a place that takes no files is exit 2 before the run) and
 * the results of an earlier run there are removed, so that DIR holds this
 * run's files or none. The trace (and course.csv) are written under
 * temporary names and renamed when complete; summary.json comes last, so a
 * summary that says "pass" or "fail" always sits next to its complete trace.
 * When anything fails — divergence, a trace or course that cannot be
 * written, a summary that cannot be written (disk full, file size limit) —
 * the trace and course are removed and summary.json records verdict "error"
 * with the reason, if even that can be written; exit 3. A controller's
 * fault (VD_ERR_CONTROLLER: a plug-in crashed, overran its budget, asked
 * for NaN) leaves no summary at all, as include/vdtest/controller.h
 * promises: exit 3 and the message on stderr. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/config.h"
#include "vdtest/control.h"
#include "vdtest/io.h"
#include "vdtest/sim.h"
#include "vdtest/summary.h"

#define DT_MIN 2e-5
#define DT_MAX 5e-3

static const char usage_text[] =
    "usage: vdtest run [SCENARIO.yaml] [-o DIR] [--set PATH=VALUE]...\n"
    "                  [--format csv|csv.gz] [--rate HZ] [--dt S]\n"
    "                  [--realtime [--speed F]] [--udp HOST:PORT] [--udp-rate HZ]\n"
    "                  [--udp-in [HOST:]PORT [--udp-watchdog S]]\n"
    "\n"
    "Run one scenario with the vehicle it names. Without SCENARIO the embedded\n"
    "demo runs (scenarios/braking-100-0-abs.yaml as built into the binary).\n"
    "Writes DIR/trace.csv.gz (or DIR/trace.csv) and DIR/summary.json and prints\n"
    "one line with the verdict and the KPIs to stderr.\n"
    "\n"
    "Options:\n"
    "  -o, --output DIR       output directory (default: out/<scenario name>/)\n"
    "  --set PATH=VALUE       override a parameter, e.g. --set vehicle.cg_height=0.9,\n"
    "                         --set maneuver.initial_speed=50km/h (repeatable)\n"
    "  --format csv|csv.gz    trace format (default: the scenario's, normally csv.gz)\n"
    "  --rate HZ              trace rows per simulated second, e.g. 100 or \"50 Hz\";\n"
    "                         > 0 and at most 1/dt (default: the scenario's)\n"
    "  --dt S                 integration step, e.g. 0.001 or \"0.5 ms\";\n"
    "                         0.02 ms to 5 ms (default: the scenario's)\n"
    "  --realtime             pace the run to the wall clock (absolute deadlines on\n"
    "                         CLOCK_MONOTONIC); overruns and jitter go into\n"
    "                         summary.json; the results do not change\n"
    "  --speed F              with --realtime: F times real time (default 1)\n"
    "  --udp HOST:PORT        stream the VDM -> simulator packet (docs/udp.md)\n"
    "  --udp-rate HZ          exchange rate of --udp and --udp-in (default 60 Hz)\n"
    "  --udp-in [HOST:]PORT   take the simulator -> VDM packet (driver, forces,\n"
    "                         road, friction, brakes; docs/udp.md); without\n"
    "                         --realtime the run waits for one packet per exchange\n"
    "  --udp-watchdog S       stop the run (exit 3, summary written) after S\n"
    "                         without a fresh input packet (default 0.5 s)\n"
    "  -h, --help             show this help\n"
    "\n"
    "Exit codes: 0 pass, 1 verdict fail, 2 bad input or usage, or DIR cannot be\n"
    "            used (not creatable, takes no files), 3 internal error, the\n"
    "            simulation diverged, or an output could not be written (disk\n"
    "            full, file size limit: no trace is left, summary.json says\n"
    "            \"error\" if it can be written).\n";

enum {
    O_OUTPUT,
    O_SET,
    O_FORMAT,
    O_RATE,
    O_DT,
    O_REALTIME,
    O_SPEED,
    O_UDP,
    O_UDP_RATE,
    O_UDP_IN,
    O_UDP_WATCHDOG,
    O_HELP
};
static const vd_opt opts[] = {
    [O_OUTPUT] = {"output", 'o', 1},
    [O_SET] = {"set", 0, 1},
    [O_FORMAT] = {"format", 0, 1},
    [O_RATE] = {"rate", 0, 1},
    [O_DT] = {"dt", 0, 1},
    [O_REALTIME] = {"realtime", 0, 0},
    [O_SPEED] = {"speed", 0, 1},
    [O_UDP] = {"udp", 0, 1},
    [O_UDP_RATE] = {"udp-rate", 0, 1},
    [O_UDP_IN] = {"udp-in", 0, 1},
    [O_UDP_WATCHDOG] = {"udp-watchdog", 0, 1},
    [O_HELP] = {"help", 'h', 0},
    {0, 0, 0},
};

typedef struct run_args {
    const char *scenario;
    const char *outdir;
    const char *format_text;
    const char *rate_text;
    const char *dt_text;
    vd_sets sets;
    double dt, rate; /* --dt, --rate; 0: the scenario's */
    /* --realtime, --speed, --udp, --udp-rate, --udp-in, --udp-watchdog */
    const char *speed_text, *udp_rate_text, *watchdog_text;
    vd_live_options live;
} run_args;

/* Everything one run owns; large, so on the heap. */
typedef struct run_ctx {
    vd_scenario sc;
    vd_vehicle_params veh;
    vd_errlist errs;
    vd_result res;
    vd_run_options ro; /* the effective step, rate and format; the paths */
    char dir[2048];
    char trace_path[2100];
    char other_trace[2100];
    char summary_path[2100];
    char course_path[2100];
    char sc_hash[65], veh_hash[65];
    vd_param_list params; /* the effective parameters, for the summary */
    vd_live *live;        /* real time and UDP; NULL: none */
} run_ctx;

/* summary.json; verdict "pass", "fail" or "error" */
static vd_status write_summary(const run_ctx *c, const run_args *a, const char *verdict,
                               const char *reason, int have_trace, vd_error *err)
{
    vd_summary s = {
        .sc = &c->sc,
        .veh = &c->veh,
        .res = &c->res,
        .verdict = verdict,
        .reason = reason,
        .dt = c->ro.dt,
        .output_rate = c->ro.output_rate,
        .format = c->ro.format,
        .trace = have_trace ? strrchr(c->trace_path, '/') + 1 : NULL,
        .overrides = a->sets.text,
        .n_overrides = a->sets.n,
        .scenario_path = c->sc.path,
        .scenario_sha256 = c->sc_hash,
        .vehicle_path = c->sc.vehicle_path,
        .vehicle_sha256 = c->veh_hash,
        .params = &c->params,
        .live = c->live,
    };
    return vd_summary_write(c->summary_path, &s, err);
}

/* "1520x", "2.1 ms" style figures for the one-line result */
static void fmt_cpu(char *buf, size_t n, double s)
{
    if (s < 1.0)
        snprintf(buf, n, "%.3g ms", s * 1e3);
    else
        snprintf(buf, n, "%.3g s", s);
}

static void print_result_line(const run_ctx *c, const char *dir)
{
    const vd_result *r = &c->res;
    fprintf(stderr, "%s: %s", c->sc.name, r->verdict == VD_PASS ? "pass" : "fail");
    if (r->verdict != VD_PASS && r->reason[0])
        fprintf(stderr, " (%s)", r->reason);
    fputc(' ', stderr);
    for (int i = 0; i < r->n_kpis; i++) {
        char v[64];
        vd_fmt_short(v, sizeof v, r->kpis[i].value);
        fprintf(stderr, " %s=%s", r->kpis[i].name, v);
    }
    char cpu[32], sim[32];
    fmt_cpu(cpu, sizeof cpu, r->cpu_time_s);
    vd_fmt_short(sim, sizeof sim, r->sim_time_s);
    fprintf(stderr, " (%s s simulated, %s CPU", sim, cpu);
    if (r->cpu_time_s > 0)
        fprintf(stderr, ", %.0fx real time", r->sim_time_s / r->cpu_time_s);
    size_t dl = strlen(dir);
    fprintf(stderr, ") -> %s%s\n", dir, dl && dir[dl - 1] == '/' ? "" : "/");
}

/* parse a unit-carrying number for --dt / --rate */
static int parse_quantity(const char *opt, const char *text, vd_dim dim, double *out)
{
    char why[256] = "";
    if (vd_units_parse(text, dim, out, why, sizeof why) != VD_OK || !isfinite(*out))
        return vd_usage_error("run", "%s '%s': %s", opt, text, why[0] ? why : "not a number");
    return 0;
}

/* the real-time and UDP options (checked together in parse_live) */
static int live_opt(run_args *a, int k, const char *arg)
{
    switch (k) {
    case O_REALTIME:
        a->live.realtime = 1;
        break;
    case O_SPEED:
        a->speed_text = arg;
        break;
    case O_UDP:
        a->live.udp_to = arg;
        break;
    case O_UDP_RATE:
        a->udp_rate_text = arg;
        break;
    case O_UDP_IN:
        a->live.udp_in = arg;
        break;
    case O_UDP_WATCHDOG:
        a->watchdog_text = arg;
        break;
    }
    return 0;
}

static int run_opt(void *ctx, int k, const char *arg)
{
    run_args *a = ctx;
    switch (k) {
    case VD_OPT_POSITIONAL:
        if (a->scenario)
            return vd_usage_error("run", "only one scenario per run ('%s' and '%s')",
                                  a->scenario, arg);
        a->scenario = arg;
        break;
    case O_OUTPUT:
        if (!arg[0])
            return vd_usage_error("run", "-o needs a directory");
        a->outdir = arg;
        break;
    case O_SET:
        return vd_sets_add(&a->sets, "run", arg);
    case O_FORMAT:
        if (strcmp(arg, "csv") != 0 && strcmp(arg, "csv.gz") != 0)
            return vd_usage_error("run", "--format '%s': expected csv or csv.gz", arg);
        a->format_text = arg;
        break;
    case O_RATE:
        a->rate_text = arg;
        break;
    case O_DT:
        a->dt_text = arg;
        break;
    default:
        return live_opt(a, k, arg);
    }
    return 0;
}

static int parse_args(run_args *a, int argc, char **argv, int *help)
{
    return vd_opt_each(argc, argv, opts, O_HELP, help, run_opt, a);
}

/* --dt and --rate as numbers, in range */
static int parse_step_rate(run_args *a)
{
    int rc;
    if (a->dt_text) {
        if ((rc = parse_quantity("--dt", a->dt_text, VD_DIM_TIME, &a->dt)) != 0)
            return rc;
        if (!(a->dt >= DT_MIN * (1 - 1e-9) && a->dt <= DT_MAX * (1 + 1e-9)))
            return vd_usage_error("run", "--dt '%s': out of range (0.02 ms to 5 ms)", a->dt_text);
    }
    if (a->rate_text) {
        if ((rc = parse_quantity("--rate", a->rate_text, VD_DIM_FREQ, &a->rate)) != 0)
            return rc;
        if (!(a->rate > 0))
            return vd_usage_error("run", "--rate '%s': must be > 0", a->rate_text);
    }
    return 0;
}

/* --speed, --udp-rate and --udp-watchdog as numbers, in range, and only
 * with the option they qualify (nothing given is silently unused). */
static int parse_live(run_args *a)
{
    vd_live_options *o = &a->live;
    int rc;
    if (a->speed_text && !o->realtime)
        return vd_usage_error("run", "--speed needs --realtime");
    if (a->udp_rate_text && !o->udp_to && !o->udp_in)
        return vd_usage_error("run", "--udp-rate needs --udp or --udp-in");
    if (a->watchdog_text && !o->udp_in)
        return vd_usage_error("run", "--udp-watchdog needs --udp-in");
    o->speed = 1.0;
    o->rate = 60.0;
    o->watchdog = 0.5;
    if (a->speed_text) {
        char *end;
        o->speed = strtod(a->speed_text, &end);
        if (*end || !(o->speed > 0 && o->speed <= 100))
            return vd_usage_error("run", "--speed '%s': expected a number above 0, at most 100",
                                  a->speed_text);
    }
    if (a->udp_rate_text &&
        ((rc = parse_quantity("--udp-rate", a->udp_rate_text, VD_DIM_FREQ, &o->rate)) != 0 ||
         !(o->rate > 0)))
        return rc ? rc : vd_usage_error("run", "--udp-rate '%s': must be > 0", a->udp_rate_text);
    if (a->watchdog_text && ((rc = parse_quantity("--udp-watchdog", a->watchdog_text,
                                                  VD_DIM_TIME, &o->watchdog)) != 0 ||
                             !(o->watchdog > 0 && o->watchdog <= 3600)))
        return rc ? rc
                  : vd_usage_error("run", "--udp-watchdog '%s': expected above 0 s, at most 1 h",
                                   a->watchdog_text);
    return 0;
}

/* The sockets, before anything is written: an address that does not
 * resolve or a port that cannot be bound is exit 2 with no output. */
static int open_live(run_ctx *c, const run_args *a)
{
    const vd_live_options *o = &a->live;
    if (!o->realtime && !o->udp_to && !o->udp_in)
        return 0;
    if (o->rate > 1.0 / c->ro.dt * (1 + 1e-9))
        return vd_usage_error("run", "--udp-rate %g Hz is above the step rate 1/dt = %g Hz",
                              o->rate, 1.0 / c->ro.dt);
    vd_error err;
    vd_status st = vd_live_open(&c->live, o, &err);
    if (st != VD_OK) {
        fprintf(stderr, "vdtest run: %s\n", err.msg);
        return vd_exit_code(st);
    }
    c->ro.live = c->live;
    return 0;
}

/* Load and validate the scenario and its vehicle. */
static int load_inputs(run_ctx *c, const run_args *a)
{
    const char *scenario = a->scenario ? a->scenario : vd_embedded_demo;
    vd_status st = vd_config_load_params(scenario, a->sets.ov, a->sets.n, &c->sc, &c->veh,
                                         &c->params, &c->errs);
    if (st == VD_OK)
        return 0;
    if (c->errs.n > 0)
        vd_print_errors(&c->errs);
    else
        fprintf(stderr, "%s: cannot load (%s)\n", scenario, vd_status_name(st));
    return st == VD_ERR_INTERNAL ? VD_EXIT_INTERNAL : VD_EXIT_USAGE;
}

/* x a positive multiple of dt (0: no constraint)? */
static int multiple_of(double x, double dt)
{
    return x <= 0.0 || vd_whole_steps(x, dt);
}

/* With --dt the controllers' periods and the sensor delays must still be
 * multiples of the step (the loader checked them against the scenario's). */
static int check_ctl_step(const run_ctx *c, double dt)
{
    const vd_ctl_list *l[2] = {&c->veh.controllers, &c->sc.controllers};
    for (int j = 0; j < 2; j++)
        for (int i = 0; i < l[j]->n; i++)
            if (!multiple_of(l[j]->c[i].period, dt))
                return vd_usage_error("run",
                                      "--dt %g ms: the period %g ms of controller %s is not a "
                                      "multiple of it",
                                      dt * 1e3, l[j]->c[i].period * 1e3, l[j]->c[i].name);
    for (int k = 0; k < VD_SENS_COUNT; k++)
        if (!multiple_of(c->sc.sensors.s[k].delay, dt))
            return vd_usage_error("run",
                                  "--dt %g ms: the delay %g ms of sensor %s is not a "
                                  "multiple of it",
                                  dt * 1e3, c->sc.sensors.s[k].delay * 1e3,
                                  vd_ctl_sensor_name(k));
    /* the driver's, where written (its defaults round: vd_driver_init) */
    const vd_driver_params *d = &c->sc.driver;
    if (d->mode == VD_DRIVER_VEDYNA && d->sample_time_given && !multiple_of(d->sample_time, dt))
        return vd_usage_error("run",
                              "--dt %g ms: driver.sample_time %g ms is not a multiple of it",
                              dt * 1e3, d->sample_time * 1e3);
    if (d->mode == VD_DRIVER_VEDYNA && d->delay_given && !multiple_of(d->delay, dt))
        return vd_usage_error("run", "--dt %g ms: driver.delay %g ms is not a multiple of it",
                              dt * 1e3, d->delay * 1e3);
    return 0;
}

/* The effective step, rate and format into c->ro; the rate must be a whole
 * number of steps. */
static int effective_options(run_ctx *c, const run_args *a)
{
    double dt = a->dt > 0 ? a->dt : c->sc.simulation.dt;
    double rate = a->rate > 0 ? a->rate : c->sc.simulation.output_rate;
    vd_format fmt = a->format_text
                        ? (strcmp(a->format_text, "csv") == 0 ? VD_FMT_CSV : VD_FMT_CSV_GZ)
                        : c->sc.simulation.format;
    if (rate > 1.0 / dt * (1 + 1e-9))
        return vd_usage_error("run", "output rate %g Hz%s is above the step rate 1/dt = %g Hz",
                              rate, a->rate > 0 ? "" : " (from the scenario)", 1.0 / dt);
    double steps_per_row = 1.0 / (rate * dt);
    if (fabs(steps_per_row - floor(steps_per_row + 0.5)) > 1e-6 * steps_per_row)
        return vd_usage_error("run",
                              "output rate %g Hz%s is not a whole number of steps of dt = %g ms "
                              "(1/(rate*dt) = %.4g)",
                              rate, a->rate > 0 ? "" : " (from the scenario)", dt * 1e3,
                              steps_per_row);
    if (a->dt > 0 && check_ctl_step(c, dt) != 0)
        return VD_EXIT_USAGE;
    c->ro.format = fmt;
    c->ro.output_rate = rate;
    c->ro.dt = dt;
    /* the parameters say what ran: --dt, --rate and --format win */
    char v[40];
    if (a->dt > 0) {
        snprintf(v, sizeof v, "%.17g", dt);
        vd_param_set(&c->params, "simulation.dt", v, "--dt");
    }
    if (a->rate > 0) {
        snprintf(v, sizeof v, "%.17g", rate);
        vd_param_set(&c->params, "simulation.output_rate", v, "--rate");
    }
    if (a->format_text)
        vd_param_set(&c->params, "simulation.format", a->format_text, "--format");
    return 0;
}

/* The output directory, only now: made, checked, the files of an earlier
 * run there removed (a stale summary.json next to a missing or new trace
 * would not belong to this one). */
static int prepare_output(run_ctx *c, const run_args *a)
{
    vd_output_dir_name(c->dir, sizeof c->dir, a->outdir, "out", c->sc.name, "scenario");
    int csv = c->ro.format == VD_FMT_CSV;
    snprintf(c->trace_path, sizeof c->trace_path, "%s/%s", c->dir,
             csv ? "trace.csv" : "trace.csv.gz");
    snprintf(c->other_trace, sizeof c->other_trace, "%s/%s", c->dir,
             csv ? "trace.csv.gz" : "trace.csv");
    snprintf(c->summary_path, sizeof c->summary_path, "%s/summary.json", c->dir);
    snprintf(c->course_path, sizeof c->course_path, "%s/course.csv", c->dir);
    vd_error err;
    vd_status st = vd_output_dir(c->dir, &err);
    if (st != VD_OK) {
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    const char *stale[] = {c->summary_path, c->trace_path, c->other_trace, c->course_path};
    for (size_t i = 0; i < sizeof stale / sizeof stale[0]; i++)
        if (unlink(stale[i]) != 0 && errno != ENOENT) {
            fprintf(stderr, "%s: cannot remove the file of an earlier run: %s\n", stale[i],
                    strerror(errno));
            return VD_EXIT_USAGE;
        }
    c->ro.trace_path = c->trace_path;
    c->ro.course_path = c->course_path;
    return 0;
}

/* A run that did not complete (st, err): no trace or course, the reason
 * printed and recorded in a summary with verdict "error". */
static int report_failure(run_ctx *c, const run_args *a, vd_status st, const vd_error *err)
{
    unlink(c->trace_path);
    unlink(c->course_path);
    char reason[2048];
    int rc;
    if (st == VD_ERR_CONTROLLER) {
        /* a controller's fault (a plug-in's crash, overrun, NaN request):
         * the message names it and the time; no summary either, so that
         * nothing in DIR looks like the result of a run */
        const char *msg = c->res.fail_state[0] ? c->res.fail_state : err->msg;
        fprintf(stderr, "%s: %s\n", c->sc.name, msg);
        return VD_EXIT_INTERNAL;
    }
    if (st == VD_ERR_DIVERGED) {
        const char *state = c->res.fail_state[0] ? c->res.fail_state : err->msg;
        /* the model's message may repeat the time: "t=1.8600 s: tires: ..." */
        const char *sep = strstr(state, " s: ");
        if (strncmp(state, "t=", 2) == 0 && sep)
            state = sep + 4;
        snprintf(reason, sizeof reason, "diverged at t=%.4g s: %s", c->res.fail_time_s, state);
        /* before the first step it is the step check, which names the dt
         * needed; later every mode the check knows was resolved, so the
         * parameters are as suspect as the step */
        fprintf(stderr, "%s: simulation diverged at t=%.4g s: %s; %s\n", c->sc.name,
                c->res.fail_time_s, state,
                c->res.fail_time_s > 0.0
                    ? "the step check found every known mode resolved: check the parameters "
                      "(too soft, too heavy, too light) or try a smaller --dt"
                    : "run with a smaller --dt");
        rc = VD_EXIT_INTERNAL;
    } else {
        vd_error_format(err, reason, sizeof reason);
        fprintf(stderr, "%s\n", reason);
        rc = vd_exit_code(st);
    }
    vd_error serr;
    if (write_summary(c, a, "error", reason, 0, &serr) != VD_OK) {
        /* nothing is left in DIR; say why the summary is missing too, unless
         * it is the same failure just reported */
        if (strcmp(serr.file, err->file) != 0)
            vd_print_error(&serr);
    }
    return rc;
}

/* Validated inputs to a result: hashes, the output directory, the run, the
 * summary. */
static int run_scenario(run_ctx *c, const run_args *a)
{
    vd_error err;
    memset(&err, 0, sizeof err);
    /* hash the inputs before anything is written */
    if (vd_hash_input(c->sc.path, c->sc_hash, &err) != VD_OK ||
        vd_hash_input(c->sc.vehicle_path, c->veh_hash, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    int rc = prepare_output(c, a);
    if (rc != 0)
        return rc;
    vd_status st = vd_run(&c->sc, &c->veh, &c->ro, &c->res, &err);
    if (st == VD_OK) {
        const char *verdict = c->res.verdict == VD_PASS ? "pass" : "fail";
        /* a run that ends before its traced part (e.g. an entry speed the
         * maneuver never reaches) has no trace: the summary says so */
        int have_trace = access(c->trace_path, F_OK) == 0;
        if (write_summary(c, a, verdict, c->res.reason, have_trace, &err) == VD_OK) {
            print_result_line(c, c->dir);
            return c->res.verdict == VD_PASS ? VD_EXIT_PASS : VD_EXIT_FAIL;
        }
        /* the summary could not be written: the run is not complete, and
         * the trace must not stay as if it were */
        st = VD_ERR_IO;
    }
    return report_failure(c, a, st, &err);
}

int vd_cmd_run(int argc, char **argv)
{
    run_args a;
    memset(&a, 0, sizeof a);
    run_ctx *c = NULL;
    int help = 0, rc = parse_args(&a, argc, argv, &help);
    if (rc == 0 && help)
        fputs(usage_text, stdout);
    else if (rc == 0 && (rc = parse_step_rate(&a)) == 0)
        rc = parse_live(&a);
    if (rc == 0 && !help) {
        c = calloc(1, sizeof *c);
        if (!c) {
            fprintf(stderr, "vdtest run: out of memory\n");
            rc = VD_EXIT_INTERNAL;
        }
    }
    if (c && (rc = load_inputs(c, &a)) == 0 && (rc = effective_options(c, &a)) == 0 &&
        (rc = open_live(c, &a)) == 0)
        rc = run_scenario(c, &a);
    vd_sets_free(&a.sets);
    if (c)
        vd_scenario_free(&c->sc); /* its tables (a failed load's too) */
    if (c)
        vd_param_list_free(&c->params);
    if (c)
        vd_live_free(c->live);
    free(c);
    return rc;
}
