/* vdtest — open-loop maneuvers: the inputs a test driver (or a steering
 * robot) gives, the KPIs the standards define, and the verdict from the
 * scenario's criteria. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "driver.h"
#include "vdtest/maneuver.h"
#include "vdtest/vmath.h"
#include "vdtest/io.h"

#define G_ACC 9.80665
#define DEG (180.0 / 3.14159265358979323846)
#define KMH 3.6

static double clamp(double x, double lo, double hi)
{
    return x < lo ? lo : (x > hi ? hi : x);
}

static double speed_of(const vd_model *m)
{
    return m->out.speed;
}

/* Throttle for the road load at speed v: drag + rolling resistance through
 * the current gear, converter near coupling. Feed-forward for the speed
 * controller, so a run that starts at speed does not sag while the
 * integrator fills. */
static double throttle_feedforward(const vd_model *m, double v)
{
    const vd_vehicle_params *p = m->p;
    const vd_aero_params *ae = &p->aero;
    double f = p->mass * G_ACC * p->tire[0].rolling_resistance +
               0.5 * ae->air_density * ae->drag_coefficient * ae->frontal_area * v * v;
    const vd_gearbox_params *gb = &p->powertrain.gearbox;
    int gear = m->s.gear > 0 ? m->s.gear : 1;
    double ratio = gb->ratios[gear - 1] * gb->final_drive;
    double te = f * p->tire[0].radius / (ratio * gb->efficiency);
    double we = v / p->tire[0].radius * ratio / 0.9;
    double full = vd_curve_eval(&p->powertrain.engine.full_load, we);
    double drag = vd_curve_eval(&p->powertrain.engine.drag, we);
    return clamp((te - drag) / (full - drag), 0.0, 1.0);
}

static double speed_control(const vd_model *m, vd_man_state *ms, double v_set, double dt)
{
    const double kp = 0.3, ki = 0.3; /* [1/(m/s)], [1/(m s)] */
    double e = v_set - speed_of(m);
    double ff = throttle_feedforward(m, v_set);
    double u = ff + kp * e + ki * ms->i_speed;
    if ((u < 1.0 || e < 0) && (u > 0.0 || e > 0))
        ms->i_speed += e * dt; /* conditional integration: no wind-up */
    return clamp(u, 0.0, 1.0);
}

double vd_man_duration(const vd_scenario *sc)
{
    if (sc->maneuver.type == VD_MAN_STEADY_CIRCLE)
        return sc->maneuver.hold_time * sc->maneuver.n_speeds;
    return sc->simulation.duration;
}

static int closed_loop(const vd_scenario *sc)
{
    switch (sc->maneuver.type) {
    case VD_MAN_SLALOM:
    case VD_MAN_ISO3888_1:
    case VD_MAN_ISO3888_2:
    case VD_MAN_PATH:
        return 1;
    default:
        return 0;
    }
}

void vd_man_init(const vd_scenario *sc, const vd_model *m, vd_man_state *ms, double dt,
                 const vd_man_pre *pre)
{
    memset(ms, 0, sizeof *ms);
    if (pre)
        ms->pre = *pre;
    ms->sd_amp = ms->pre.sis_angle * sc->maneuver.sine_scale;
    {
        /* FMVSS 126: the steering amplitude is capped at 270 deg */
        double cap = 270.0 / DEG;
        if (ms->sd_amp > cap)
            ms->sd_amp = cap;
    }
    vd_course_build(sc, m->p, m->road, &ms->course);
    vd_driver_init(&sc->driver, dt, &ms->drv);
    ms->min_speed = 1e30;
    ms->last_cone = -1;
    ms->roll_cone = -1;
    ms->t60 = ms->t100 = ms->t80 = ms->t120 = ms->t402 = NAN;
    ms->t_stop = NAN;
    ms->t_peak = ms->t90 = NAN;
}

/* The CG's station/offset and the set point there, once per state. */
static void where_on_course(const vd_model *m, vd_man_state *ms)
{
    if (ms->at_valid && ms->at_t == m->s.t)
        return;
    vd_model_cg(m, ms->at_cg);
    double s_lap;
    vd_road_project(m->road, ms->at_cg[0], ms->at_cg[1], &ms->hint, &s_lap, &ms->at_r);
    /* a closed course: the lap's station made continuous (the first lap
     * starts at 0; a point just behind the start line is at -x) */
    ms->at_s = vd_road_unwrap(m->road, s_lap, ms->at_valid ? ms->at_s : 0.0);
    vd_course_offset(&ms->course, ms->at_s, &ms->at_rd, &ms->at_drd, &ms->at_ddrd);
    ms->at_t = m->s.t;
    ms->at_valid = 1;
}

void vd_man_track(const vd_model *m, vd_man_state *ms, double *s, double *r)
{
    where_on_course(m, ms);
    *s = ms->at_s;
    *r = ms->at_r;
}

/* Closed loop: the VEDYNA driver follows the course's set point; the
 * pedals follow the maneuver's throttle mode in the test section. */
static void closed_loop_inputs(const vd_scenario *sc, const vd_model *m, vd_man_state *ms,
                               double dt, vd_vehicle_inputs *in)
{
    const vd_driver_params *dp = &sc->driver;
    vd_driver_target tg;
    where_on_course(m, ms);
    double s = ms->at_s;
    tg.s = s;
    tg.off = ms->at_r;
    tg.r = ms->at_rd;
    tg.dr = ms->at_drd;
    tg.ddr = ms->at_ddrd;
    double v = sc->maneuver.initial_speed;
    if (dp->online_speed) {
        /* the speed the path's curvature allows one second ahead */
        double look = s + fmax(m->out.speed, 5.0), r2, dr2, ddr2, x, y, h, k;
        vd_course_offset(&ms->course, look, &r2, &dr2, &ddr2);
        vd_road_point(m->road, look, 0.0, &x, &y, &h, &k);
        double kap = fabs(k) + fabs(ddr2), mu = 0.5 * (m->out.w[0].mu + m->out.w[1].mu);
        if (kap > 1e-6) {
            double vmax = sqrt(dp->ay_fraction * mu * G_ACC / kap);
            if (vmax < v)
                v = vmax;
        }
    }
    tg.v = v;
    tg.dv = 0.0;
    tg.control_speed = 1;
    if (s >= ms->course.s_begin && dp->throttle_mode != VD_THROTTLE_CONTROL) {
        if (!ms->throttle_frozen) {
            ms->throttle_frozen = 1;
            ms->throttle_hold = dp->throttle_mode == VD_THROTTLE_HOLD ? ms->drv.throttle : 0.0;
        }
        tg.control_speed = 0;
        in->throttle = ms->throttle_hold;
        in->brake_pedal = 0.0;
    }
    vd_driver_step(dp, m->road, m, &tg, dt, &ms->drv, in);
}

/* Hold the path curvature 1/R: feed-forward L/R plus PI on the curvature
 * error (yaw rate / speed), as a steering robot on a circle does. */
static double curvature_control(const vd_model *m, vd_man_state *ms, double radius, double dt)
{
    const vd_vehicle_params *p = m->p;
    double v = speed_of(m) > 1.0 ? speed_of(m) : 1.0;
    double kappa = m->s.rate[2] / v;
    double e = 1.0 / radius - kappa;
    double L = p->wheelbase, i = p->steering.ratio;
    ms->i_curv += e * dt;
    return i * (L / radius + L * (1.0 * e + 2.0 * ms->i_curv));
}

static double ramp(double t, double t0, double dur, double amp)
{
    if (t <= t0)
        return 0.0;
    if (dur <= 0.0 || t >= t0 + dur)
        return amp;
    return amp * (t - t0) / dur;
}

void vd_man_inputs(const vd_scenario *sc, const vd_model *m, vd_man_state *ms, double t,
                   double dt, vd_vehicle_inputs *in)
{
    const vd_maneuver_params *mp = &sc->maneuver;
    const vd_vehicle_params *p = m->p;
    memset(in, 0, sizeof *in);
    in->abs_enabled = mp->abs < 0 ? p->abs.enabled : mp->abs;
    if (t >= sc->external.start && t < sc->external.end) {
        for (int k = 0; k < 3; k++) {
            in->f_ext[k] = sc->external.force[k];
            in->m_ext[k] = sc->external.moment[k];
        }
    }
    if (closed_loop(sc) && sc->driver.mode == VD_DRIVER_VEDYNA) {
        closed_loop_inputs(sc, m, ms, dt, in);
        in->throttle = clamp(in->throttle, 0.0, 1.0);
        in->brake_pedal = clamp(in->brake_pedal, 0.0, 1.0);
        return;
    }
    /* a course driven open loop (driver.mode: open-loop): the tables of the
     * open-loop driver, the course's cones and monitors */
    switch (closed_loop(sc) ? VD_MAN_OPEN_LOOP : mp->type) {
    case VD_MAN_ACCELERATION:
        in->throttle = mp->throttle;
        break;
    case VD_MAN_BRAKING:
        if (t < mp->brake_start) {
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
        } else {
            in->brake_pedal = ramp(t, mp->brake_start, mp->brake_ramp, mp->brake_pedal);
        }
        break;
    case VD_MAN_STEP_STEER:
        if (t < mp->steer_start) {
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
            ms->throttle_hold = in->throttle;
        } else {
            in->throttle = ms->throttle_hold; /* ISO 7401: throttle held */
        }
        in->stw_angle = ramp(t, mp->steer_start, mp->steer_ramp, mp->steer_amplitude);
        break;
    case VD_MAN_SINE_DWELL:
        if (t < mp->steer_start) {
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
        } else if (ms->pre.sis_phase) {
            /* slowly increasing steer at constant speed */
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
            in->stw_angle = mp->sis_rate * (t - mp->steer_start);
        } else {
            /* FMVSS 126 sine with dwell, coasting: A sin(2 pi f t) to the
             * third quarter, hold -A for the dwell, the last quarter back */
            double f = mp->sine_frequency, tt = t - mp->steer_start, A = ms->sd_amp;
            double t34 = 0.75 / f;
            if (tt < t34)
                in->stw_angle = A * sin(2.0 * 3.14159265358979323846 * f * tt);
            else if (tt < t34 + mp->dwell)
                in->stw_angle = -A;
            else if (tt < 1.0 / f + mp->dwell)
                in->stw_angle =
                    A * sin(2.0 * 3.14159265358979323846 * f * (tt - mp->dwell));
            else
                in->stw_angle = 0.0;
        }
        break;
    case VD_MAN_STEADY_CIRCLE: {
        int k = (int)(t / mp->hold_time);
        if (k >= mp->n_speeds)
            k = mp->n_speeds - 1;
        double tk = t - k * mp->hold_time;
        double v0 = k > 0 ? mp->speeds[k - 1] : mp->speeds[0];
        double v1 = mp->speeds[k];
        double frac = clamp(tk / (0.4 * mp->hold_time), 0.0, 1.0);
        double vset = v0 + (v1 - v0) * frac;
        in->throttle = speed_control(m, ms, vset, dt);
        in->stw_angle = curvature_control(m, ms, mp->radius, dt);
        break;
    }
    case VD_MAN_BRAKING_TURN:
        if (t < mp->brake_start) {
            /* ISO 7975: steady state on the circle at the initial speed */
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
            in->stw_angle = curvature_control(m, ms, mp->radius, dt);
            ms->stw_hold = in->stw_angle;
        } else {
            /* steering wheel fixed, throttle released, brake step to the
             * pedal that gives brake_decel on a level road (torque
             * brake_decel m r over max_torque), within brake_ramp */
            in->stw_angle = ms->stw_hold;
            double pedal = mp->brake_decel * p->mass * m->g.r_static[0] / p->brakes.max_torque;
            in->brake_pedal = ramp(t, mp->brake_start, mp->brake_ramp, clamp(pedal, 0.0, 1.0));
        }
        break;
    default:
    case VD_MAN_OPEN_LOOP:
        if (mp->throttle_table.n > 0)
            in->throttle = vd_curve_eval(&mp->throttle_table, t);
        else if (mp->initial_speed > 0.0 && mp->brake_table.n == 0)
            in->throttle = speed_control(m, ms, mp->initial_speed, dt);
        if (mp->brake_table.n > 0)
            in->brake_pedal = vd_curve_eval(&mp->brake_table, t);
        if (mp->steering.n > 0)
            in->stw_angle = vd_curve_eval(&mp->steering, t);
        break;
    }
    in->throttle = clamp(in->throttle, 0.0, 1.0);
    in->brake_pedal = clamp(in->brake_pedal, 0.0, 1.0);
}

/* Two-wheel lift and rollover: both wheels of one side off the ground;
 * the car has rolled over once its CG has passed the line of the loaded
 * side's contact points (the point of no return without a side force
 * pushing it back), or beyond the scenario's roll bound. */
static int rollover_check(const vd_scenario *sc, const vd_model *m, vd_man_state *ms, double dt)
{
    const vd_vehicle_out *o = &m->out;
    int left = o->w[VD_FL].fz <= 0.0 && o->w[VD_RL].fz <= 0.0;
    int right = o->w[VD_FR].fz <= 0.0 && o->w[VD_RR].fz <= 0.0;
    if (!left && !right && fabs(m->s.ang[0]) <= sc->max_roll)
        return 0;
    if (!left && !right)
        left = m->s.ang[0] > 0.0 ? 0 : 1, right = !left;
    if ((o->w[VD_FL].fz <= 0.0 && o->w[VD_RL].fz <= 0.0) ||
        (o->w[VD_FR].fz <= 0.0 && o->w[VD_RR].fz <= 0.0))
        ms->lift_time += dt;
    double cg[3];
    vd_model_cg(m, cg);
    double nx, ny; /* the car's left */
    vd_sincos(m->s.ang[2], &nx, &ny);
    nx = -nx;
    int a = left ? VD_FR : VD_FL, b = left ? VD_RR : VD_RL;  /* the loaded side */
    double px = 0.5 * (o->w[a].contact[0] + o->w[b].contact[0]);
    double py = 0.5 * (o->w[a].contact[1] + o->w[b].contact[1]);
    double d = (cg[0] - px) * nx + (cg[1] - py) * ny; /* CG left of the loaded line */
    int over = left ? d < 0.0 : d > 0.0;
    if (over || fabs(m->s.ang[0]) > sc->max_roll) {
        double s, r;
        vd_road_project(m->road, cg[0], cg[1], &ms->hint, &s, &r);
        ms->rolled = 1;
        ms->roll_time = m->s.t;
        ms->roll_station = s;
        ms->roll_cone = ms->last_cone;
        return 1;
    }
    return 0;
}

/* Closed loop: section, path error, cones (footprint vs cone), off-road. */
static int closed_loop_observe(const vd_scenario *sc, const vd_model *m, vd_man_state *ms)
{
    const vd_course *c = &ms->course;
    const vd_vehicle_params *p = m->p;
    where_on_course(m, ms);
    const double *cg = ms->at_cg;
    double s = ms->at_s, r = ms->at_r, rd = ms->at_rd;
    double v = m->out.speed;
    if (s >= c->s_begin && !ms->passed_begin) {
        ms->passed_begin = 1;
        ms->entry_speed = v;
    }
    if (s >= c->s_begin && s <= c->s_end) {
        if (fabs(r - rd) > ms->max_path_err)
            ms->max_path_err = fabs(r - rd);
        if (v < ms->min_speed)
            ms->min_speed = v;
    }
    if (fabs(r) > sc->road.half_width) {
        ms->off_road = 1;
        ms->off_time = m->s.t;
        return 1;
    }
    /* cones: the footprint (overall length and width about the CG) */
    double cp, sp;
    vd_sincos(m->s.ang[2], &sp, &cp);
    double xf = p->cg_to_front_axle + p->dimensions.front_overhang;
    double xr = -(p->wheelbase - p->cg_to_front_axle) - p->dimensions.rear_overhang;
    double hw = 0.5 * p->dimensions.width, rc = sc->maneuver.cone_radius;
    for (int i = 0; i < c->n_cones; i++) {
        const vd_cone *k = &c->cones[i];
        if (k->s <= s && i > ms->last_cone)
            ms->last_cone = i;
        if (fabs(k->s - s) > 8.0 || ms->cone_hit[i])
            continue;
        double dx = c->cx[i] - cg[0], dy = c->cy[i] - cg[1];
        double xl = dx * cp + dy * sp, yl = -dx * sp + dy * cp;
        double ex = xl > xf ? xl - xf : (xl < xr ? xr - xl : 0.0);
        double ey = fabs(yl) > hw ? fabs(yl) - hw : 0.0;
        if (ex * ex + ey * ey < rc * rc) {
            ms->cone_hit[i] = 1;
            ms->n_hits++;
        }
    }
    return s > c->s_end + 30.0;
}

int vd_man_observe(const vd_scenario *sc, const vd_model *m, vd_man_state *ms,
                   const vd_vehicle_inputs *in, double dt)
{
    const vd_maneuver_params *mp = &sc->maneuver;
    const vd_vehicle_state *s = &m->s;
    const vd_vehicle_out *o = &m->out;
    double t = s->t, v = o->speed;
    double ay = fabs(o->acc_body[1]), roll = fabs(s->ang[0]), r = fabs(s->rate[2]);
    if (ay > ms->max_ay)
        ms->max_ay = ay;
    if (roll > ms->max_roll)
        ms->max_roll = roll;
    if (r > ms->max_r)
        ms->max_r = r;
    if (v > 5.0 && fabs(o->sideslip) > ms->max_beta)
        ms->max_beta = fabs(o->sideslip);
    if (v > 5.0 && fabs(o->sideslip) > sc->max_sideslip) {
        ms->spun = 1;
        ms->spin_time = t;
        return 1;
    }
    if (rollover_check(sc, m, ms, dt))
        return 1;
    if (closed_loop(sc))
        return closed_loop_observe(sc, m, ms);
    switch (mp->type) {
    case VD_MAN_ACCELERATION: {
        double kmh = v * KMH;
        if (isnan(ms->t60) && kmh >= 60.0)
            ms->t60 = t;
        if (isnan(ms->t80) && kmh >= 80.0)
            ms->t80 = t;
        if (isnan(ms->t100) && kmh >= 100.0)
            ms->t100 = t;
        if (isnan(ms->t120) && kmh >= 120.0)
            ms->t120 = t;
        double cg[3];
        vd_model_cg(m, cg);
        if (isnan(ms->t402) && cg[0] >= 402.0)
            ms->t402 = t;
        if (v > ms->vmax)
            ms->vmax = v;
        break;
    }
    case VD_MAN_BRAKING: {
        double cg[3];
        if (!ms->braking && in->brake_pedal > 0.0) {
            vd_model_cg(m, cg);
            ms->braking = 1;
            ms->tb = t - dt; /* the pedal moved during this step */
            ms->xb = cg[0];
            ms->yb = cg[1];
            ms->yawb = s->ang[2];
            ms->vb = v;
        }
        if (!ms->braking)
            break;
        vd_model_cg(m, cg);
        double dyaw = fabs(s->ang[2] - ms->yawb), dy = fabs(cg[1] - ms->yb);
        if (dyaw > ms->max_dyaw)
            ms->max_dyaw = dyaw;
        if (dy > ms->max_dy)
            ms->max_dy = dy;
        if (!ms->have08 && v <= 0.8 * ms->vb) {
            ms->have08 = 1;
            ms->s08 = cg[0] - ms->xb;
        }
        if (!ms->have01 && v <= 0.1 * ms->vb) {
            ms->have01 = 1;
            ms->s01 = cg[0] - ms->xb;
        }
        if (v > 10.0 / KMH) {
            int any = 0;
            for (int i = 0; i < VD_NWHEEL; i++)
                if (o->w[i].slip < -0.95)
                    any = 1;
            if (any)
                ms->lock_time += dt;
            int act = 0;
            for (int i = 0; i < VD_NWHEEL; i++)
                act |= s->w[i].abs_active;
            if (act)
                ms->abs_seen = 1;
            if (ms->abs_seen && in->abs_enabled) {
                for (int i = 0; i < VD_NWHEEL; i++) {
                    double sl = -o->w[i].slip;
                    ms->slip_sum += sl;
                    ms->slip_n += 1.0;
                    if (sl > ms->slip_max)
                        ms->slip_max = sl;
                }
            }
        }
        if (!ms->stopped && v < 0.02) {
            ms->stopped = 1;
            ms->t_stop = t;
            ms->x_stop = cg[0];
        }
        if (ms->stopped && t > ms->t_stop + 0.5)
            return 1;
        break;
    }
    case VD_MAN_STEP_STEER: {
        /* yaw-rate history from the 50 % steer point, sampled every
         * max(dt, 1 ms): 16 s of it fit whatever the step */
        double t50 = mp->steer_start + 0.5 * mp->steer_ramp;
        if (ms->n_hist == 0) {
            ms->hist_dt = dt > 1e-3 ? dt : 1e-3;
            ms->next_hist = t50;
        }
        if (t >= ms->next_hist - 0.5 * dt &&
            ms->n_hist < (int)(sizeof ms->r_hist / sizeof ms->r_hist[0])) {
            ms->r_hist[ms->n_hist++] = s->rate[2];
            ms->next_hist = t50 + ms->n_hist * ms->hist_dt;
        }
        if (t > sc->simulation.duration - 1.0) {
            ms->ss_n += 1.0;
            ms->ss_r += s->rate[2];
            ms->ss_ay += o->acc_body[1];
            ms->ss_beta += o->sideslip;
            ms->ss_roll += s->ang[0];
            ms->ss_delta += s->rack_angle;
            ms->ss_v += v;
        }
        break;
    }
    case VD_MAN_SINE_DWELL: {
        if (t < mp->steer_start)
            break;
        if (ms->pre.sis_phase) {
            /* the steering-wheel angle at which a_y reaches 0.3 g */
            if (fabs(o->acc_body[1]) >= 0.3 * G_ACC) {
                ms->sis_found = in->stw_angle;
                return 1;
            }
            break;
        }
        double f = mp->sine_frequency, tt = t - mp->steer_start;
        double t_sign = 0.5 / f, t_end = 1.0 / f + mp->dwell;
        double cg[3];
        vd_model_cg(m, cg);
        if (!ms->sd_have107 && tt <= dt)
            ms->sd_y0 = cg[1];
        /* the first local peak of yaw rate after the steering changes sign */
        if (tt >= t_sign && tt <= t_end + 0.5 && fabs(s->rate[2]) > fabs(ms->sd_peak))
            ms->sd_peak = s->rate[2];
        if (!ms->sd_have107 && tt >= 1.07) {
            ms->sd_have107 = 1;
            ms->sd_y107 = cg[1] - ms->sd_y0;
        }
        if (!ms->sd_have10 && tt >= t_end + 1.0) {
            ms->sd_have10 = 1;
            ms->sd_r10 = s->rate[2];
        }
        if (!ms->sd_have175 && tt >= t_end + 1.75) {
            ms->sd_have175 = 1;
            ms->sd_r175 = s->rate[2];
            return 1;
        }
        break;
    }
    case VD_MAN_BRAKING_TURN: {
        double cg[3];
        vd_model_cg(m, cg);
        if (!ms->bt_started && in->brake_pedal > 0.0) {
            /* t0: the state the ratios refer to; the unbraked reference
             * path is the circle the car was on */
            ms->bt_started = 1;
            ms->bt_t0 = t - dt;
            ms->bt_r0 = s->rate[2];
            ms->bt_ay0 = o->acc_body[1];
            ms->bt_beta0 = o->sideslip;
            ms->bt_v0 = v;
            double psi = s->ang[2] + o->sideslip; /* the direction of travel */
            ms->bt_cx = cg[0] - mp->radius * sin(psi);
            ms->bt_cy = cg[1] + mp->radius * cos(psi);
        }
        if (ms->bt_started && !ms->bt_done && t >= ms->bt_t0 + 1.0) {
            ms->bt_done = 1;
            ms->bt_r1 = s->rate[2];
            ms->bt_ay1 = o->acc_body[1];
            ms->bt_beta1 = o->sideslip;
            ms->bt_v1 = v;
            ms->bt_dev = mp->radius - hypot(cg[0] - ms->bt_cx, cg[1] - ms->bt_cy);
        }
        if (ms->bt_done && t >= ms->bt_t0 + 2.0)
            return 1;
        break;
    }
    case VD_MAN_STEADY_CIRCLE: {
        int k = (int)((t - 0.5 * dt) / mp->hold_time);
        if (k >= mp->n_speeds)
            return 1;
        double tk = t - k * mp->hold_time;
        if (tk > 0.7 * mp->hold_time) {
            vd_man_point *pt = &ms->pts[k];
            pt->n += 1.0;
            pt->delta += s->rack_angle;
            pt->stw += in->stw_angle;
            pt->ay += o->acc_body[1];
            pt->roll += s->ang[0];
            pt->beta += o->sideslip;
            pt->r += s->rate[2];
            pt->v += v;
            double rad = v / (fabs(s->rate[2]) > 1e-6 ? fabs(s->rate[2]) : 1e-6);
            double err = fabs(rad - mp->radius) / mp->radius * 100.0;
            if (err > ms->max_rad_err)
                ms->max_rad_err = err;
        }
        break;
    }
    default:
    case VD_MAN_OPEN_LOOP:
        break;
    }
    return 0;
}

static void kpi(vd_result *res, const char *name, double v)
{
    if (res->n_kpis >= VD_MAX_KPIS)
        return;
    vd_kpi *k = &res->kpis[res->n_kpis++];
    snprintf(k->name, sizeof k->name, "%s", name);
    k->value = v;
}

/* Least-squares slope of y on x. */
static double slope(const double *x, const double *y, int n)
{
    double sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (int i = 0; i < n; i++) {
        sx += x[i];
        sy += y[i];
        sxx += x[i] * x[i];
        sxy += x[i] * y[i];
    }
    double d = n * sxx - sx * sx;
    return n >= 2 && d != 0.0 ? (n * sxy - sx * sy) / d : NAN;
}

void vd_man_finish(const vd_scenario *sc, const vd_model *m, const vd_man_state *ms,
                   vd_result *res)
{
    const vd_maneuver_params *mp = &sc->maneuver;
    const vd_vehicle_params *p = m->p;
    res->n_kpis = 0;
    switch (mp->type) {
    case VD_MAN_ACCELERATION:
        kpi(res, "t_0_60_kmh_s", ms->t60);
        kpi(res, "t_0_100_kmh_s", ms->t100);
        kpi(res, "t_80_120_kmh_s", ms->t120 - ms->t80);
        kpi(res, "t_402_m_s", ms->t402);
        kpi(res, "v_max_kmh", ms->vmax * KMH);
        break;
    case VD_MAN_BRAKING: {
        double sd = ms->stopped ? ms->x_stop - ms->xb : NAN;
        kpi(res, "stopping_distance_m", sd);
        double vn = mp->initial_speed > 0 ? mp->initial_speed : ms->vb;
        kpi(res, "stopping_distance_corrected_m", sd * (vn / ms->vb) * (vn / ms->vb));
        kpi(res, "brake_speed_kmh", ms->vb * KMH);
        double vb = 0.8 * ms->vb, ve = 0.1 * ms->vb;
        kpi(res, "mfdd_mps2",
            ms->have01 ? (vb * vb - ve * ve) / (2.0 * (ms->s01 - ms->s08)) : NAN);
        kpi(res, "max_yaw_deg", ms->max_dyaw * DEG);
        kpi(res, "max_lateral_deviation_m", ms->max_dy);
        kpi(res, "wheel_lock_time_s", ms->lock_time);
        kpi(res, "abs_slip_mean", ms->slip_n > 0 ? ms->slip_sum / ms->slip_n : NAN);
        kpi(res, "abs_slip_max", ms->slip_n > 0 ? ms->slip_max : NAN);
        kpi(res, "time_to_stop_s", ms->stopped ? ms->t_stop - ms->tb : NAN);
        break;
    }
    case VD_MAN_STEP_STEER: {
        double n = ms->ss_n > 0 ? ms->ss_n : NAN;
        double r = ms->ss_r / n, ay = ms->ss_ay / n, v = ms->ss_v / n;
        double delta = ms->ss_delta / n;
        double dt = ms->hist_dt;
        double t90 = NAN, tpk = NAN, rpk = 0.0;
        for (int i = 0; i < ms->n_hist; i++) {
            double ri = ms->r_hist[i] * (r < 0 ? -1.0 : 1.0);
            if (isnan(t90) && ri >= 0.9 * fabs(r))
                t90 = i * dt;
            if (ri > rpk) {
                rpk = ri;
                tpk = i * dt;
            }
        }
        kpi(res, "speed_kmh", v * KMH);
        kpi(res, "yaw_rate_ss_dps", r * DEG);
        kpi(res, "ay_ss_mps2", ay);
        kpi(res, "yaw_rate_gain_per_s", mp->steer_amplitude != 0 ? r / mp->steer_amplitude : NAN);
        kpi(res, "response_time_s", t90);
        kpi(res, "peak_response_time_s", tpk);
        kpi(res, "yaw_overshoot_pct", (rpk - fabs(r)) / fabs(r) * 100.0);
        kpi(res, "sideslip_ss_deg", ms->ss_beta / n * DEG);
        kpi(res, "roll_ss_deg", ms->ss_roll / n * DEG);
        kpi(res, "roll_gradient_deg_per_g", ms->ss_roll / n * DEG / (ay / G_ACC));
        kpi(res, "understeer_gradient_deg_per_g",
            (delta - p->wheelbase * r / v) * DEG / (ay / G_ACC));
        break;
    }
    case VD_MAN_STEADY_CIRCLE: {
        double x[VD_MAN_MAX_POINTS], yd[VD_MAN_MAX_POINTS], ys[VD_MAN_MAX_POINTS],
            yr[VD_MAN_MAX_POINTS], yb[VD_MAN_MAX_POINTS];
        int n = 0;
        double maxay = 0.0;
        for (int k = 0; k < mp->n_speeds; k++) {
            const vd_man_point *pt = &ms->pts[k];
            if (pt->n <= 0)
                continue;
            double ay = pt->ay / pt->n;
            if (fabs(ay) > maxay)
                maxay = fabs(ay);
            /* the linear range: ISO 4138 evaluates gradients at low a_y */
            if (fabs(ay) > 0.4 * G_ACC)
                continue;
            x[n] = ay / G_ACC;
            yd[n] = pt->delta / pt->n * DEG;
            ys[n] = pt->stw / pt->n * DEG;
            yr[n] = pt->roll / pt->n * DEG;
            yb[n] = pt->beta / pt->n * DEG;
            n++;
        }
        kpi(res, "understeer_gradient_deg_per_g", slope(x, yd, n));
        kpi(res, "steer_gradient_deg_per_g", slope(x, ys, n));
        kpi(res, "roll_gradient_deg_per_g", slope(x, yr, n));
        kpi(res, "sideslip_gradient_deg_per_g", slope(x, yb, n));
        kpi(res, "max_steady_ay_mps2", maxay);
        kpi(res, "max_radius_error_pct", ms->max_rad_err);
        break;
    }
    case VD_MAN_SINE_DWELL: {
        if (ms->pre.sis_phase) {
            kpi(res, "sis_angle_deg", ms->sis_found != 0.0 ? fabs(ms->sis_found) * DEG : NAN);
            break;
        }
        double pk = fabs(ms->sd_peak);
        kpi(res, "sis_angle_deg", ms->pre.sis_angle * DEG);
        kpi(res, "sine_amplitude_deg", ms->sd_amp * DEG);
        kpi(res, "yaw_rate_peak_dps", pk * DEG);
        /* the ratios keep the sign relative to the peak: a car that keeps
         * yawing the same way has a positive ratio */
        double sgn = ms->sd_peak < 0 ? -1.0 : 1.0;
        kpi(res, "yaw_ratio_1s_pct", ms->sd_have10 && pk > 0 ? 100.0 * sgn * ms->sd_r10 / pk : NAN);
        kpi(res, "yaw_ratio_175s_pct",
            ms->sd_have175 && pk > 0 ? 100.0 * sgn * ms->sd_r175 / pk : NAN);
        kpi(res, "lateral_displacement_m", ms->sd_have107 ? fabs(ms->sd_y107) : NAN);
        break;
    }
    case VD_MAN_BRAKING_TURN: {
        int ok = ms->bt_done;
        kpi(res, "ay_initial_mps2", ms->bt_started ? ms->bt_ay0 : NAN);
        kpi(res, "speed_initial_kmh", ms->bt_started ? ms->bt_v0 * KMH : NAN);
        kpi(res, "decel_mean_mps2", ok ? (ms->bt_v0 - ms->bt_v1) / 1.0 : NAN);
        kpi(res, "yaw_rate_ratio", ok && ms->bt_r0 != 0 ? ms->bt_r1 / ms->bt_r0 : NAN);
        kpi(res, "ay_ratio", ok && ms->bt_ay0 != 0 ? ms->bt_ay1 / ms->bt_ay0 : NAN);
        kpi(res, "sideslip_change_deg", ok ? (ms->bt_beta1 - ms->bt_beta0) * DEG : NAN);
        kpi(res, "path_deviation_m", ok ? ms->bt_dev : NAN);
        break;
    }
    case VD_MAN_OPEN_LOOP:
        break;
    case VD_MAN_SLALOM:
    case VD_MAN_ISO3888_1:
    case VD_MAN_ISO3888_2:
    case VD_MAN_PATH:
        kpi(res, "cone_hits", ms->n_hits);
        kpi(res, "max_path_error_m", ms->max_path_err);
        kpi(res, "entry_speed_kmh", ms->passed_begin ? ms->entry_speed * KMH : NAN);
        kpi(res, "min_speed_kmh", ms->min_speed < 1e29 ? ms->min_speed * KMH : NAN);
        if (mp->type == VD_MAN_PATH) { /* how far, and on a closed course how many laps */
            kpi(res, "distance_m", ms->at_s);
            kpi(res, "laps_completed", m->road->closed ? floor(ms->at_s / m->road->lap) : NAN);
            kpi(res, "mean_speed_kmh", m->s.t > 0 ? ms->at_s / m->s.t * KMH : NAN);
        }
        break;
    }
    res->n_hit_cones = 0;
    for (int i = 0; i < ms->course.n_cones && res->n_hit_cones < VD_MAX_CONES; i++)
        if (ms->cone_hit[i])
            res->hit_cones[res->n_hit_cones++] = i;
    kpi(res, "two_wheel_lift_time_s", ms->lift_time);
    kpi(res, "rollover_time_s", ms->rolled ? ms->roll_time : NAN);
    kpi(res, "rollover_station_m", ms->rolled ? ms->roll_station : NAN);
    kpi(res, "rollover_cone", ms->rolled ? ms->roll_cone : NAN);
    kpi(res, "max_ay_mps2", ms->max_ay);
    kpi(res, "max_roll_deg", ms->max_roll * DEG);
    kpi(res, "max_yaw_rate_dps", ms->max_r * DEG);
    kpi(res, "max_sideslip_deg", ms->max_beta * DEG);
    kpi(res, "final_speed_kmh", m->out.speed * KMH);

    /* verdict */
    res->verdict = VD_PASS;
    res->reason[0] = '\0';
    if (ms->rolled) {
        res->verdict = VD_FAIL;
        snprintf(res->reason, sizeof res->reason,
                 "rollover at t=%.2f s, station %.1f m (after cone %d)", ms->roll_time,
                 ms->roll_station, ms->roll_cone);
        return;
    }
    if (ms->spun) {
        res->verdict = VD_FAIL;
        snprintf(res->reason, sizeof res->reason, "spin-out: sideslip beyond %.0f deg at t=%.2f s",
                 sc->max_sideslip * DEG, ms->spin_time);
        return;
    }
    if (ms->off_road) {
        res->verdict = VD_FAIL;
        snprintf(res->reason, sizeof res->reason, "off the road at t=%.2f s", ms->off_time);
        return;
    }
    if (ms->n_hits > 0) {
        res->verdict = VD_FAIL;
        int len = snprintf(res->reason, sizeof res->reason, "cone hit: %d cone%s (", ms->n_hits,
                           ms->n_hits > 1 ? "s" : "");
        for (int i = 0; i < res->n_hit_cones && len < (int)sizeof res->reason - 16; i++)
            len += snprintf(res->reason + len, sizeof res->reason - (size_t)len, "%s%d",
                            i ? ", " : "", res->hit_cones[i]);
        snprintf(res->reason + len, sizeof res->reason - (size_t)len, ")");
    }
    for (int c = 0; c < sc->n_criteria; c++) {
        const vd_criterion *cr = &sc->criteria[c];
        double v = NAN;
        int found = 0;
        for (int k = 0; k < res->n_kpis; k++)
            if (strcmp(res->kpis[k].name, cr->kpi) == 0) {
                v = res->kpis[k].value;
                found = 1;
            }
        const char *why = NULL;
        char buf[200];
        if (!found || isnan(v))
            why = "not reached";
        else if (cr->has_min && v < cr->min) {
            snprintf(buf, sizeof buf, "%.4g < min %.4g", v, cr->min);
            why = buf;
        } else if (cr->has_max && v > cr->max) {
            snprintf(buf, sizeof buf, "%.4g > max %.4g", v, cr->max);
            why = buf;
        }
        if (why) {
            size_t len = strlen(res->reason);
            snprintf(res->reason + len, sizeof res->reason - len, "%s%s %s",
                     res->verdict == VD_FAIL ? "; " : "", cr->kpi, why);
            res->verdict = VD_FAIL;
        }
    }
}

double vd_man_sis_angle(const vd_man_state *ms)
{
    return fabs(ms->sis_found);
}

/* "kind,x,y,s,r,hit" rows at 0.1 mm */
static size_t course_row(char *p, const char *kind, double x, double y, double s, double r,
                         int hit)
{
    char *q = p;
    size_t k = strlen(kind);
    memcpy(q, kind, k);
    q += k;
    const double v[4] = {x, y, s, r};
    for (int i = 0; i < 4; i++) {
        *q++ = ',';
        q += vd_fmt_fixed(q, v[i], 4);
    }
    *q++ = ',';
    if (hit >= 0)
        *q++ = hit ? '1' : '0';
    *q++ = '\n';
    return (size_t)(q - p);
}

vd_status vd_man_write_course(const vd_man_state *ms, const vd_road *road, const char *path,
                              vd_error *err)
{
    const vd_course *c = &ms->course;
    int has_path = c->slalom || c->n_holds > 0;
    if (c->n_cones == 0 && !has_path)
        return VD_OK;
    double s0 = c->s_begin - 20.0, s1 = c->s_end + 20.0;
    if (s0 < 0.0)
        s0 = 0.0;
    long n_sp = has_path && s1 > s0 ? (long)((s1 - s0) / 0.5) + 1 : 0;
    if (n_sp > 20000)
        n_sp = 20000;
    /* a row: kind (8) + 4 fields of at most 32 + separators + hit */
    size_t cap = 64 + (size_t)(c->n_cones + n_sp) * 160, len = 0;
    char *buf = malloc(cap);
    if (!buf)
        return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    static const char head[] = "kind,x,y,s,r,hit\n";
    memcpy(buf, head, sizeof head - 1);
    len = sizeof head - 1;
    for (int i = 0; i < c->n_cones; i++)
        len += course_row(buf + len, "cone", c->cx[i], c->cy[i], c->cones[i].s, c->cones[i].r,
                          ms->cone_hit[i] ? 1 : 0);
    for (long k = 0; k < n_sp; k++) {
        double s = s0 + 0.5 * (double)k, r, dr, ddr, x, y, h, kap;
        vd_course_offset(c, s, &r, &dr, &ddr);
        vd_road_point(road, s, r, &x, &y, &h, &kap);
        len += course_row(buf + len, "setpoint", x, y, s, r, -1);
    }
    vd_status st = vd_write_file_atomic(path, buf, len, err);
    free(buf);
    return st;
}
