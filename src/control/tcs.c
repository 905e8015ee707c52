/* vdtest — the built-in traction control (`tcs`), written against
 * include/vdtest/controller.h alone, as a user's plug-in would be.
 *
 * Two loops, as in the Bosch ASR/TCS (Bosch Automotive Handbook,
 * "Traction control system"): the engine loop holds the common drive slip
 * of the driven axle (the smaller of its two wheels' slips: low mu under
 * both) at its target by taking engine torque away; the brake loop brakes a
 * driven wheel that spins faster than the other wheel of its axle (split
 * mu), through the pump (VD_CTL_PRESSURE), so that the open differential
 * passes the braked wheel's torque to the wheel on the grip side: the
 * brake acts as a differential lock. The brake loop works only below
 * brake_max_speed (production systems: up to 40-80 km/h, where the brake
 * energy stays small); both hand back when the driver brakes.
 *
 * The drive slip is measured from the wheel speeds and the yaw rate (each
 * wheel's speed compensated for its place in a turn, r y_i): against the mean
 * circumferential speed of the undriven wheels, or, when every wheel is
 * driven (AWD), against the slowest wheel's speed kept within ref_margin
 * of what the longitudinal accelerometer predicts (a braked or spinning
 * wheel must not carry the reference away).
 * Each value's source is in its parameter's doc and docs/control.md
 * ("TCS"). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "vdtest/controller.h"

enum {
    P_SLIP,    /* engine loop's target */
    P_KP,      /* engine PI */
    P_KI,      /*  */
    P_DSLIP,   /* brake loop's threshold on the differential slip */
    P_KB,      /* brake P gain [Pa per unit slip] */
    P_KBI,     /* brake I gain [Pa/s per unit slip] */
    P_VMAX_B,  /* brake loop off above */
    P_REF_ACC, /* AWD reference rise */
    P_V_LOW,   /* slip's speed floor */
    P_P_MIN,   /* driver braking */
    P_COUNT
};

static const vd_ctl_param_def tcs_params[] = {
    [P_SLIP] = {"target_slip", "", 0.02, 0.5, 0.10,
                "drive slip the engine loop holds: 0.10, below the 0.15-0.2 peak of passenger-car "
                "tires, where the tire still has most of its side force"},
    [P_KP] = {"engine_kp", "", 0.0, 100.0, 5.0,
              "engine loop's proportional gain: torque reduction per unit slip error (0.1 over the "
              "target takes half the torque away)"},
    [P_KI] = {"engine_ki", "1/s", 0.0, 1000.0, 20.0,
              "engine loop's integral gain: a 0.05 excess takes the full torque away within 1 s, "
              "the response of a throttle/ignition intervention (0.1-0.3 s) with margin"},
    [P_DSLIP] = {"brake_slip", "", 0.0, 0.5, 0.05,
                 "drive-slip difference between the wheels of an axle above which the faster one is "
                 "braked: 0.05"},
    [P_KB] = {"brake_kp", "Pa", 0.0, 1e9, 200e5,
              "brake loop's proportional gain: 20 bar per 0.1 of excess slip (~370 N m on a "
              "sedan's front brake, the order of a spinning wheel's excess drive torque in "
              "first gear: half the axle's 2000 N m less what 0.3 mu carries)"},
    [P_KBI] = {"brake_ki", "Pa/s", 0.0, 1e10, 500e5,
               "brake loop's integral gain: 0.1 of excess builds 50 bar/s more, well below the "
               "pump's ~1000 bar/s so the loop does not overshoot into braking both wheels"},
    [P_VMAX_B] = {"brake_max_speed", "m/s", 0.0, 70.0, 80.0 / 3.6,
                  "reference speed above which the brake loop stops: 80 km/h"},
    [P_REF_ACC] = {"ref_margin", "m/s^2", 0.1, 20.0, 0.1 * 9.80665,
                   "AWD only: how far the reference speed's rate may differ from the "
                   "accelerometer's reading: 0.1 g (pitch, grade, sensor offset)"},
    [P_V_LOW] = {"low_speed", "m/s", 0.1, 10.0, 2.0,
                 "floor of the speed the slip is divided by, so that a start from standstill has a "
                 "finite slip: 2 m/s (a 0.1 slip is then 0.2 m/s of spin)"},
    [P_P_MIN] = {"min_pressure", "Pa", 0.0, 2e6, 1e5,
                 "master-cylinder pressure above which the driver brakes (TCS hands back): 1 bar"},
    [P_COUNT] = {NULL, NULL, 0, 0, 0, NULL}};

typedef struct tcs_self {
    double p[P_COUNT];
    double r[4];
    double y[4]; /* each wheel's lateral position, + left (half the track) [m] */
    int driven[4], ndriven;
    double t_prev, vref;
    int started;
    double p_max;      /* the pump's pressure limit [Pa] */
    double last_red;   /* the torque reduction this controller wrote last */
    double eng_int;    /* engine loop's integral (of reduction) */
    double brk_int[4]; /* brake loop's integrals [Pa] */
    int owned[4];
} tcs_self;

static void *tcs_init(const vd_ctl_vehicle *car, const double *param, char *err, size_t errlen)
{
    tcs_self *s = calloc(1, sizeof *s);
    if (!s) {
        snprintf(err, errlen, "out of memory");
        return NULL;
    }
    for (int k = 0; k < P_COUNT; k++)
        s->p[k] = param[k];
    for (int i = 0; i < 4; i++) {
        s->r[i] = car->rolling_radius[i];
        s->y[i] = (i % 2 ? -0.5 : 0.5) * car->track[i / 2];
        s->driven[i] = car->driven[i] != 0;
        s->ndriven += s->driven[i];
    }
    if (s->ndriven == 0) {
        snprintf(err, errlen, "the car has no driven wheel");
        free(s);
        return NULL;
    }
    s->p_max = car->max_pressure * VD_CTL_PUMP_FACTOR;
    return s;
}

static void tcs_fini(void *self)
{
    free(self);
}

/* the reference speed: the undriven wheels' mean, or (AWD) the slowest
 * wheel within ref_margin * dt of the accelerometer's prediction, so that
 * a wheel the brake loop holds back does not drag it down */
static double tcs_reference(tcs_self *s, const double v[4], double ax, double dt)
{
    double sum = 0.0, vmin = 1e300;
    int n = 0;
    for (int i = 0; i < 4; i++) {
        vmin = v[i] < vmin ? v[i] : vmin;
        if (!s->driven[i]) {
            sum += v[i];
            n++;
        }
    }
    if (n > 0)
        return sum / n;
    if (!s->started)
        return vmin;
    double pred = s->vref + ax * dt, m = s->p[P_REF_ACC] * dt;
    return vmin < pred - m ? pred - m : vmin > pred + m ? pred + m : vmin;
}

/* engine loop: PI on the common spin of a driven axle (the smaller of its
 * two drive slips; the larger one's excess is the brake loop's) over the
 * target, the worst axle */
static double tcs_engine(tcs_self *s, const double slip[4], double dt)
{
    double worst = -1e300;
    for (int ax = 0; ax < 2; ax++) {
        int a = 2 * ax, b = a + 1;
        if (!s->driven[a] && !s->driven[b])
            continue;
        double m = slip[a] < slip[b] ? slip[a] : slip[b];
        worst = m > worst ? m : worst;
    }
    double e = worst - s->p[P_SLIP];
    s->eng_int += s->p[P_KI] * e * dt;
    s->eng_int = s->eng_int < 0.0 ? 0.0 : s->eng_int > 1.0 ? 1.0 : s->eng_int;
    double u = s->eng_int + s->p[P_KP] * e;
    return u < 0.0 ? 0.0 : u > 1.0 ? 1.0 : u;
}

/* brake loop on wheel i against the other wheel of its axle; returns the
 * requested pressure (0: no intervention). The wheel must spin, against
 * the car as well as against the other wheel: when another controller (the
 * ESC) brakes one driven wheel, the other one is faster than it without
 * spinning, and braking it too would turn the ESC's one-sided yaw moment
 * into symmetric braking. */
static double tcs_brake(tcs_self *s, int i, const double slip[4], double vref, double dt,
                        double p_max)
{
    int j = i ^ 1;
    double d = slip[i] - slip[j];
    double e = (d < slip[i] ? d : slip[i]) - s->p[P_DSLIP];
    if (vref > s->p[P_VMAX_B])
        e = -1.0;
    s->brk_int[i] += s->p[P_KBI] * e * dt;
    s->brk_int[i] = s->brk_int[i] < 0.0 ? 0.0 : s->brk_int[i] > p_max ? p_max : s->brk_int[i];
    double pr = s->brk_int[i] + s->p[P_KB] * e;
    return pr < 0.0 ? 0.0 : pr > p_max ? p_max : pr;
}

/* the torque reduction: this controller's own, or an earlier one's if larger */
static void tcs_reduce(tcs_self *s, vd_ctl_actuators *out, double red)
{
    if (out->engine_torque_reduction == s->last_red || red > out->engine_torque_reduction)
        out->engine_torque_reduction = red;
    s->last_red = out->engine_torque_reduction;
}

static void tcs_release(tcs_self *s, vd_ctl_actuators *out)
{
    s->eng_int = 0.0;
    tcs_reduce(s, out, 0.0);
    for (int i = 0; i < 4; i++) {
        s->brk_int[i] = 0.0;
        if (s->owned[i] && out->wheel_mode[i] == VD_CTL_PRESSURE) {
            out->wheel_mode[i] = VD_CTL_DRIVER;
            out->wheel_pressure[i] = 0.0;
        }
        s->owned[i] = 0;
    }
}

static int tcs_step(void *self, const vd_ctl_sensors *in, vd_ctl_actuators *out, char *err,
                    size_t errlen)
{
    (void)err;
    (void)errlen;
    tcs_self *s = self;
    double dt = s->started ? in->t - s->t_prev : 0.0, v[4], slip[4];
    s->t_prev = in->t;
    /* cornering compensation: in a turn at yaw rate r the outer wheels run
     * faster by r times half the track, which is not spin (0.05 of slip at
     * 0.5 rad/s and 15 m/s, the brake loop's threshold); each wheel's
     * speed is taken back to the body's centre line */
    for (int i = 0; i < 4; i++)
        v[i] = in->wheel_speed[i] * s->r[i] + in->yaw_rate * s->y[i];
    s->vref = tcs_reference(s, v, in->ax, dt);
    s->started = 1;
    if (in->master_pressure > s->p[P_P_MIN]) {
        tcs_release(s, out);
        return 0;
    }
    double den = s->vref > s->p[P_V_LOW] ? s->vref : s->p[P_V_LOW];
    for (int i = 0; i < 4; i++)
        slip[i] = (v[i] - s->vref) / den;
    double red = tcs_engine(s, slip, dt);
    int any = red > 0.0;
    tcs_reduce(s, out, red);
    for (int i = 0; i < 4; i++) {
        if (!s->driven[i] || !s->driven[i ^ 1])
            continue; /* the brake loop needs a differential: both wheels driven */
        double pr = tcs_brake(s, i, slip, s->vref, dt, s->p_max);
        if (pr > 0.0) {
            out->wheel_mode[i] = VD_CTL_PRESSURE;
            out->wheel_pressure[i] = pr;
            s->owned[i] = any = 1;
        } else if (s->owned[i]) {
            out->wheel_mode[i] = VD_CTL_DRIVER;
            out->wheel_pressure[i] = 0.0;
            s->owned[i] = 0;
        }
    }
    if (any)
        out->active |= VD_CTL_ACTIVE_TCS;
    return 0;
}

const vd_ctl_plugin vd_ctl_tcs = {
    VD_CTL_ABI_VERSION,
    "tcs",
    "traction control: the driven axle's common drive slip held at a target by engine torque "
    "reduction, a spinning driven wheel braked (differential lock) below a speed",
    tcs_params,
    tcs_init,
    tcs_step,
    tcs_fini,
};
