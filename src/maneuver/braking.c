/* vdtest — straight-line braking (ISO 21994; ECE R13-H type-0 figures): the
 * speed held, then the brake pedal applied within brake_ramp and held to a
 * stop. Stopping distance (and corrected to the nominal speed, s (v_nom /
 * v_0)^2), MFDD between 0.8 and 0.1 of the brake speed, yaw and lateral
 * deviation, wheel lock time and the ABS's slip. */
#include <math.h>

#include "man.h"

typedef struct braking_params {
    double brake_start; /* time the pedal starts to move [s] */
    double brake_pedal; /* pedal fraction held [-] */
    double brake_ramp;  /* pedal application time 0 -> brake_pedal [s] */
} braking_params;

typedef struct braking_state {
    vd_speed_hold speed;
    int braking, stopped;
    double tb, xb, yb, zb, yawb, vb, t_stop, x_stop; /* brake onset: time, CG, yaw, speed;
                                                      * stop: time, distance [m] */
    double s08, s01;                                 /* distances at 0.8 and 0.1 of vb [m] */
    int have08, have01;
    double max_dyaw, max_dy, lock_time, slip_sum, slip_n, slip_max;
    int abs_seen;
    /* the last step's speed, CG, yaw and distance: the brake onset is the
     * start of the step in which the pedal moved, and the events below fall
     * between two steps (vd_cross_at) */
    double v_prev, cg_prev[3], yaw_prev, s_prev;
    int have_prev;
} braking_state;

static void defaults(void *p)
{
    braking_params *b = p;
    b->brake_start = 1.0;
    b->brake_pedal = 1.0;
    b->brake_ramp = 0.2;
}

static const vd_key keys[] = {
    VD_KEY_NUM_(braking_params, brake_start, VD_DIM_TIME, VD_TIME_RANGE,
                "time the brake pedal starts to move (the speed is held before)"),
    VD_KEY_NUM_(braking_params, brake_pedal, VD_DIM_NONE, VD_FRACTION_RANGE,
                "brake pedal held, a fraction of full travel"),
    VD_KEY_NUM_(braking_params, brake_ramp, VD_DIM_TIME, VD_R_CC(0, 100),
                "time the pedal takes from 0 to brake_pedal"),
};
static const vd_keytab keytab = VD_KEYTAB(keys);

static void init(const vd_man_ctx *x, void *state)
{
    (void)x;
    braking_state *st = state;
    st->t_stop = NAN;
}

static void inputs(const vd_man_ctx *x, void *state, double t, vd_vehicle_inputs *in)
{
    const braking_params *P = VD_PARAMS(braking_params, x);
    braking_state *st = state;
    if (t < P->brake_start)
        in->throttle = vd_speed_control(x->m, &st->speed, x->sc->maneuver.initial_speed, x->dt);
    else
        in->brake_pedal = vd_ramp(t, P->brake_start, P->brake_ramp, P->brake_pedal);
}

/* Wheel lock above 10 km/h, and the ABS's slip once it has acted. */
static void watch_wheels(const vd_model *m, braking_state *st, const vd_vehicle_inputs *in,
                         double dt)
{
    const vd_vehicle_out *o = &m->out;
    int any = 0;
    for (int i = 0; i < VD_NWHEEL; i++)
        if (o->w[i].slip < -0.95)
            any = 1;
    if (any)
        st->lock_time += dt;
    /* the chain's ABS (abs-pi, abs) said it intervened this step */
    if (in->ctl.active & VD_CTL_ACTIVE_ABS)
        st->abs_seen = 1;
    if (st->abs_seen) {
        for (int i = 0; i < VD_NWHEEL; i++) {
            double sl = -o->w[i].slip;
            st->slip_sum += sl;
            st->slip_n += 1.0;
            if (sl > st->slip_max)
                st->slip_max = sl;
        }
    }
}

/* Distance travelled since the brake onset, along the road: the straight
 * line's length in the vertical plane of X (on a grade the horizontal X
 * alone falls short by cos of the slope: 0.5 % on 10 %, the MFDD as much
 * too high). */
static double path(const braking_state *st, const double cg[3])
{
    double dx = cg[0] - st->xb, dz = cg[2] - st->zb;
    return copysign(sqrt(dx * dx + dz * dz), dx);
}

/* The pedal moved in the step that ends now: the onset is where that step
 * began (the last step's state; at the first step, this one). */
static void brake_onset(braking_state *st, const vd_man_ctx *x, double t, double v,
                        const double cg[3])
{
    const double *c0 = st->have_prev ? st->cg_prev : cg;
    st->braking = 1;
    st->tb = t - x->dt;
    st->xb = c0[0];
    st->yb = c0[1];
    st->zb = c0[2];
    st->yawb = st->have_prev ? st->yaw_prev : x->m->s.ang[2];
    st->vb = st->have_prev ? st->v_prev : v;
    st->v_prev = st->vb;
    st->s_prev = 0.0;
}

static void remember(braking_state *st, double v, const double cg[3], double yaw)
{
    st->v_prev = v;
    for (int k = 0; k < 3; k++)
        st->cg_prev[k] = cg[k];
    st->yaw_prev = yaw;
    st->have_prev = 1;
}

/* A braking step: the largest yaw and drift, the distances where the
 * speed crosses its levels and the stop, each interpolated between this
 * step and the last (speed against distance, against time). */
static void while_braking(braking_state *st, const vd_man_ctx *x, const vd_vehicle_inputs *in,
                          double t, double v, const double cg[3])
{
    const vd_model *m = x->m;
    double sp = st->s_prev, sc = path(st, cg), vp = st->v_prev;
    st->s_prev = sc;
    double dyaw = fabs(m->s.ang[2] - st->yawb), dy = fabs(cg[1] - st->yb);
    if (dyaw > st->max_dyaw)
        st->max_dyaw = dyaw;
    if (dy > st->max_dy)
        st->max_dy = dy;
    if (!st->have08 && v <= 0.8 * st->vb) {
        st->have08 = 1;
        st->s08 = vd_cross_at(sp, vp, sc, v, 0.8 * st->vb);
    }
    if (!st->have01 && v <= 0.1 * st->vb) {
        st->have01 = 1;
        st->s01 = vd_cross_at(sp, vp, sc, v, 0.1 * st->vb);
    }
    if (v > 10.0 / VD_KMH)
        watch_wheels(m, st, in, x->dt);
    if (!st->stopped && v < 0.02) {
        st->stopped = 1;
        st->t_stop = vd_cross_at(t - x->dt, vp, t, v, 0.02);
        st->x_stop = vd_cross_at(sp, vp, sc, v, 0.02);
    }
}

static int observe(const vd_man_ctx *x, void *state, const vd_vehicle_inputs *in)
{
    braking_state *st = state;
    const vd_model *m = x->m;
    double t = m->s.t, v = m->out.speed;
    const double *cg = vd_man_cg(x);
    if (!st->braking && in->brake_pedal > 0.0)
        brake_onset(st, x, t, v, cg);
    if (st->braking)
        while_braking(st, x, in, t, v, cg);
    remember(st, v, cg, m->s.ang[2]);
    return st->stopped && t > st->t_stop + 0.5;
}

static void finish(const vd_man_ctx *x, const void *state, vd_result *res)
{
    const braking_state *st = state;
    double sd = st->stopped ? st->x_stop : NAN;
    vd_result_kpi(res, "stopping_distance_m", sd);
    double v0 = x->sc->maneuver.initial_speed;
    double vn = v0 > 0 ? v0 : st->vb;
    vd_result_kpi(res, "stopping_distance_corrected_m", sd * (vn / st->vb) * (vn / st->vb));
    vd_result_kpi(res, "brake_speed_kmh", st->vb * VD_KMH);
    double vb = 0.8 * st->vb, ve = 0.1 * st->vb;
    vd_result_kpi(res, "mfdd_mps2",
                  st->have01 ? (vb * vb - ve * ve) / (2.0 * (st->s01 - st->s08)) : NAN);
    vd_result_kpi(res, "max_yaw_deg", st->max_dyaw * VD_DEG);
    vd_result_kpi(res, "max_lateral_deviation_m", st->max_dy);
    vd_result_kpi(res, "wheel_lock_time_s", st->lock_time);
    vd_result_kpi(res, "abs_slip_mean", st->slip_n > 0 ? st->slip_sum / st->slip_n : NAN);
    vd_result_kpi(res, "abs_slip_max", st->slip_n > 0 ? st->slip_max : NAN);
    vd_result_kpi(res, "time_to_stop_s", st->stopped ? st->t_stop - st->tb : NAN);
}

static const char *const kpis[] = {"stopping_distance_m",
                                   "stopping_distance_corrected_m",
                                   "brake_speed_kmh",
                                   "mfdd_mps2",
                                   "max_yaw_deg",
                                   "max_lateral_deviation_m",
                                   "wheel_lock_time_s",
                                   "abs_slip_mean",
                                   "abs_slip_max",
                                   "time_to_stop_s",
                                   NULL};

_Static_assert(sizeof(braking_params) <= VD_MAN_PARAMS_BYTES, "braking parameters too large");

const vd_maneuver_def vd_man_braking = {
    .kd = {"braking",
           "straight-line braking to a stop (ISO 21994): stopping distance, MFDD, ABS slip",
           &keytab, sizeof(braking_params), defaults},
    .kpis = kpis,
    .state_size = sizeof(braking_state),
    .init = init,
    .inputs = inputs,
    .observe = observe,
    .finish = finish,
};
