/* vdtest — straight-ahead acceleration at a fixed throttle (the Chalmers
 * thesis's performance tests, its Tables E.1/E.2): 0-60 and 0-100 km/h,
 * 80-120 km/h, the standing 402 m (quarter mile), top speed. */
#include <math.h>

#include "man.h"

typedef struct accel_params {
    double throttle; /* pedal fraction [-] */
} accel_params;

typedef struct accel_state {
    double t60, t100, t80, t120, t402, vmax; /* [s], top speed [m/s] */
    double t_prev, kmh_prev, x_prev;         /* the last step's time, speed, CG x */
    int have_prev;
} accel_state;

static void defaults(void *p)
{
    ((accel_params *)p)->throttle = 1.0;
}

static const vd_key keys[] = {
    VD_KEY_NUM_(accel_params, throttle, VD_DIM_NONE, VD_FRACTION_RANGE,
                "throttle pedal held from the start, a fraction of full travel"),
};
static const vd_keytab keytab = VD_KEYTAB(keys);

static void init(const vd_man_ctx *x, void *state)
{
    (void)x;
    accel_state *st = state;
    st->t60 = st->t100 = st->t80 = st->t120 = st->t402 = NAN;
}

static void inputs(const vd_man_ctx *x, void *state, double t, vd_vehicle_inputs *in)
{
    (void)state;
    (void)t;
    in->throttle = VD_PARAMS(accel_params, x)->throttle;
}

static int observe(const vd_man_ctx *x, void *state, const vd_vehicle_inputs *in)
{
    (void)in;
    accel_state *st = state;
    double t = x->m->s.t, v = x->m->out.speed;
    double kmh = v * VD_KMH;
    const double *cg = vd_man_cg(x);
    /* each time where its level is crossed, between this step and the last */
    double t0 = st->have_prev ? st->t_prev : t, k0 = st->have_prev ? st->kmh_prev : kmh;
    double x0 = st->have_prev ? st->x_prev : cg[0];
    static const double level[4] = {60.0, 80.0, 100.0, 120.0};
    double *at[4] = {&st->t60, &st->t80, &st->t100, &st->t120};
    for (int k = 0; k < 4; k++)
        if (isnan(*at[k]) && kmh >= level[k])
            *at[k] = vd_cross_at(t0, k0, t, kmh, level[k]);
    if (isnan(st->t402) && cg[0] >= 402.0)
        st->t402 = vd_cross_at(t0, x0, t, cg[0], 402.0);
    st->t_prev = t;
    st->kmh_prev = kmh;
    st->x_prev = cg[0];
    st->have_prev = 1;
    if (v > st->vmax)
        st->vmax = v;
    return 0;
}

static void finish(const vd_man_ctx *x, const void *state, vd_result *res)
{
    (void)x;
    const accel_state *st = state;
    vd_result_kpi(res, "t_0_60_kmh_s", st->t60);
    vd_result_kpi(res, "t_0_100_kmh_s", st->t100);
    vd_result_kpi(res, "t_80_120_kmh_s", st->t120 - st->t80);
    vd_result_kpi(res, "t_402_m_s", st->t402);
    vd_result_kpi(res, "v_max_kmh", st->vmax * VD_KMH);
}

static const char *const kpis[] = {"t_0_60_kmh_s", "t_0_100_kmh_s", "t_80_120_kmh_s",
                                   "t_402_m_s",    "v_max_kmh",     NULL};

const vd_maneuver_def vd_man_acceleration = {
    .kd = {"acceleration",
           "straight-ahead acceleration at a fixed throttle: 0-100 km/h, 402 m, top speed",
           &keytab, sizeof(accel_params), defaults},
    .kpis = kpis,
    .state_size = sizeof(accel_state),
    .init = init,
    .inputs = inputs,
    .observe = observe,
    .finish = finish,
};
