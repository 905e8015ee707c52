/* vdtest — abs-pi: the PI-servo ABS, a built-in controller (the model's
 * ABS until issue 13, ported unchanged: a vehicle file's `abs:` block
 * runs it). A per-wheel PI controller on the braking slip (Chalmers
 * thesis, Table 4.1: target 0.15, Kp 10, Ki 2), off below a speed
 * threshold and without the pedal; its output u is the fraction of the
 * pressure the wheel would get that the modulator takes away, requested
 * as VD_CTL_PRESSURE. Rear wheels select-low (both get the lower of the
 * two commands), as production ABS does to keep the rear axle's side force
 * on split mu; the front wheels individually, with a yaw-moment build-up
 * delay: their pressure difference grows at most at yaw_moment_rate after
 * the pedal is applied.
 *
 * It reads the ideal sensors wheel_slip and ground_speed (controller.h):
 * the model's true slip and speed, which no production ABS has; the valve
 * ABS `abs` is the one that estimates them from the wheel speeds. Period:
 * every step (its integrator uses the period as its time step). */
#include <math.h>
#include <stdlib.h>

#include "ctl.h"
#include "vdtest/util.h"

static const vd_ctl_param_def params[] = {
    {"target_slip", "", 0.01, 0.9, 0.15, "braking slip the controller holds"},
    {"kp", "", 0.0, 1e6, 10.0,
     "proportional gain: share of the pedal pressure taken away per unit slip error"},
    {"ki", "1/s", 0.0, 1e6, 2.0, "integral gain"},
    {"min_speed", "m/s", 0.0, 100.0, 2.0, "the controller is off below this vehicle speed"},
    {"yaw_moment_rate", "Pa/s", 0.0, 1e9, 0.0,
     "yaw-moment build-up delay: the front wheels' pressure difference grows at most this "
     "fast after the pedal is applied (0: individual control)"},
    {NULL, NULL, 0.0, 0.0, 0.0, NULL},
};

typedef struct abs_pi {
    double target, kp, ki, min_speed, ymr, h;
    double integ[VD_CTL_NWHEEL];  /* slip-error integral per wheel [s] */
    double u_prev[VD_CTL_NWHEEL]; /* the PI's last output, before the midpoint's */
    int have[VD_CTL_NWHEEL];
    double brake_time; /* time since the pedal was applied [s] */
} abs_pi;

static void *init(const vd_ctl_vehicle *car, const double *param, char *err, size_t errlen)
{
    (void)err;
    (void)errlen;
    abs_pi *a = calloc(1, sizeof *a);
    if (!a)
        return NULL;
    a->target = param[0];
    a->kp = param[1];
    a->ki = param[2];
    a->min_speed = param[3];
    a->ymr = param[4];
    a->h = car->period;
    return a;
}

/* The PI's share taken away from wheel i's pressure, u in [0, 1]. */
static double pi_share(abs_pi *a, int i, double slip)
{
    double e = slip - a->target;
    a->integ[i] += e * a->h;
    /* anti-windup: the integral only ever holds back pressure */
    if (a->integ[i] < 0.0)
        a->integ[i] = 0.0;
    if (a->ki > 0.0 && a->integ[i] > 1.0 / a->ki)
        a->integ[i] = 1.0 / a->ki;
    double u = a->kp * e + a->ki * a->integ[i];
    /* a continuous PI run every step: its value at the step's midpoint */
    return vd_mid_command(u, &a->u_prev[i], &a->have[i]);
}

/* Select-low on the rear axle, the yaw-moment build-up cap on the front. */
static void limit(const abs_pi *a, double cmd[VD_CTL_NWHEEL])
{
    double lo = cmd[VD_CTL_RL] < cmd[VD_CTL_RR] ? cmd[VD_CTL_RL] : cmd[VD_CTL_RR];
    cmd[VD_CTL_RL] = cmd[VD_CTL_RR] = lo;
    if (a->ymr <= 0.0)
        return;
    double flo = cmd[VD_CTL_FL] < cmd[VD_CTL_FR] ? cmd[VD_CTL_FL] : cmd[VD_CTL_FR];
    double cap = flo + a->ymr * a->brake_time;
    for (int i = VD_CTL_FL; i <= VD_CTL_FR; i++)
        if (cmd[i] > cap)
            cmd[i] = cap;
}

static int step(void *self, const vd_ctl_sensors *in, vd_ctl_actuators *out, char *err,
                size_t errlen)
{
    (void)err;
    (void)errlen;
    abs_pi *a = self;
    int on = in->brake_pedal > 0.0 && in->ground_speed > a->min_speed;
    double frac[VD_CTL_NWHEEL];
    int any = 0;
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        frac[i] = 1.0;
        if (!on) {
            a->integ[i] = 0.0;
            a->have[i] = 0;
            continue;
        }
        double u = pi_share(a, i, -in->wheel_slip[i]);
        frac[i] = 1.0 - u;
        any |= u > 0.0;
    }
    a->brake_time = in->brake_pedal > 0.0 ? a->brake_time + a->h : 0.0;
    out->active &= ~(uint32_t)VD_CTL_ACTIVE_ABS;
    if (!on)
        return 0; /* the requests as the controllers before left them */
    double cmd[VD_CTL_NWHEEL];
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        /* the pressure the wheel would get: a PRESSURE request before, else the pedal's */
        double base = out->wheel_mode[i] == VD_CTL_PRESSURE ? out->wheel_pressure[i]
                                                            : in->master_pressure;
        cmd[i] = frac[i] * base;
    }
    limit(a, cmd);
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        out->wheel_mode[i] = VD_CTL_PRESSURE;
        out->wheel_pressure[i] = cmd[i];
    }
    if (any)
        out->active |= VD_CTL_ACTIVE_ABS;
    return 0;
}

const vd_ctl_plugin vd_ctl_abs_pi = {
    VD_CTL_ABI_VERSION,
    "abs-pi",
    "PI-servo ABS on the true slip (the abs block's controller; ideal sensors)",
    params,
    init,
    step,
    free,
};
