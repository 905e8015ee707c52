/* vdtest — maneuver building blocks: speed and curvature holding, ramps,
 * the open-loop inputs, the slowly increasing steer (see man.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "man.h"

/* Drag and rolling resistance at speed v [N]. */
static double road_load(const vd_model *m, double v)
{
    const vd_vehicle_params *p = m->p;
    const vd_aero_params *ae = &p->aero;
    return p->mass * VD_G * p->tire[0].rolling_resistance +
           0.5 * ae->air_density * ae->drag_coefficient * ae->frontal_area * v * v;
}

/* Throttle [0, 1] for a wheel force f [N] at speed v through the current
 * gear, converter near coupling. */
static double throttle_for_force(const vd_model *m, double v, double f)
{
    const vd_vehicle_params *p = m->p;
    const vd_gearbox_params *gb = &p->powertrain.gearbox;
    int gear = m->s.gear > 0 ? m->s.gear : 1;
    double ratio = gb->ratios[gear - 1] * gb->final_drive;
    double te = f * p->tire[0].radius / (ratio * gb->efficiency);
    double we = v / p->tire[0].radius * ratio / 0.9;
    double full = vd_curve_eval(&p->powertrain.engine.full_load, we);
    double drag = vd_curve_eval(&p->powertrain.engine.drag, we);
    return vd_clamp((te - drag) / (full - drag), 0.0, 1.0);
}

/* Throttle for the road load at speed v: drag + rolling resistance through
 * the current gear, converter near coupling. Feed-forward for the speed
 * controller, so a run that starts at speed does not sag while the
 * integrator fills. */
static double throttle_feedforward(const vd_model *m, double v)
{
    return throttle_for_force(m, v, road_load(m, v));
}

double vd_speed_control(const vd_model *m, vd_speed_hold *h, double v_set, double dt)
{
    const double kp = 0.3, ki = 0.3; /* [1/(m/s)], [1/(m s)] */
    double e = v_set - m->out.speed;
    double ff = throttle_feedforward(m, v_set);
    double u = ff + kp * e + ki * h->i;
    if ((u < 1.0 || e < 0) && (u > 0.0 || e > 0))
        h->i += e * dt; /* conditional integration: no wind-up */
    return vd_mid_command(u, &h->u_prev, &h->have);
}

double vd_curvature_control(const vd_model *m, vd_curv_hold *h, double radius, double dt)
{
    const vd_vehicle_params *p = m->p;
    double v = m->out.speed > 1.0 ? m->out.speed : 1.0;
    double kappa = m->s.rate[2] / v;
    double e = 1.0 / radius - kappa;
    double L = p->wheelbase, i = p->steering.ratio;
    h->i += e * dt;
    return vd_mid_output(i * (L / radius + L * (1.0 * e + 2.0 * h->i)), &h->u_prev, &h->have);
}

double vd_ramp(double t, double t0, double dur, double amp)
{
    if (t <= t0)
        return 0.0;
    if (dur <= 0.0 || t >= t0 + dur)
        return amp;
    return amp * (t - t0) / dur;
}

double vd_cross_at(double t0, double y0, double t1, double y1, double y)
{
    double d = y1 - y0;
    if (d == 0.0)
        return t1;
    double f = (y - y0) / d;
    f = f < 0.0 ? 0.0 : (f > 1.0 ? 1.0 : f);
    return t0 + f * (t1 - t0);
}

double vd_peak_refine(double t, double h, double ym, double y, double yp, double *peak)
{
    double c = ym - 2.0 * y + yp; /* 2 a h^2 of y = a (t - tv)^2 + ...: < 0 at a maximum */
    *peak = y;
    if (!(c < 0.0))
        return t;
    double u = 0.5 * (ym - yp) / c; /* the vertex, in steps from t: within [-1/2, 1/2] */
    *peak = y - 0.25 * (ym - yp) * u;
    return t + u * h;
}

/* ---- acceleration demand ----------------------------------------------------------- */
void vd_accel_control(const vd_model *m, vd_accel_hold *h, double a, int neutral, double dt,
                      vd_vehicle_inputs *in)
{
    /* the speed error's dynamics with a perfect feed-forward:
     * e'' + kp e' + ki e = 0, 2 rad/s critically damped, well inside the
     * brake pressure lag's (20-50 ms) and the converter's bandwidth */
    const double kp = 4.0, ki = 4.0; /* [1/s], [1/s^2] */
    const vd_vehicle_params *p = m->p;
    double v = m->out.speed;
    if (!h->started) {
        h->started = 1;
        h->v_ref = v;
    }
    h->v_ref += a * dt;
    if (h->v_ref < 0.0)
        h->v_ref = 0.0; /* a stop, not reverse */
    double e = h->v_ref - v;
    double r = p->tire[0].radius;
    double jw = 2.0 * (p->suspension[0].wheel_inertia + p->suspension[1].wheel_inertia);
    double f = (p->mass + jw / (r * r)) * (a + kp * e + ki * h->i) + road_load(m, v);
    double u = 0.0;
    if (!neutral && m->s.gear > 0)
        u = throttle_for_force(m, v, f);
    /* what the closed-throttle engine does not give, by the force it gives
     * now (the converter's: drag, and the engine's inertia spun up through
     * a downshift; 0 in neutral), not by its drag curve: the converter
     * slips in overrun, and a downshift's impulse is felt at once */
    double f_eng = 0.0;
    for (int k = 0; k < VD_NWHEEL; k++)
        f_eng += m->out.w[k].drive_torque / r;
    double fb = u > 0.0 ? 0.0 : f_eng - f;
    double pedal = fb > 0.0 ? vd_clamp(fb * r / p->brakes.max_torque, 0.0, 1.0) : 0.0;
    /* conditional integration: not while a pedal is at its end in the
     * error's direction, nor held at a stop */
    int wind = (u >= 1.0 && e > 0.0) || (pedal >= 1.0 && e < 0.0) ||
               (h->v_ref <= 0.0 && e <= 0.0);
    if (!wind)
        h->i += e * dt;
    int have = h->have; /* one flag for both pedals */
    in->throttle = vd_clamp(vd_mid_output(u, &h->u_prev, &have), 0.0, 1.0);
    in->brake_pedal = vd_clamp(vd_mid_output(pedal, &h->b_prev, &h->have), 0.0, 1.0);
}

/* ---- open-loop inputs ------------------------------------------------------------- */
static const vd_key sine_keys[] = {
    VD_KEY_NUMQ_(vd_ol_sine, amplitude, VD_DIM_ANGLE, VD_R_OC(0, 4 * VD_PI),
                 "steering-wheel angle amplitude (the first half cycle steers left)"),
    VD_KEY_NUMQ_(vd_ol_sine, frequency, VD_DIM_FREQ, VD_R_OC(0, 100),
                 "its frequency (a chirp's at its start)"),
    VD_KEY_NUM_(vd_ol_sine, frequency_end, VD_DIM_FREQ, VD_R_CC(0, 100),
                "a linear chirp: the frequency at its end, after its cycles or duration "
                "(0: a sine at frequency)"),
    VD_KEY_NUM_(vd_ol_sine, start, VD_DIM_TIME, VD_TIME_RANGE,
                "when it starts (the angle is 0 before)"),
    VD_KEY_NUM_(vd_ol_sine, cycles, VD_DIM_NONE, VD_R_OC(0, 1e4),
                "how many cycles, whole or half (or give duration)"),
    VD_KEY_NUM_(vd_ol_sine, duration, VD_DIM_TIME, VD_R_OC(0, 1e5),
                "or how long (a chirp: its sweep time); it ends at the last zero crossing "
                "within it"),
};
const vd_keytab vd_ol_sine_keys = VD_KEYTAB(sine_keys);

void vd_ol_params_defaults(vd_ol_params *op)
{
    op->speed_hold_until = INFINITY; /* not given: decided by the pedal inputs */
    op->neutral_from = INFINITY;
}

double vd_ol_sine_end(const vd_ol_sine *s, double *sweep)
{
    double f0 = s->frequency, f1 = s->frequency_end > 0.0 ? s->frequency_end : f0;
    if (s->cycles > 0.0) {
        /* the phase f0 T + (f1 - f0) T / 2 = cycles at T */
        *sweep = 2.0 * s->cycles / (f0 + f1);
        return *sweep;
    }
    double T = s->duration;
    *sweep = T;
    /* the half cycles within T (the phase there is T (f0 + f1) / 2), and
     * the time the phase f0 t + k t^2 / 2 reaches the last of them, in the
     * form without cancellation (k = 0: a sine) */
    double half = floor(T * (f0 + f1) * (1.0 + 1e-12) + 1e-9);
    if (!(half >= 1.0) || !(T > 0.0))
        return 0.0;
    double k = (f1 - f0) / T;
    return half / (f0 + sqrt(f0 * f0 + k * half));
}

/* The sine's own checks (given: amplitude > 0); NULL or the key at fault. */
static const char *sine_check(const vd_ol_sine *s, char *msg, size_t n)
{
    double sweep;
    if (s->cycles > 0.0 && s->duration > 0.0) {
        snprintf(msg, n, "give cycles or duration, not both");
        return "steering_sine.duration";
    }
    if (!(s->cycles > 0.0) && !(s->duration > 0.0)) {
        snprintf(msg, n, "give how long it lasts: cycles or duration");
        return "steering_sine";
    }
    if (s->cycles > 0.0 && fabs(2.0 * s->cycles - round(2.0 * s->cycles)) > 1e-9) {
        snprintf(msg, n,
                 "must be a whole or half number (the sine ends at a zero crossing), got %g",
                 s->cycles);
        return "steering_sine.cycles";
    }
    if (vd_ol_sine_end(s, &sweep) <= 0.0) {
        double f1 = s->frequency_end > 0.0 ? s->frequency_end : s->frequency;
        snprintf(msg, n, "%g s holds no half cycle (from %g Hz to %g Hz that takes %g s)",
                 s->duration, s->frequency, f1, 1.0 / (s->frequency + f1));
        return "steering_sine.duration";
    }
    return NULL;
}

const char *vd_ol_check(const vd_ol_params *op, char *msg, size_t n)
{
    const vd_ol_sine *s = &op->steering_sine;
    if (s->amplitude > 0.0 && op->steering.n > 0) {
        snprintf(msg, n,
                 "the steering wheel follows a table (steering) or a sine "
                 "(steering_sine), not both");
        return "steering_sine";
    }
    const char *key = s->amplitude > 0.0 ? sine_check(s, msg, n) : NULL;
    if (key)
        return key;
    if (op->accel_table.n > 0 && (op->throttle_table.n > 0 || op->brake_table.n > 0)) {
        snprintf(msg, n, "the acceleration demand drives both pedals: not together with %s",
                 op->throttle_table.n > 0 ? "throttle_table" : "brake_table");
        return "accel_table";
    }
    if (isfinite(op->speed_hold_until) && op->speed_hold_until > op->neutral_from) {
        snprintf(msg, n, "%g s is after neutral_from (%g s): no speed is held in neutral",
                 op->speed_hold_until, op->neutral_from);
        return "speed_hold_until";
    }
    return NULL;
}

/* When the speed hold ends [s]. */
static double hold_end(const vd_ol_params *op)
{
    double h = op->speed_hold_until;
    if (isinf(h) && (op->throttle_table.n > 0 || op->brake_table.n > 0 || op->accel_table.n > 0))
        h = 0.0; /* not given, with pedal inputs: they drive from the start */
    return h < op->neutral_from ? h : op->neutral_from;
}

/* The sine's (or chirp's) steering-wheel angle at t [rad]. */
static double sine_angle(const vd_ol_sine *s, vd_ol_state *os, double t)
{
    if (!os->sine_ready) {
        os->sine_end = vd_ol_sine_end(s, &os->sine_sweep);
        os->sine_ready = 1;
    }
    double tau = t - s->start;
    if (tau < 0.0 || tau >= os->sine_end)
        return 0.0;
    double f0 = s->frequency, f1 = s->frequency_end > 0.0 ? s->frequency_end : f0;
    double k = (f1 - f0) / os->sine_sweep; /* sweep rate [Hz/s] */
    /* phase-continuous: the instantaneous frequency f0 + k tau */
    return s->amplitude * sin(2.0 * VD_PI * (f0 * tau + 0.5 * k * tau * tau));
}

void vd_ol_inputs(const vd_man_ctx *x, const vd_ol_params *op, vd_ol_state *os, double t,
                  vd_vehicle_inputs *in)
{
    double v0 = x->sc->maneuver.initial_speed;
    int neutral = t >= op->neutral_from;
    in->neutral = neutral;
    if (t < hold_end(op)) {
        if (v0 > 0.0)
            in->throttle = vd_speed_control(x->m, &os->speed, v0, x->dt);
    } else if (op->accel_table.n > 0) {
        double a = vd_table_eval(&op->accel_table, t, &os->hint[3]);
        vd_accel_control(x->m, &os->accel, a, neutral, x->dt, in);
    } else {
        if (op->throttle_table.n > 0)
            in->throttle = vd_table_eval(&op->throttle_table, t, &os->hint[1]);
        if (op->brake_table.n > 0)
            in->brake_pedal = vd_table_eval(&op->brake_table, t, &os->hint[2]);
    }
    if (op->steering.n > 0)
        in->stw_angle = vd_table_eval(&op->steering, t, &os->hint[0]);
    else if (op->steering_sine.amplitude > 0.0)
        in->stw_angle = sine_angle(&op->steering_sine, os, t);
}

void vd_sis_inputs(const vd_model *m, vd_speed_hold *sh, double v, double steer_start,
                   double rate, double t, double dt, vd_vehicle_inputs *in)
{
    in->throttle = vd_speed_control(m, sh, v, dt);
    if (t >= steer_start)
        in->stw_angle = rate * (t - steer_start);
}

int vd_sis_observe(const vd_model *m, const vd_vehicle_inputs *in, double *found)
{
    if (fabs(m->out.acc_body[1]) >= 0.3 * VD_G) {
        *found = in->stw_angle;
        return 1;
    }
    return 0;
}

void vd_proc_kpi(const vd_scenario *sc, const char *kpi, double value, const char *note,
                 vd_result *res)
{
    vd_result_kpi(res, kpi, value);
    for (int c = 0; c < sc->n_criteria; c++)
        if (strcmp(sc->criteria[c].kpi, kpi) == 0)
            vd_result_judge(res, &sc->criteria[c], value, note);
}

void vd_proc_criteria_without(vd_scenario *dst, const vd_scenario *src, const char *kpi)
{
    dst->n_criteria = 0;
    for (int c = 0; c < src->n_criteria; c++)
        if (strcmp(src->criteria[c].kpi, kpi) != 0)
            dst->criteria[dst->n_criteria++] = src->criteria[c];
}

void vd_sis_finish(const vd_man_ctx *x, double found, vd_result *res)
{
    vd_result_kpi(res, "sis_angle_deg", found != 0.0 ? fabs(found) * VD_DEG : NAN);
    if (x->scratch)
        *(double *)x->scratch = fabs(found);
}

vd_status vd_sis_prerun(const vd_man_proc *p, const vd_scenario *v, double *angle,
                        vd_result *res, vd_error *err)
{
    *angle = 0.0;
    vd_status st = p->run(p, v, 0, angle, res, err);
    if (st == VD_OK && !(*angle > 0.0)) {
        /* the SIS run's own verdict does not count: the maneuver never ran */
        vd_result_clear_verdict(res);
        vd_result_fail(res, "slowly increasing steer never reached 0.3 g lateral acceleration");
    }
    return st;
}
