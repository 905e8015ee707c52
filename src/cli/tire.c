/* vdtest tire — the steady-state characteristic of one tire as CSV: a .tir
 * property file as the file describes it, or the tire of a vehicle file's
 * axle (any model behind include/vdtest/tire.h), over a grid of loads,
 * slip ratios and slip angles, optionally drawn by gnuplot (plots/tire.gp).
 *
 * The grid is given in the .tir world's slips (kappa, alpha) at a speed and
 * converted to the tire interface's sx, sy, v* (tire.h) as the wheel stage
 * would produce them for a wheel rolling at that speed; see tire_point. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

#include "cli.h"
#include "vdtest/config.h"
#include "vdtest/io.h"
#include "vdtest/tire.h"
#include "vdtest/yaml.h"

static const char usage_text[] =
    "usage: vdtest tire FILE [--axle front|rear] [--fz N[,N...]]\n"
    "                   [--slip-angle FROM:TO:STEP] [--slip-ratio FROM:TO:STEP]\n"
    "                   [--camber X] [--speed V] [--set PATH=VALUE]... [-o CSV]\n"
    "                   [--plot PNG]\n"
    "\n"
    "Print the steady-state characteristic of a tire as CSV, header\n"
    "\n"
    "  fz,kappa,alpha,gamma,fx,fy,mz\n"
    "\n"
    "in SI (N, 1, rad, rad, N, N, N*m), one row per (fz, kappa, alpha). FILE\n"
    "is a .tir property file (by its name: *.tir; the tire as its file describes it: its own\n"
    "TYRESIDE, not mirrored, the file's own friction scaling) or a vehicle\n"
    "(or scenario) file, whose --axle tire is taken (TMeasy or MF, at the\n"
    "tire's nominal road friction).\n"
    "\n"
    "Slips as a .tir file defines them, for a wheel rolling at --speed V:\n"
    "kappa = -(V - Omega*re)/V, tan(alpha) = vy/V (vy the contact point's\n"
    "lateral velocity, y to the left); forces and torque in ISO 8855 wheel\n"
    "axes (x forward, y left, z up): a positive alpha gives a negative fy.\n"
    "gamma is the inclination angle, positive with the wheel's top to the\n"
    "left. Values may carry units: --fz 4kN, --slip-angle -15deg:15deg:0.5deg,\n"
    "--camber 2deg, --speed 60km/h (plain numbers are SI: N, rad, m/s).\n"
    "\n"
    "Default grid: --fz 0.5, 1 and 1.5 x the tire's nominal load; without\n"
    "--slip-angle and --slip-ratio, alpha -15..15 deg by 0.5 deg at kappa 0,\n"
    "then kappa -1..1 by 0.01 at alpha 0 (the point kappa = alpha = 0 once);\n"
    "with one of them, the other is 0; with both, every combination.\n"
    "\n"
    "Options:\n"
    "  --axle front|rear      the vehicle file's tire (default front)\n"
    "  --set PATH=VALUE       override a value of the vehicle (or scenario) file, as\n"
    "                         for vdtest run: --set vehicle.tires.front.LMUY=0.8\n"
    "  --fz N[,N...]          wheel loads (> 0)\n"
    "  --slip-angle F:T:S     slip angles from F to T by S (S > 0)\n"
    "  --slip-ratio F:T:S     slip ratios from F to T by S (S > 0)\n"
    "  --camber X             inclination angle (default 0)\n"
    "  --speed V              wheel speed (> 0, default 60 km/h)\n"
    "  -o CSV                 write the table to CSV (atomically) instead of stdout\n"
    "  --plot PNG             draw Fy(alpha), Fx(kappa) and Mz(alpha) per load\n"
    "                         into PNG with gnuplot (plots/tire.gp)\n"
    "  -h, --help             show this help\n"
    "\n"
    "Exit codes: 0 written, 2 bad input or usage (nothing written), 3 a write\n"
    "            failed or gnuplot is missing or failed.\n";

#define TIRE_MAX_FZ 64
#define TIRE_MAX_ROWS 2000000

/* A slip grid FROM:TO:STEP. */
typedef struct tire_range {
    int given;
    double from, to, step;
    int n;
} tire_range;

typedef struct tire_args {
    const char *file;
    const char *axle;
    const char *out;
    const char *plot;
    double fz[TIRE_MAX_FZ];
    int nfz;
    tire_range alpha, kappa;
    double camber, speed;
    int nfiles;
    vd_sets sets;
} tire_args;

enum { O_AXLE, O_FZ, O_ALPHA, O_KAPPA, O_CAMBER, O_SPEED, O_OUT, O_PLOT, O_SET, O_HELP };

/* One value of argument opt in the dimension dim: 0, or exit 2 after a
 * message naming the argument. */
static int arg_value(const char *opt, const char *text, vd_dim dim, double *x)
{
    char why[256];
    if (vd_units_parse(text, dim, x, why, sizeof why) != VD_OK)
        return vd_usage_error("tire", "%s '%s': %s", opt, text, why);
    return 0;
}

static int parse_fz(tire_args *a, const char *arg)
{
    char buf[1024];
    if (strlen(arg) >= sizeof buf)
        return vd_usage_error("tire", "--fz: too long");
    strcpy(buf, arg);
    a->nfz = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        if (a->nfz == TIRE_MAX_FZ)
            return vd_usage_error("tire", "--fz: more than %d loads", TIRE_MAX_FZ);
        double *f = &a->fz[a->nfz++];
        int rc = arg_value("--fz", tok, VD_DIM_FORCE, f);
        if (rc)
            return rc;
        if (!(*f > 0))
            return vd_usage_error("tire", "--fz '%s': a load must be > 0", tok);
    }
    if (a->nfz == 0)
        return vd_usage_error("tire", "--fz '%s': no load given", arg);
    return 0;
}

/* FROM:TO:STEP in dimension dim; the count of points (TO included when
 * the steps reach it within 1e-9 of a step). */
static int parse_range(tire_range *r, const char *opt, const char *arg, vd_dim dim)
{
    char buf[256];
    if (strlen(arg) >= sizeof buf)
        return vd_usage_error("tire", "%s: too long", opt);
    strcpy(buf, arg);
    char *c1 = strchr(buf, ':'), *c2 = c1 ? strchr(c1 + 1, ':') : NULL;
    if (!c1 || !c2 || strchr(c2 + 1, ':'))
        return vd_usage_error("tire", "%s '%s': expected FROM:TO:STEP", opt, arg);
    *c1 = *c2 = '\0';
    int rc = arg_value(opt, buf, dim, &r->from);
    if (!rc)
        rc = arg_value(opt, c1 + 1, dim, &r->to);
    if (!rc)
        rc = arg_value(opt, c2 + 1, dim, &r->step);
    if (rc)
        return rc;
    if (!(r->step > 0))
        return vd_usage_error("tire", "%s '%s': STEP must be > 0", opt, arg);
    if (r->to < r->from)
        return vd_usage_error("tire", "%s '%s': TO is below FROM", opt, arg);
    double n = floor((r->to - r->from) / r->step + 1e-9) + 1;
    if (n > TIRE_MAX_ROWS)
        return vd_usage_error("tire", "%s '%s': more than %d points", opt, arg, TIRE_MAX_ROWS);
    r->n = (int)n;
    r->given = 1;
    return 0;
}

static int on_opt(void *ctx, int k, const char *arg)
{
    tire_args *a = ctx;
    switch (k) {
    case O_AXLE:
        if (strcmp(arg, "front") != 0 && strcmp(arg, "rear") != 0)
            return vd_usage_error("tire", "--axle '%s': front or rear", arg);
        a->axle = arg;
        return 0;
    case O_FZ:
        return parse_fz(a, arg);
    case O_ALPHA:
        return parse_range(&a->alpha, "--slip-angle", arg, VD_DIM_ANGLE);
    case O_KAPPA:
        return parse_range(&a->kappa, "--slip-ratio", arg, VD_DIM_NONE);
    case O_CAMBER:
        return arg_value("--camber", arg, VD_DIM_ANGLE, &a->camber);
    case O_SPEED:
        if (arg_value("--speed", arg, VD_DIM_SPEED, &a->speed))
            return VD_EXIT_USAGE;
        return a->speed > 0 ? 0 : vd_usage_error("tire", "--speed '%s': must be > 0", arg);
    case O_OUT:
        a->out = arg;
        return 0;
    case O_PLOT:
        a->plot = arg;
        return 0;
    case O_SET:
        return vd_sets_add(&a->sets, "tire", arg);
    case VD_OPT_POSITIONAL:
        if (a->nfiles++ > 0)
            return vd_usage_error("tire", "one FILE at a time (got '%s' after '%s')", arg,
                                  a->file);
        a->file = arg;
        return 0;
    default:
        return 0;
    }
}

/* ---- the tire ------------------------------------------------------------------ */

static int is_tir(const char *path)
{
    size_t n = strlen(path);
    return n > 4 && strcasecmp(path + n - 4, ".tir") == 0;
}

/* The tire of FILE into *tp: 0, or the exit code after the messages. */
static int load_tire(const tire_args *a, vd_tire_params *tp, int *side, vd_vehicle_params *veh,
                     vd_errlist *errs)
{
    if (is_tir(a->file)) {
        if (a->axle || a->sets.n)
            return vd_usage_error("tire", "%s: %s is a .tir file, not a vehicle",
                                  a->axle ? "--axle" : "--set", a->file);
        vd_errlist *notes = malloc(sizeof *notes);
        if (!notes) {
            fprintf(stderr, "vdtest tire: out of memory\n");
            return VD_EXIT_INTERNAL;
        }
        notes->n = notes->dropped = 0;
        vd_status st = vd_tir_load(a->file, tp, errs, notes);
        vd_print_errors(notes); /* unknown keys: reported, not fatal */
        free(notes);
        if (st != VD_OK) {
            vd_print_errors(errs);
            return vd_exit_code(st);
        }
        return 0;
    }
    int is_scenario = 0;
    vd_status st = vd_config_file_kind(a->file, &is_scenario, errs);
    vd_scenario *sc = NULL;
    if (st == VD_OK && is_scenario) {
        sc = calloc(1, sizeof *sc);
        st = sc ? vd_config_load(a->file, a->sets.ov, a->sets.n, sc, veh, errs) : VD_ERR_INTERNAL;
    } else if (st == VD_OK) {
        st = vd_config_load_vehicle(a->file, a->sets.ov, a->sets.n, veh, errs);
    }
    if (sc)
        vd_scenario_free(sc);
    free(sc);
    if (st != VD_OK) {
        vd_print_errors(errs);
        return vd_exit_code(st);
    }
    *tp = veh->tire[a->axle && strcmp(a->axle, "rear") == 0 ? 1 : 0];
    *side = 1; /* the axle's left wheel, as the model mounts its tire */
    return 0;
}

/* The tire's nominal load [N] (TMeasy's fz_nom, MF's FNOMIN), or 0. */
static double nominal_load(vd_tire_params *tp)
{
    static const char *const keys[] = {"fz_nom", "FNOMIN", "fnomin"};
    for (size_t i = 0; i < sizeof keys / sizeof keys[0]; i++) {
        double *v = vd_tire_param(tp, keys[i]);
        if (v && *v > 0)
            return *v;
    }
    return 0;
}

/* The road friction the tire is evaluated at: the one its characteristic
 * was measured on (TMeasy's mu_nom), else 1 (MF: the file's LMUX/LMUY). */
static double own_mu(vd_tire_params *tp)
{
    double *v = vd_tire_param(tp, "mu_nom");
    return v && *v > 0 ? *v : 1.0;
}

/* ---- the table ----------------------------------------------------------------- */

/* The tire interface's operating point of a wheel rolling at speed V with
 * slip ratio kappa and slip angle alpha (the .tir world's slips): the
 * contact point moves with vx = V, vy = V tan(alpha); the wheel's
 * circumferential speed is vr = rD Omega = V (1 + kappa). Then (tire.h)
 * v* = |vr| + vN, sx = (vr - vx) / v* = V kappa / v*, sy = -vy / v*. */
static void tire_point(double fz, double kappa, double alpha, double gamma, double v, double vn,
                       double mu, vd_tire_in *in)
{
    memset(in, 0, sizeof *in);
    in->vx = v;
    in->vy = v * tan(alpha);
    in->vr = v * (1 + kappa);
    in->vstar = fabs(in->vr) + vn;
    in->fz = fz;
    in->sx = (in->vr - in->vx) / in->vstar;
    in->sy = -in->vy / in->vstar;
    in->camber = gamma;
    in->mu = mu;
}

typedef struct tire_table {
    const vd_tire *t;
    double vn, mu, camber, speed;
    int side;
    vd_buf *b;
    long rows, outside[VD_TIRE_RANGE_KINDS]; /* points, and those outside each range */
} tire_table;

static void put_row(tire_table *tt, double fz, double kappa, double alpha)
{
    vd_tire_in in;
    vd_tire_out out;
    tire_point(fz, kappa, alpha, tt->camber, tt->speed, tt->vn, tt->mu, &in);
    in.side = tt->side;
    memset(&out, 0, sizeof out);
    vd_tire_eval(tt->t, &in, &out);
    tt->rows++;
    for (int k = 0; k < VD_TIRE_RANGE_KINDS; k++)
        tt->outside[k] += (out.range >> k) & 1u;
    vd_buf_printf(tt->b, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", fz, kappa, alpha,
                  tt->camber, out.fx, out.fy, out.mz);
}

static double range_at(const tire_range *r, int i)
{
    return r->from + i * r->step;
}

/* Every row of one load: the combined grid, or the two pure sweeps (alpha
 * at kappa 0, then kappa at alpha 0 without the repeated zero point). */
static void put_load(tire_table *tt, const tire_args *a, double fz)
{
    if (a->alpha.given || a->kappa.given) {
        int nk = a->kappa.given ? a->kappa.n : 1, na = a->alpha.given ? a->alpha.n : 1;
        for (int i = 0; i < nk; i++)
            for (int j = 0; j < na; j++)
                put_row(tt, fz, a->kappa.given ? range_at(&a->kappa, i) : 0,
                        a->alpha.given ? range_at(&a->alpha, j) : 0);
        return;
    }
    for (int j = -30; j <= 30; j++)
        put_row(tt, fz, 0, j * 0.5 * VD_PI / 180);
    for (int i = -100; i <= 100; i++)
        if (i != 0)
            put_row(tt, fz, i * 0.01, 0);
}

/* The grid's value nearest to 0 (0 when the grid is not given): where the
 * plot cuts the other slip's curves. */
static double nearest_zero(const tire_range *r)
{
    if (!r->given)
        return 0;
    double best = r->from;
    for (int i = 1; i < r->n; i++)
        if (fabs(range_at(r, i)) < fabs(best))
            best = range_at(r, i);
    return best;
}

/* The points outside the ranges the tire's data were fitted over (a .tir's
 * range sections), on stderr: the model reports them, the table keeps them. */
static void report_ranges(const tire_table *tt, const char *file)
{
    static const char *const what[VD_TIRE_RANGE_KINDS] = {
        "below FZMIN",
        "above FZMAX (evaluated at FZMAX)",
        "outside KPUMIN..KPUMAX (evaluated at the limit)",
        "outside ALPMIN..ALPMAX (evaluated at the limit)",
        "outside CAMMIN..CAMMAX (evaluated at the limit)",
        "outside PRESMIN..PRESMAX"};
    for (int k = 0; k < VD_TIRE_RANGE_KINDS; k++)
        if (tt->outside[k] > 0)
            fprintf(stderr, "vdtest tire: %s: %ld of %ld points %s\n", file, tt->outside[k],
                    tt->rows, what[k]);
}

static int table_text(const tire_args *a, vd_tire_params *tp, int side, vd_buf *b)
{
    vd_tire t;
    vd_tire_init(&t, tp);
    tire_table tt = {&t, tp->v_n, own_mu(tp), a->camber, a->speed, side, b, 0, {0}};
    vd_buf_puts(b, "fz,kappa,alpha,gamma,fx,fy,mz\n");
    for (int i = 0; i < a->nfz; i++)
        put_load(&tt, a, a->fz[i]);
    if (b->failed) {
        fprintf(stderr, "vdtest tire: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    report_ranges(&tt, a->file);
    return 0;
}

static int default_loads(tire_args *a, vd_tire_params *tp)
{
    double fn = nominal_load(tp);
    if (!(fn > 0))
        return vd_usage_error("tire", "%s: the tire has no nominal load: give --fz", a->file);
    a->nfz = 3;
    for (int i = 0; i < 3; i++)
        a->fz[i] = fn * 0.5 * (i + 1);
    return 0;
}

static long grid_rows(const tire_args *a)
{
    if (!a->alpha.given && !a->kappa.given)
        return 61 + 200;
    return (long)(a->alpha.given ? a->alpha.n : 1) * (a->kappa.given ? a->kappa.n : 1);
}

static int check_outputs(const tire_args *a)
{
    vd_error err;
    if (a->out && vd_output_file_check(a->out, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    if (a->plot && vd_output_file_check(a->plot, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    if ((a->nfz ? a->nfz : 3) * grid_rows(a) > TIRE_MAX_ROWS)
        return vd_usage_error("tire", "the grid has more than %d rows", TIRE_MAX_ROWS);
    return 0;
}

static int plot_table(const tire_args *a, const vd_buf *b)
{
    int pure = !a->alpha.given && !a->kappa.given;
    vd_tire_cut cut = {nearest_zero(&a->kappa), nearest_zero(&a->alpha),
                       pure             ? 61
                       : a->alpha.given ? a->alpha.n
                                        : 1,
                       pure             ? 201
                       : a->kappa.given ? a->kappa.n
                                        : 1};
    char title[1200];
    snprintf(title, sizeof title, "%s%s%s: camber %g deg, %g km/h", a->file, a->axle ? " " : "",
             a->axle ? a->axle : "", a->camber * 180 / VD_PI, a->speed * 3.6);
    return vd_tire_plot(a->plot, b->p, b->len, title, a->fz, a->nfz, &cut);
}

static int run_tire(tire_args *a)
{
    int rc = check_outputs(a);
    if (rc)
        return rc;
    vd_errlist *errs = malloc(sizeof *errs);
    vd_vehicle_params *veh = malloc(sizeof *veh);
    vd_tire_params *tp = malloc(sizeof *tp);
    vd_buf b = {0};
    if (!errs || !veh || !tp) {
        fprintf(stderr, "vdtest tire: out of memory\n");
        rc = VD_EXIT_INTERNAL;
        goto done;
    }
    errs->n = errs->dropped = 0;
    int side = 0; /* a .tir: the tire as its file describes it */
    rc = load_tire(a, tp, &side, veh, errs);
    if (!rc && a->nfz == 0)
        rc = default_loads(a, tp);
    if (!rc)
        rc = table_text(a, tp, side, &b);
    if (!rc && a->plot)
        rc = plot_table(a, &b);
    if (!rc)
        rc = vd_write_table(a->out, &b);
done:
    vd_buf_free(&b);
    free(errs);
    free(veh);
    free(tp);
    return rc;
}

int vd_cmd_tire(int argc, char **argv)
{
    static const vd_opt opts[] = {{"axle", 0, 1},       {"fz", 0, 1},     {"slip-angle", 0, 1},
                                  {"slip-ratio", 0, 1}, {"camber", 0, 1}, {"speed", 0, 1},
                                  {"output", 'o', 1},   {"plot", 0, 1},   {"set", 0, 1},
                                  {"help", 'h', 0},     {0, 0, 0}};
    tire_args a;
    memset(&a, 0, sizeof a);
    a.speed = 60 / 3.6;
    int help = 0;
    int rc = vd_opt_each(argc, argv, opts, O_HELP, &help, on_opt, &a);
    if (help) {
        fputs(usage_text, stdout);
    } else if (rc == 0 && !a.file) {
        rc = vd_usage_error("tire", "no FILE given");
    } else if (rc == 0) {
        rc = run_tire(&a);
    }
    vd_sets_free(&a.sets);
    return help ? VD_EXIT_PASS : rc;
}
