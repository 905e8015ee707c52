/* vdtest — scenario defaults, the input tables (vd_table) and the release
 * of what the loader allocated for a scenario. */
#include <stdlib.h>
#include <string.h>

#include "vdtest/maneuver.h"
#include "vdtest/scenario.h"
#include "vdtest/util.h"

void vd_maneuver_set(vd_maneuver_params *mp, const vd_maneuver_def *d)
{
    mp->def = &d->kd;
    memset(mp->p.bytes, 0, sizeof mp->p.bytes);
    if (d->kd.defaults)
        d->kd.defaults(mp->p.bytes);
}

void vd_scenario_defaults(vd_scenario *s)
{
    memset(s, 0, sizeof *s);
    vd_maneuver_set(&s->maneuver, vd_maneuver_find("open-loop"));
    s->maneuver.abs = -1;
    s->sensors.seed = 1; /* docs/control.md: the default noise seed */
    s->road.mu = 1.0;
    s->road.half_width = 1e4; /* no road edge unless the scenario gives one */
    s->road.odr_lane = -1;    /* OpenDRIVE: the first lane right of the reference line */
    s->external.start = 0.0;
    s->external.end = 1e30;
    s->simulation.dt = 1e-3;
    s->simulation.duration = 10.0;
    s->simulation.output_rate = 100.0;
    s->simulation.format = VD_FMT_CSV_GZ;
    s->max_sideslip = 30.0 * VD_PI / 180.0;
    s->max_roll = 50.0 * VD_PI / 180.0;
    vd_driver_params *d = &s->driver;
    d->mode = VD_DRIVER_OPEN_LOOP;
    d->omega_lat = 3.0;
    d->zeta_lat = 1.0;
    d->omega_lon = 1.0;
    d->zeta_lon = 1.0;
    d->yaw_damping = 3.0; /* zero-dynamics damping 0.35 -> ~0.5 at 80 km/h (vedyna.c) */
    d->max_stw_angle = 720.0 * VD_PI / 180.0;
    d->max_stw_rate = 1000.0 * VD_PI / 180.0;
    d->max_pedal_rate = 10.0;
    d->delay = 0.0;
    /* 200 Hz: a driver's closed loop crosses over near 0.5 Hz (omega 3
     * rad/s); a zero-order hold of 5 ms adds ~2.5 ms of lag there (0.4 deg
     * of phase) and costs a fifth of the law's work */
    d->sample_time = 0.005;
    d->online_speed = 0;
    d->ay_fraction = 0.8;
    d->throttle_mode = VD_THROTTLE_CONTROL;
}

/* ---- input tables ---------------------------------------------------------------- */
void vd_table_free(vd_table *t)
{
    free(t->x);
    t->n = 0;
    t->x = t->y = NULL;
}

void vd_table_adopt(vd_table *t, int n, double *xy)
{
    vd_table_free(t);
    t->n = n;
    t->x = xy;
    t->y = xy + n;
}

vd_status vd_table_set(vd_table *t, int n, const double *x, const double *y)
{
    vd_table_free(t);
    double *xy = n > 0 ? malloc(2 * (size_t)n * sizeof *xy) : NULL;
    if (!xy)
        return n > 0 ? VD_ERR_INTERNAL : VD_OK;
    memcpy(xy, x, (size_t)n * sizeof *xy);
    memcpy(xy + n, y, (size_t)n * sizeof *xy);
    vd_table_adopt(t, n, xy);
    return VD_OK;
}

/* The segment lo of t with x[lo] <= v < x[lo + 1], for x[0] < v < x[n-1]:
 * from a hint at or before it, galloping forward (1, 2, 4, ... segments)
 * then bisecting, O(log d) for a distance of d segments; from anywhere
 * else, bisecting the whole table. */
static int table_segment(const vd_table *t, double v, int hint)
{
    int n = t->n, a = 0, b = n - 1;
    if (hint >= 0 && hint <= n - 2 && t->x[hint] <= v) {
        a = hint;
        if (v < t->x[a + 1])
            return a;
        for (int step = 1;; step *= 2) {
            int next = a + step < n - 1 ? a + step : n - 1;
            if (v < t->x[next]) {
                b = next;
                break;
            }
            a = next; /* x[a] <= v, and a < n - 1 since v < x[n-1] */
        }
    }
    while (b - a > 1) {
        int mid = a + (b - a) / 2;
        if (t->x[mid] <= v)
            a = mid;
        else
            b = mid;
    }
    return a;
}

double vd_table_eval(const vd_table *t, double x, int *hint)
{
    int n = t->n;
    if (n <= 0)
        return 0.0;
    if (x <= t->x[0])
        return t->y[0];
    if (x >= t->x[n - 1])
        return t->y[n - 1];
    int lo = table_segment(t, x, *hint);
    *hint = lo;
    /* the arithmetic of vd_curve_eval: a short table gives the same bits */
    double s = (t->y[lo + 1] - t->y[lo]) / (t->x[lo + 1] - t->x[lo]);
    return t->y[lo] + s * (x - t->x[lo]);
}

/* The tables of the keys of table kt over the struct at base, and of its
 * maps' structs. */
static void free_tables(const vd_keytab *kt, unsigned char *base)
{
    for (int i = 0; kt && i < kt->n; i++) {
        const vd_key *k = &kt->keys[i];
        if (k->kind == VD_KEY_TABLE)
            vd_table_free((vd_table *)(void *)(base + k->off));
        else if (k->kind == VD_KEY_MAP)
            free_tables(k->sub, base + k->off);
    }
}

void vd_scenario_free(vd_scenario *s)
{
    if (s->maneuver.def)
        free_tables(s->maneuver.def->keys, s->maneuver.p.bytes);
}
