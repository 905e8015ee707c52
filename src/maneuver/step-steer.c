/* vdtest — ISO 7401 step steer: the speed held, then the steering wheel
 * ramped to steer_amplitude within steer_ramp with the throttle held. The
 * steady state of the last second, the yaw-rate response time (50 % steer
 * to 90 % of the steady yaw rate), the peak response time and overshoot,
 * and the understeer and roll gradients of that state. */
#include <math.h>

#include "man.h"

typedef struct step_params {
    double steer_start;     /* [s] */
    double steer_amplitude; /* steering-wheel angle [rad] */
    double steer_ramp;      /* [s] */
} step_params;

#define HIST 16384
typedef struct step_state {
    vd_speed_hold speed;
    double throttle_hold;
    double ss_n, ss_r, ss_ay, ss_beta, ss_roll, ss_delta, ss_v; /* sums over the last second */
    int n_hist;
    double hist_dt;      /* sample interval of r_hist [s] (>= 1 ms) */
    double next_hist;    /* time of the next sample [s] */
    double r_hist[HIST]; /* yaw rate after the 50 % steer point [rad/s] */
} step_state;

static void defaults(void *p)
{
    step_params *s = p;
    s->steer_start = 1.0;
    s->steer_ramp = 0.15;
}

static const vd_key keys[] = {
    VD_KEY_NUM_(step_params, steer_start, VD_DIM_TIME, VD_TIME_RANGE,
                "time the steering wheel starts to turn (the speed is held before)"),
    VD_KEY_NUM_(step_params, steer_amplitude, VD_DIM_ANGLE, VD_SW_ANGLE_RANGE,
                "steering-wheel angle of the step, + left"),
    VD_KEY_NUM_(step_params, steer_ramp, VD_DIM_TIME, VD_R_CC(0, 100),
                "time the steering wheel takes to reach the amplitude (ISO 7401: 0.08-0.2 s)"),
};
static const vd_keytab keytab = VD_KEYTAB(keys);

static void inputs(const vd_man_ctx *x, void *state, double t, vd_vehicle_inputs *in)
{
    const step_params *P = VD_PARAMS(step_params, x);
    step_state *st = state;
    if (t < P->steer_start) {
        in->throttle = vd_speed_control(x->m, &st->speed, x->sc->maneuver.initial_speed, x->dt);
        st->throttle_hold = in->throttle;
    } else {
        in->throttle = st->throttle_hold; /* ISO 7401: throttle held */
    }
    in->stw_angle = vd_ramp(t, P->steer_start, P->steer_ramp, P->steer_amplitude);
}

static int observe(const vd_man_ctx *x, void *state, const vd_vehicle_inputs *in)
{
    (void)in;
    const step_params *P = VD_PARAMS(step_params, x);
    step_state *st = state;
    const vd_vehicle_state *s = &x->m->s;
    const vd_vehicle_out *o = &x->m->out;
    double t = s->t, dt = x->dt;
    /* yaw-rate history from the 50 % steer point, sampled every
     * max(dt, 1 ms): 16 s of it fit whatever the step */
    double t50 = P->steer_start + 0.5 * P->steer_ramp;
    if (st->n_hist == 0) {
        st->hist_dt = dt > 1e-3 ? dt : 1e-3;
        st->next_hist = t50;
    }
    if (t >= st->next_hist - 0.5 * dt && st->n_hist < HIST) {
        st->r_hist[st->n_hist++] = s->rate[2];
        st->next_hist = t50 + st->n_hist * st->hist_dt;
    }
    if (t > x->sc->simulation.duration - 1.0) {
        st->ss_n += 1.0;
        st->ss_r += s->rate[2];
        st->ss_ay += o->acc_body[1];
        st->ss_beta += o->sideslip;
        st->ss_roll += s->ang[0];
        st->ss_delta += s->rack_angle;
        st->ss_v += o->speed;
    }
    return 0;
}

static void finish(const vd_man_ctx *x, const void *state, vd_result *res)
{
    const step_params *P = VD_PARAMS(step_params, x);
    const step_state *st = state;
    double n = st->ss_n > 0 ? st->ss_n : NAN;
    double r = st->ss_r / n, ay = st->ss_ay / n, v = st->ss_v / n;
    double delta = st->ss_delta / n;
    double dt = st->hist_dt;
    double t90 = NAN, tpk = NAN, rpk = 0.0, sg = r < 0 ? -1.0 : 1.0;
    int ipk = -1;
    for (int i = 0; i < st->n_hist; i++) {
        double ri = st->r_hist[i] * sg;
        /* the 90 % crossing between this sample and the last */
        if (isnan(t90) && ri >= 0.9 * fabs(r))
            t90 = i == 0 ? 0.0
                         : vd_cross_at((i - 1) * dt, st->r_hist[i - 1] * sg, i * dt, ri,
                                       0.9 * fabs(r));
        if (ri > rpk) {
            rpk = ri;
            ipk = i;
        }
    }
    /* the peak between the samples: the parabola through its neighbours */
    if (ipk > 0 && ipk + 1 < st->n_hist)
        tpk = vd_peak_refine(ipk * dt, dt, st->r_hist[ipk - 1] * sg, rpk,
                             st->r_hist[ipk + 1] * sg, &rpk);
    else if (ipk >= 0)
        tpk = ipk * dt;
    vd_result_kpi(res, "speed_kmh", v * VD_KMH);
    vd_result_kpi(res, "yaw_rate_ss_dps", r * VD_DEG);
    vd_result_kpi(res, "ay_ss_mps2", ay);
    vd_result_kpi(res, "yaw_rate_gain_per_s",
                  P->steer_amplitude != 0 ? r / P->steer_amplitude : NAN);
    vd_result_kpi(res, "response_time_s", t90);
    vd_result_kpi(res, "peak_response_time_s", tpk);
    vd_result_kpi(res, "yaw_overshoot_pct", (rpk - fabs(r)) / fabs(r) * 100.0);
    vd_result_kpi(res, "sideslip_ss_deg", st->ss_beta / n * VD_DEG);
    vd_result_kpi(res, "roll_ss_deg", st->ss_roll / n * VD_DEG);
    vd_result_kpi(res, "roll_gradient_deg_per_g", st->ss_roll / n * VD_DEG / (ay / VD_G));
    vd_result_kpi(res, "understeer_gradient_deg_per_g",
                  (delta - x->m->p->wheelbase * r / v) * VD_DEG / (ay / VD_G));
}

static const char *const kpis[] = {"speed_kmh",
                                   "yaw_rate_ss_dps",
                                   "ay_ss_mps2",
                                   "yaw_rate_gain_per_s",
                                   "response_time_s",
                                   "peak_response_time_s",
                                   "yaw_overshoot_pct",
                                   "sideslip_ss_deg",
                                   "roll_ss_deg",
                                   "roll_gradient_deg_per_g",
                                   "understeer_gradient_deg_per_g",
                                   NULL};

const vd_maneuver_def vd_man_step_steer = {
    .kd = {"step-steer", "ISO 7401 step steer: yaw-rate response time, overshoot, gradients",
           &keytab, sizeof(step_params), defaults},
    .kpis = kpis,
    .state_size = sizeof(step_state),
    .inputs = inputs,
    .observe = observe,
    .finish = finish,
};
