/* vdtest road — a road sampled along its stations as CSV: an OpenDRIVE
 * road's reference line or a lane's centre (the line the driver follows),
 * or the road of a vdtest scenario; optionally drawn from above with its
 * edges by gnuplot (plots/road.gp). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "vdtest/config.h"
#include "vdtest/io.h"
#include "vdtest/road.h"
#include "vdtest/scenario.h"
#include "vdtest/yaml.h"

static const char usage_text[] =
    "usage: vdtest road FILE [--road ID] [--lane ID] [--step DS | --at S1,S2,...]\n"
    "                   [-o CSV] [--plot PNG]\n"
    "\n"
    "Sample a road along its stations and print CSV with the header\n"
    "\n"
    "  s,x,y,z,hdg,curvature,superelevation,width\n"
    "\n"
    "in SI (m, m, m, m, rad, 1/m, rad, m). FILE is an OpenDRIVE file (*.xodr)\n"
    "or a vdtest scenario (its road: a YAML centre line or its road.opendrive).\n"
    "For a .xodr without --lane the line is the reference line (s its station,\n"
    "width the drivable width edge to edge); with --lane ID the lane's centre as\n"
    "vdtest drives it (s the station along it, width the lane's). z is the\n"
    "height of the line, superelevation the road's roll angle (YAML:\n"
    "atan(crossfall)), a YAML road's width twice its half_width.\n"
    "\n"
    "Options:\n"
    "  --road ID          the .xodr's road (default: its only road)\n"
    "  --lane ID          the lane whose centre to sample (+ left, - right)\n"
    "  --step DS          stations 0, DS, 2 DS, ... to the end (default 1 m)\n"
    "  --at S1,S2,...     these stations instead\n"
    "  -o CSV             write the table to CSV (atomically) instead of stdout\n"
    "  --plot PNG         draw the line and the road's edges from above into PNG\n"
    "                     with gnuplot (plots/road.gp)\n"
    "  -h, --help         show this help\n"
    "\n"
    "Exit codes: 0 written, 2 bad input or usage (nothing written), 3 a write\n"
    "            failed or gnuplot is missing or failed.\n";

#define ROAD_MAX_AT 100000
#define ROAD_MAX_ROWS 10000000L

enum { O_ROAD, O_LANE, O_STEP, O_AT, O_OUT, O_PLOT, O_HELP };

typedef struct road_args {
    const char *file, *road, *out, *plot;
    int lane, has_lane, nfiles;
    double step;
    int has_step;
    double *at;
    int nat;
} road_args;

static int parse_at(road_args *a, const char *arg)
{
    free(a->at);
    a->at = calloc(ROAD_MAX_AT, sizeof *a->at);
    if (!a->at)
        return vd_usage_error("road", "out of memory");
    a->nat = 0;
    const char *p = arg;
    for (;;) {
        char *end;
        double v = strtod(p, &end);
        if (end == p || !isfinite(v) || (*end != ',' && *end != '\0'))
            return vd_usage_error("road", "--at '%s': expected stations S1,S2,... in metres",
                                  arg);
        if (a->nat == ROAD_MAX_AT)
            return vd_usage_error("road", "--at: more than %d stations", ROAD_MAX_AT);
        a->at[a->nat++] = v;
        if (*end == '\0')
            return 0;
        p = end + 1;
    }
}

static int parse_lane(road_args *a, const char *arg)
{
    char *end;
    long v = strtol(arg, &end, 10);
    if (end == arg || *end != '\0' || v < -100 || v > 100)
        return vd_usage_error("road", "--lane '%s': expected a lane id (a whole number)", arg);
    a->lane = (int)v;
    a->has_lane = 1;
    return 0;
}

static int on_opt(void *ctx, int k, const char *arg)
{
    road_args *a = ctx;
    switch (k) {
    case O_ROAD:
        a->road = arg;
        return 0;
    case O_LANE:
        return parse_lane(a, arg);
    case O_STEP: {
        char why[256];
        if (vd_units_parse(arg, VD_DIM_LENGTH, &a->step, why, sizeof why) != VD_OK)
            return vd_usage_error("road", "--step '%s': %s", arg, why);
        a->has_step = 1;
        return a->step > 0 ? 0 : vd_usage_error("road", "--step '%s': must be > 0", arg);
    }
    case O_AT:
        return parse_at(a, arg);
    case O_OUT:
        a->out = arg;
        return 0;
    case O_PLOT:
        a->plot = arg;
        return 0;
    case VD_OPT_POSITIONAL:
        if (a->nfiles++ > 0)
            return vd_usage_error("road", "one FILE at a time (got '%s' after '%s')", arg,
                                  a->file);
        a->file = arg;
        return 0;
    default:
        return 0;
    }
}

static int is_xodr(const char *path)
{
    size_t n = strlen(path);
    return n > 5 && strcmp(path + n - 5, ".xodr") == 0;
}

/* the road: a .xodr's road and lane, or a scenario's road into rp */
static int load_road(const road_args *a, vd_road_params *rp)
{
    vd_error err;
    memset(&err, 0, sizeof err);
    if (is_xodr(a->file)) {
        char note[1400];
        rp->mu = 1.0;
        rp->half_width = 1e4;
        vd_status st = vd_odr_load(a->file, NULL, 0, a->road ? a->road : "",
                                   a->has_lane ? a->lane : 0, &rp->ext, &err, note, sizeof note);
        for (char *l = note, *nl; l && *l; l = nl) { /* a note a line */
            nl = strchr(l, '\n');
            fprintf(stderr, "vdtest road: note: %.*s\n", nl ? (int)(nl - l) : (int)strlen(l), l);
            nl = nl ? nl + 1 : NULL;
        }
        if (st != VD_OK)
            vd_print_error(&err);
        return st == VD_OK ? 0 : vd_exit_code(st);
    }
    if (a->road || a->has_lane)
        return vd_usage_error("road", "--road and --lane choose in a .xodr FILE; a scenario's "
                                      "road says its own (road.road, road.lane)");
    vd_errlist *errs = malloc(sizeof *errs);
    vd_scenario *sc = calloc(1, sizeof *sc);
    vd_vehicle_params *veh = malloc(sizeof *veh);
    vd_status st = errs && sc && veh ? VD_OK : VD_ERR_INTERNAL;
    if (st == VD_OK) {
        errs->n = errs->dropped = 0;
        st = vd_config_load(a->file, NULL, 0, sc, veh, errs);
        if (st != VD_OK)
            vd_print_errors(errs);
        else
            *rp = sc->road;
        vd_scenario_free(sc);
    }
    free(errs);
    free(sc);
    free(veh);
    return st == VD_OK ? 0 : vd_exit_code(st);
}

static void put_row(vd_buf *b, const vd_road *r, double s, int *hint)
{
    const vd_road_params *p = r->p;
    double x, y, h, k, z, n[3], mu, sup, w;
    if (p->ext && vd_road_ext_reference(p->ext, s, &x, &y, &z, &h, &k, &sup, &w)) {
        /* the reference line, exact, at its own stations */
    } else {
        vd_road_point(r, s, 0.0, &x, &y, &h, &k);
        vd_road_query(r, x, y, hint, &z, n, &mu, NULL, NULL);
        if (p->ext) {
            double z0;
            vd_road_ext_profile(p->ext, s, &z0, &sup, &w);
        } else {
            sup = atan(p->crossfall);
            w = 2.0 * p->half_width;
        }
    }
    vd_buf_printf(b, "%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n", s, x, y, z, h, k, sup,
                  w);
}

/* the last station: the road's (a .xodr's reference line: its length) */
static double road_length(const vd_road *r)
{
    const vd_road_params *p = r->p;
    double x, y, z, h, k, sup, w;
    if (p->ext && vd_road_ext_reference(p->ext, 0.0, &x, &y, &z, &h, &k, &sup, &w))
        return vd_road_ext_length(p->ext);
    return r->s0[r->n];
}

static int table(const road_args *a, const vd_road *r, vd_buf *b)
{
    vd_buf_puts(b, "s,x,y,z,hdg,curvature,superelevation,width\n");
    int hint = 0;
    if (a->nat) {
        for (int i = 0; i < a->nat; i++)
            put_row(b, r, a->at[i], &hint);
    } else {
        double L = road_length(r), ds = a->has_step ? a->step : 1.0;
        double m = floor(L / ds * (1.0 + 1e-12));
        if (m + 2 > ROAD_MAX_ROWS)
            return vd_usage_error("road", "--step %g m: more than %ld rows", ds, ROAD_MAX_ROWS);
        for (long i = 0; i <= (long)m; i++)
            put_row(b, r, i * ds, &hint);
        if (L - m * ds > 1e-9 * (1.0 + L))
            put_row(b, r, L, &hint); /* the end */
    }
    if (b->failed) {
        fprintf(stderr, "vdtest road: out of memory\n");
        return VD_EXIT_INTERNAL;
    }
    return 0;
}

static int check_args(const road_args *a)
{
    vd_error err;
    if (!a->file)
        return vd_usage_error("road", "no FILE given");
    if (a->nat && a->has_step)
        return vd_usage_error("road", "--step and --at: give one of them");
    if (a->out && vd_output_file_check(a->out, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    if (a->plot && vd_output_file_check(a->plot, &err) != VD_OK) {
        vd_print_error(&err);
        return VD_EXIT_USAGE;
    }
    return 0;
}

static int run_road(const road_args *a)
{
    int rc = check_args(a);
    if (rc)
        return rc;
    vd_road_params *rp = calloc(1, sizeof *rp);
    vd_road *r = calloc(1, sizeof *r);
    vd_buf b = {0};
    if (!rp || !r) {
        fprintf(stderr, "vdtest road: out of memory\n");
        rc = VD_EXIT_INTERNAL;
    }
    if (!rc)
        rc = load_road(a, rp);
    if (!rc && vd_road_init(r, rp) != VD_OK) {
        fprintf(stderr, "vdtest road: out of memory\n");
        rc = VD_EXIT_INTERNAL;
    }
    if (!rc)
        rc = table(a, r, &b);
    if (!rc && a->plot)
        rc = vd_road_plot(a->plot, r, a->file);
    if (!rc)
        rc = vd_write_table(a->out, &b);
    if (r)
        vd_road_free(r);
    vd_buf_free(&b);
    free(r);
    free(rp);
    return rc;
}

int vd_cmd_road(int argc, char **argv)
{
    static const vd_opt opts[] = {{"road", 0, 1},   {"lane", 0, 1},     {"step", 0, 1},
                                  {"at", 0, 1},     {"output", 'o', 1}, {"plot", 0, 1},
                                  {"help", 'h', 0}, {0, 0, 0}};
    road_args a;
    memset(&a, 0, sizeof a);
    int help = 0;
    int rc = vd_opt_each(argc, argv, opts, O_HELP, &help, on_opt, &a);
    if (help)
        fputs(usage_text, stdout);
    else if (rc == 0)
        rc = run_road(&a);
    free(a.at);
    return help ? VD_EXIT_PASS : rc;
}
