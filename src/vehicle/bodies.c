/* vdtest — the bodies: the chassis (6 DOF, body-frame velocities) and the
 * four wheel carriers (1 DOF each along e_i). Equations of motion from
 * Kane's (Jourdain's) principle with the partial velocities
 *   v_i = V + W x rho_i + zeta_dot_i e_i;
 * the 10 x 10 mass matrix of chassis + carriers is reduced to 6 x 6 by
 * eliminating the (diagonal) carrier block and solved by Cholesky. The
 * step is the explicit midpoint rule (model.c): vd_bodies_mid_pose puts
 * the bodies at t + h/2, vd_bodies_accel gives their accelerations there,
 * vd_bodies_end carries them over the step. */
#include <math.h>
#include <string.h>

#include "internal.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

/* R = Rz(psi) Ry(theta) Rx(phi): body -> inertial; trig: sin/cos of roll,
 * pitch. */
static void rotation_trig(const double ang[3], double R[3][3], double trig[4])
{
    double sf, cf, st, ct, sp, cp;
    vd_sincos(ang[0], &sf, &cf);
    vd_sincos(ang[1], &st, &ct);
    vd_sincos(ang[2], &sp, &cp);
    trig[0] = sf;
    trig[1] = cf;
    trig[2] = st;
    trig[3] = ct;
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

void vd_model_rotation_refresh(vd_model *m)
{
    const double *a = m->s.ang;
    rotation_trig(a, m->rot, m->rot_trig);
    memcpy(m->rot_ang, a, sizeof m->rot_ang);
    m->rot_valid = 1;
}

void vd_model_attitude_trig(const vd_model *m, double trig[4])
{
    double R[3][3];
    vd_model_rotation(m, R, trig);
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
static int mass_factor(const vd_vehicle_params *p, const vd_model_geom *g,
                       const vd_vehicle_state *s, vd_mass_cache *mc)
{
    double(*M6)[6] = mc->L;
    memset(mc->L, 0, sizeof mc->L);
    const vd_inertia_params *I = &p->inertia;
    M6[3][3] = I->roll;
    M6[4][4] = I->pitch;
    M6[5][5] = I->yaw;
    M6[5][3] = -I->xz;
    for (int k = 0; k < 3; k++)
        M6[k][k] = p->mass;
    for (int i = 0; i < VD_NWHEEL; i++) {
        double mi = g->mu_[i], r[3], e[3];
        mc->zeta[i] = s->w[i].zeta;
        vd_carrier_path(p, g, i, mc->zeta[i], r, e, NULL);
        /* V-W coupling -m [rho]x and the carriers' inertia about the CG */
        double S[3][3] = {{0, -r[2], r[1]}, {r[2], 0, -r[0]}, {-r[1], r[0], 0}};
        double r2 = vd_dot(r, r);
        /* only the lower triangle: all chol6_factor reads */
        for (int a = 0; a < 3; a++)
            for (int b = 0; b < 3; b++) {
                M6[3 + b][a] -= mi * S[a][b];
                if (b <= a)
                    M6[3 + a][3 + b] += mi * ((a == b ? r2 : 0.0) - r[a] * r[b]);
            }
        double re[3];
        vd_cross(r, e, re);
        for (int k = 0; k < 3; k++) {
            mc->b[i][k] = mi * e[k];
            mc->b[i][3 + k] = mi * re[k];
        }
        mc->d[i] = mi * vd_dot(e, e);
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

/* The wheels' spin angular momentum in the chassis equations: each wheel
 * carries H_i = I_w,i Omega_i a_i about its spin axis a_i (body axes: the
 * heading's normal in the body's x-y plane, (-sin d, cos d, 0) for road-wheel
 * angle d). Kane's generalised inertia force of that momentum on the chassis
 * rotation is -(dH/dt) in body axes = -(W x H_i + I_w,i Omega_i' a_i): the
 * gyroscopic moment and the reaction of the spin acceleration. The second
 * makes the chassis receive what physically reacts on it, the brake torque
 * (through the carrier) and the drive shaft torque, instead of the tire
 * force's whole moment about the wheel centre (which the contact terms
 * apply). Only the wheel's own inertia: the turbine and gearbox spin about
 * the gearbox's axes; the steering rate's share (I_w Omega d' z x a) is left
 * out. Both terms do no work on W in sum with the wheel's own equation. */
static void wheel_spin_moments(const vd_model_geom *g, const vd_vehicle_state *s,
                               const vd_step_ctx *c, double Q[6])
{
    double H[3] = {0.0, 0.0, 0.0}, Hd[3] = {0.0, 0.0, 0.0};
    for (int i = 0; i < VD_NWHEEL; i++) {
        double t = c->steer[i], ax = 0.0, ay = 1.0;
        if (t != 0.0) {
            ay = 1.0 / sqrt(1.0 + t * t);
            ax = -t * ay;
        }
        double hi = g->iw[i] * s->w[i].omega, hd = g->iw[i] * c->wdot[i];
        H[0] += hi * ax;
        H[1] += hi * ay;
        Hd[0] += hd * ax;
        Hd[1] += hd * ay;
    }
    double wh[3];
    vd_cross(s->rate, H, wh);
    for (int k = 0; k < 3; k++)
        Q[3 + k] -= wh[k] + Hd[k];
}

/* Generalised forces: gravity, external loads, aero, the tire forces at the
 * contacts and the carriers' gravity and velocity-product terms, the
 * chassis' own velocity terms. ftot: the external forces on the whole car
 * (tires), body axes. */
static void generalised_forces(const vd_vehicle_params *p, const vd_model_geom *g,
                               const vd_vehicle_state *s, const vd_vehicle_inputs *in,
                               const vd_vehicle_out *out, vd_step_ctx *c, double ftot[3])
{
    const double *W = s->rate;
    double gw[3] = {0.0, 0.0, -VD_G}, *gb = c->gb, *Q = c->Q, *Qz = c->Qz;
    vd_mulvt(c->R, gw, gb);
    for (int k = 0; k < 3; k++) {
        Q[k] = g->ms * gb[k] + in->f_ext[k];
        Q[3 + k] = in->m_ext[k];
        ftot[k] = 0.0;
    }
    /* aerodynamics: drag at the CG, lift at the axles */
    Q[0] -= c->f_drag;
    Q[2] += c->f_lift[0] + c->f_lift[1];
    Q[4] += c->m_pitch;
    /* carriers: tire forces at the contact points, gravity and the
     * velocity-product (Coriolis/centripetal) accelerations
     *   c_i = W x V + W x (W x rho_i) + 2 W x (zeta_dot_i e_i)
     *         + (de_i/dzeta) zeta_dot_i^2 (a curved path: the roll-centre table),
     * lumped per carrier as G_i = m_i (g - c_i) acting at rho_i. The
     * W x V part is left out here, for chassis and carriers alike: it is a
     * uniform acceleration field on every body, so its generalised response
     * is exactly V' = -W x V, W' = 0, zeta'' = 0, and vd_bodies_end applies it
     * as the exact (Cayley) rotation of V, which keeps |V| (rotate_v). */
    double w2 = vd_dot(W, W);
    for (int i = 0; i < VD_NWHEEL; i++) {
        const double *e = c->e[i], *r = c->rho[i];
        double mi = g->mu_[i], zd2 = 2.0 * s->w[i].zeta_dot;
        double cp[3] = {0.0, 0.5 * zd2 * s->w[i].zeta_dot * c->dey[i], 0.0};
        double Fb[3], T[3], M[3], dc[3], wr = vd_dot(W, r);
        /* W x (W x r) = W (W.r) - r |W|^2; W x e */
        double we[3];
        vd_cross(W, e, we);
        for (int k = 0; k < 3; k++) {
            Fb[k] = c->fxd[i] * c->ex[i][k] + c->fyd[i] * c->ey[i][k] + c->fz[i] * c->nr[i][k];
            double cc = W[k] * wr - r[k] * w2 + zd2 * we[k] + cp[k];
            T[k] = Fb[k] + mi * (gb[k] - cc);
            dc[k] = c->rhoc[i][k] - r[k];
            Q[k] += T[k];
            ftot[k] += Fb[k];
        }
        /* moment: rho x (F + G) + (contact - rho) x F + the tire's
         * aligning torque about the road normal */
        double M2[3];
        vd_cross(r, T, M);
        vd_cross(dc, Fb, M2);
        for (int k = 0; k < 3; k++)
            Q[3 + k] += M[k] + M2[k] + out->w[i].mz * c->nr[i][k];
        Qz[i] += vd_dot(e, T);
    }
    /* chassis velocity terms */
    const vd_inertia_params *I = &p->inertia;
    double Iw[3], wIw[3];
    Iw[0] = I->roll * W[0] - I->xz * W[2];
    Iw[1] = I->pitch * W[1];
    Iw[2] = I->yaw * W[2] - I->xz * W[0];
    vd_cross(W, Iw, wIw);
    for (int k = 0; k < 3; k++)
        Q[3 + k] -= wIw[k];
    wheel_spin_moments(g, s, c, Q);
}

/* The reduced solve: chassis accelerations c->acc, then the carriers'
 * c->zdd. */
static void solve(vd_mass_cache *mc, vd_step_ctx *c)
{
    double *acc = c->acc;
    for (int a = 0; a < 6; a++) {
        double q = c->Q[a];
        for (int i = 0; i < VD_NWHEEL; i++)
            q -= mc->bd[i][a] * c->Qz[i];
        acc[a] = q;
    }
    chol6_solve_factored(mc->L, mc->inv_l, acc);
    for (int i = 0; i < VD_NWHEEL; i++) {
        double sacc = 0.0;
        for (int a = 0; a < 6; a++)
            sacc += mc->b[i][a] * acc[a];
        c->zdd[i] = (c->Qz[i] - sacc) * mc->inv_d[i];
    }
}

/* V <- exp(-[W] h) V by the Cayley form of the rotation by -W h (an
 * orthogonal matrix for any h, so |V| is kept exactly, with no trig):
 *   R = I + 2/(1 + |q|^2) ([q]x + [q]x^2),  q = -W h / 2.
 * Explicit Euler of V' = -W x V grows |V| by (|W| h)^2 / 2 per step, the
 * energy drift the review found (+1.39 kJ per 5 s at 30 m/s, 0.6 rad/s). */
static void rotate_v(double V[3], const double W[3], double h)
{
    double q[3] = {-0.5 * h * W[0], -0.5 * h * W[1], -0.5 * h * W[2]};
    double qv[3], qqv[3];
    vd_cross(q, V, qv);
    vd_cross(q, qv, qqv);
    double f = 2.0 / (1.0 + vd_dot(q, q));
    for (int k = 0; k < 3; k++)
        V[k] += f * (qv[k] + qqv[k]);
}

int vd_bodies_accel(const vd_vehicle_params *p, const vd_model_geom *g, vd_mass_cache *mc,
                    const vd_vehicle_state *s, const vd_vehicle_inputs *in, vd_step_ctx *c,
                    vd_vehicle_out *out)
{
    double ftot[3];
    generalised_forces(p, g, s, in, out, c, ftot);
    /* the mass matrix, refreshed when a carrier has moved */
    int refresh = !mc->valid;
    for (int i = 0; i < VD_NWHEEL && !refresh; i++)
        if (fabs(s->w[i].zeta - mc->zeta[i]) > VD_MASS_REFRESH_TRAVEL ||
            (c->dey[i] != 0.0 && s->w[i].zeta != mc->zeta[i])) /* e_i follows the travel */
            refresh = 1;
    if (refresh && mass_factor(p, g, s, mc) != 0)
        return -1;
    solve(mc, c);
    /* total-vehicle CG acceleration (Newton for the whole system), body axes */
    double fa[3];
    for (int k = 0; k < 3; k++)
        fa[k] = ftot[k] + p->mass * c->gb[k] + in->f_ext[k];
    fa[0] -= c->f_drag;
    fa[2] += c->f_lift[0] + c->f_lift[1];
    for (int k = 0; k < 3; k++)
        out->acc_body[k] = fa[k] * g->inv_mass;
    return 0;
}

/* Euler-angle rates of the body rates W at the attitude of trig (sin/cos
 * of roll, pitch), times h, added to ang. */
static void add_euler_rates(double ang[3], const double trig[4], const double W[3], double h)
{
    double sf = trig[0], cf = trig[1], ict = 1.0 / trig[3], tt = trig[2] * ict;
    double q = W[1], r = W[2];
    ang[0] += h * (W[0] + (q * sf + r * cf) * tt);
    ang[1] += h * (q * cf - r * sf);
    ang[2] += h * (q * sf + r * cf) * ict;
}

void vd_bodies_mid_pose(vd_vehicle_state *s, double R[3][3], const double trig[4],
                        const double acc[6], const double zdd[VD_NWHEEL], double h)
{
    double hh = 0.5 * h, vw[3];
    /* the pose: half a step at the start velocities (an O(h^2) error of
     * the midpoint's pose moves its forces by O(h^2): the step stays
     * second order) */
    vd_mulv(R, s->vel, vw);
    for (int k = 0; k < 3; k++)
        s->pos[k] += hh * vw[k];
    add_euler_rates(s->ang, trig, s->rate, hh);
    /* the velocities: half a step of the last step's midpoint
     * accelerations, V turned by W over it */
    rotate_v(s->vel, s->rate, hh);
    for (int k = 0; k < 3; k++) {
        s->vel[k] += hh * acc[k];
        s->rate[k] += hh * acc[3 + k];
    }
    for (int i = 0; i < VD_NWHEEL; i++) {
        s->w[i].zeta += hh * s->w[i].zeta_dot;
        s->w[i].zeta_dot += hh * zdd[i];
    }
}

void vd_bodies_end(vd_vehicle_state *s, const vd_vehicle_state *s0, vd_step_ctx *c, double h)
{
    /* velocities: V turned by the midpoint rate over the step (Cayley: the
     * midpoint rule of V' = -W x V, which keeps |V|), plus the midpoint
     * accelerations */
    double W[3], Wm[3], V[3], Vm[3];
    memcpy(W, s->rate, sizeof W); /* the rate at the midpoint */
    memcpy(V, s0->vel, sizeof V);
    rotate_v(V, W, h);
    for (int k = 0; k < 3; k++) {
        s->vel[k] = V[k] + h * c->acc[k];
        s->rate[k] = s0->rate[k] + h * c->acc[3 + k];
        Vm[k] = 0.5 * (s0->vel[k] + s->vel[k]);
        Wm[k] = 0.5 * (s0->rate[k] + s->rate[k]);
    }
    for (int i = 0; i < VD_NWHEEL; i++) {
        double zd = s0->w[i].zeta_dot + h * c->zdd[i];
        s->w[i].zeta = s0->w[i].zeta + 0.5 * h * (s0->w[i].zeta_dot + zd);
        s->w[i].zeta_dot = zd;
    }
    /* positions by the midpoint rule: the mean velocity through the
     * midpoint's attitude (c->R, c->trig) */
    double vw[3];
    vd_mulv(c->R, Vm, vw);
    for (int k = 0; k < 3; k++)
        s->pos[k] = s0->pos[k] + h * vw[k];
    memcpy(s->ang, s0->ang, sizeof s->ang);
    add_euler_rates(s->ang, c->trig, Wm, h);
}
