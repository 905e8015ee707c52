/* vdtest — helpers of the physics validation tests (see valid_util.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>

#include "../test.h"
#include "valid_util.h"
#include "vdtest/config.h"

const char *const valid_vehicle_names[VALID_NVEH] = {"sedan-1600", "suv-1600"};

static void report_errs(const char *what, const vd_errlist *errs)
{
    for (int i = 0; i < errs->n; i++) {
        char buf[1600];
        vd_error_format(&errs->e[i], buf, sizeof buf);
        vd_test_fail(__FILE__, __LINE__, "%s: %s", what, buf);
    }
    if (errs->n == 0)
        vd_test_fail(__FILE__, __LINE__, "%s: did not load", what);
}

int valid_vehicle(int k, vd_vehicle_params *p)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/vehicles/%s.yaml", vd_test_srcdir(), valid_vehicle_names[k]);
    struct stat st;
    if (stat(path, &st) != 0) {
        vd_vehicle_defaults(p);
        vd_test_report("%s: not found, using vd_vehicle_defaults()", path);
        return 0;
    }
    static vd_errlist errs; /* large; tests run one at a time */
    memset(&errs, 0, sizeof errs);
    if (vd_config_load_vehicle(path, NULL, 0, p, &errs) != VD_OK) {
        report_errs(path, &errs);
        return -1;
    }
    return 0;
}

void valid_strip_kc(vd_vehicle_params *p)
{
    for (int a = 0; a < 2; a++) {
        vd_suspension_params *sp = &p->suspension[a];
        sp->camber.n = 0;
        sp->toe.n = 0;
        sp->roll_center_shift.n = 0;
        sp->roll_steer = 0.0;
        sp->wheel_path_angle = 0.0;
        sp->lateral_compliance_steer = 0.0;
        sp->lateral_compliance_camber = 0.0;
        sp->aligning_compliance_steer = 0.0;
    }
}

int valid_scenario(const char *name, int veh_k, vd_scenario *sc, vd_vehicle_params *p)
{
    char path[2048];
    snprintf(path, sizeof path, "%s/scenarios/%s.yaml", vd_test_srcdir(), name);
    static vd_errlist errs;
    memset(&errs, 0, sizeof errs);
    if (vd_config_load(path, NULL, 0, sc, p, &errs) != VD_OK) {
        report_errs(path, &errs);
        return -1;
    }
    if (veh_k >= 0)
        return valid_vehicle(veh_k, p);
    return 0;
}

double valid_kpi(const vd_result *r, const char *name)
{
    for (int i = 0; i < r->n_kpis; i++)
        if (strcmp(r->kpis[i].name, name) == 0)
            return r->kpis[i].value;
    return NAN;
}

double valid_tire(const vd_tire_params *t, const char *key)
{
    const double *v = vd_tire_param((vd_tire_params *)t, key);
    return v ? *v : NAN;
}

double valid_degressive(double y1, double y2, double fz, double fn)
{
    double r = fz / fn;
    return r * (2.0 * y1 - 0.5 * y2 - (y1 - 0.5 * y2) * r);
}

double valid_linear(double y1, double y2, double fz, double fn)
{
    return y1 + (y2 - y1) * (fz / fn - 1.0);
}

double valid_tmeasy_curve(double s, double df0, double sm, double fm, double ss, double fs)
{
    if (s <= sm) {
        double sig = s / sm;
        return df0 * s / (1.0 + sig * (sig + df0 * sm / fm - 2.0));
    }
    if (s <= ss) {
        double sig = (s - sm) / (ss - sm);
        return fm - (fm - fs) * sig * sig * (3.0 - 2.0 * sig);
    }
    return fs;
}

int valid_axle(int i)
{
    return i >= 2;
}

void valid_geom_compute(const vd_vehicle_params *p, valid_geom *g)
{
    memset(g, 0, sizeof *g);
    g->m = p->mass;
    g->L = p->wheelbase;
    g->a = p->cg_to_front_axle;
    g->b = g->L - g->a;
    double mu_sum = 0.0, mx = 0.0, mz = 0.0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        int ax = valid_axle(i);
        const vd_tire_params *t = &p->tire[ax];
        g->mu_[i] = p->suspension[ax].unsprung_mass;
        /* rigid car on flat ground: axle load from the lever rule, half per wheel */
        g->fz[i] = 0.5 * g->m * VG * (ax ? g->a : g->b) / g->L;
        g->rs[i] = t->radius - g->fz[i] / t->cz;
        g->rd[i] = (2.0 * t->radius + g->rs[i]) / 3.0;
        double xi = ax ? -g->b : g->a;
        mu_sum += g->mu_[i];
        mx += g->mu_[i] * xi;
        mz += g->mu_[i] * g->rs[i];
    }
    g->ms = g->m - mu_sum;
    g->xs = -mx / g->ms; /* m x_cg = 0 = ms xs + sum mu x_i */
    g->hs = (g->m * p->cg_height - mz) / g->ms;
    for (int i = 0; i < VD_NWHEEL; i++) {
        int ax = valid_axle(i);
        double t = ax ? p->track_rear : p->track_front;
        g->x[i] = (ax ? -g->b : g->a) - g->xs;
        g->y[i] = (i & 1) ? -0.5 * t : 0.5 * t;
        g->dz[i] = g->rs[i] - g->hs;
    }
}

void valid_flat_road(vd_road_params *rp, vd_road *road, double mu)
{
    memset(rp, 0, sizeof *rp);
    rp->mu = mu;
    vd_road_init(road, rp);
}

unsigned long long valid_fnv1a(const void *data, unsigned long n, unsigned long long h)
{
    const unsigned char *c = data;
    for (unsigned long i = 0; i < n; i++) {
        h ^= c[i];
        h *= 1099511628211ULL;
    }
    return h;
}

double valid_table_at(const vd_curve *c, double x)
{
    if (c->n == 0)
        return 0.0;
    if (x <= c->x[0])
        return c->y[0];
    for (int j = 0; j + 1 < c->n; j++)
        if (x <= c->x[j + 1])
            return c->y[j] + (c->y[j + 1] - c->y[j]) * (x - c->x[j]) / (c->x[j + 1] - c->x[j]);
    return c->y[c->n - 1];
}

/* ---- traces written by vd_run as CSV (header, units row, rows) ---- */
int valid_trace_col(const valid_trace *t, const char *name)
{
    for (int j = 0; j < t->ncol; j++)
        if (!strcmp(t->name[j], name))
            return j;
    return -1;
}

double valid_trace_at(const valid_trace *t, int row, int col)
{
    return col < 0 ? NAN : t->v[(size_t)row * (size_t)t->ncol + (size_t)col];
}

int valid_trace_read(const char *path, valid_trace *t)
{
    FILE *f = fopen(path, "r");
    if (!f)
        return -1;
    static char line[1 << 16];
    memset(t, 0, sizeof *t);
    t->v = malloc(sizeof(double) * VALID_TRACE_MAXROW * VALID_TRACE_NCOL);
    if (!fgets(line, sizeof line, f) || !t->v) {
        fclose(f);
        return -1;
    }
    for (char *tok = strtok(line, ",\r\n"); tok && t->ncol < VALID_TRACE_NCOL;
         tok = strtok(NULL, ",\r\n"))
        snprintf(t->name[t->ncol++], sizeof t->name[0], "%s", tok);
    if (!fgets(line, sizeof line, f)) /* units */
        t->n = 0;
    while (t->n < VALID_TRACE_MAXROW && fgets(line, sizeof line, f)) {
        char *p = line;
        for (int j = 0; j < t->ncol; j++) {
            t->v[(size_t)t->n * (size_t)t->ncol + (size_t)j] = strtod(p, &p);
            if (*p == ',')
                p++;
        }
        t->n++;
    }
    fclose(f);
    return 0;
}
