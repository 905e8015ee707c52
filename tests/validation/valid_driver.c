/* vdtest — the VEDYNA driver on its own (issue 3, "What must hold"):
 *  valid_driver_offset_step         lateral offset step on a straight road: the
 *                                   measured error dynamics against the design;
 *  valid_driver_curve_steady_state  clothoid-entered R = 100 m arc: steady-state
 *                                   offset error below 5 cm;
 *  valid_driver_limits              steering-wheel rate limit and transport delay.
 *
 * The closed loop is the one the maneuvers run (src/maneuver/maneuver.c):
 * each step the total-vehicle CG is projected on the road (vd_road_project
 * of vd_model_cg), the driver computes the inputs for the next step from the
 * model's current state, the model advances by dt. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../test.h"
#include "valid_util.h"
#include "vdtest/driver.h"

#define DRV_DT 1e-3
#define DRV_NMAX 40000 /* recorded steps per run (40 s at 1 ms) */

/* ---- the closed loop ------------------------------------------------------------ */

typedef struct drv_rec {
    int n;
    double t[DRV_NMAX];    /* time [s] */
    double s[DRV_NMAX];    /* CG station [m] */
    double off[DRV_NMAX];  /* CG offset [m] */
    double doff[DRV_NMAX]; /* its rate (driver diagnostic) [m/s] */
    double ay[DRV_NMAX];   /* body lateral acceleration of the CG [m/s^2] */
    double u[DRV_NMAX];    /* forward speed [m/s] */
    double stw[DRV_NMAX];  /* steering-wheel command sent to the model [rad] */
    double thr[DRV_NMAX], brk[DRV_NMAX];
    double stw_int[DRV_NMAX]; /* the driver's command before the delay line [rad] */
} drv_rec;

/* A set-point offset that steps from 0 to r_step at t_step (dr = ddr = 0). */
typedef struct drv_case {
    double v;       /* initial speed = speed set point [m/s] */
    double r_step;  /* [m] */
    double t_step;  /* [s] */
    double t_end;   /* [s] */
    double s_end;   /* stop when the CG station passes this [m] (0: no limit) */
} drv_case;

/* Run the closed loop; record every step (state before the step, the command
 * computed from it). Returns 0, or -1 when the model failed. */
static int drv_run(const vd_vehicle_params *p, const vd_road *road, const vd_driver_params *dp,
                   const drv_case *c, drv_rec *rec)
{
    static vd_model m;
    static vd_driver_state ds;
    vd_error err;
    double x0, y0, h0, k0;
    vd_road_point(road, 0.0, 0.0, &x0, &y0, &h0, &k0);
    if (vd_model_init(&m, p, road, x0, y0, h0, c->v, &err) != VD_OK) {
        vd_test_fail(__FILE__, __LINE__, "vd_model_init: %s", err.msg);
        return -1;
    }
    vd_driver_init(dp, DRV_DT, &ds);
    vd_vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.abs_enabled = p->abs.enabled;
    int hint = 0, N = (int)lround(c->t_end / DRV_DT);
    if (N > DRV_NMAX)
        N = DRV_NMAX;
    rec->n = 0;
    for (int k = 0; k < N; k++) {
        double t = k * DRV_DT, cg[3], s, off;
        vd_model_cg(&m, cg);
        vd_road_project(road, cg[0], cg[1], &hint, &s, &off);
        if (c->s_end > 0.0 && s > c->s_end)
            break;
        vd_driver_target tg;
        memset(&tg, 0, sizeof tg);
        tg.s = s;
        tg.off = off;
        tg.r = t >= c->t_step - 0.5 * DRV_DT ? c->r_step : 0.0;
        tg.v = c->v;
        tg.control_speed = 1;
        vd_driver_step(dp, road, &m, &tg, DRV_DT, &ds, &in);
        rec->t[k] = t;
        rec->s[k] = s;
        rec->off[k] = off;
        rec->doff[k] = ds.dr;
        rec->ay[k] = m.out.acc_body[1];
        rec->u[k] = m.s.vel[0];
        rec->stw[k] = in.stw_angle;
        rec->thr[k] = in.throttle;
        rec->brk[k] = in.brake_pedal;
        rec->stw_int[k] = ds.stw;
        rec->n = k + 1;
        if (vd_model_step(&m, &in, DRV_DT, &err) != VD_OK) {
            vd_test_fail(__FILE__, __LINE__, "vd_model_step at t = %.3f s: %s", t, err.msg);
            return -1;
        }
    }
    return 0;
}

static void drv_defaults(vd_driver_params *dp)
{
    static vd_scenario sc;
    vd_scenario_defaults(&sc);
    *dp = sc.driver;
    dp->mode = VD_DRIVER_VEDYNA;
}

/* ---- second-order step response and its fit -------------------------------------- */

/* The error e = r_d - r of e'' + 2 z w e' + w^2 e = 0 from e(0) = e0,
 * e'(0) = de0: e^{-z w t} (e0 C(t) + (de0 + z w e0) S(t)), with C, S = cos,
 * sin(w_d t)/w_d (z < 1), 1, t (z = 1), cosh, sinh(g t)/g (z > 1). */
static double err2(double w, double z, double e0, double de0, double t)
{
    double sg = z * w, d = 1.0 - z * z, b = de0 + sg * e0, C, S;
    if (fabs(d) < 1e-9) {
        C = 1.0;
        S = t;
    } else if (d > 0.0) {
        double wd = w * sqrt(d);
        C = cos(wd * t);
        S = sin(wd * t) / wd;
    } else {
        double g = w * sqrt(-d);
        C = cosh(g * t);
        S = sinh(g * t) / g;
    }
    return exp(-sg * t) * (e0 * C + b * S);
}

/* Least-squares fit of (w, z) of the designed error dynamics to a measured
 * offset r(t) (t from the step, set point R, measured initial state): a
 * 21 x 21 grid around the guess, refined eight times (robust, no
 * derivatives; the sum of squares has one minimum in this box). Returns the
 * rms residual [m]. */
static double fit2(const double *t, const double *r, int n, double R, double e0, double de0,
                   double w_g, double z_g, double *w_fit, double *z_fit)
{
    double wc = w_g, zc = z_g, hw = 0.5 * w_g, hz = 0.5 * z_g, best = 1e300;
    for (int it = 0; it < 8; it++) {
        double bw = wc, bz = zc;
        for (int i = -10; i <= 10; i++)
            for (int j = -10; j <= 10; j++) {
                double w = wc + hw * i / 10.0, z = zc + hz * j / 10.0, ss = 0.0;
                if (w <= 0.0 || z <= 0.0)
                    continue;
                for (int k = 0; k < n; k++) {
                    double d = r[k] - (R - err2(w, z, e0, de0, t[k]));
                    ss += d * d;
                }
                if (ss < best) {
                    best = ss;
                    bw = w;
                    bz = z;
                }
            }
        wc = bw;
        zc = bz;
        hw *= 0.2;
        hz *= 0.2;
    }
    *w_fit = wc;
    *z_fit = zc;
    return sqrt(best / n);
}

/* x with 1 - (1 + x) e^{-x} = 1/2 (critically damped 50 % rise: 1.678). */
static double x50_critical(void)
{
    double x = 1.7;
    for (int i = 0; i < 30; i++)
        x -= (1.0 - (1.0 + x) * exp(-x) - 0.5) / (x * exp(-x));
    return x;
}

/* ---- 1. offset step on a straight road ------------------------------------------ */

typedef struct step_fig {
    double w_fit, z_fit, rms;   /* least-squares fit */
    double w_ext, z_ext;        /* from the extrema (z < 1) or t50 (z = 1; z_ext = NAN) */
    double overshoot;           /* (peak - R)/(R - r0) */
    double r0, dr0, ay_max;     /* start offset, its rate, max |a_y| */
    double du_max;              /* max |u - v| [m/s] */
} step_fig;

static int step_case(const vd_vehicle_params *p, double v, double w, double z, double kyaw,
                     step_fig *f)
{
    static drv_rec rec;
    vd_road_params rp;
    vd_road road;
    valid_flat_road(&rp, &road, 1.0);
    vd_driver_params dp;
    drv_defaults(&dp);
    dp.omega_lat = w;
    dp.zeta_lat = z;
    dp.yaw_damping = kyaw;
    dp.delay = 0.0;
    dp.max_stw_rate = 1e5 / VDEG; /* no rate limit: the linear law alone */
    dp.max_pedal_rate = 1e3;
    const double R = 0.5, t_step = 1.5, T_fit = 12.0 / w;
    drv_case c = {v, R, t_step, t_step + T_fit + 0.01, 0.0};
    if (drv_run(p, &road, &dp, &c, &rec) != 0)
        return -1;
    int k0 = (int)lround(t_step / DRV_DT);
    if (rec.n <= k0 + 10)
        return -1;
    /* samples every 10 ms from the step */
    static double ts[4096], rs[4096];
    int n = 0;
    for (int k = k0; k < rec.n && n < 4096; k += 10) {
        ts[n] = rec.t[k] - rec.t[k0];
        rs[n] = rec.off[k];
        n++;
    }
    memset(f, 0, sizeof *f);
    f->r0 = rec.off[k0];
    f->dr0 = rec.doff[k0];
    for (int k = k0; k < rec.n; k++) {
        f->ay_max = fmax(f->ay_max, fabs(rec.ay[k]));
        f->du_max = fmax(f->du_max, fabs(rec.u[k] - v));
    }
    f->rms = fit2(ts, rs, n, R, R - f->r0, -f->dr0, w, z, &f->w_fit, &f->z_fit);
    /* the extrema: first maximum, the minimum after it */
    int kp = k0, kt;
    for (int k = k0; k < rec.n; k++)
        if (rec.off[k] > rec.off[kp])
            kp = k;
        else if (rec.off[k] < rec.off[kp] - 1e-4)
            break;
    kt = kp;
    for (int k = kp; k < rec.n; k++)
        if (rec.off[k] < rec.off[kt])
            kt = k;
        else if (rec.off[k] > rec.off[kt] + 1e-4)
            break;
    f->overshoot = (rec.off[kp] - R) / (R - f->r0);
    if (z < 1.0) {
        /* half a damped period between the extrema; logarithmic decrement
         * over it: ln(a1/a2) = pi z / sqrt(1 - z^2) */
        double wd = VPI / (rec.t[kt] - rec.t[kp]);
        double a1 = rec.off[kp] - R, a2 = R - rec.off[kt];
        double dl = log(a1 / a2);
        f->z_ext = dl / sqrt(VPI * VPI + dl * dl);
        f->w_ext = wd / sqrt(1.0 - f->z_ext * f->z_ext);
    } else {
        double y50 = f->r0 + 0.5 * (R - f->r0), t50 = NAN;
        for (int k = k0 + 1; k < rec.n; k++)
            if (rec.off[k] >= y50) {
                double a = (y50 - rec.off[k - 1]) / (rec.off[k] - rec.off[k - 1]);
                t50 = rec.t[k - 1] + a * DRV_DT - rec.t[k0];
                break;
            }
        f->w_ext = x50_critical() / t50;
        f->z_ext = NAN;
    }
    return 0;
}

/* Theory. On a straight road (kappa = 0) the driver asks for the normal
 * acceleration r''* = 2 z w (r_d' - r') + w^2 (r_d - r) (r_d' = r_d'' = 0 for
 * a pure step of the set point), takes it into body axes, and asks the front
 * axle for F_yf = (m a_y* - F_yr)/cos(delta) plus the yaw-damping force
 * k_psi I_z/a (r_ref - psi') (r_ref = 0 here). If the tires delivered that
 * force at once, m r'' = m r''* exactly (the rear force is measured, not
 * modelled): the offset obeys e'' + 2 z w e' + w^2 e = 0, e = r_d - r — the
 * designed error dynamics, whatever the speed. From the settled start the
 * step response is the textbook one: overshoot exp(-pi z/sqrt(1 - z^2)),
 * damped period 2 pi/(w sqrt(1 - z^2)) (z < 1); critically damped
 * 1 - (1 + w t) e^{-w t}, 50 % at w t50 = 1.678.
 * What makes the measured differ:
 *  - the yaw-damping term: its front force -k_psi I_z/a psi' is not part of
 *    the lateral law. With psi' ~ r''/u (heading follows the path, small
 *    sideslip change), m r'' (1 + c) = m r''*, c = k_psi I_z/(a m u): w and z
 *    both scale by ~1/sqrt(1 + c) — 0.89 at 80 km/h, 0.85 at 50 km/h for
 *    k_psi = 4 (sedan) — more than the 10 % budget; the position loop does
 *    not "correct" it, it is a loop-gain change. So the designed-dynamics
 *    check runs with yaw_damping = 0 (the yaw mode's own damping at these
 *    speeds, ~0.35 at 80 km/h and more at 50, is enough in the linear
 *    range) and the default k_psi = 4 is reported against the 1/sqrt(1 + c)
 *    prediction.
 *  - lags the inversion does not see: the steering actuator (rack time
 *    constant 20 ms), the column compliance, the tires' lateral relaxation
 *    (contact deflection state); together some 30-50 ms, small against
 *    1/w = 0.3-0.5 s: a few % on w and z;
 *  - the inversion uses the pure-slip characteristic at the present loads;
 *    combined slip (drive force), roll and load transfer make the delivered
 *    force differ slightly (second order at these a_y).
 * Linear range: the step asks for w^2 * 0.5 m at once: 2 m/s^2 (0.2 g) for
 * w = 2, 4.5 m/s^2 (0.46 g) for w = 3 — the driver inverts the tire
 * characteristic, so it is the lags and the rear axle that see the level.
 * Tolerance 10 % (the issue's), on the least-squares fit of the analytic
 * step response (measured initial offset and rate) over 12/w seconds; the
 * extrema (z = 0.5: logarithmic decrement + half period) and the 50 % rise
 * time (z = 1) are independent estimates and get the same bound (z from the
 * decrement of one half period is sensitive to 1 mm of error: reported,
 * checked at 15 %). */
TEST(valid_driver_offset_step)
{
    static const struct {
        double w, z;
    } des[2] = {{2.0, 0.5}, {3.0, 1.0}};
    static const double speeds[2] = {80.0 / 3.6, 50.0 / 3.6};
    for (int vk = 0; vk < VALID_NVEH; vk++) {
        vd_vehicle_params p;
        if (valid_vehicle(vk, &p) != 0)
            continue;
        for (int si = 0; si < 2; si++)
            for (int di = 0; di < 2; di++)
                for (int yk = 0; yk < 2; yk++) {
                    double v = speeds[si], w = des[di].w, z = des[di].z;
                    double kyaw = yk ? 4.0 : 0.0;
                    step_fig f;
                    if (step_case(&p, v, w, z, kyaw, &f) != 0) {
                        vd_test_fail(__FILE__, __LINE__, "%s %.0f km/h: run failed",
                                     valid_vehicle_names[vk], v * 3.6);
                        continue;
                    }
                    double c = kyaw * p.inertia.yaw / (p.cg_to_front_axle * p.mass * v);
                    vd_test_report("%s %3.0f km/h design w %.1f z %.1f yaw_damping %.0f: "
                                   "fit w %.3f (%+.1f %%) z %.3f (%+.1f %%) rms %.1f mm; "
                                   "%s w %.3f (%+.1f %%) z %.3f; overshoot %.2f %% "
                                   "(design %.2f %%); r0 %.1f mm dr0 %.1f mm/s; "
                                   "max|ay| %.2f m/s^2; max|du| %.3f m/s; "
                                   "1/sqrt(1+c) %.3f",
                                   valid_vehicle_names[vk], v * 3.6, w, z, kyaw, f.w_fit,
                                   100.0 * (f.w_fit / w - 1.0), f.z_fit,
                                   100.0 * (f.z_fit / z - 1.0), 1e3 * f.rms,
                                   z < 1.0 ? "extrema" : "t50", f.w_ext,
                                   100.0 * (f.w_ext / w - 1.0), f.z_ext, 100.0 * f.overshoot,
                                   z < 1.0 ? 100.0 * exp(-VPI * z / sqrt(1.0 - z * z)) : 0.0,
                                   1e3 * f.r0, 1e3 * f.dr0, f.ay_max, f.du_max,
                                   1.0 / sqrt(1.0 + c));
                    if (kyaw == 0.0) {
                        CHECK_REL(f.w_fit, w, 0.10);
                        CHECK_REL(f.z_fit, z, 0.10);
                        CHECK_REL(f.w_ext, w, 0.10);
                        if (z < 1.0)
                            CHECK_REL(f.z_ext, z, 0.15);
                    }
                }
    }
}
