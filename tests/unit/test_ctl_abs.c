/* vdtest — the built-in valve ABS (`abs`) and TCS (`tcs`) on a small,
 * independent longitudinal car written here: one mass with four wheels,
 * quasi-static longitudinal load transfer, a wheel brake per wheel with the
 * hydraulic unit's modes (controller.h: lag T, build and dump gradients),
 * Burckhardt's tire-road friction curve mu(s) = c1 (1 - exp(-c2 s)) - c3 s
 * (Burckhardt, Fahrwerktechnik: Radschlupf-Regelsysteme, 1993; the surface
 * constants of its table: dry asphalt, wet asphalt, snow), and for TCS a
 * front-wheel drive through an open differential (equal torque each side).
 * Nothing of vdtest's model is used, so the controllers are judged against
 * physics they did not see. The controllers are called through their
 * vd_ctl_plugin as the runtime calls a plug-in, with the bus's ideal
 * sensors (ground_speed, sideslip, wheel_slip) set to NaN: a controller
 * that used them would turn its outputs and these runs into NaN.
 *
 * The bounds, from the curve: the locked wheel brakes at mu(1) g, no
 * controller at more than the peak mu* g (sum of Fz = m g at every
 * instant). Dry asphalt: peak slip s* = ln(c1 c2 / c3) / c2 = 0.170,
 * mu* = 1.170, mu(1) = 0.760. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "vdtest/controller.h"

extern const vd_ctl_plugin vd_ctl_abs, vd_ctl_tcs;

typedef struct qc_surf {
    double c1, c2, c3;
} qc_surf;

/* Burckhardt's constants (1993 table, reprinted in Kiencke & Nielsen,
 * Automotive Control Systems, 2005, Table 7.2) */
static const qc_surf QC_DRY = {1.2801, 23.99, 0.52};
static const qc_surf QC_WET = {0.857, 33.822, 0.347};
static const qc_surf QC_SNOW = {0.1946, 94.129, 0.0646};

static double qc_mu(const qc_surf *s, double slip)
{
    double a = fabs(slip) > 1.0 ? 1.0 : fabs(slip);
    return s->c1 * (1.0 - exp(-s->c2 * a)) - s->c3 * a;
}

static double qc_peak_slip(const qc_surf *s)
{
    return log(s->c1 * s->c2 / s->c3) / s->c2;
}

#define QC_G 9.80665
#define QC_DT \
    1e-4 /* explicit Euler: the wheel's slip time constant J v / (dmu/ds Fz r^2) \
                    * is >= 2.6e-4 s at the 3 m/s slip floor below */

typedef struct qc {
    /* a 1600 kg front-drive sedan (the class of vehicles/sedan-1600.yaml) */
    double m, h, L, lf, r, J[4], gain[4], T, g_build, g_dump, pmax;
    const qc_surf *before[4], *after[4];
    double x_step; /* the surfaces change at this distance */
    double drive;  /* engine torque at the driven (front) axle, before TCS [N m] */
    /* state */
    double t, x, v, ax, w[4], p[4];
    vd_ctl_actuators act;
    /* what the run saw */
    int dumps[4], locked_steps, deep_steps;
    double slip_sum[4], ctl_time, vref_err, p_diff_max_early;
} qc;

static void qc_init(qc *c, double v0, const qc_surf *left, const qc_surf *right)
{
    memset(c, 0, sizeof *c);
    c->m = 1600.0; /* vehicles/sedan-1600.yaml */
    c->h = 0.55;   /* CG height */
    c->L = 2.64;   /* wheelbase */
    c->lf = 1.07;  /* CG behind the front axle: 59 % of the weight on the front */
    c->r = 0.316;  /* 205/55 R16 */
    c->J[0] = c->J[1] = 1.2;
    c->J[2] = c->J[3] = 0.9;
    /* 8000 N m at 150 bar on four wheels, 70 % front (sedan-1600.yaml brakes) */
    c->pmax = 150e5;
    c->gain[0] = c->gain[1] = 0.35 * 8000.0 / c->pmax;
    c->gain[2] = c->gain[3] = 0.15 * 8000.0 / c->pmax;
    c->T = 0.03;         /* wheel-brake lag */
    c->g_build = 1000e5; /* the hydraulic unit's gradients (brakes.build_rate, dump_rate) */
    c->g_dump = 2000e5;
    for (int i = 0; i < 4; i++) {
        c->before[i] = c->after[i] = (i % 2 == 0) ? left : right;
        c->w[i] = v0 / c->r;
    }
    c->x_step = 1e9;
    c->v = v0;
}

static double qc_hydraulic(const qc *c, int mode, double p, double pm, double req)
{
    double a = QC_DT / (c->T + QC_DT);
    switch (mode) {
    case VD_CTL_BUILD:
        return p + fmin(a * (pm - p), c->g_build * QC_DT);
    case VD_CTL_HOLD:
        return p;
    case VD_CTL_DUMP:
        return fmax(0.0, p - c->g_dump * QC_DT);
    case VD_CTL_PRESSURE:
        return p + a * (fmin(req, c->pmax) - p);
    default:
        return p + a * (pm - p);
    }
}

/* The drive torque at the front axle through an open differential (each
 * side half of it): c->drive at full throttle, cut by the engine's rev
 * limiter between 5500 and 6000 rpm of an engine turning 10 times the
 * driven wheels' mean speed (first gear of the sedan's class). */
static double qc_drive(const qc *c)
{
    double rpm = 10.0 * 0.5 * (c->w[0] + c->w[1]) * 60.0 / (2.0 * 3.14159265358979);
    double f = (6000.0 - rpm) / 500.0;
    return c->drive * (f < 0.0 ? 0.0 : f > 1.0 ? 1.0 : f);
}

/* one Euler step of the car at pedal [0, 1] */
static void qc_step(qc *c, double pedal)
{
    double pm = pedal * c->pmax, fsum = 0.0;
    double dfz = c->m * c->ax * c->h / c->L / 2.0; /* braking (ax < 0) loads the front */
    for (int i = 0; i < 4; i++) {
        double fz = i < 2 ? c->m * QC_G * (c->L - c->lf) / c->L / 2.0 - dfz
                          : c->m * QC_G * c->lf / c->L / 2.0 + dfz;
        const qc_surf *s = c->x < c->x_step ? c->before[i] : c->after[i];
        double slip = (c->v - c->w[i] * c->r) / fmax(c->v, 3.0); /* + braking */
        double fx = -copysign(qc_mu(s, slip) * fz, slip);
        c->p[i] = qc_hydraulic(c, c->act.wheel_mode[i], c->p[i], pm, c->act.wheel_pressure[i]);
        double td = i < 2 ? 0.5 * qc_drive(c) * (1.0 - c->act.engine_torque_reduction) : 0.0;
        double wn = c->w[i] + QC_DT * (td - fx * c->r - c->gain[i] * c->p[i]) / c->J[i];
        c->w[i] = wn < 0.0 ? 0.0 : wn; /* a stopped wheel stays locked */
        fsum += fx;
    }
    c->ax = fsum / c->m;
    c->x += c->v * QC_DT;
    c->v = fmax(0.0, c->v + c->ax * QC_DT);
    c->t += QC_DT;
}

static void qc_bus(const qc *c, vd_ctl_sensors *b, double pedal, double throttle)
{
    memset(b, 0, sizeof *b);
    b->t = c->t;
    for (int i = 0; i < 4; i++) {
        b->wheel_speed[i] = c->w[i];
        b->wheel_pressure[i] = c->p[i];
        b->wheel_slip[i] = NAN;
    }
    b->ax = c->ax;
    b->master_pressure = pedal * c->pmax;
    b->brake_pedal = pedal;
    b->throttle = throttle;
    b->gear = 1;
    b->ground_speed = NAN;
    b->sideslip = NAN;
}

static void qc_car_data(const qc *c, vd_ctl_vehicle *car, double period)
{
    memset(car, 0, sizeof *car);
    car->mass = c->m;
    car->wheelbase = c->L;
    car->cg_to_front = c->lf;
    car->cg_height = c->h;
    car->max_pressure = c->pmax;
    for (int i = 0; i < 4; i++) {
        car->rolling_radius[i] = c->r;
        car->brake_gain[i] = c->gain[i];
        car->wheel_inertia[i] = c->J[i];
        car->driven[i] = i < 2;
    }
    car->step = QC_DT;
    car->period = period;
}

static void *qc_make(const vd_ctl_plugin *pl, const qc *c, double period, const double *over)
{
    double param[32];
    int n = 0;
    for (; pl->params[n].name; n++)
        param[n] = over && !isnan(over[n]) ? over[n] : pl->params[n].value;
    vd_ctl_vehicle car;
    qc_car_data(c, &car, period);
    char err[200];
    return pl->init(&car, param, err, sizeof err);
}

/* one controller call; every output must be finite and in range */
static void qc_call(qc *c, const vd_ctl_plugin *pl, void *self, double pedal, double throttle)
{
    vd_ctl_sensors b;
    qc_bus(c, &b, pedal, throttle);
    char err[200];
    c->act.active = 0;
    CHECK(pl->step(self, &b, &c->act, err, sizeof err) == 0);
    for (int i = 0; i < 4; i++) {
        CHECK(c->act.wheel_mode[i] >= 0 && c->act.wheel_mode[i] < VD_CTL_NMODES);
        CHECK(isfinite(c->act.wheel_pressure[i]));
    }
    CHECK(c->act.engine_torque_reduction >= 0.0 && c->act.engine_torque_reduction <= 1.0);
}

/* what a braking step adds to the run's record (true slip from the true speed) */
static void qc_record(qc *c, const int prev[4])
{
    int ctl = (c->act.active & VD_CTL_ACTIVE_ABS) && c->v > 3.0;
    if (ctl)
        c->ctl_time += QC_DT;
    for (int i = 0; i < 4; i++) {
        if (c->act.wheel_mode[i] == VD_CTL_DUMP && prev[i] != VD_CTL_DUMP)
            c->dumps[i]++;
        if (ctl)
            c->slip_sum[i] += (c->v - c->w[i] * c->r) / c->v * QC_DT;
    }
    if (c->v > 3.0 && (c->w[0] == 0.0 || c->w[1] == 0.0 || c->w[2] == 0.0 || c->w[3] == 0.0))
        c->locked_steps++;
    if (c->v > 3.0 && c->t > 0.2)
        for (int i = 0; i < 4; i++)
            if ((c->v - c->w[i] * c->r) / c->v > 0.5)
                c->deep_steps++;
}

/* full braking (pedal ramp 0.2 s, as scenarios/braking-100-0-abs.yaml) to a
 * stop, with the controller pl at period (NULL: none); the distance [m] */
static double qc_brake(qc *c, const vd_ctl_plugin *pl, double period, const double *over)
{
    void *self = pl ? qc_make(pl, c, period, over) : NULL;
    long every = lround(period / QC_DT);
    for (long k = 0; c->v > 0.0 && c->t < 30.0; k++) {
        double pedal = fmin(1.0, c->t / 0.2);
        int prev[4];
        memcpy(prev, c->act.wheel_mode, sizeof prev);
        if (self && k % every == 0)
            qc_call(c, pl, self, pedal, 0.0);
        qc_record(c, prev);
        if (getenv("QC_TRACE") && k % 10 == 0)
            printf("T %.4f %.3f %.3f %.3f %d %.1f %d %.1f\n", c->t, c->v, c->w[0] * c->r,
                   c->w[2] * c->r, c->act.wheel_mode[0], c->p[0] / 1e5, c->act.wheel_mode[2],
                   c->p[2] / 1e5);
        qc_step(c, pedal);
        double d = c->p[0] - c->p[1];
        if (c->t < 1.0 && fabs(d) > c->p_diff_max_early)
            c->p_diff_max_early = fabs(d);
    }
    if (self && pl->fini)
        pl->fini(self);
    return c->x;
}

static void qc_report_abs(const qc *c, const char *what, double d, double d_locked)
{
    vd_test_report("%s: %.2f m (locked %.2f m, ratio %.3f); control %.2f s; slip > 0.5 for "
                   "%.3f s, locked for %.3f s",
                   what, d, d_locked, d / d_locked, c->ctl_time, c->deep_steps * QC_DT,
                   c->locked_steps * QC_DT);
    for (int i = 0; i < 4; i++)
        vd_test_report("  wheel %d: %d dumps (%.1f Hz), mean slip %.3f", i, c->dumps[i],
                       c->dumps[i] / c->ctl_time, c->slip_sum[i] / c->ctl_time);
}

/* dry asphalt from 100 km/h: the ABS stops >= 10 % shorter than the locked
 * wheels, cycles at a few Hz (production ABS: 5-12 cycles per second on
 * asphalt, BMW ASC5 description; the bound 2-15 Hz), never locks a wheel
 * above 3 m/s, and holds a mean slip near the curve's peak s* = 0.170
 * (bound 0.08-0.25: a valve cycle spans its slip from below to past the
 * peak, and the curve is within 3 % of its peak over that band). No
 * controller beats mu* g: the distance is at least v0^2 / (2 mu* g). */
static void qc_dry(double period)
{
    const double v0 = 100.0 / 3.6;
    qc c;
    qc_init(&c, v0, &QC_DRY, &QC_DRY);
    double d_locked = qc_brake(&c, NULL, period, NULL);
    qc_init(&c, v0, &QC_DRY, &QC_DRY);
    double d = qc_brake(&c, &vd_ctl_abs, period, NULL);
    qc_report_abs(&c, period < 2e-3 ? "dry, period 1 ms" : "dry, period 5 ms", d, d_locked);
    double mu_pk = qc_mu(&QC_DRY, qc_peak_slip(&QC_DRY));
    CHECK(d <= 0.9 * d_locked);
    CHECK(d >= v0 * v0 / (2.0 * mu_pk * QC_G));
    CHECK(c.locked_steps == 0);
    for (int i = 0; i < 4; i++) {
        double f = c.dumps[i] / c.ctl_time, s = c.slip_sum[i] / c.ctl_time;
        CHECK_MSG(f >= 2.0 && f <= 15.0, "wheel %d cycles at %.1f Hz", i, f);
        CHECK_MSG(s >= 0.08 && s <= 0.25, "wheel %d mean slip %.3f", i, s);
    }
}

TEST(ctl_abs_valve_dry)
{
    /* the test car itself: locked, it brakes at exactly mu(1) g (sum Fz = m g) */
    qc c;
    qc_init(&c, 20.0, &QC_DRY, &QC_DRY);
    for (int k = 0; k < 20000; k++)
        qc_step(&c, 1.0);
    CHECK_REL(-c.ax, qc_mu(&QC_DRY, 1.0) * QC_G, 1e-9);
    CHECK_NEAR(qc_peak_slip(&QC_DRY), 0.170, 0.001);
    qc_dry(1e-3);
    qc_dry(5e-3);
}

/* wet asphalt and snow: no locked wheel above 3 m/s, shorter than locked */
TEST(ctl_abs_valve_wet_snow)
{
    const qc_surf *surf[2] = {&QC_WET, &QC_SNOW};
    for (int k = 0; k < 2; k++) {
        qc c;
        qc_init(&c, 100.0 / 3.6, surf[k], surf[k]);
        double d_locked = qc_brake(&c, NULL, 1e-3, NULL);
        qc_init(&c, 100.0 / 3.6, surf[k], surf[k]);
        double d = qc_brake(&c, &vd_ctl_abs, 1e-3, NULL);
        qc_report_abs(&c, k ? "snow" : "wet", d, d_locked);
        CHECK(c.locked_steps == 0);
        CHECK(d < d_locked);
    }
}

/* a mu step 20 m into the stop (the road's friction zone of the scenarios):
 * high -> low, no wheel locks after the step and the stop is <= 0.95 of
 * the locked one on the same road; low -> high, the ABS takes up the new
 * friction: the mean deceleration from 0.5 s after the step (the +A build
 * and the pulsed build take a few cycles) down to 5 m/s reaches 85 % of the
 * dry peak mu* g (the dry stop above averages ~90 % of it) */
TEST(ctl_abs_valve_mu_step)
{
    const qc_surf *from[2] = {&QC_DRY, &QC_SNOW}, *to[2] = {&QC_SNOW, &QC_DRY};
    for (int k = 0; k < 2; k++) {
        double d[2];
        qc c;
        for (int on = 0; on < 2; on++) {
            qc_init(&c, 100.0 / 3.6, from[k], from[k]);
            c.x_step = 20.0;
            for (int i = 0; i < 4; i++)
                c.after[i] = to[k];
            d[on] = qc_brake(&c, on ? &vd_ctl_abs : NULL, 1e-3, NULL);
        }
        qc_report_abs(&c, k ? "mu step snow -> dry" : "mu step dry -> snow", d[1], d[0]);
        /* at the step to snow the wheels, braked at the dry limit, stop within
         * the dump's ~50 ms (110 bar at 2000 bar/s): a short lock is
         * physical, a lasting one is not (ECE R13-H Annex 6: no lock above
         * 15 km/h except short instants; here 0.1 s in all) */
        CHECK(c.locked_steps * QC_DT <= 0.1);
        CHECK(d[1] <= 0.95 * d[0]);
    }
    /* low -> high: the deceleration after the step */
    qc c;
    qc_init(&c, 100.0 / 3.6, &QC_SNOW, &QC_SNOW);
    c.x_step = 20.0;
    for (int i = 0; i < 4; i++)
        c.after[i] = &QC_DRY;
    void *self = qc_make(&vd_ctl_abs, &c, 1e-3, NULL);
    double t_step = -1.0, v_a = 0.0, t_a = 0.0;
    for (long k = 0; c.v > 5.0; k++) {
        if (k % 10 == 0)
            qc_call(&c, &vd_ctl_abs, self, fmin(1.0, c.t / 0.2), 0.0);
        qc_step(&c, fmin(1.0, c.t / 0.2));
        if (t_step < 0.0 && c.x >= 20.0)
            t_step = c.t;
        if (t_step > 0.0 && t_a == 0.0 && c.t >= t_step + 0.5) {
            t_a = c.t;
            v_a = c.v;
        }
    }
    vd_ctl_abs.fini(self);
    double dec = (v_a - c.v) / (c.t - t_a), mu_pk = qc_mu(&QC_DRY, qc_peak_slip(&QC_DRY));
    vd_test_report("snow -> dry: %.2f m/s^2 after the step (mu* g = %.2f)", dec, mu_pk * QC_G);
    CHECK(dec >= 0.85 * mu_pk * QC_G);
}

/* split mu (dry left, snow right): select-low holds both rear pressures
 * equal (the rear left on dry is braked as little as the rear right on
 * snow), and the yaw-moment build-up delay keeps the front pressure
 * difference growing at most at yaw_delta0 + yaw_rate t above the snow
 * wheel's lock pressure: in the first second of control it stays below
 * 30 + 0 + 20 = 50 bar, bound 60 (snow front wheel locks at < 30 bar: mu* Fz r /
 * gain = 0.19 * 5.5 kN * 0.316 m / 18.7 N m/bar = 18 bar), while without
 * the delay (yaw_rate and yaw_delta0 at their maxima) the dry front wheel
 * takes the ~110 bar it can carry (1.17 * 5.5 kN * 0.316 / 18.7 = 109). */
TEST(ctl_abs_valve_split_mu)
{
    double no_gma[32];
    for (int k = 0; k < 32; k++)
        no_gma[k] = NAN;
    for (int k = 0; vd_ctl_abs.params[k].name; k++)
        if (!strcmp(vd_ctl_abs.params[k].name, "yaw_rate") ||
            !strcmp(vd_ctl_abs.params[k].name, "yaw_delta0"))
            no_gma[k] = vd_ctl_abs.params[k].max;
    double diff[2];
    for (int g = 0; g < 2; g++) {
        qc c;
        qc_init(&c, 100.0 / 3.6, &QC_DRY, &QC_SNOW);
        void *self = qc_make(&vd_ctl_abs, &c, 1e-3, g ? no_gma : NULL);
        double rear = 0.0;
        diff[g] = 0.0;
        for (long k = 0; c.v > 0.0 && c.t < 30.0; k++) {
            double pedal = fmin(1.0, c.t / 0.2);
            if (k % 10 == 0)
                qc_call(&c, &vd_ctl_abs, self, pedal, 0.0);
            qc_step(&c, pedal);
            rear = fmax(rear, fabs(c.p[2] - c.p[3]));
            if (c.t < 1.0)
                diff[g] = fmax(diff[g], c.p[0] - c.p[1]);
        }
        vd_ctl_abs.fini(self);
        vd_test_report("%s: front difference in the first 1 s at most %.1f bar, rear %.3g bar; "
                       "stop %.1f m",
                       g ? "no delay" : "yaw-moment delay", diff[g] / 1e5, rear / 1e5, c.x);
        CHECK(rear <= 1.0); /* Pa: round-off of the same modes */
    }
    CHECK(diff[0] <= 60e5);
    CHECK(diff[1] >= 80e5);
}

/* Full-throttle launch from 5 m/s for 5 s, front-wheel drive, 2000 N m at
 * the axle (a 200 N m engine in first gear, ~10:1 overall: the sedan's
 * class) up to the rev limiter (qc_drive), TCS at 10 ms or none. The speed gained and the driven wheels'
 * mean drive slip over the last 4 s. */
static double qc_launch(qc *c, int tcs, double *slip_mean, double *slip_diff)
{
    void *self = tcs ? qc_make(&vd_ctl_tcs, c, 1e-2, NULL) : NULL;
    double v0 = c->v, sum = 0.0, dsum = 0.0, n = 0.0;
    c->drive = 2000.0;
    for (long k = 0; c->t < 5.0; k++) {
        if (self && k % 100 == 0)
            qc_call(c, &vd_ctl_tcs, self, 0.0, 1.0);
        qc_step(c, 0.0);
        if (c->t >= 1.0) {
            double s0 = (c->w[0] * c->r - c->v) / c->v, s1 = (c->w[1] * c->r - c->v) / c->v;
            sum += 0.5 * (s0 + s1);
            dsum += fabs(s0 - s1);
            n += 1.0;
        }
    }
    if (self)
        vd_ctl_tcs.fini(self);
    *slip_mean = sum / n;
    *slip_diff = dsum / n;
    return c->v - v0;
}

/* TCS on snow (both sides) and on split mu (left dry, right snow):
 *  - snow: the engine loop holds the mean drive slip at its 0.10 target
 *    (bound 0.05-0.15: a PI on a 10 ms loop against the wheel's spin-up
 *    time constant of ~20 ms); the car gains at least as much speed as with
 *    the wheels spinning (Burckhardt's snow curve falls from its peak
 *    mu 0.19 at s 0.06 to 0.13 when sliding);
 *  - split mu: the brake loop holds the difference of the two drive slips
 *    near its 0.05 threshold (bound 0.15) and the car gains >= 1.5 times
 *    the speed: the open differential passes the braked wheel's torque to
 *    the dry wheel (without, the snow wheel spins the engine into its
 *    limiter and each side gets the snow wheel's ~0.13 Fz r). */
TEST(ctl_tcs_launch)
{
    const qc_surf *right[2] = {&QC_SNOW, &QC_SNOW}, *left[2] = {&QC_SNOW, &QC_DRY};
    for (int k = 0; k < 2; k++) {
        double dv[2], sm[2], sd[2];
        for (int on = 0; on < 2; on++) {
            qc c;
            qc_init(&c, 5.0, left[k], right[k]);
            dv[on] = qc_launch(&c, on, &sm[on], &sd[on]);
        }
        vd_test_report("%s: TCS off +%.2f m/s (mean drive slip %.3f, difference %.3f); on "
                       "+%.2f m/s (slip %.3f, difference %.3f)",
                       k ? "split mu" : "snow", dv[0], sm[0], sd[0], dv[1], sm[1], sd[1]);
        if (k == 0) {
            CHECK(sm[1] >= 0.05 && sm[1] <= 0.15);
            CHECK(dv[1] >= dv[0]);
        } else {
            CHECK(sd[1] <= 0.15);
            CHECK(dv[1] >= 1.5 * dv[0]);
        }
    }
}

/* The TCS called for 1 s at 10 ms on a car whose wheels turn at
 * ground speeds v[4] [m/s] (FL, FR, RL, RR), the yaw rate on the bus
 * yaw_rate, throttle 0.3; the number of calls and wheels it intervened on
 * (a wheel not left to the driver, or a torque reduction). */
static int tcs_interventions(const double v[4], double yaw_rate)
{
    qc c;
    qc_init(&c, 15.0, &QC_DRY, &QC_DRY);
    double param[32];
    int n = 0;
    for (; vd_ctl_tcs.params[n].name; n++)
        param[n] = vd_ctl_tcs.params[n].value;
    vd_ctl_vehicle car;
    qc_car_data(&c, &car, 1e-2);
    car.track[0] = car.track[1] = 1.54; /* vehicles/sedan-1600.yaml */
    char err[200];
    void *self = vd_ctl_tcs.init(&car, param, err, sizeof err);
    CHECK(self != NULL);
    if (!self)
        return -1;
    int hits = 0;
    for (int k = 0; k <= 100; k++) {
        c.t = 0.01 * k;
        for (int i = 0; i < 4; i++)
            c.w[i] = v[i] / c.r;
        vd_ctl_sensors b;
        qc_bus(&c, &b, 0.0, 0.3);
        b.yaw_rate = yaw_rate;
        memset(&c.act, 0, sizeof c.act);
        CHECK(vd_ctl_tcs.step(self, &b, &c.act, err, sizeof err) == 0);
        for (int i = 0; i < 4; i++)
            hits += c.act.wheel_mode[i] != VD_CTL_DRIVER;
        hits += c.act.engine_torque_reduction > 0.0;
    }
    vd_ctl_tcs.fini(self);
    return hits;
}

/* In a steady left turn of 10 m radius at 8 m/s (0.8 rad/s, 6.4 m/s^2),
 * the wheels rolling freely, each wheel runs at u - r y_i (y_i = +-t/2,
 * + left): the outer front wheel is 0.8 * 0.77 / 8 = 0.077 above the car
 * and 0.154 above the inner wheel, both past the brake loop's 0.05. That
 * is not spin: with the yaw rate on the bus the TCS leaves every wheel to
 * the driver and the engine alone; the same wheel speeds with the yaw rate
 * read as 0 (a TCS that does not compensate for the turn) brake the outer
 * front wheel. */
TEST(ctl_tcs_turn_is_not_spin)
{
    const double r = 0.8, u = 8.0, y = 0.77;
    const double v[4] = {u - r * y, u + r * y, u - r * y, u + r * y};
    int with = tcs_interventions(v, r), without = tcs_interventions(v, 0.0);
    vd_test_report("steady turn, 0.8 rad/s at 8 m/s: %d interventions with the yaw rate, %d "
                   "without (of 101 calls)",
                   with, without);
    CHECK(with == 0);
    CHECK(without > 0);
}

/* A driven wheel another controller brakes (the ESC: FL 10 % slower than
 * the car) leaves the other driven wheel 0.1 faster than it, but that
 * wheel rolls at the car's speed and does not spin: the TCS must not brake
 * it (that would turn the ESC's one-sided moment into symmetric braking).
 * The same 0.1 difference with FR spinning 0.1 above the car is spin. */
TEST(ctl_tcs_braked_neighbour_is_not_spin)
{
    const double braked[4] = {13.5, 15.0, 15.0, 15.0}, spin[4] = {15.0, 16.5, 15.0, 15.0};
    int b = tcs_interventions(braked, 0.0), sp = tcs_interventions(spin, 0.0);
    vd_test_report("FL braked 10 %%: %d interventions; FR spinning 10 %%: %d", b, sp);
    CHECK(b == 0);
    CHECK(sp > 0);
}
