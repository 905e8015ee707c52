/* vdtest — the start state: static (or quasi-static) equilibrium of the car
 * on the road under it, before t = 0.
 *
 * The residual is the model's own: the step's stages run on a trial state
 * with a vanishing step (EQ_H: the implicit solves return the forces and
 * rates at the state), and vd_bodies_accel gives the chassis' and
 * carriers' accelerations. A damped Newton iteration with a
 * finite-difference Jacobian drives them to zero; the Jacobian is kept
 * while it serves (eq_solve). So whatever the stages
 * compute (carrier directions e_i, kinematics tables, tire model, road
 * shape) the start is an equilibrium of the same equations the step
 * integrates; nothing here copies their formulas.
 *
 * Unknowns and equations:
 *  - the pose: sprung-CG height Z, roll, pitch and the four carrier
 *    travels (7) against the accelerations w', p', q' and the four
 *    carriers' zeta'' (7). X, Y and yaw are given. The remaining
 *    accelerations u', v', r' are free: a car that is not held (brakes
 *    off on a slope, a moving start) starts in the pose of the
 *    acceleration its forces give it (d'Alembert);
 *  - held at rest (speed 0, brakes on): also the tread deflections, as the
 *    rigid in-plane shift (ux, uy, u_psi) of the chassis against the stuck
 *    contact patches, against u', v', r' (10 x 10). A tread patch at rest
 *    sticks (wheels.c), so each tire then acts as the springs cx, cy and
 *    the deflections of a rigid shift are what a car lowered onto the road
 *    and released would take; they carry the downhill and the crossfall
 *    force.
 *  - moving: also per wheel the spin and the tread deflection xe against
 *    the spin acceleration and the deflection rate (8), and the engine
 *    speed against its rate (1; 16 x 16 in all): the wheels roll at the
 *    slip that carries the drive (or brake) torque of the first inputs, the
 *    tread holds that force, the converter is at its operating point. The
 *    car's u' is what those forces give (~0 when the first throttle holds
 *    the speed, as the maneuvers' speed control's feed-forward does), and
 *    the pose carries the squat or dive of it. In neutral the engine speed
 *    is left as it is (15 x 15).
 * Wheel spins: zero at rest. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

/* The step of a residual evaluation: short, so that nothing moves on it,
 * but long enough that a rate taken as (x(h) - x) / h keeps its digits for
 * a state as large as the engine speed (300 rad/s: 6e-8 rad/s^2). It does
 * not move the solution: for the linearly implicit solves a state is a
 * fixed point of the step exactly when its rates vanish. */
#define EQ_H 1e-6
#define EQ_DQ 1e-7          /* finite-difference step, relative to max(1, |q|) [m, rad, rad/s] */
#define EQ_TOL 1e-7         /* converged: max |rate| [m/s^2, rad/s^2, m/s] */
#define EQ_ITER 40          /* Newton iterations at most */
#define EQ_NQ_MAX 16        /* unknowns at most */
#define EQ_CHORD_GAIN 0.1   /* a kept Jacobian serves while each step cuts the residual 10x */
#define EQ_BROYDEN_GAIN 0.9 /* below 10x, Broyden's update while a step gains 10 % */

typedef struct eq_problem {
    vd_model *m;
    const vd_vehicle_inputs *in;
    vd_vehicle_state s0; /* the state the trial states start from */
    int nq; /* 7: pose only; 10: with the tread shift; 15: rolling; 16: and the engine */
    double spin[VD_NWHEEL]; /* rolling spin at the last trial: contact speed / rD [rad/s] */
    double vel[3];          /* the start velocity, inertial: along the road [m/s] */
    /* The outputs the stages read from the step before (the tire forces
     * the steering's kingpin moment and the K&C compliances take): held
     * fixed while a Newton step's residuals are evaluated, so that the
     * residual is a function of the unknowns alone, and updated after each
     * step (a fixed point: at the solution they are the solution's own). */
    vd_vehicle_out out0;
    vd_mass_cache mc; /* the mass matrix's factors at the last residual's travels */
} eq_problem;

/* Trial state from the unknowns: the pose into s (rolling: also the spins,
 * deflections and engine speed). */
static void eq_apply_pose(const eq_problem *e, const double *q, vd_vehicle_state *s)
{
    *s = e->s0;
    s->pos[2] = q[0];
    s->ang[0] = q[1];
    s->ang[1] = q[2];
    for (int i = 0; i < VD_NWHEEL; i++)
        s->w[i].zeta = q[3 + i];
    if (e->nq >= 15)
        for (int i = 0; i < VD_NWHEEL; i++) {
            s->w[i].xe = q[7 + 2 * i];
            s->w[i].omega = q[8 + 2 * i];
        }
    if (e->nq == 16)
        s->engine_speed = q[15];
}

/* The tread deflections of the rigid in-plane shift u = (ux, uy, u_psi)
 * (body axes): the contact point i is displaced by d = (ux, uy, 0) +
 * u_psi z x rho_c,i relative to its patch, and the deflection is -d in the
 * contact frame (a stuck patch: xe' = -vs). */
static void eq_tread(const double *u, const vd_step_ctx *c, vd_vehicle_state *s)
{
    for (int i = 0; i < VD_NWHEEL; i++) {
        const double *r = c->rhoc[i];
        double d[3] = {u[0] - u[2] * r[1], u[1] + u[2] * r[0], 0.0};
        s->w[i].xe = -vd_dot(d, c->ex[i]);
        s->w[i].ye = -vd_dot(d, c->ey[i]);
    }
}

/* The equations of the problem from the stages' results (the step that
 * vanished left the state moved by EQ_H times its rates), and the trial
 * state back in m->s (the deflections as the stages hold them at the
 * pose). */
static void eq_equations(const eq_problem *e, const double *q, const vd_step_ctx *c, double *r)
{
    vd_vehicle_state *s = &e->m->s, keep = *s;
    eq_apply_pose(e, q, s);
    for (int i = 0; i < VD_NWHEEL; i++) {
        s->w[i].ye = keep.w[i].ye;
        if (e->nq == 10)
            s->w[i].xe = keep.w[i].xe;
    }
    r[0] = c->acc[2]; /* w' */
    r[1] = c->acc[3]; /* p' */
    r[2] = c->acc[4]; /* q' */
    for (int i = 0; i < VD_NWHEEL; i++)
        r[3 + i] = c->zdd[i];
    if (e->nq == 10) {
        r[7] = c->acc[0]; /* u' */
        r[8] = c->acc[1]; /* v' */
        r[9] = c->acc[5]; /* r' */
    } else if (e->nq >= 15) {
        for (int i = 0; i < VD_NWHEEL; i++) {
            r[7 + 2 * i] = c->wdot[i];                           /* Omega' */
            r[8 + 2 * i] = (keep.w[i].xe - q[7 + 2 * i]) / EQ_H; /* xe' */
        }
    }
    if (e->nq == 16)
        r[15] = (keep.engine_speed - q[15]) / EQ_H;
}

/* The stages of vd_model_step on the trial state, accelerations into r
 * (the nq equations). Leaves the trial state in m->s and its outputs in
 * m->out. Nonzero when the mass matrix is not positive definite. */
static int eq_residual(eq_problem *e, const double *q, double *r)
{
    vd_model *m = e->m;
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    vd_vehicle_state *s = &m->s;
    vd_vehicle_out *out = &m->out;
    *out = e->out0;
    eq_apply_pose(e, q, s);
    vd_step_ctx c;
    memset(&c, 0, sizeof c);
    c.h = EQ_H;
    c.t0 = s->t;
    c.t1 = s->t + EQ_H;
    c.s0 = NULL;
    for (int i = 0; i < VD_NWHEEL; i++) /* the powertrain at the trial spins */
        c.spin_mid[i] = s->w[i].omega;
    c.spin_mid[VD_NWHEEL] = s->engine_speed;
    c.damping = !m->sw.no_damping;
    c.no_tire_forces = m->sw.no_tire_forces;
    c.env = e->in ? e->in->env : NULL; /* the simulator's surface (model.h) */
    vd_model_rotation(m, c.R, c.trig);
    vd_mulvt(c.R, e->vel, s->vel); /* the pose turns the body axes under it */
    e->s0.vel[0] = s->vel[0];
    e->s0.vel[1] = s->vel[1];
    e->s0.vel[2] = s->vel[2];
    vd_steering_stage(p, g, s, e->in, &c, out);
    vd_kc_stage(p, g, s, m->kc_hint, &c, out);
    vd_contact_stage(p, g, s, m->road, m->road_hint, &c, out);
    if (e->nq == 10)
        eq_tread(q + 7, &c, s);
    vd_brakes_stage(p, s, e->in, &c, out);
    vd_powertrain_stage(p, g, s, e->in, m->curve_hint, &c, out);
    vd_wheels_stage(p, g, s, &c, out);
    vd_suspension_stage(p, g, s, &c);
    vd_aero_stage(&p->aero, g, s, &c);
    /* the mass matrix is a function of the travels alone: the factors of
     * the last residual serve where they are the same to the bit (the
     * columns of the Jacobian that move no carrier) */
    for (int i = 0; i < VD_NWHEEL && e->mc.valid; i++)
        if (s->w[i].zeta != e->mc.zeta[i])
            e->mc.valid = 0;
    if (vd_bodies_accel(p, g, &e->mc, s, e->in, &c, out) != 0)
        return -1;
    eq_equations(e, q, &c, r);
    out->speed = hypot(s->vel[0], s->vel[1]);
    for (int i = 0; i < VD_NWHEEL; i++)
        e->spin[i] = c.vxc[i] / c.rd[i];
    return 0;
}

static double eq_norm(const double *r, int n)
{
    double x = 0.0;
    for (int k = 0; k < n; k++)
        x = fmax(x, fabs(r[k]));
    return x;
}

/* LU factors of A (n x n, partial pivoting) in place, the row exchanges
 * in piv. Nonzero when singular. */
static int eq_lu_factor(double A[EQ_NQ_MAX][EQ_NQ_MAX], int *piv, int n)
{
    for (int k = 0; k < n; k++) {
        int p = k;
        for (int i = k + 1; i < n; i++)
            if (fabs(A[i][k]) > fabs(A[p][k]))
                p = i;
        if (!(fabs(A[p][k]) > 0.0))
            return -1;
        piv[k] = p;
        for (int j = 0; j < n; j++) {
            double t = A[k][j];
            A[k][j] = A[p][j];
            A[p][j] = t;
        }
        for (int i = k + 1; i < n; i++) {
            double f = A[i][k] / A[k][k];
            A[i][k] = f;
            for (int j = k + 1; j < n; j++)
                A[i][j] -= f * A[k][j];
        }
    }
    return 0;
}

/* x = A^-1 b from the factors of eq_lu_factor, in place in b. */
static void eq_lu_solve(double A[EQ_NQ_MAX][EQ_NQ_MAX], const int *piv, double *b, int n)
{
    for (int k = 0; k < n; k++) { /* the row exchanges first (whole rows moved) */
        double t = b[k];
        b[k] = b[piv[k]];
        b[piv[k]] = t;
    }
    for (int k = 0; k < n; k++)
        for (int i = k + 1; i < n; i++)
            b[i] -= A[i][k] * b[k];
    for (int k = n - 1; k >= 0; k--) {
        double s = b[k];
        for (int j = k + 1; j < n; j++)
            s -= A[k][j] * b[j];
        b[k] = s / A[k][k];
    }
}

/* The Jacobian of the residual at q (residual r) by forward differences.
 * Nonzero when a trial state fails. */
static int eq_jacobian(eq_problem *e, const double *q, const double *r,
                       double J[EQ_NQ_MAX][EQ_NQ_MAX])
{
    int n = e->nq;
    double qt[EQ_NQ_MAX], rt[EQ_NQ_MAX];
    for (int j = 0; j < n; j++) {
        memcpy(qt, q, sizeof qt);
        double d = EQ_DQ * fmax(1.0, fabs(q[j]));
        qt[j] += d;
        if (eq_residual(e, qt, rt) != 0)
            return -1;
        for (int i = 0; i < n; i++)
            J[i][j] = (rt[i] - r[i]) / d;
    }
    return 0;
}

/* One damped step q - J^-1 r from q (residual r, norm *nr) with the
 * factored J; returns 0 when it improved the residual. */
static int eq_newton_step(eq_problem *e, double J[EQ_NQ_MAX][EQ_NQ_MAX], const int *piv,
                          double *q, double *r, double *nr)
{
    int n = e->nq;
    double dq[EQ_NQ_MAX], qt[EQ_NQ_MAX], rt[EQ_NQ_MAX];
    for (int i = 0; i < n; i++)
        dq[i] = -r[i];
    eq_lu_solve(J, piv, dq, n);
    for (double a = 1.0; a > 1e-3; a *= 0.5) {
        for (int k = 0; k < n; k++)
            qt[k] = q[k] + a * dq[k];
        if (eq_residual(e, qt, rt) != 0)
            return -1;
        double nt = eq_norm(rt, n);
        if (nt < *nr) {
            memcpy(q, qt, sizeof qt);
            memcpy(r, rt, sizeof rt);
            *nr = nt;
            return 0;
        }
    }
    return -1;
}

/* Broyden's rank-one update of J (unfactored, n x n) for the step dq that
 * moved the residual by dr: J + (dr - J dq) dq^T / (dq^T dq). */
static void eq_broyden(double J[EQ_NQ_MAX][EQ_NQ_MAX], const double *dq, const double *dr, int n)
{
    double qq = 0.0;
    for (int k = 0; k < n; k++)
        qq += dq[k] * dq[k];
    if (!(qq > 0.0))
        return;
    for (int i = 0; i < n; i++) {
        double u = dr[i];
        for (int k = 0; k < n; k++)
            u -= J[i][k] * dq[k];
        u /= qq;
        for (int k = 0; k < n; k++)
            J[i][k] += u * dq[k];
    }
}

/* Newton from q until converged or stuck; the best state is left in m->s.
 * The Jacobian is kept while it serves (a chord iteration: each step then
 * costs one residual, not nq + 1); where a step with it gains less than
 * EQ_CHORD_GAIN it is corrected by Broyden's update for that step (no
 * residual: the step itself measured how the residual moves along it), and
 * taken again by differences where a step gains less than EQ_BROYDEN_GAIN
 * or fails. */
static double eq_solve(eq_problem *e, double *q)
{
    double r[EQ_NQ_MAX], nr, J[EQ_NQ_MAX][EQ_NQ_MAX], Jd[EQ_NQ_MAX][EQ_NQ_MAX];
    double q0[EQ_NQ_MAX], r0[EQ_NQ_MAX];
    int n = e->nq, piv[EQ_NQ_MAX];
    int fresh = 0; /* J: 0 none, 1 taken at q, 2 kept from before, 3 updated */
    e->out0 = e->m->out;
    if (eq_residual(e, q, r) != 0)
        return INFINITY;
    nr = eq_norm(r, n);
    for (int it = 0; it < EQ_ITER && nr > EQ_TOL; it++) {
        if (!fresh) {
            if (eq_jacobian(e, q, r, Jd) != 0)
                break;
            fresh = 1;
        }
        if (fresh != 2) { /* factors of a new or updated Jd */
            memcpy(J, Jd, sizeof J);
            if (eq_lu_factor(J, piv, n) != 0) {
                if (fresh == 1)
                    break;
                fresh = 0;
                continue;
            }
        }
        double before = nr;
        memcpy(q0, q, sizeof q0);
        memcpy(r0, r, sizeof r0);
        if (eq_newton_step(e, J, piv, q, r, &nr) != 0) {
            if (fresh == 1)
                break; /* a new Jacobian does not help either */
            fresh = 0; /* try again with a new one */
            continue;
        }
        e->out0 = e->m->out; /* the forces of the accepted point */
        if (eq_residual(e, q, r) != 0)
            return INFINITY;
        nr = eq_norm(r, n);
        if (nr < EQ_CHORD_GAIN * before) {
            fresh = 2;
        } else if (nr < EQ_BROYDEN_GAIN * before) {
            double dq[EQ_NQ_MAX], dr[EQ_NQ_MAX];
            for (int k = 0; k < n; k++) {
                dq[k] = q[k] - q0[k];
                dr[k] = r[k] - r0[k];
            }
            eq_broyden(Jd, dq, dr, n);
            fresh = 3;
        } else {
            fresh = 0;
        }
    }
    eq_residual(e, q, r); /* m->s and m->out at the best point */
    return nr;
}

/* The unknowns of a state (its pose; the tread shift u given). */
static void eq_pose_of(const vd_vehicle_state *s, const double u[3], double *q)
{
    q[0] = s->pos[2];
    q[1] = s->ang[0];
    q[2] = s->ang[1];
    for (int i = 0; i < VD_NWHEEL; i++)
        q[3 + i] = s->w[i].zeta;
    for (int k = 0; k < 3; k++)
        q[7 + k] = u[k];
}

/* First guess of the pose: the plane through the road heights under the
 * four wheels of the car as vd_model_init placed it (level, on Z = its
 * height at rest): roll and pitch of that plane, Z from the plane under the
 * sprung CG. */
static void eq_guess(const vd_model *m, const vd_vehicle_inputs *in, double *q)
{
    const vd_model_geom *g = &m->g;
    const vd_vehicle_state *s = &m->s;
    double R[3][3], trig[4], hgt[VD_NWHEEL], x[VD_NWHEEL], y[VD_NWHEEL];
    vd_model_rotation(m, R, trig);
    for (int i = 0; i < VD_NWHEEL; i++) {
        double pw[3], n[3], mu;
        int hint = 0;
        vd_mulv(R, g->r_wheel[i], pw);
        x[i] = g->r_wheel[i][0];
        y[i] = g->r_wheel[i][1];
        vd_road_query(m->road, s->pos[0] + pw[0], s->pos[1] + pw[1], &hint, &hgt[i], n, &mu,
                      NULL, NULL);
        if (in->env) /* the simulator's surface (model.h) */
            vd_wheel_env_apply(in->env, i, &hgt[i], n, &mu);
    }
    double hf = 0.5 * (hgt[VD_FL] + hgt[VD_FR]), hr = 0.5 * (hgt[VD_RL] + hgt[VD_RR]);
    double hl = 0.5 * (hgt[VD_FL] + hgt[VD_RL]), hrt = 0.5 * (hgt[VD_FR] + hgt[VD_RR]);
    double xf = x[VD_FL], xr = x[VD_RL], yl = 0.5 * (y[VD_FL] + y[VD_RL]);
    double yr = 0.5 * (y[VD_FR] + y[VD_RR]);
    double slope_x = (hf - hr) / (xf - xr), slope_y = (hl - hrt) / (yl - yr);
    double hcg = hr - slope_x * xr + 0.5 * (hl + hrt) - 0.5 * (hf + hr);
    q[0] = hcg + g->hs * sqrt(1.0 + slope_x * slope_x + slope_y * slope_y);
    q[1] = atan(slope_y);
    q[2] = -atan(slope_x); /* ISO: + nose down */
    for (int i = 0; i < VD_NWHEEL; i++)
        q[3 + i] = 0.0;
    for (int k = 7; k < EQ_NQ_MAX; k++)
        q[k] = 0.0;
}

/* The start velocity v0 along the road under the sprung CG: the heading
 * (yaw) projected onto the road plane there, inertial axes. A body-axes
 * velocity (v0, 0, 0) would climb out of (or dive into) a slope the pose
 * pitches the body to, or a flat road when the drive squats it. */
static void eq_start_velocity(const vd_model *m, double v0, double vel[3])
{
    double n[3], hgt, mu, sy, cy;
    int hint = 0;
    vd_road_query(m->road, m->s.pos[0], m->s.pos[1], &hint, &hgt, n, &mu, NULL, NULL);
    vd_sincos(m->s.ang[2], &sy, &cy);
    double hd[3] = {cy, sy, 0.0}, hn = vd_dot(hd, n);
    for (int k = 0; k < 3; k++)
        vel[k] = hd[k] - hn * n[k];
    double l = v0 / sqrt(vd_dot(vel, vel));
    for (int k = 0; k < 3; k++)
        vel[k] *= l;
}

/* Pose (and tread) solve; then, for a moving car, the wheels rolling at the
 * contact speed over rD of the solved pose and the pose again. */
double vd_model_equilibrium(vd_model *m, const vd_vehicle_inputs *in)
{
    if (!m->road)
        return INFINITY; /* no road: the level start of vd_model_init stays */
    vd_vehicle_inputs none;
    if (!in) {
        memset(&none, 0, sizeof none);
        none.neutral = 1;
        in = &none;
    }
    eq_problem e;
    e.m = m;
    e.mc.valid = 0;
    e.in = in;
    double v0 = m->s.vel[0];
    int held = v0 == 0.0 && in->brake_pedal > 0.0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_wheel_state *w = &m->s.w[i];
        w->xe = w->ye = 0.0;
        w->zeta_dot = 0.0;
        /* held at rest: the pressure the pedal holds (no ABS at rest) */
        w->p_brake = held ? in->brake_pedal * m->p->brakes.max_pressure : 0.0;
        if (v0 == 0.0)
            w->omega = 0.0;
    }
    memset(m->s.rate, 0, sizeof m->s.rate);
    eq_start_velocity(m, v0, e.vel);
    e.s0 = m->s;
    e.nq = held ? 10 : 7;
    double q[EQ_NQ_MAX];
    if ((m->s.ang[0] == 0.0 && m->s.ang[1] == 0.0) || in->env) {
        eq_guess(m, in, q); /* the level start of vd_model_init, or a simulator's surface */
    } else {                /* a pose solved before (another inputs' equilibrium) */
        double u[3] = {0.0, 0.0, 0.0};
        eq_pose_of(&m->s, u, q);
    }
    double nr = eq_solve(&e, q);
    if (v0 != 0.0) { /* rolling, from the spins of that pose */
        e.s0 = m->s;
        e.nq = in->neutral ? 15 : 16; /* in neutral the engine idles on its own */
        for (int i = 0; i < VD_NWHEEL; i++) {
            q[7 + 2 * i] = 0.0;
            q[8 + 2 * i] = e.spin[i];
        }
        q[15] = m->s.engine_speed;
        nr = eq_solve(&e, q);
    }
    vd_model_forget(m); /* a new state: nothing of a step before to extrapolate from */
    return nr;
}
