/* vdtest — the full-car multibody model (VEDYNA class).
 *
 * Nine rigid bodies in minimal coordinates: the chassis (sprung mass, 6 DOF,
 * body-frame velocities), four wheel carriers (unsprung masses) moving along
 * a body-fixed direction e_i relative to the chassis (1 DOF each), four
 * wheels spinning on the carriers (1 DOF each). The equations of motion
 * come from Kane's (Jourdain's) principle with the partial velocities
 *   v_i = V + W x rho_i + zeta_dot_i e_i.
 * The mass matrix of chassis + carriers (10 x 10) is reduced to 6 x 6 by
 * eliminating the carrier rows (their block is diagonal) and solved by
 * Cholesky; the wheel spins are solved per wheel together with the tire's
 * longitudinal deflection (2 x 2, linearly implicit). Suspension forces are
 * internal: they enter only the carrier equations. The carrier direction
 * e_i = (0, +-2 h_rc / t, 1) puts the kinematic roll centre at h_rc: a
 * lateral tire force then also pushes on the carrier (jacking).
 *
 * Integration: semi-implicit (symplectic) Euler: velocities from the forces
 * at the current positions, then positions from the new velocities; stiff
 * tire/wheel/brake/engine states linearly implicit. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "internal.h"
#include "vdtest/model.h"
#include "vdtest/vmath.h"

#define G_ACC 9.80665

static inline void cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* R = Rz(psi) Ry(theta) Rx(phi): body -> inertial; trig: sin/cos of roll,
 * pitch (optional output). */
static void rotation_trig(const double ang[3], double R[3][3], double trig[4])
{
    double sf, cf, st, ct, sp, cp;
    vd_sincos(ang[0], &sf, &cf);
    vd_sincos(ang[1], &st, &ct);
    vd_sincos(ang[2], &sp, &cp);
    if (trig) {
        trig[0] = sf;
        trig[1] = cf;
        trig[2] = st;
        trig[3] = ct;
    }
    R[0][0] = cp * ct;
    R[0][1] = cp * st * sf - sp * cf;
    R[0][2] = cp * st * cf + sp * sf;
    R[1][0] = sp * ct;
    R[1][1] = sp * st * sf + cp * cf;
    R[1][2] = sp * st * cf - cp * sf;
    R[2][0] = -st;
    R[2][1] = ct * sf;
    R[2][2] = ct * cf;
}

/* The rotation of the current attitude, computed once per attitude. */
static void rotation_of(const vd_model *mc, double R[3][3], double trig[4])
{
    vd_model *m = (vd_model *)mc; /* cache only; the state is not touched */
    const double *a = m->s.ang;
    if (!m->rot_valid || a[0] != m->rot_ang[0] || a[1] != m->rot_ang[1] || a[2] != m->rot_ang[2]) {
        rotation_trig(a, m->rot, m->rot_trig);
        memcpy(m->rot_ang, a, sizeof m->rot_ang);
        m->rot_valid = 1;
    }
    memcpy(R, m->rot, sizeof m->rot);
    if (trig)
        memcpy(trig, m->rot_trig, sizeof m->rot_trig);
}

static inline void mulv(double R[3][3], const double v[3], double o[3])
{
    o[0] = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
    o[1] = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
    o[2] = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
}

static inline void mulvt(double R[3][3], const double v[3], double o[3])
{
    o[0] = R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2];
    o[1] = R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2];
    o[2] = R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2];
}

static int axle_of(int i)
{
    return i >= 2;
}

static double track_of(const vd_vehicle_params *p, int i)
{
    return axle_of(i) ? p->track_rear : p->track_front;
}

static double side_of(int i)
{
    return (i & 1) ? -1.0 : 1.0; /* FL, RL left (+y) */
}

/* Cholesky factor of a symmetric positive definite 6x6 matrix, in place
 * (lower triangle). */
static int chol6_factor(double A[6][6])
{
    for (int j = 0; j < 6; j++) {
        double d = A[j][j];
        for (int k = 0; k < j; k++)
            d -= A[j][k] * A[j][k];
        if (!(d > 0.0))
            return -1;
        d = sqrt(d);
        A[j][j] = d;
        for (int i = j + 1; i < 6; i++) {
            double s = A[i][j];
            for (int k = 0; k < j; k++)
                s -= A[i][k] * A[j][k];
            A[i][j] = s / d;
        }
    }
    return 0;
}

static void chol6_solve_factored(double L[6][6], const double inv_l[6], double b[6])
{
    for (int i = 0; i < 6; i++) {
        double s = b[i];
        for (int k = 0; k < i; k++)
            s -= L[i][k] * b[k];
        b[i] = s * inv_l[i];
    }
    for (int i = 5; i >= 0; i--) {
        double s = b[i];
        for (int k = i + 1; k < 6; k++)
            s -= L[k][i] * b[k];
        b[i] = s * inv_l[i];
    }
}

/* Assemble the mass matrix of chassis + carriers at the current travel,
 * eliminate the (diagonal) carrier block and factorise the 6x6 rest. */
static int mass_factor(vd_model *m)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    vd_mass_cache *mc = &m->mc;
    double (*M6)[6] = mc->L;
    memset(mc->L, 0, sizeof mc->L);
    const vd_inertia_params *I = &p->inertia;
    M6[3][3] = I->roll;
    M6[4][4] = I->pitch;
    M6[5][5] = I->yaw;
    M6[5][3] = -I->xz;
    for (int k = 0; k < 3; k++)
        M6[k][k] = p->mass;
    for (int i = 0; i < VD_NWHEEL; i++) {
        double mi = g->mu_[i], r[3];
        const double *e = g->e_dir[i];
        mc->zeta[i] = m->s.w[i].zeta;
        for (int k = 0; k < 3; k++)
            r[k] = g->r_wheel[i][k] + mc->zeta[i] * e[k];
        /* V-W coupling -m [rho]x and the carriers' inertia about the CG */
        double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
        double r2 = dot(r, r);
        /* only the lower triangle: all chol6_factor reads */
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                M6[3 + b][a] -= mi * S[a][b];
                if (b <= a)
                    M6[3 + a][3 + b] += mi * ((a == b ? r2 : 0.0) - r[a] * r[b]);
            }
        double re[3];
        cross(r, e, re);
        for (int k = 0; k < 3; k++) {
            mc->b[i][k] = mi * e[k];
            mc->b[i][3 + k] = mi * re[k];
        }
        mc->d[i] = mi * dot(e, e);
        mc->inv_d[i] = 1.0 / mc->d[i];
        for (int a = 0; a < 6; a++)
            mc->bd[i][a] = mc->b[i][a] / mc->d[i];
        for (int a = 0; a < 6; a++)
            for (int b = 0; b <= a; b++)
                M6[a][b] -= mc->bd[i][a] * mc->b[i][b];
    }
    mc->valid = chol6_factor(M6) == 0;
    for (int k = 0; k < 6; k++)
        mc->inv_l[k] = 1.0 / M6[k][k];
    return mc->valid ? 0 : -1;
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
        g->mu_[i] = p->suspension[axle_of(i)].unsprung_mass;
        g->iw[i] = p->suspension[axle_of(i)].wheel_inertia;
        munsp += g->mu_[i];
    }
    g->ms = mtot - munsp;
    /* static wheel loads of the rigid car on flat ground */
    double ff = mtot * G_ACC * b / L, fr = mtot * G_ACC * a / L;
    double xs = 0.0, zs = mtot * p->cg_height;
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[axle_of(i)];
        g->fz_static[i] = 0.5 * (axle_of(i) ? fr : ff);
        g->r_static[i] = t->radius - g->fz_static[i] / t->cz;
        double xi = axle_of(i) ? -b : a;
        xs -= g->mu_[i] * xi;
        zs -= g->mu_[i] * g->r_static[i];
    }
    xs /= g->ms; /* sprung CG ahead of the total CG */
    g->hs = zs / g->ms;
    if (!(g->hs > 0.0))
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "vehicle.cg_height: sprung-mass CG below ground");
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_suspension_params *sp = &p->suspension[axle_of(i)];
        double t = track_of(p, i);
        g->r_wheel[i][0] = (axle_of(i) ? -b : a) - xs;
        g->r_wheel[i][1] = side_of(i) * 0.5 * t;
        g->r_wheel[i][2] = g->r_static[i] - g->hs;
        g->e_dir[i][0] = 0.0;
        g->e_dir[i][1] = side_of(i) * 2.0 * sp->roll_center_height / t;
        g->e_dir[i][2] = 1.0;
        g->spring_preload[i] = g->fz_static[i] - g->mu_[i] * G_ACC;
        double share = axle_of(i) ? (1.0 - p->brakes.front_share) : p->brakes.front_share;
        g->brake_gain[i] = 0.5 * share * p->brakes.max_torque / p->brakes.max_pressure;
    }
    for (int a = 0; a < 2; a++)
        vd_tire_prepare(&p->tire[a], &g->tc[a]);
    vd_converter_capacity(&p->powertrain.converter, &g->conv_cap);
    g->cg_offset[0] = -xs;
    g->cg_offset[1] = 0.0;
    g->cg_offset[2] = p->cg_height - g->hs;
    g->inv_mass = 1.0 / p->mass;
    g->inv_ratio = 1.0 / p->steering.ratio;
    for (int a = 0; a < 2; a++) {
        double t = a ? p->track_rear : p->track_front;
        const vd_tire_params *tp = &p->tire[a];
        g->arb_k[a] = p->suspension[a].anti_roll_bar / (t * t);
        g->fmax_per_mu[a] = 1.2 * (tp->fxm_1 > tp->fym_1 ? tp->fxm_1 : tp->fym_1) / tp->mu_nom;
    }
    double fs = 0.0;
    switch (p->powertrain.layout) {
    case VD_FWD: fs = 1.0; break;
    case VD_RWD: fs = 0.0; break;
    case VD_AWD: fs = p->powertrain.front_share; break;
    }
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
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[axle_of(i)];
        double rd = (2.0 * t->radius + g->r_static[i]) / 3.0;
        s->w[i].omega = v0 / rd;
    }
    double wheel = v0 / ((2.0 * p->tire[0].radius + g->r_static[0]) / 3.0);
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
    m->out.total_fz = p->mass * G_ACC;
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
        /* the carrier's damping (damper + tire) is explicit too: a step of
         * dt c/m above 2 overshoots and grows; 1 keeps the margin the
         * stiffness check keeps (this sedan: 0.09) */
        double c = fmax(sp->damper_bump, sp->damper_rebound) + p->tire[a].dz;
        double dcm = dt * c / sp->unsprung_mass;
        if (dcm > 1.0)
            return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0,
                                "t=0 s: suspension: the %s carrier's damping (damper + tire, "
                                "%.4g N*s/m on %.4g kg) is unstable at dt = %.4g ms (dt*c/m = "
                                "%.2f > 1); it needs dt <= %.3g ms",
                                a ? "rear" : "front", c, sp->unsprung_mass, dt * 1e3, dcm,
                                1e3 * sp->unsprung_mass / c);
        if (dt * w > 1.0)
            return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0,
                                "t=0 s: suspension: the %s wheel-hop mode (%.0f Hz, tire + spring + "
                                "bump stop on %.4g kg) is unstable at dt = %.4g ms (dt*omega = "
                                "%.2f > 1); it needs dt <= %.3g ms",
                                a ? "rear" : "front", w / (2.0 * 3.14159265358979323846),
                                sp->unsprung_mass, dt * 1e3, dt * w, 1e3 / w);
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
                                ws / (2.0 * 3.14159265358979323846), dt * 1e3, dt * ws, 1e3 / ws);
    }
    return VD_OK;
}

void vd_model_cg(const vd_model *m, double out[3])
{
    /* total CG = sprung CG + the rest offset + the carriers' travel share */
    double R[3][3], r[3];
    rotation_of(m, R, NULL);
    for (int k = 0; k < 3; k++)
        r[k] = m->g.cg_offset[k];
    for (int i = 0; i < VD_NWHEEL; i++) {
        double f = m->g.mu_[i] * m->s.w[i].zeta / m->p->mass;
        for (int k = 0; k < 3; k++)
            r[k] += f * m->g.e_dir[i][k];
    }
    double o[3];
    mulv(R, r, o);
    for (int k = 0; k < 3; k++)
        out[k] = m->s.pos[k] + o[k];
}

/* Suspension force on the carrier coordinate (spring + preload + damper +
 * stops), positive = pushes the carrier down (against bump). */
static double strut_force(const vd_suspension_params *sp, double preload, double z, double zd,
                          int damping)
{
    double f = preload + sp->spring_rate * z;
    if (damping)
        f += (zd > 0.0 ? sp->damper_bump : sp->damper_rebound) * zd;
    if (z > sp->bump_stop_gap)
        f += sp->bump_stop_rate * (z - sp->bump_stop_gap);
    if (z < -sp->rebound_stop_gap)
        f += sp->rebound_stop_rate * (z + sp->rebound_stop_gap);
    return f;
}

static vd_status diverged(vd_error *err, double t, const char *stage, const char *what)
{
    return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0, "t=%.4f s: %s: %s", t, stage, what);
}

vd_status vd_model_step(vd_model *m, const vd_vehicle_inputs *in, double h, vd_error *err)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    vd_vehicle_state *s = &m->s;
    vd_vehicle_out *out = &m->out;
    const int damping = !m->sw.no_damping;

    /* ---- steering --------------------------------------------------------- */
    double kp_moment = 0.0;
    for (int i = 0; i < 2; i++)
        kp_moment += out->w[i].mz - p->steering.caster_trail * out->w[i].fy;
    double steer[VD_NWHEEL] = {0, 0, 0, 0};
    vd_steering_step(p, s, in->stw_angle, kp_moment, h, &steer[VD_FL], &steer[VD_FR]);
    out->stw_torque = -kp_moment * g->inv_ratio;

    /* ---- kinematics -------------------------------------------------------- */
    double R[3][3], trig[4];
    rotation_of(m, R, trig);
    const double *V = s->vel, *W = s->rate;
    double rho[VD_NWHEEL][3], rhoc[VD_NWHEEL][3];
    double fz[VD_NWHEEL], mu[VD_NWHEEL], vxc[VD_NWHEEL], vyc[VD_NWHEEL], rd[VD_NWHEEL],
        rs[VD_NWHEEL];
    double ex[VD_NWHEEL][3], ey[VD_NWHEEL][3], nr[VD_NWHEEL][3];
    double vref = sqrt(V[0] * V[0] + V[1] * V[1]);
    /* Everything per wheel is done in body axes; only the wheel centre's
     * inertial position is needed, to ask the road. */
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[axle_of(i)];
        const vd_wheel_state *w = &s->w[i];
        double vb[3], wr[3], pw[3], nw[3], *n = nr[i];
        for (int k = 0; k < 3; k++)
            rho[i][k] = g->r_wheel[i][k] + w->zeta * g->e_dir[i][k];
        mulv(R, rho[i], pw);
        for (int k = 0; k < 3; k++)
            pw[k] += s->pos[k];
        cross(W, rho[i], wr);
        for (int k = 0; k < 3; k++)
            vb[k] = V[k] + wr[k] + w->zeta_dot * g->e_dir[i][k];
        double hgt;
        vd_road_query(m->road, pw[0], pw[1], &m->road_hint[i], &hgt, nw, &mu[i], NULL, NULL);
        if (nw[0] == 0.0 && nw[1] == 0.0) {
            n[0] = R[2][0]; /* level road: the normal in body axes is R^T e_z */
            n[1] = R[2][1];
            n[2] = R[2][2];
        } else {
            mulvt(R, nw, n); /* road normal, body axes */
        }
        double dist = (pw[2] - hgt) * nw[2];
        double defl = t->radius - dist;
        double ddot = -dot(vb, n);
        double f = 0.0;
        if (defl > 0.0) {
            f = t->cz * defl + (damping ? t->dz * ddot : 0.0);
            if (f < 0.0)
                f = 0.0;
        }
        fz[i] = f;
        rs[i] = t->radius - (defl > 0.0 ? defl : 0.0);
        rd[i] = (2.0 * t->radius + rs[i]) * (1.0 / 3.0);
        /* contact point (carrier-fixed) and its velocity */
        double dcb[3], wdc[3], vc[3];
        for (int k = 0; k < 3; k++) {
            dcb[k] = -dist * n[k];
            rhoc[i][k] = rho[i][k] + dcb[k];
        }
        cross(W, dcb, wdc);
        for (int k = 0; k < 3; k++)
            vc[k] = vb[k] + wdc[k];
        /* wheel heading projected onto the road plane */
        double hb[3] = {1.0, 0.0, 0.0};
        if (steer[i] != 0.0) { /* from the tangent: cos = 1/sqrt(1 + tan^2) (|angle| < 90 deg) */
            hb[0] = 1.0 / sqrt(1.0 + steer[i] * steer[i]);
            hb[1] = steer[i] * hb[0];
        }
        double hn = dot(hb, n);
        for (int k = 0; k < 3; k++)
            ex[i][k] = hb[k] - hn * n[k];
        double ln = 1.0 / sqrt(dot(ex[i], ex[i]));
        for (int k = 0; k < 3; k++)
            ex[i][k] *= ln;
        cross(n, ex[i], ey[i]);
        vxc[i] = dot(vc, ex[i]);
        vyc[i] = dot(vc, ey[i]);
        for (int k = 0; k < 3; k++)
            out->w[i].contact[k] = pw[k] - dist * nw[k];
        out->w[i].steer_tan = steer[i];
        out->w[i].mu = mu[i];
        out->w[i].vx = vxc[i];
        out->w[i].vy = vyc[i];
    }

    /* ---- brakes / ABS (slip from the last step) ------------------------------ */
    double bslip[VD_NWHEEL];
    for (int i = 0; i < VD_NWHEEL; i++)
        bslip[i] = -out->w[i].slip;
    vd_brakes_step(p, s, in->brake_pedal, in->abs_enabled, bslip, vref, h);

    /* ---- powertrain ------------------------------------------------------------ */
    vd_drive dr;
    vd_powertrain_eval(&p->powertrain, g, s, in->throttle, in->neutral, &dr, m->curve_hint);
    out->engine_torque = dr.engine_torque;
    out->turbine_speed = dr.turbine_speed;
    double kd_common = dr.ratio * dr.ratio * p->powertrain.gearbox.efficiency * dr.dturb_dwt;
    if (kd_common > 0.0)
        kd_common = 0.0;

    /* ---- tires and wheel spin (linearly implicit per wheel) -------------------- */
    double fxd[VD_NWHEEL], fyd[VD_NWHEEL];
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[axle_of(i)];
        vd_wheel_state *w = &s->w[i];
        vd_wheel_out *wo = &out->w[i];
        double tdrive = g->drive_share[i] * dr.shaft_torque;
        double kd = g->drive_share[i] * g->drive_share[i] * kd_common;
        /* the turbine and gearbox input turn with the driven wheels:
         * their inertia, reflected through the total ratio, is shared out
         * like the torque (kinetic energy J_t w_t^2 / 2 with w_t = G sum s_i w_i) */
        double iw = g->iw[i] + g->drive_share[i] * dr.ratio * dr.ratio *
                                   p->powertrain.converter.turbine_inertia;
        double tb = g->brake_gain[i] * w->p_brake;
        wo->drive_torque = tdrive;
        if (m->sw.no_tire_forces || fz[i] <= 0.0) {
            /* free wheel: only drive and brake act; deflections relax */
            double wf = (iw * w->omega + h * tdrive) / (iw - h * kd);
            double lim = h * tb / (iw - h * kd);
            if (fabs(wf) <= lim) {
                wf = 0.0;
                wo->locked = tb > 0.0;
            } else {
                wf -= (wf > 0 ? 1.0 : -1.0) * lim;
                wo->locked = 0;
            }
            w->omega = wf;
            w->xe = w->ye = 0.0;
            fxd[i] = fyd[i] = 0.0;
            wo->fx = wo->fy = wo->mz = 0.0;
            wo->fz = fz[i];
            wo->brake_torque = wo->locked ? 0.0 : tb;
            wo->slip = 0.0;
            continue;
        }
        double vstar = rd[i] * fabs(w->omega) + t->v_n;
        double ivs = 1.0 / vstar; /* reciprocals: a division costs several multiplications */
        double sx = -(vxc[i] - rd[i] * w->omega) * ivs;
        double sy = -vyc[i] * ivs;
        vd_tire_force tf;
        vd_tire_steady_c(&g->tc[axle_of(i)], fz[i], mu[i], sx, sy, &tf);
        /* longitudinal deflection + spin: 2x2 implicit system */
        double Dx = vstar * tf.shx * t->dx + tf.f;
        double iDx = 1.0 / Dx;
        double A = -vstar * tf.shx * t->cx * iDx, B = -tf.f * iDx;
        double a11 = 1.0 - h * A, a12 = h * B * rd[i];
        double a21 = h * rd[i] * (t->cx + t->dx * A);
        double a22 = iw - h * kd - h * rd[i] * rd[i] * t->dx * B;
        double wspeed = rd[i] * fabs(w->omega);
        double fade = (wspeed - 0.1) * 2.5; /* 0 below 0.1 m/s, 1 above 0.5 m/s */
        fade = fade < 0.0 ? 0.0 : (fade > 1.0 ? 1.0 : fade);
        double troll = -t->rolling_resistance * fz[i] * rs[i] * fade * (w->omega > 0 ? 1.0 : -1.0);
        double b1 = w->xe + h * B * vxc[i];
        double b2 = iw * w->omega - h * kd * w->omega + h * (tdrive + troll) -
                    h * rd[i] * t->dx * B * vxc[i];
        double det = a11 * a22 - a12 * a21;
        double idet = 1.0 / det;
        double om = (a11 * b2 - a21 * b1) * idet;
        double lim = h * tb * a11 * idet; /* spin change the full brake torque makes */
        if (fabs(om) <= lim) {
            wo->locked = tb > 0.0;
            wo->brake_torque = fabs(om) * det / (h * a11);
            om = 0.0;
        } else {
            om -= (om > 0 ? 1.0 : -1.0) * lim;
            wo->locked = 0;
            wo->brake_torque = tb;
        }
        double xe = (b1 - a12 * om) / a11;
        double xed = A * xe + B * (vxc[i] - rd[i] * om);
        w->omega = om;
        w->xe = xe;
        fxd[i] = t->cx * xe + t->dx * xed;
        /* lateral deflection, implicit scalar */
        double Dy = vstar * tf.shy * t->dy + tf.f;
        double iDy = 1.0 / Dy;
        double Ay = -vstar * tf.shy * t->cy * iDy, By = -tf.f * iDy;
        double ye = (w->ye + h * By * vyc[i]) / (1.0 - h * Ay);
        double yed = Ay * ye + By * vyc[i];
        w->ye = ye;
        fyd[i] = t->cy * ye + t->dy * yed;
        /* the dynamic forces can never exceed what friction allows */
        double fmax = g->fmax_per_mu[axle_of(i)] * fz[i] * mu[i];
        double fh = sqrt(fxd[i] * fxd[i] + fyd[i] * fyd[i]);
        if (fh > fmax) {
            double sc = fmax / fh;
            fxd[i] *= sc;
            fyd[i] *= sc;
        }
        wo->fx = fxd[i];
        wo->fy = fyd[i];
        wo->fz = fz[i];
        wo->mz = tf.mz * (fabs(tf.fy) > 1e-9 ? fyd[i] / tf.fy : 0.0);
        double vw = rd[i] * om;
        double den = fabs(vxc[i]) > fabs(vw) ? fabs(vxc[i]) : fabs(vw);
        if (den < 0.5)
            den = 0.5;
        wo->slip = (vw - vxc[i]) / den;
    }

    /* ---- generalised forces ------------------------------------------------------ */
    double gw[3] = {0.0, 0.0, -G_ACC}, gb[3];
    mulvt(R, gw, gb);
    double Q[6] = {0, 0, 0, 0, 0, 0}, Qz[VD_NWHEEL];
    double ftot[3] = {0, 0, 0}; /* all external forces, body axes (for the CG acceleration) */
    for (int k = 0; k < 3; k++) {
        Q[k] = g->ms * gb[k] + in->f_ext[k];
        Q[3 + k] = in->m_ext[k];
    }
    /* aerodynamics: drag at the CG, lift at the axles */
    {
        const vd_aero_params *ae = &p->aero;
        double qd = 0.5 * ae->air_density * ae->frontal_area;
        double u = V[0];
        Q[0] -= qd * ae->drag_coefficient * u * fabs(u);
        double lf = qd * ae->lift_front * u * u, lr = qd * ae->lift_rear * u * u;
        double xf = 0.5 * (g->r_wheel[0][0] + g->r_wheel[1][0]);
        double xr = 0.5 * (g->r_wheel[2][0] + g->r_wheel[3][0]);
        Q[2] += lf + lr;
        Q[4] -= xf * lf + xr * lr; /* pitch moment of upward forces at x: -x F */
    }
    /* suspension (internal), anti-roll bars */
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_suspension_params *sp = &p->suspension[axle_of(i)];
        Qz[i] = -strut_force(sp, g->spring_preload[i], s->w[i].zeta, s->w[i].zeta_dot, damping);
    }
    for (int a = 0; a < 2; a++) {
        int l = 2 * a, r = 2 * a + 1;
        double f = g->arb_k[a] * (s->w[l].zeta - s->w[r].zeta);
        Qz[l] -= f;
        Qz[r] += f;
    }
    /* carriers: tire forces at the contact points, gravity and the
     * velocity-product (Coriolis/centripetal) accelerations
     *   c_i = W x V + W x (W x rho_i) + 2 W x (zeta_dot_i e_i),
     * lumped per carrier as G_i = m_i (g - c_i) acting at rho_i. */
    double wv[3], w2 = dot(W, W);
    cross(W, V, wv);
    for (int i = 0; i < VD_NWHEEL; i++) {
        const double *e = g->e_dir[i], *r = rho[i];
        double mi = g->mu_[i], zd2 = 2.0 * s->w[i].zeta_dot;
        double Fb[3], T[3], M[3], dc[3], wr = dot(W, r);
        /* W x (W x r) = W (W.r) - r |W|^2; W x e */
        double we[3];
        cross(W, e, we);
        for (int k = 0; k < 3; k++) {
            Fb[k] = fxd[i] * ex[i][k] + fyd[i] * ey[i][k] + fz[i] * nr[i][k];
            double c = wv[k] + W[k] * wr - r[k] * w2 + zd2 * we[k];
            T[k] = Fb[k] + mi * (gb[k] - c);
            dc[k] = rhoc[i][k] - r[k];
            Q[k] += T[k];
            ftot[k] += Fb[k];
        }
        /* moment: rho x (F + G) + (contact - rho) x F + the tire's
         * aligning torque about the road normal */
        double M2[3];
        cross(r, T, M);
        cross(dc, Fb, M2);
        for (int k = 0; k < 3; k++)
            Q[3 + k] += M[k] + M2[k] + out->w[i].mz * nr[i][k];
        Qz[i] += dot(e, T);
    }
    /* chassis velocity terms */
    {
        const vd_inertia_params *I = &p->inertia;
        double Iw[3], wIw[3];
        Iw[0] = I->roll * W[0] - I->xz * W[2];
        Iw[1] = I->pitch * W[1];
        Iw[2] = I->yaw * W[2] - I->xz * W[0];
        cross(W, Iw, wIw);
        for (int k = 0; k < 3; k++) {
            Q[k] -= g->ms * wv[k];
            Q[3 + k] -= wIw[k];
        }
    }

    /* ---- mass matrix, reduced to 6x6 ------------------------------------------------ */
    vd_mass_cache *mc = &m->mc;
    int refresh = !mc->valid;
    for (int i = 0; i < VD_NWHEEL && !refresh; i++)
        if (fabs(s->w[i].zeta - mc->zeta[i]) > VD_MASS_REFRESH_TRAVEL)
            refresh = 1;
    if (refresh && mass_factor(m) != 0)
        return diverged(err, s->t, "bodies", "mass matrix not positive definite");
    double acc[6];
    for (int a = 0; a < 6; a++) {
        double q = Q[a];
        for (int i = 0; i < VD_NWHEEL; i++)
            q -= mc->bd[i][a] * Qz[i];
        acc[a] = q;
    }
    chol6_solve_factored(mc->L, mc->inv_l, acc);
    double zdd[VD_NWHEEL];
    for (int i = 0; i < VD_NWHEEL; i++) {
        double sacc = 0.0;
        for (int a = 0; a < 6; a++)
            sacc += mc->b[i][a] * acc[a];
        zdd[i] = (Qz[i] - sacc) * mc->inv_d[i];
    }

    /* total-vehicle CG acceleration (Newton for the whole system), body axes */
    {
        double fa[3];
        for (int k = 0; k < 3; k++)
            fa[k] = ftot[k] + p->mass * gb[k] + in->f_ext[k];
        const vd_aero_params *ae = &p->aero;
        double qd = 0.5 * ae->air_density * ae->frontal_area;
        fa[0] -= qd * ae->drag_coefficient * V[0] * fabs(V[0]);
        fa[2] += qd * (ae->lift_front + ae->lift_rear) * V[0] * V[0];
        for (int k = 0; k < 3; k++)
            out->acc_body[k] = fa[k] * g->inv_mass;
    }

    /* ---- integrate: velocities, then positions (symplectic Euler) ------------------- */
    for (int k = 0; k < 3; k++) {
        s->vel[k] += h * acc[k];
        s->rate[k] += h * acc[3 + k];
    }
    for (int i = 0; i < VD_NWHEEL; i++) {
        s->w[i].zeta_dot += h * zdd[i];
        s->w[i].zeta += h * s->w[i].zeta_dot;
    }
    {
        double sf = trig[0], cf = trig[1], ict = 1.0 / trig[3], tt = trig[2] * ict;
        double pq = s->rate[0], q = s->rate[1], r = s->rate[2];
        double vw[3];
        mulv(R, s->vel, vw);
        for (int k = 0; k < 3; k++)
            s->pos[k] += h * vw[k];
        s->ang[0] += h * (pq + (q * sf + r * cf) * tt);
        s->ang[1] += h * (q * cf - r * sf);
        s->ang[2] += h * (q * sf + r * cf) * ict;
    }
    vd_powertrain_advance(&p->powertrain, g, s, &dr, in->throttle, h);
    s->t += h;

    /* ---- outputs and guards -------------------------------------------------------------- */
    out->speed = sqrt(s->vel[0] * s->vel[0] + s->vel[1] * s->vel[1]);
    out->sideslip = out->speed > 0.5 ? vd_atan2(s->vel[1], s->vel[0]) : 0.0;
    out->total_fz = fz[0] + fz[1] + fz[2] + fz[3];

    /* One sum catches any NaN/Inf (they propagate); only then look for
     * which state it was. */
    double sum = 0.0, big = 0.0;
    for (int k = 0; k < 3; k++)
        sum += s->pos[k] + s->vel[k] + s->ang[k] + s->rate[k];
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_wheel_state *w = &s->w[i];
        sum += w->zeta + w->zeta_dot + w->omega + w->xe + w->ye;
        double a = fabs(w->zeta) + fabs(w->xe) + fabs(w->ye);
        if (a > big)
            big = a;
        if (fabs(w->omega) > 2000.0)
            return diverged(err, s->t, "tires", "wheel spin above 2000 rad/s");
    }
    if (!isfinite(sum)) {
        for (int k = 0; k < 3; k++) {
            if (!isfinite(s->pos[k]) || !isfinite(s->vel[k]))
                return diverged(err, s->t, "bodies", "chassis position/velocity not finite");
            if (!isfinite(s->ang[k]) || !isfinite(s->rate[k]))
                return diverged(err, s->t, "bodies", "chassis attitude/rate not finite");
        }
        for (int i = 0; i < VD_NWHEEL; i++) {
            const vd_wheel_state *w = &s->w[i];
            if (!isfinite(w->zeta) || !isfinite(w->zeta_dot))
                return diverged(err, s->t, "suspension", "wheel carrier travel not finite");
            if (!isfinite(w->omega))
                return diverged(err, s->t, "tires", "wheel spin not finite");
        }
        return diverged(err, s->t, "tires", "tire deflection not finite");
    }
    if (big > 1.0)
        return diverged(err, s->t, "suspension",
                        "carrier travel or tire deflection beyond 1 m");
    if (out->speed > 200.0)
        return diverged(err, s->t, "bodies", "speed above 200 m/s");
    if (!isfinite(s->engine_speed) || s->engine_speed > 2000.0)
        return diverged(err, s->t, "powertrain", "engine speed not finite or > 2000 rad/s");
    return VD_OK;
}

double vd_model_energy(const vd_model *m)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    const vd_vehicle_state *s = &m->s;
    const double *V = s->vel, *W = s->rate;
    const vd_inertia_params *I = &p->inertia;
    double e = 0.5 * g->ms * dot(V, V);
    e += 0.5 * (I->roll * W[0] * W[0] + I->pitch * W[1] * W[1] + I->yaw * W[2] * W[2] -
                2.0 * I->xz * W[0] * W[2]);
    double R[3][3];
    rotation_of(m, R, NULL);
    e += g->ms * G_ACC * s->pos[2];
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_wheel_state *w = &s->w[i];
        const vd_suspension_params *sp = &p->suspension[axle_of(i)];
        const vd_tire_params *t = &p->tire[axle_of(i)];
        double rho[3], wr[3], v[3], pw[3];
        for (int k = 0; k < 3; k++)
            rho[k] = g->r_wheel[i][k] + w->zeta * g->e_dir[i][k];
        cross(W, rho, wr);
        for (int k = 0; k < 3; k++)
            v[k] = V[k] + wr[k] + w->zeta_dot * g->e_dir[i][k];
        e += 0.5 * g->mu_[i] * dot(v, v) + 0.5 * g->iw[i] * w->omega * w->omega;
        mulv(R, rho, pw);
        double zc = s->pos[2] + pw[2];
        e += g->mu_[i] * G_ACC * zc;
        double z = w->zeta;
        e += g->spring_preload[i] * z + 0.5 * sp->spring_rate * z * z;
        if (z > sp->bump_stop_gap)
            e += 0.5 * sp->bump_stop_rate * (z - sp->bump_stop_gap) * (z - sp->bump_stop_gap);
        if (z < -sp->rebound_stop_gap)
            e += 0.5 * sp->rebound_stop_rate * (z + sp->rebound_stop_gap) *
                 (z + sp->rebound_stop_gap);
        double hgt = 0.0, n[3], mu, st_s, st_r;
        int hint = m->road_hint[i];
        if (m->road)
            vd_road_query(m->road, s->pos[0] + pw[0], s->pos[1] + pw[1], &hint, &hgt, n, &mu,
                          &st_s, &st_r);
        double defl = t->radius - (zc - hgt);
        if (defl > 0.0)
            e += 0.5 * t->cz * defl * defl;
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
