/* vdtest — the full-car multibody model (VEDYNA class): set-up, the step
 * as an orchestrator of its stages, energy and CG for tests and monitors.
 *
 * Nine rigid bodies in minimal coordinates: the chassis (sprung mass, 6 DOF,
 * body-frame velocities), four wheel carriers (unsprung masses) moving along
 * a body-fixed direction e_i relative to the chassis (1 DOF each), four
 * wheels spinning on the carriers (1 DOF each). The equations of motion
 * come from Kane's (Jourdain's) principle (bodies.c); the wheel spins are
 * solved per wheel together with the tire's longitudinal deflection (2 x 2,
 * linearly implicit, wheels.c). Suspension forces are internal: they enter
 * only the carrier equations. The carrier direction e_i = (0, +-2 h_rc / t,
 * 1) puts the kinematic roll centre at h_rc: a lateral tire force then also
 * pushes on the carrier (jacking).
 *
 * Integration: the explicit midpoint rule, second order (vd_model_step;
 * docs/model.md#integration): the stages run once per step, at the state
 * of t + h/2; the stiff tire/wheel/brake/engine states are solved linearly
 * implicitly over the first half step and extrapolated to the end. The
 * stages and what each owns: internal.h. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "vdtest/model.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

static double track_of(const vd_vehicle_params *p, int i)
{
    return vd_axle_of(i) ? p->track_rear : p->track_front;
}

vd_status vd_model_init(vd_model *m, const vd_vehicle_params *p, const vd_road *road, double x0,
                        double y0, double yaw0, double v0, vd_error *err)
{
    memset(m, 0, sizeof *m);
    m->p = p;
    m->road = road;
    vd_model_geom *g = &m->g;
    double L = p->wheelbase, a = p->cg_to_front_axle, b = L - a;
    double mtot = p->mass;
    double munsp = 0.0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        g->mu_[i] = p->suspension[vd_axle_of(i)].unsprung_mass;
        g->iw[i] = p->suspension[vd_axle_of(i)].wheel_inertia;
        munsp += g->mu_[i];
    }
    g->ms = mtot - munsp;
    /* static wheel loads of the rigid car on flat ground */
    double ff = mtot * VD_G * b / L, fr = mtot * VD_G * a / L;
    double xs = 0.0, zs = mtot * p->cg_height;
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[vd_axle_of(i)];
        g->fz_static[i] = 0.5 * (vd_axle_of(i) ? fr : ff);
        g->r_static[i] = t->radius - g->fz_static[i] / t->cz;
        double xi = vd_axle_of(i) ? -b : a;
        xs -= g->mu_[i] * xi;
        zs -= g->mu_[i] * g->r_static[i];
    }
    xs /= g->ms; /* sprung CG ahead of the total CG */
    g->hs = zs / g->ms;
    if (!(g->hs > 0.0))
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "vehicle.cg_height: sprung-mass CG below ground");
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_suspension_params *sp = &p->suspension[vd_axle_of(i)];
        double t = track_of(p, i);
        g->r_wheel[i][0] = (vd_axle_of(i) ? -b : a) - xs;
        g->r_wheel[i][1] = vd_side_of(i) * 0.5 * t;
        g->r_wheel[i][2] = g->r_static[i] - g->hs;
        /* the side-view path: + forward in bump (anti-dive at the front,
         * negative for anti-lift / anti-squat at the rear) */
        g->e_dir[i][0] = tan(sp->wheel_path_angle);
        g->e_dir[i][1] = vd_side_of(i) * 2.0 * sp->roll_center_height / t;
        g->e_dir[i][2] = 1.0;
        g->spring_preload[i] = g->fz_static[i] - g->mu_[i] * VD_G;
        double share = vd_axle_of(i) ? (1.0 - p->brakes.front_share) : p->brakes.front_share;
        g->brake_gain[i] = 0.5 * share * p->brakes.max_torque / p->brakes.max_pressure;
    }
    for (int a = 0; a < 2; a++) {
        vd_tire_init(&g->tire[a], &p->tire[a]);
        g->kc[a] = vd_kc_axle_has(&p->suspension[a]);
        g->toe_gain[a] = 2.0 * p->suspension[a].roll_steer / (a ? p->track_rear : p->track_front);
    }
    vd_converter_capacity(&p->powertrain.converter, &g->conv_cap);
    g->cg_offset[0] = -xs;
    g->cg_offset[1] = 0.0;
    g->cg_offset[2] = p->cg_height - g->hs;
    g->inv_mass = 1.0 / p->mass;
    g->inv_ratio = 1.0 / p->steering.ratio;
    for (int a = 0; a < 2; a++) {
        double t = a ? p->track_rear : p->track_front;
        g->arb_k[a] = p->suspension[a].anti_roll_bar / (t * t);
        g->fmax_per_mu[a] = vd_tire_force_cap_per_mu(&p->tire[a]);
    }
    double fs = 0.0;
    /* clang-format off */
    switch (p->powertrain.layout) {
    case VD_FWD: fs = 1.0; break;
    case VD_RWD: fs = 0.0; break;
    case VD_AWD: fs = p->powertrain.front_share; break;
    }
    /* clang-format on */
    g->drive_share[VD_FL] = g->drive_share[VD_FR] = 0.5 * fs;
    g->drive_share[VD_RL] = g->drive_share[VD_RR] = 0.5 * (1.0 - fs);

    vd_vehicle_state *s = &m->s;
    double cy, sy;
    vd_sincos(yaw0, &sy, &cy);
    s->pos[0] = x0 + cy * xs;
    s->pos[1] = y0 + sy * xs;
    s->pos[2] = g->hs; /* flat start: road height at the start is taken as 0 */
    if (road) {
        double h, n[3], mu, rs, ro;
        int hint = 0;
        vd_road_query(road, x0, y0, &hint, &h, n, &mu, &rs, &ro);
        s->pos[2] += h;
    }
    s->ang[2] = yaw0;
    s->vel[0] = v0;
    /* the spins of the start speed (the start's equilibrium refines them);
     * a speed-dependent radius is taken at the free radius's spin */
    for (int i = 0; i < VD_NWHEEL; i++)
        s->w[i].omega = v0 / vd_wheel_rolling_radius(p, g, i, g->r_static[i],
                                                     v0 / p->tire[vd_axle_of(i)].radius);
    double wheel = s->w[VD_FL].omega;
    s->gear = vd_powertrain_initial_gear(&p->powertrain, wheel);
    const vd_gearbox_params *gb = &p->powertrain.gearbox;
    double wt = wheel * gb->ratios[s->gear - 1] * gb->final_drive;
    s->engine_speed = wt / 0.9;
    if (s->engine_speed < p->powertrain.engine.idle_speed)
        s->engine_speed = p->powertrain.engine.idle_speed;
    s->shift_timer = gb->shift_time;
    /* outputs of the initial state (the first trace row is written before
     * the first step): static wheel loads, speed, rolling wheels */
    for (int i = 0; i < VD_NWHEEL; i++) {
        m->out.w[i].fz = g->fz_static[i];
        m->out.w[i].vx = v0;
        m->out.w[i].mu = 1.0;
    }
    m->out.speed = v0;
    /* the level start above is the first guess of the equilibrium on the
     * road under the car (equilibrium.c) */
    if (road)
        vd_model_equilibrium(m, NULL);
    return VD_OK;
}

vd_status vd_model_check_step(const vd_model *m, double dt, vd_error *err)
{
    const vd_vehicle_params *p = m->p;
    for (int a = 0; a < 2; a++) {
        const vd_suspension_params *sp = &p->suspension[a];
        /* highest vertical stiffness a carrier meets: tire + spring + stop
         * (+ its share of the anti-roll bar) */
        double t = a ? p->track_rear : p->track_front;
        double k = p->tire[a].cz + sp->spring_rate + sp->bump_stop_rate +
                   2.0 * sp->anti_roll_bar / (t * t);
        double w = sqrt(k / sp->unsprung_mass);
        /* the carrier's damping (damper + tire) is explicit too: the
         * midpoint step with its velocity predicted from the last step's
         * acceleration has a spectral radius above 1 from dt c/m ~ 1 on
         * (0.75 with dt omega = 1); 1/2 keeps it below 1 for dt omega up
         * to 1.2 (docs/model.md#integration; this sedan: 0.09 at 1 ms) */
        double c = fmax(sp->damper_bump, sp->damper_rebound) + p->tire[a].dz;
        double dcm = dt * c / sp->unsprung_mass;
        if (dcm > 0.5)
            return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0,
                                "t=0 s: suspension: the %s carrier's damping (damper + tire, "
                                "%.4g N*s/m on %.4g kg) is unstable at dt = %.4g ms (dt*c/m = "
                                "%.2f > 0.5); it needs dt <= %.3g ms",
                                a ? "rear" : "front", c, sp->unsprung_mass, dt * 1e3, dcm,
                                0.5e3 * sp->unsprung_mass / c);
        if (dt * w > 1.0)
            return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0,
                                "t=0 s: suspension: the %s wheel-hop mode (%.0f Hz, tire + spring + "
                                "bump stop on %.4g kg) is unstable at dt = %.4g ms (dt*omega = "
                                "%.2f > 1); it needs dt <= %.3g ms",
                                a ? "rear" : "front", w / (2.0 * VD_PI), sp->unsprung_mass,
                                dt * 1e3, dt * w, 1e3 / w);
        /* the wheel's spin against the tire's longitudinal (tread) stiffness:
         * omega = sqrt(cx r^2 / I). The 2x2 spin + deflection solve is
         * linearly implicit, so it never blows up, but a step that does not
         * resolve this mode damps it numerically and ABS/traction results
         * then depend on dt (a 0.01 kg*m^2 wheel: ABS peak slip 0.23 at 1 ms,
         * 0.76 at 0.2 ms). The wheel's own inertia is used (the driveline
         * share only slows the mode). */
        const vd_tire_params *tp = &p->tire[a];
        double ws = tp->radius * sqrt(tp->cx / sp->wheel_inertia);
        if (dt * ws > 1.0)
            return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0,
                                "t=0 s: tires: the %s wheel's spin mode (wheel inertia %.4g kg*m^2 "
                                "against the tread stiffness %.4g N/m, %.0f Hz) is not resolved "
                                "at dt = %.4g ms (dt*omega = %.2f > 1); it needs dt <= %.3g ms",
                                a ? "rear" : "front", sp->wheel_inertia, tp->cx,
                                ws / (2.0 * VD_PI), dt * 1e3, dt * ws, 1e3 / ws);
    }
    return VD_OK;
}

VD_OUT_OF_LINE void vd_model_cg(const vd_model *m, double out[3])
{
    /* total CG = sprung CG + the rest offset + the carriers' travel share */
    double R[3][3], r[3];
    vd_model_rotation(m, R, NULL);
    for (int k = 0; k < 3; k++)
        r[k] = m->g.cg_offset[k];
    for (int i = 0; i < VD_NWHEEL; i++) {
        double f = m->g.mu_[i] * m->s.w[i].zeta / m->p->mass, d[3] = {0.0, 0.0, 0.0};
        for (int k = 0; k < 3; k++)
            r[k] += f * m->g.e_dir[i][k];
        if (!vd_rc_table(m->p, i))
            continue; /* its share is 0 */
        vd_rc_path(m->p, i, m->s.w[i].zeta, d, NULL, NULL);
        r[1] += m->g.mu_[i] / m->p->mass * d[1];
    }
    double o[3];
    vd_mulv(R, r, o);
    for (int k = 0; k < 3; k++)
        out[k] = m->s.pos[k] + o[k];
}

/* After stage K its check; the test hook (an armed NaN in the stage's
 * check sum) takes the same, cold, branch. */
#define STAGE_DONE(K)                                        \
    do {                                                     \
        if (!vd_stage_ok((K), s, &c, out, m->stage_bias[K])) \
            return vd_stage_fail(m, in, &c, (K), err);       \
    } while (0)

void vd_model_forget(vd_model *m)
{
    memset(m->acc_mid, 0, sizeof m->acc_mid);
    memset(m->zdd_mid, 0, sizeof m->zdd_mid);
    memset(m->spin_rate, 0, sizeof m->spin_rate);
    m->have_mid = 0;
}

/* ---- the midpoint step ---------------------------------------------------------
 * A step of h from the state s0 of t:
 *  1. the chassis and carriers to t + h/2 (vd_bodies_mid_pose): the pose
 *     half a step at s0's velocities, the velocities half a step at the
 *     last step's midpoint accelerations;
 *  2. the stages there, with the step c.h = h/2: every state a stage
 *     advances (rack, brake pressures, engine speed, wheel spins, tread
 *     deflections) it advances linearly implicitly from s0 to the
 *     midpoint, and its forces are those of the midpoint;
 *  3. the accelerations at the midpoint carried over the whole step
 *     (vd_bodies_end: velocities, then positions by the midpoint rule),
 *     and the advanced states extrapolated to the end, x(t + h) =
 *     2 x(t + h/2) - x(t) (lags_at_end, vd_wheels_end): the trapezoidal
 *     rule for the linear lags, with the input at the midpoint;
 *  4. the outputs (forces, slips, accelerations) are the midpoint's,
 *     extrapolated to the step's end from the last step's midpoint
 *     (outputs_at_end), so that the trace, the sensors and the KPIs see
 *     the state of t + h.
 * What the stages take from the step before (the kingpin moment, the K&C
 * compliances: the tire forces) is extrapolated to the midpoint
 * (forces_at_mid), and the powertrain is evaluated at the spins and the
 * engine speed predicted for the midpoint (c.spin_mid): every term then
 * has an error of O(h^2) at the midpoint, and the step is second order.
 * One evaluation of the stages per step, as before. */

/* The tire forces of the step before at this step's midpoint, for the
 * stages that read them from out (steering.c, kinematics.c): out holds
 * them at the last step's end, F(t), extrapolated from its midpoint F(t -
 * h/2); half a step further is 2 F(t) - F(t - h/2). */
static void forces_at_mid(const vd_model *m, vd_vehicle_out *out)
{
    if (!m->have_mid)
        return;
    for (int i = 0; i < VD_NWHEEL; i++) {
        out->w[i].fy = vd_at_end(m->out_mid.w[i].fy, out->w[i].fy);
        out->w[i].mz = vd_at_end(m->out_mid.w[i].mz, out->w[i].mz);
    }
}

/* The lagged states the stages advanced to the midpoint (steering,
 * brakes, powertrain), at the step's end; the spin rates remembered. */
static void lags_at_end(vd_model *m, const vd_vehicle_state *s0, double h)
{
    vd_vehicle_state *s = &m->s;
    s->rack_angle = vd_at_end(s0->rack_angle, s->rack_angle);
    for (int i = 0; i < VD_NWHEEL; i++) {
        double pb = vd_at_end(s0->w[i].p_brake, s->w[i].p_brake);
        s->w[i].p_brake = pb > 0.0 ? pb : 0.0; /* a dump to 0 within the step */
        m->spin_rate[i] = (s->w[i].omega - s0->w[i].omega) / h;
    }
    double we = vd_at_end(s0->engine_speed, s->engine_speed);
    s->engine_speed = we > 0.0 ? we : 0.0;
    m->spin_rate[VD_NWHEEL] = (s->engine_speed - s0->engine_speed) / h;
    /* a shift at the midpoint starts its timer there; else a whole step */
    if (s->gear == s0->gear)
        s->shift_timer = s0->shift_timer + h;
}

/* x at the step's end from the midpoint's (in *x) and the last step's
 * midpoint's (*x_mid, then this step's midpoint value for the next). */
static inline void out_at_end(double *x, double *x_mid, int have)
{
    double m = *x;
    if (have)
        *x = vd_half_ahead(*x_mid, m);
    *x_mid = m;
}

/* The outputs at the step's end: the midpoint's (what the stages wrote)
 * extrapolated by half a step with the last step's midpoint, which
 * m->out_mid holds (and then this step's, for the next). The flags
 * (locked, tire_range) and the contact's road values stay the midpoint's,
 * and so do the torques the inputs set (engine, drive and brake torque: a
 * pedal's jump within the step would be extrapolated past both sides). */
static void outputs_at_end(vd_model *m, vd_vehicle_out *out)
{
    vd_vehicle_out *o = &m->out_mid;
    int have = m->have_mid;
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_wheel_out *w = &out->w[i], *wm = &o->w[i];
        int held = w->locked || wm->locked;
        out_at_end(&w->fx, &wm->fx, have);
        out_at_end(&w->fy, &wm->fy, have);
        out_at_end(&w->fz, &wm->fz, have);
        if (w->fz < 0.0)
            w->fz = 0.0; /* a wheel lifting within the step: no pull */
        out_at_end(&w->mz, &wm->mz, have);
        /* a held wheel's slip is the midpoint's, and no slip is
         * extrapolated past the +-1 of a wheel that stops or spins */
        double sm = w->slip;
        out_at_end(&w->slip, &wm->slip, have && !held);
        /* fmin(-1, sm), fmax(1, sm) without the library calls (NaN: -1, 1) */
        w->slip = vd_clamp(w->slip, sm < -1.0 ? sm : -1.0, sm > 1.0 ? sm : 1.0);
        out_at_end(&w->vx, &wm->vx, have);
        out_at_end(&w->vy, &wm->vy, have);
        out_at_end(&w->steer_tan, &wm->steer_tan, have);
        out_at_end(&w->tilt, &wm->tilt, have);
        out_at_end(&w->camber, &wm->camber, have);
        out_at_end(&w->kc_steer, &wm->kc_steer, have);
        for (int k = 0; k < 3; k++)
            out_at_end(&w->contact[k], &wm->contact[k], have);
        wm->locked = w->locked;
    }
    for (int k = 0; k < 3; k++)
        out_at_end(&out->acc_body[k], &o->acc_body[k], have);
    out_at_end(&out->turbine_speed, &o->turbine_speed, have);
    out_at_end(&out->stw_torque, &o->stw_torque, have);
    m->have_mid = 1;
}

/* The spins and the engine speed the powertrain is evaluated at: the
 * midpoint's, predicted from the last step's rates. */
static void predict_spins(const vd_model *m, double h, vd_step_ctx *c)
{
    const vd_vehicle_state *s = &m->s;
    for (int i = 0; i < VD_NWHEEL; i++)
        c->spin_mid[i] = s->w[i].omega + 0.5 * h * m->spin_rate[i];
    c->spin_mid[VD_NWHEEL] = s->engine_speed + 0.5 * h * m->spin_rate[VD_NWHEEL];
}

vd_status vd_model_step(vd_model *m, const vd_vehicle_inputs *in, double h, vd_error *err)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    vd_vehicle_state *s = &m->s;
    vd_vehicle_out *out = &m->out;
    if (m->sw.inject_nan_stage != m->stage_bias_for)
        vd_stage_arm(m);
    const vd_vehicle_state s0 = *s;
    vd_step_ctx c;
    c.h = 0.5 * h; /* the stages: from the start to the midpoint */
    c.t0 = s->t;
    c.t1 = s->t + h;
    c.s0 = &s0;
    c.damping = !m->sw.no_damping;
    c.no_tire_forces = m->sw.no_tire_forces;
    c.env = in->env;
    predict_spins(m, h, &c);
    double R0[3][3], trig0[4];
    vd_model_rotation(m, R0, trig0);
    vd_bodies_mid_pose(s, R0, trig0, m->acc_mid, m->zdd_mid, h);
    vd_model_rotation(m, c.R, c.trig);
    forces_at_mid(m, out);

    vd_steering_stage(p, g, s, in, &c, out);
    vd_kc_stage(p, g, s, m->kc_hint, &c, out);
    STAGE_DONE(VD_STAGE_STEERING);
    vd_contact_stage(p, g, s, m->road, m->road_hint, &c, out);
    STAGE_DONE(VD_STAGE_CONTACT);
    vd_brakes_stage(p, s, in, &c, out);
    STAGE_DONE(VD_STAGE_BRAKES);
    vd_powertrain_stage(p, g, s, in, m->curve_hint, &c, out);
    STAGE_DONE(VD_STAGE_POWERTRAIN);
    vd_wheels_stage(p, g, s, &c, out);
    STAGE_DONE(VD_STAGE_TIRES);
    vd_suspension_stage(p, g, s, &c);
    STAGE_DONE(VD_STAGE_SUSPENSION);
    vd_aero_stage(&p->aero, g, s, &c);
    STAGE_DONE(VD_STAGE_AERO);
    if (vd_bodies_accel(p, g, &m->mc, s, in, &c, out) != 0)
        return vd_diverged(err, c.t0, VD_STAGE_BODIES, "mass matrix not positive definite");

    vd_bodies_end(s, &s0, &c, h);
    vd_wheels_end(s, &s0, &c, out);
    lags_at_end(m, &s0, h);
    memcpy(m->acc_mid, c.acc, sizeof m->acc_mid);
    memcpy(m->zdd_mid, c.zdd, sizeof m->zdd_mid);
    s->t = s0.t + h;
    outputs_at_end(m, out);
    out->speed = sqrt(s->vel[0] * s->vel[0] + s->vel[1] * s->vel[1]);
    out->sideslip = out->speed > 0.5 ? vd_atan2(s->vel[1], s->vel[0]) : 0.0;
    STAGE_DONE(VD_STAGE_BODIES);
    return VD_OK;
}

/* The radial springs' potential of wheel i (contact.c's vd_tire_radial) at
 * height hz over the road of normal nw, with the wheel's tilt to the road
 * the step's contact found. */
static double tire_potential(const vd_model *m, int i, double hz, const double nw[3])
{
    const vd_tire_params *t = &m->p->tire[vd_axle_of(i)];
    double pot, yc;
    vd_tire_radial(hz * nw[2], -m->out.w[i].tilt, t->radius, t->width, t->cz, &pot, &yc);
    return pot;
}

double vd_model_energy(const vd_model *m)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    const vd_vehicle_state *s = &m->s;
    const double *V = s->vel, *W = s->rate;
    const vd_inertia_params *I = &p->inertia;
    double e = 0.5 * g->ms * vd_dot(V, V);
    e += 0.5 * (I->roll * W[0] * W[0] + I->pitch * W[1] * W[1] + I->yaw * W[2] * W[2] -
                2.0 * I->xz * W[0] * W[2]);
    double R[3][3];
    vd_model_rotation(m, R, NULL);
    e += g->ms * VD_G * s->pos[2];
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_wheel_state *w = &s->w[i];
        const vd_suspension_params *sp = &p->suspension[vd_axle_of(i)];
        const vd_tire_params *t = &p->tire[vd_axle_of(i)];
        double rho[3], wr[3], v[3], pw[3], ei[3];
        vd_carrier_path(p, g, i, w->zeta, rho, ei, NULL);
        vd_cross(W, rho, wr);
        for (int k = 0; k < 3; k++)
            v[k] = V[k] + wr[k] + w->zeta_dot * ei[k];
        e += 0.5 * g->mu_[i] * vd_dot(v, v) + 0.5 * g->iw[i] * w->omega * w->omega;
        vd_mulv(R, rho, pw);
        double zc = s->pos[2] + pw[2];
        e += g->mu_[i] * VD_G * zc;
        double z = w->zeta;
        e += g->spring_preload[i] * z + 0.5 * sp->spring_rate * z * z;
        if (z > sp->bump_stop_gap)
            e += 0.5 * sp->bump_stop_rate * (z - sp->bump_stop_gap) * (z - sp->bump_stop_gap);
        if (z < -sp->rebound_stop_gap)
            e += 0.5 * sp->rebound_stop_rate * (z + sp->rebound_stop_gap) *
                 (z + sp->rebound_stop_gap);
        double hgt = 0.0, n[3] = {0.0, 0.0, 1.0}, mu, st_s, st_r;
        int hint = m->road_hint[i];
        if (m->road)
            vd_road_query(m->road, s->pos[0] + pw[0], s->pos[1] + pw[1], &hint, &hgt, n, &mu,
                          &st_s, &st_r);
        e += tire_potential(m, i, zc - hgt, n);
        e += 0.5 * t->cx * w->xe * w->xe + 0.5 * t->cy * w->ye * w->ye;
    }
    for (int a = 0; a < 2; a++) {
        double t = a ? p->track_rear : p->track_front;
        double dz = s->w[2 * a].zeta - s->w[2 * a + 1].zeta;
        e += 0.5 * p->suspension[a].anti_roll_bar / (t * t) * dz * dz;
    }
    return e;
}

double vd_wheel_alpha(const vd_wheel_out *w)
{
    double vx = fabs(w->vx) > 0.1 ? fabs(w->vx) : 0.1;
    return vd_atan2(w->vy, vx);
}

double vd_wheel_steer(const vd_wheel_out *w)
{
    return vd_atan2(w->steer_tan, 1.0);
}
