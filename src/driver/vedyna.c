/* vdtest — the VEDYNA virtual driver (see include/vdtest/driver.h). */
#include <math.h>
#include <string.h>

#include "vdtest/driver.h"
#include "vdtest/model.h"
#include "vdtest/tire.h"
#include "vdtest/vmath.h"

#define G_ACC 9.80665

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static double uu_signed(double u)
{
    return fabs(u) > 1.0 ? u : (u >= 0 ? 1.0 : -1.0);
}

/* A driver's rate limit, in continuous time over the step: the command
 * moves from prev towards want at the rate until it gets there. Returns
 * its value at the step's end; *mean is its mean over the step, what the
 * step applies (the model's step takes the mean of its inputs: a ramp at
 * the rate limit is its midpoint value, not its end's). */
static double rate_limit(double prev, double want, double rate, double dt, double *mean)
{
    double d = rate * dt, w = want - prev, a = fabs(w);
    double end = prev + clamp(w, -d, d);
    double sg = w >= 0.0 ? 1.0 : -1.0;
    if (a >= d)
        *mean = prev + sg * 0.5 * d;
    else /* reached at t* = a / rate: a (1 - t* / (2 dt)) */
        *mean = prev + sg * a * (1.0 - 0.5 * a / d);
    return end;
}

void vd_driver_init(const vd_driver_params *dp, double dt, vd_driver_state *ds)
{
    memset(ds, 0, sizeof *ds);
    int n = (int)lround(dp->delay / dt);
    ds->n_delay = n < 0 ? 0 : (n > VD_DRIVER_DELAY_MAX ? VD_DRIVER_DELAY_MAX : n);
    long k = lround(dp->sample_time / dt);
    ds->every = k < 1 ? 1 : (k > 1000 ? 1000 : (int)k);
    ds->period = ds->every * dt;
}

/* Engine torque for a wanted shaft force, through gear, final drive,
 * efficiency and the converter's present torque ratio; then the throttle
 * that gives it at the present engine speed. */
static double throttle_for(const vd_model *m, double fx)
{
    const vd_powertrain_params *pt = &m->p->powertrain;
    const vd_gearbox_params *gb = &pt->gearbox;
    int gear = m->s.gear > 0 ? m->s.gear : 1;
    double ratio = gb->ratios[gear - 1] * gb->final_drive;
    double r = m->g.r_static[0];
    double we = m->s.engine_speed;
    double wt = m->out.turbine_speed;
    double sr = we > 1.0 ? clamp(wt / we, 0.0, 1.0) : 0.0;
    double tr = vd_curve_eval(&pt->converter.torque_ratio, sr);
    double te = fx * r / (ratio * gb->efficiency * tr);
    double full = vd_curve_eval(&pt->engine.full_load, we);
    double drag = vd_curve_eval(&pt->engine.drag, we);
    return clamp((te - drag) / (full - drag), 0.0, 1.0);
}

/* The control law, once per sample period T: the wanted steering-wheel
 * angle and (when the driver has the pedals) throttle and brake. */
static void driver_law(const vd_driver_params *dp, const vd_road *road, const vd_model *m,
                       const vd_driver_target *tg, double T, vd_driver_state *ds,
                       const vd_vehicle_inputs *in)
{
    const vd_vehicle_params *p = m->p;
    const vd_vehicle_state *st = &m->s;
    const vd_vehicle_out *o = &m->out;
    /* where the CG is, in the road's track system */
    double s = tg->s, r = tg->off, xr, yr, psi_r, kappa;
    vd_road_point(road, s, 0.0, &xr, &yr, &psi_r, &kappa);
    double psi = st->ang[2], dpsi = psi - psi_r;
    double u = st->vel[0], v = st->vel[1], rr = st->rate[2];
    /* CG velocity in the road frame (planar) */
    double cd, sd;
    vd_sincos(dpsi, &sd, &cd);
    double vt = u * cd - v * sd, vn = u * sd + v * cd;
    double sdot = vt / (1.0 - kappa * r), rdot = vn;
    if (!ds->started) {
        ds->s_d = s;
        ds->started = 1;
    }
    /* lateral: r'' wanted = r_d'' + 2 zeta w (r_d' - r') + w^2 (r_d - r),
     * with r_d a function of the station; normal acceleration adds the road
     * curvature's centripetal part */
    double w = dp->omega_lat, z = dp->zeta_lat;
    double rd_dot = tg->dr * sdot;
    double rd_ddot = tg->ddr * sdot * sdot + tg->dr * o->acc_body[0];
    double an = rd_ddot + 2.0 * z * w * (rd_dot - rdot) + w * w * (tg->r - r) +
                kappa * sdot * sdot * (1.0 - kappa * r);
    /* longitudinal: the set point runs at the speed set point */
    double at = 0.0;
    if (tg->control_speed) {
        ds->s_d += tg->v * T;
        /* a car that cannot keep up does not wind the set point up */
        ds->s_d = clamp(ds->s_d, s - 5.0, s + 5.0);
        double wl = dp->omega_lon, zl = dp->zeta_lon;
        at = tg->dv + 2.0 * zl * wl * (tg->v - sdot) + wl * wl * (ds->s_d - s);
    } else {
        ds->s_d = s;
    }
    /* into body axes */
    double ax = at * cd + an * sd;
    double ay = -at * sd + an * cd;
    double mass = p->mass;
    /* single-track decoupling: the rear axle's side force is what the tires
     * give now; the front must supply the rest */
    double fyr = o->w[VD_RL].fy + o->w[VD_RR].fy;
    double delta0 = st->rack_angle;
    double sd0, cd0;
    vd_sincos(delta0, &sd0, &cd0);
    double fyf = (mass * ay - fyr) / cd0;
    /* The yaw motion is the zero dynamics of CG position control: for a car
     * it is a lightly damped mode (zeta ~ L C_r b / (2 sqrt(L C_r I) u),
     * 0.35 at 80 km/h) that limit handling and the column lag make worse.
     * It shows as a sideslip rate, r - a_y/u: a yaw-rate term towards a_y/u
     * (the yaw rate of a car whose heading follows its path) damps it and
     * vanishes whenever the car's heading follows its CG path, so it does
     * not alter the designed lateral error dynamics. */
    double r_ref = o->acc_body[1] / uu_signed(u);
    fyf += dp->yaw_damping * p->inertia.yaw / m->g.r_wheel[0][0] * (r_ref - rr);
    /* front slip (tan of the slip angle) for that force at the front loads
     * and friction, saturated at the tires' peak */
    double sy = 0.0;
    for (int i = VD_FL; i <= VD_FR; i++)
        sy += 0.5 * vd_tire_lateral_slip_for(&m->g.tire[0], o->w[i].fz, o->w[i].mu, 0.5 * fyf);
    ds->fy_front_wanted = fyf;
    /* road-wheel angle: the front axle's velocity direction plus the slip
     * angle; steering wheel: ratio, and the column wind-up the kingpin
     * moments cause (the driver holds against it) */
    double uu = fabs(u) > 1.0 ? u : (u >= 0 ? 1.0 : -1.0);
    double a_f = m->g.r_wheel[0][0];
    double beta_f = vd_atan2(v + a_f * rr, uu);
    /* the suspension's own steer (toe, roll and compliance steer, K&C) is
     * part of that angle: the rack gives the rest */
    double delta = beta_f + vd_atan2(sy, 1.0) -
                   0.5 * (o->w[VD_FL].kc_steer + o->w[VD_FR].kc_steer);
    double kp = 0.0;
    for (int i = 0; i < 2; i++)
        kp += o->w[i].mz - p->steering.caster_trail * o->w[i].fy;
    double stw = p->steering.ratio * delta -
                 kp / (p->steering.ratio * p->steering.column_stiffness);
    /* longitudinal force: inertia, drag, rolling resistance, and the share
     * of the front side force along x */
    double thr = in->throttle, brk = in->brake_pedal;
    if (tg->control_speed) {
        const vd_aero_params *ae = &p->aero;
        double fres = 0.5 * ae->air_density * ae->drag_coefficient * ae->frontal_area * u *
                          fabs(u) +
                      p->tire[0].rolling_resistance * mass * G_ACC;
        double fx = mass * ax + fres + fyf * sd0;
        if (fx >= 0.0) {
            thr = throttle_for(m, fx);
            brk = 0.0;
        } else {
            thr = 0.0;
            brk = clamp(-fx * m->g.r_static[0] / p->brakes.max_torque, 0.0, 1.0);
        }
    }
    /* the rack follows the steering wheel with a first-order lag (its time
     * constant is the car's, known to this driver): lead it by tau d/dt */
    {
        double raw = stw;
        if (ds->have_raw)
            stw += p->steering.time_constant * (raw - ds->stw_raw) / T;
        ds->stw_raw = raw;
        ds->have_raw = 1;
    }
    ds->want_stw = stw;
    ds->want_thr = thr;
    ds->want_brk = brk;
    ds->s = s;
    ds->r = r;
    ds->r_d = tg->r;
    ds->ds = sdot;
    ds->dr = rdot;
}

void vd_driver_step(const vd_driver_params *dp, const vd_road *road, const vd_model *m,
                    const vd_driver_target *tg, double dt, vd_driver_state *ds,
                    vd_vehicle_inputs *in)
{
    /* the law runs at its sample rate (and at once when it takes or gives
     * up the pedals); limits and delay act every step on what it wants */
    if (ds->count % ds->every == 0 || tg->control_speed != ds->had_pedals)
        driver_law(dp, road, m, tg, ds->period, ds, in);
    ds->count++;
    ds->had_pedals = tg->control_speed;
    double stw = ds->want_stw, thr = in->throttle, brk = in->brake_pedal;
    if (tg->control_speed) {
        thr = ds->want_thr;
        brk = ds->want_brk;
    }
    /* a driver's limits */
    stw = clamp(stw, -dp->max_stw_angle, dp->max_stw_angle);
    ds->stw = rate_limit(ds->stw, stw, dp->max_stw_rate, dt, &stw);
    ds->throttle = rate_limit(ds->throttle, thr, dp->max_pedal_rate, dt, &thr);
    ds->brake = rate_limit(ds->brake, brk, dp->max_pedal_rate, dt, &brk);
    ds->stw_mean = stw;
    /* transport delay */
    if (ds->n_delay > 0) {
        /* a ring of n_delay slots: what goes in now comes out n_delay steps later */
        int n = ds->n_delay;
        double *slot = ds->buf[ds->head];
        double out_stw = slot[0], out_thr = slot[1], out_brk = slot[2];
        slot[0] = stw;
        slot[1] = thr;
        slot[2] = brk;
        ds->head = (ds->head + 1) % n;
        stw = out_stw;
        thr = out_thr;
        brk = out_brk;
    }
    in->stw_angle = stw;
    if (tg->control_speed) {
        in->throttle = thr;
        in->brake_pedal = brk;
    }
}
