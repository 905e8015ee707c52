/* vdtest — tires and wheel spin: slips from the contact velocities, the
 * steady-state tire forces (through the tire interface, tire.h), and per
 * wheel the linearly implicit solve of the spin together with the tire's
 * longitudinal deflection (2 x 2) and the lateral deflection (scalar):
 * first-order tire dynamics after Rill, Road Vehicle Dynamics, 2012, ch. 3
 * (the tread as spring cx, cy and damper dx, dy in series with the steady
 * characteristic). Brake torque acts as
 * Coulomb friction: it can hold the wheel (locked) but never reverse it. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "vdtest/util.h"

/* What one rolling wheel's solve needs besides its state. */
typedef struct wheel_in {
    const vd_tire_params *t;
    double fz, mu, vx, vy; /* load [N], road friction [-], contact velocity [m/s] */
    double rd, rs;         /* dynamic and loaded radius [m] */
    double iw;             /* the wheel's own spin inertia [kg m^2] */
    double tdrive, tb;     /* drive torque, available brake torque [N m] */
    double fmax_per_mu;    /* cap of the dynamic force per load and mu [-] */
} wheel_in;

/* Wheel i's tire at its operating point: slips against v* = rD |Omega| +
 * vN, the steady result into tf. */
static void tire_forces(const vd_tire_params *t, const vd_tire *tire, const vd_step_ctx *c,
                        int i, double omega, vd_tire_out *tf)
{
    double rd = c->rd[i];
    double vstar = rd * fabs(omega) + t->v_n;
    double ivs = 1.0 / vstar; /* reciprocals: a division costs several multiplications */
    vd_tire_in ti;
    ti.fz = c->fz[i];
    ti.sx = -(c->vxc[i] - rd * omega) * ivs;
    ti.sy = -c->vyc[i] * ivs;
    ti.camber = c->camber[i];
    ti.vstar = vstar;
    ti.mu = c->mu[i];
    ti.vx = c->vxc[i];
    ti.vy = c->vyc[i];
    ti.vr = rd * omega;
    ti.side = (i & 1) ? -1 : 1; /* FL, RL left; FR, RR right */
    vd_tire_eval(tire, &ti, tf);
}

/* The stick state at standstill. The tread force equals the steady
 * characteristic at the sliding velocity, F = cx xe + dx xe' = -(f/nx)(vs + xe')
 * (vs = vx - rD Omega): at rest v* = vN and that characteristic is a viscous
 * damper of rate f/nx, so a standing tire that carries a force slides at
 * F nx / f for ever (0.12 mm/s on a 20 % grade). A real tread at rest
 * sticks: its deflection follows the contact point, xe' = -vs, ye' = -vy
 * (no sliding), a spring cx, cy. The factor lam in [0, 1] blends the two,
 * xe' = (1 - lam) (A xe + B vs) - lam vs: full stick while the contact
 * moves slower than VD_STICK_V0 and the elastic force stays below
 * VD_STICK_FORCE of the friction cap; none above VD_STICK_V1 or at the cap
 * (the tread then slides on the steady characteristic as before). Every
 * tire model gets it: it acts on the wheel solve, not inside a model. */
#define VD_STICK_V0 0.05   /* [m/s] */
#define VD_STICK_V1 0.15   /* [m/s] */
#define VD_STICK_FORCE 0.8 /* [-] */
static double stick_factor(const vd_tire_params *t, const vd_wheel_state *w, double vx,
                           double vy, double rd, double fcap)
{
    double vc = fabs(vx) + fabs(vy), vw = rd * fabs(w->omega);
    if (vc >= VD_STICK_V1 || vw >= VD_STICK_V1)
        return 0.0; /* the common case: two comparisons */
    double v = vc > vw ? vc : vw;
    double ls = vd_clamp((VD_STICK_V1 - v) * (1.0 / (VD_STICK_V1 - VD_STICK_V0)), 0.0, 1.0);
    double fe = hypot(t->cx * w->xe, t->cy * w->ye);
    double lf = vd_clamp((1.0 - fe / fcap) * (1.0 / (1.0 - VD_STICK_FORCE)), 0.0, 1.0);
    return ls * lf;
}

/* One wheel's spin equation with its deflection eliminated, before the
 * driveline coupling and the brake: K Omega+ = R, a spin change the full
 * brake torque makes lim (wheel_spins); the rest of the 2 x 2 for the
 * deflection afterwards (rolling_finish). */
typedef struct wheel_sys {
    double A, B, C, a11, a12, b1; /* xe+ = (b1 - a12 Omega+) / a11, xe' = A xe + B vs + C */
    double K, iK, R, lim;         /* [kg m^2], 1/K, [kg m^2 rad/s], [rad/s] */
    double lam;                   /* stick factor */
} wheel_sys;

/* A rolling wheel: the tread (cx, dx) in series with the steady force's
 * secant -f/nx in the slip velocity; longitudinal deflection + spin as a
 * 2 x 2 linearly implicit system, reduced to the spin. */
static void rolling_setup(const wheel_in *a, const vd_tire_out *tf, double h,
                          const vd_wheel_state *w, wheel_sys *y)
{
    const vd_tire_params *t = a->t;
    double rd = a->rd, vx = a->vx, iw = a->iw;
    double Dx = tf->nx * t->dx + tf->f;
    double iDx = 1.0 / Dx;
    double A = -tf->nx * t->cx * iDx, B = -tf->f * iDx;
    double C = tf->nx * tf->fx0 * iDx; /* the secant's offset (tire.h) */
    double fcap = a->fmax_per_mu * a->fz * a->mu;
    double lam = stick_factor(t, w, vx, a->vy, rd, fcap);
    if (lam != 0.0) { /* lam = 0 (rolling, the common case) leaves them exactly as they are */
        A *= 1.0 - lam;
        B = (1.0 - lam) * B - lam;
        C *= 1.0 - lam;
    }
    double a11 = 1.0 - h * A, a12 = h * B * rd;
    double a21 = h * rd * (t->cx + t->dx * A);
    double a22 = iw - h * rd * rd * t->dx * B;
    double wspeed = rd * fabs(w->omega);
    double fade = (wspeed - 0.1) * 2.5; /* 0 below 0.1 m/s, 1 above 0.5 m/s */
    fade = vd_clamp(fade, 0.0, 1.0);
    double troll = tf->rolling * a->rs * fade * (w->omega > 0 ? 1.0 : -1.0);
    double b1 = w->xe + h * (B * vx + C);
    double b2 = iw * w->omega + h * (a->tdrive + troll) - h * rd * t->dx * (B * vx + C);
    double ia11 = 1.0 / a11;
    y->A = A;
    y->B = B;
    y->C = C;
    y->a11 = a11;
    y->a12 = a12;
    y->b1 = b1;
    y->lam = lam;
    y->K = a22 - a12 * a21 * ia11;
    y->iK = 1.0 / y->K;
    y->R = b2 - a21 * b1 * ia11;
    y->lim = h * a->tb * y->iK;
}

/* No load (or the test switch): only drive and brake act on the spin. */
static void free_setup(double iw, double tdrive, double tb, double h, const vd_wheel_state *w,
                       wheel_sys *y)
{
    memset(y, 0, sizeof *y);
    y->a11 = 1.0;
    y->K = iw;
    y->iK = 1.0 / iw;
    y->R = iw * w->omega + h * tdrive;
    y->lim = h * tb * y->iK;
}

/* Brake as Coulomb friction on a spin the rest would make om: held at 0
 * within lim, else reduced by lim towards 0. */
static double brake_clip(double om, double lim)
{
    if (fabs(om) <= lim)
        return 0.0;
    return om - (om > 0 ? lim : -lim);
}

/* The spins of the four wheels, coupled through the driveline. The
 * turbine (and gearbox input) turns at w_t = G sum s_j Omega_j (open
 * differentials: the mean of an axle's wheels), so its kinetic energy
 * J_t w_t^2 / 2 adds the rank-one inertia J_t G^2 s s^T to the wheels'
 * (FWD, s = 1/2: J_t G^2 / 4 on each entry: the sum mode gets J_t G^2 / 2 per
 * wheel, the wheel-against-wheel mode nothing), and the shaft torque's
 * slope in the turbine speed the rank-one -h kd s s^T. With
 * c = J_t G^2 - h kd and u = sum s_j Omega_j, wheel i's equation is
 *     K_i Omega_i+ + s_i c (u+ - u) = R_i   (brake-clipped),
 * one scalar equation in du = u+ - u, monotone and piecewise linear:
 * solved by Newton on its pieces (exact within at most a few steps). */
static void wheel_spins(const double s[VD_NWHEEL], double c, const wheel_sys y[VD_NWHEEL],
                        const double om0[VD_NWHEEL], double om[VD_NWHEEL], double free[VD_NWHEEL])
{
    double u = 0.0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        free[i] = y[i].R * y[i].iK; /* an undriven wheel: this is all */
        om[i] = brake_clip(free[i], y[i].lim);
        if (s[i] != 0.0)
            u += s[i] * om0[i];
    }
    if (c == 0.0)
        return;
    /* no wheel braked: one linear solve (Sherman-Morrison) */
    double sr = 0.0, ss = 0.0, lims = 0.0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        sr += s[i] * free[i];
        ss += s[i] * s[i] * y[i].iK;
        lims += s[i] * y[i].lim;
    }
    double du = 0.0;
    if (lims == 0.0) {
        du = (sr - u) / (1.0 + c * ss);
        for (int i = 0; i < VD_NWHEEL; i++)
            if (s[i] != 0.0)
                om[i] = free[i] = (y[i].R - s[i] * c * du) * y[i].iK;
        return;
    }
    for (int it = 0; it < 8; it++) {
        double gsum = -u - du, slope = -1.0;
        for (int i = 0; i < VD_NWHEEL; i++) {
            if (s[i] == 0.0)
                continue;
            free[i] = (y[i].R - s[i] * c * du) * y[i].iK;
            om[i] = brake_clip(free[i], y[i].lim);
            gsum += s[i] * om[i];
            if (om[i] != 0.0)
                slope -= s[i] * s[i] * c * y[i].iK;
        }
        if (!(fabs(gsum) > 1e-12 * (fabs(u) + 1.0))) /* done (or not finite: the guard's) */
            return;
        du -= gsum / slope;
    }
}

/* After the spin: the deflections, the dynamic forces and the outputs. */
static void rolling_finish(const wheel_in *a, const vd_tire_out *tf, double h,
                           const wheel_sys *y, double om, vd_wheel_state *w, vd_wheel_out *wo,
                           double *fxd_out, double *fyd_out)
{
    const vd_tire_params *t = a->t;
    double rd = a->rd, vx = a->vx, vy = a->vy;
    double xe = (y->b1 - y->a12 * om) / y->a11;
    double xed = y->A * xe + y->B * (vx - rd * om) + y->C;
    w->xe = xe;
    double fxd = t->cx * xe + t->dx * xed;
    /* lateral deflection, implicit scalar */
    double Dy = tf->ny * t->dy + tf->f;
    double iDy = 1.0 / Dy;
    double Ay = -tf->ny * t->cy * iDy, By = -tf->f * iDy;
    double Cy = tf->ny * tf->fy0 * iDy; /* the secant's offset */
    if (y->lam != 0.0) {                /* as in rolling_setup */
        Cy *= 1.0 - y->lam;
        Ay *= 1.0 - y->lam;
        By = (1.0 - y->lam) * By - y->lam;
    }
    double ye = (w->ye + h * (By * vy + Cy)) / (1.0 - h * Ay);
    double yed = Ay * ye + By * vy + Cy;
    w->ye = ye;
    double fyd = t->cy * ye + t->dy * yed;
    /* the dynamic forces can never exceed what friction allows */
    double fcap = a->fmax_per_mu * a->fz * a->mu;
    double fh = sqrt(fxd * fxd + fyd * fyd);
    if (fh > fcap) {
        double sc = fcap / fh;
        fxd *= sc;
        fyd *= sc;
    }
    wo->fx = fxd;
    wo->fy = fyd;
    wo->fz = a->fz;
    wo->tire_range = tf->range;
    /* the aligning torque follows the dynamic side force at the trail's
     * lever (scaling mz by fyd / fy, as before, blew up where a camber
     * thrust or a shift puts fy through zero with mz not: a 1-step kick
     * of the body's yaw and of the steering) */
    wo->mz = tf->mz + tf->mz_fy * (fyd - tf->fy);
    double vw = rd * om;
    double den = fabs(vx) > fabs(vw) ? fabs(vx) : fabs(vw);
    if (den < 0.5)
        den = 0.5;
    wo->slip = (vw - vx) / den;
    *fxd_out = fxd;
    *fyd_out = fyd;
}

/* A wheel off the ground: no forces, the deflections relax at once. */
static void free_finish(double fz, vd_wheel_state *w, vd_wheel_out *wo, double *fxd, double *fyd)
{
    w->xe = w->ye = 0.0;
    *fxd = *fyd = 0.0;
    wo->fx = wo->fy = wo->mz = 0.0;
    wo->fz = fz;
    wo->tire_range = 0;
    wo->slip = 0.0;
}

/* Wheel i's tire carries load (its tangential forces on): the rolling
 * solve; else the free one (in the air, or the test switch). */
static int wheel_rolling(const vd_step_ctx *c, int i)
{
    return !c->no_tire_forces && c->fz[i] > 0.0;
}

/* Wheel i's inputs from the stages before. */
static void wheel_input(const vd_vehicle_params *p, const vd_model_geom *g, const vd_step_ctx *c,
                        const vd_vehicle_state *s, int i, wheel_in *a)
{
    int ax = vd_axle_of(i);
    a->tdrive = g->drive_share[i] * c->dr.shaft_torque;
    a->iw = g->iw[i];
    a->tb = g->brake_gain[i] * s->w[i].p_brake;
    a->t = &p->tire[ax];
    a->fz = c->fz[i];
    a->mu = c->mu[i];
    a->vx = c->vxc[i];
    a->vy = c->vyc[i];
    a->rd = c->rd[i];
    a->rs = c->rs[i];
    a->fmax_per_mu = g->fmax_per_mu[ax];
}

void vd_wheels_stage(const vd_vehicle_params *p, const vd_model_geom *g, vd_vehicle_state *s,
                     vd_step_ctx *c, vd_vehicle_out *out)
{
    /* the tire forces first, all four (the model is called through a
     * pointer: nothing of the solve is live across the calls) */
    vd_tire_out tf[VD_NWHEEL];
    int rolling[VD_NWHEEL];
    for (int i = 0; i < VD_NWHEEL; i++) {
        rolling[i] = wheel_rolling(c, i);
        if (rolling[i])
            tire_forces(&p->tire[vd_axle_of(i)], &g->tire[vd_axle_of(i)], c, i, s->w[i].omega,
                        &tf[i]);
    }
    wheel_in a[VD_NWHEEL];
    wheel_sys y[VD_NWHEEL];
    double om0[VD_NWHEEL], om[VD_NWHEEL], free[VD_NWHEEL];
    for (int i = 0; i < VD_NWHEEL; i++) {
        wheel_input(p, g, c, s, i, &a[i]);
        om0[i] = s->w[i].omega;
        if (rolling[i])
            rolling_setup(&a[i], &tf[i], c->h, &s->w[i], &y[i]);
        else
            free_setup(a[i].iw, a[i].tdrive, a[i].tb, c->h, &s->w[i], &y[i]);
    }
    /* the shaft torque c->dr was evaluated at the predicted spins
     * c->spin_mid (powertrain.c): its slope kd_common acts from there,
     * T = T(u_m) + kd (u+ - u_m), while the solve's term (wheel_spins)
     * reads from the start u: the difference kd (u_m - u) goes to the
     * right-hand sides */
    if (c->kd_common != 0.0) {
        double du = 0.0;
        for (int i = 0; i < VD_NWHEEL; i++)
            du += g->drive_share[i] * (c->spin_mid[i] - om0[i]);
        for (int i = 0; i < VD_NWHEEL; i++)
            y[i].R -= g->drive_share[i] * c->h * c->kd_common * du;
    }
    double G = c->dr.ratio;
    wheel_spins(g->drive_share,
                G * G * p->powertrain.converter.turbine_inertia - c->h * c->kd_common, y, om0,
                om, free);
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_wheel_state *w = &s->w[i];
        vd_wheel_out *wo = &out->w[i];
        /* held by the brake: the torque it takes to hold the wheel (a
         * wheel in the air: none is reported) */
        wo->locked = om[i] == 0.0 && a[i].tb > 0.0;
        wo->brake_torque = a[i].tb;
        if (wo->locked)
            wo->brake_torque = rolling[i] ? fabs(free[i]) * y[i].K / c->h : 0.0;
        wo->drive_torque = a[i].tdrive;
        w->omega = om[i];
        c->wdot[i] = (om[i] - om0[i]) / c->h;
        if (rolling[i])
            rolling_finish(&a[i], &tf[i], c->h, &y[i], om[i], w, wo, &c->fxd[i], &c->fyd[i]);
        else
            free_finish(c->fz[i], w, wo, &c->fxd[i], &c->fyd[i]);
    }
}

void vd_wheels_end(vd_vehicle_state *s, const vd_vehicle_state *s0, const vd_step_ctx *c,
                   const vd_vehicle_out *out)
{
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_wheel_state *w = &s->w[i];
        const vd_wheel_state *w0 = &s0->w[i];
        if (wheel_rolling(c, i)) {
            w->xe = vd_at_end(w0->xe, w->xe);
            w->ye = vd_at_end(w0->ye, w->ye);
        } /* else in the air: relaxed at once (free_finish), at the end too */
        double om = vd_at_end(w0->omega, w->omega);
        /* the brake is Coulomb friction: a wheel it held at the midpoint
         * (in the air too, where no holding torque is reported) is held at
         * the end, and one it stops within the step stops at 0 */
        const vd_wheel_out *wo = &out->w[i];
        if (wo->locked || (wo->brake_torque > 0.0 && om * w0->omega < 0.0))
            om = 0.0;
        w->omega = om;
    }
}
