/* vdtest — road contact: per wheel the centre's position and velocity (from
 * the chassis motion and the carrier travel along e_i), the road under it,
 * the contact frame (the wheel heading projected onto the road plane) and
 * the vertical tire force, a radial spring and damper that lifts off
 * (never pulls). The contact geometry is Rill's (Road Vehicle Dynamics,
 * 2012, ch. 3, contact geometry) for the wheel tilted by its spin axis a
 * (road-wheel angle, inclination against the body; body roll, pitch and
 * crossfall come through the road normal), over the tread's width
 * (docs/model.md, contact geometry of the tilted wheel). On an axle with
 * K&C the wheel's inclination to the road normal goes to the tire as
 * camber; without K&C the tire gets camber 0 (the wheel still tilts). */
#include <math.h>

#include "internal.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

/* The contact frame ex (heading in the road plane), ey = n x ex and the
 * contact-point velocity in it. */
static void contact_frame(double cd, double sd, const double n[3], const double vc[3],
                          double ex[3], double ey[3], double *vx, double *vy)
{
    double hb[3] = {cd, sd + 0.0, 0.0}; /* straight: +0 (sd may be a -0) */
    double hn = vd_dot(hb, n);
    for (int k = 0; k < 3; k++)
        ex[k] = hb[k] - hn * n[k];
    double ln = 1.0 / sqrt(vd_dot(ex, ex));
    for (int k = 0; k < 3; k++)
        ex[k] *= ln;
    vd_cross(n, ex, ey);
    *vx = vd_dot(vc, ex);
    *vy = vd_dot(vc, ey);
}

/* cos and sin of the road-wheel angle from its tangent: cos = 1/sqrt(1 +
 * tan^2) (|angle| < 90 deg); straight ahead (the rear wheels) without the
 * root (cos 1, sin the tangent, a signed zero). */
static void steer_cs(double steer, double *cd, double *sd)
{
    *cd = 1.0;
    *sd = steer;
    if (steer != 0.0) {
        *cd = 1.0 / sqrt(1.0 + steer * steer);
        *sd = steer * *cd;
    }
}

/* The spin axis in body axes: tilted by the inclination against the body
 * (+ top left puts the axle's left end down) and turned by the road-wheel
 * angle (cos cd, sin sd), a = (-sin d cos e, cos d cos e, -sin e). */
static void spin_axis(double cd, double sd, double incl, double a[3])
{
    double se, ce;
    vd_sincos(incl, &se, &ce);
    a[0] = -sd * ce;
    a[1] = cd * ce;
    a[2] = -se;
}

/* The radial spring of a tire of width b whose tread is the cylinder
 * r0 x b about the spin axis a (Rill's contact geometry widened over the
 * tread): the slice at y along a reaches down to M - r0 e_z + y a and
 * sinks into the road by delta(y) = r0 cos(gamma) - dist - y (a.n), the
 * springs cz/b per width each push along n. Full contact: F = cz delta(0),
 * one shoulder up (contact width w = delta_max / sin|gamma|): the
 * triangle's F = cz delta_max^2 / (2 b sin|gamma|). Gives the force, the
 * potential (the springs' energy, the same one vd_model_energy sums) and
 * the centroid yc of the pressure along a; 0 without contact. */
double vd_tire_radial(double dist, double an, double r0, double b, double cz, double *pot,
                      double *yc)
{
    double s = fabs(an), d0 = r0 * sqrt(1.0 - an * an) - dist;
    double dmax = d0 + 0.5 * b * s, dmin = d0 - 0.5 * b * s, f, u;
    *pot = 0.0;
    *yc = 0.0;
    if (dmax <= 0.0)
        return 0.0;
    if (dmin >= 0.0) {
        f = cz * d0;
        *pot = 0.5 * cz * (d0 * d0 + b * b * s * s * (1.0 / 12.0));
        u = b * b * s / (12.0 * d0);
    } else {
        double w = dmax / s; /* dmin < 0 < dmax: s > 0 */
        f = 0.5 * cz * dmax * w / b;
        *pot = f * dmax * (1.0 / 3.0);
        u = 0.5 * b - w * (1.0 / 3.0);
    }
    *yc = an > 0.0 ? -u : u; /* towards the deeper shoulder */
    return f;
}

/* Out of line: VD_OUT_OF_LINE in internal.h says why. */
VD_OUT_OF_LINE void vd_contact_stage(const vd_vehicle_params *p, const vd_model_geom *g,
                                     const vd_vehicle_state *s, const vd_road *road,
                                     int road_hint[VD_NWHEEL], vd_step_ctx *c,
                                     vd_vehicle_out *out)
{
    double(*R)[3] = c->R;
    const double *V = s->vel, *W = s->rate;
    /* Everything per wheel is done in body axes; only the wheel centre's
     * inertial position is needed, to ask the road. */
    for (int i = 0; i < VD_NWHEEL; i++) {
        const vd_tire_params *t = &p->tire[vd_axle_of(i)];
        const vd_wheel_state *w = &s->w[i];
        double *rho = c->rho[i], *n = c->nr[i];
        double vb[3], wr[3], pw[3], nw[3];
        vd_carrier_path(p, g, i, w->zeta, rho, c->e[i], &c->dey[i]);
        vd_mulv(R, rho, pw);
        for (int k = 0; k < 3; k++)
            pw[k] += s->pos[k];
        vd_cross(W, rho, wr);
        for (int k = 0; k < 3; k++)
            vb[k] = V[k] + wr[k] + w->zeta_dot * c->e[i][k];
        double hgt;
        vd_road_query(road, pw[0], pw[1], &road_hint[i], &hgt, nw, &c->mu[i], NULL, NULL);
        if (c->env)
            vd_wheel_env_apply(c->env, i, &hgt, nw, &c->mu[i]);
        if (nw[0] == 0.0 && nw[1] == 0.0) {
            n[0] = R[2][0]; /* level road: the normal in body axes is R^T e_z */
            n[1] = R[2][1];
            n[2] = R[2][2];
        } else {
            vd_mulvt(R, nw, n); /* road normal, body axes */
        }
        double dist = (pw[2] - hgt) * nw[2], a[3], pot, yc, cd, sd;
        steer_cs(c->steer[i], &cd, &sd);
        spin_axis(cd, sd, c->incl[i], a);
        double an = vd_dot(a, n), cg = sqrt(1.0 - an * an);
        double fs = vd_tire_radial(dist, an, t->radius, t->width, t->cz, &pot, &yc);
        /* the pressure centre: the tread's lowest line M - r0 e_z + yc a,
         * e_z = (n - (a.n) a) / cos(gamma), moved along n onto the road
         * (along the force: the same moment) */
        double dcb[3], wdc[3], vc[3], h = dist - t->radius * cg + yc * an;
        for (int k = 0; k < 3; k++) {
            dcb[k] = -t->radius * (n[k] - an * a[k]) / cg + yc * a[k] - h * n[k];
            c->rhoc[i][k] = rho[k] + dcb[k];
        }
        vd_cross(W, dcb, wdc);
        for (int k = 0; k < 3; k++)
            vc[k] = vb[k] + wdc[k];
        double f = 0.0, ddot = -vd_dot(vc, n), rs = dist / cg;
        if (fs > 0.0) {
            f = fs + (c->damping ? t->dz * ddot : 0.0);
            if (f < 0.0)
                f = 0.0;
        }
        c->fz[i] = f;
        /* static radius: the centre's distance to the road in the wheel plane */
        c->rs[i] = rs < t->radius ? rs : t->radius;
        c->rd[i] = vd_wheel_rolling_radius(p, g, i, c->rs[i], s->w[i].omega);
        contact_frame(cd, sd, n, vc, c->ex[i], c->ey[i], &c->vxc[i], &c->vyc[i]);
        /* on a K&C axle the camber's sine here, the angle below */
        double tilt = vd_clamp(-an, -1.0, 1.0);
        c->camber[i] = g->kc[vd_axle_of(i)] ? tilt : 0.0;
        vd_wheel_out *wo = &out->w[i];
        wo->tilt = tilt;
        vd_mulv(R, dcb, wdc);
        for (int k = 0; k < 3; k++)
            wo->contact[k] = pw[k] + wdc[k];
        double dmax = t->radius * cg - dist + 0.5 * t->width * fabs(an);
        wo->lift = dmax < 0.0 ? -dmax : 0.0;
        wo->steer_tan = c->steer[i];
        wo->camber = c->camber[i];
        wo->mu = c->mu[i];
        wo->vx = c->vxc[i];
        wo->vy = c->vyc[i];
    }
    /* the camber angles in a loop of their own: the library call inside the
     * loop above made it keep its values on the stack around it */
    if (g->kc[0] || g->kc[1])
        for (int i = 0; i < VD_NWHEEL; i++)
            if (g->kc[vd_axle_of(i)])
                out->w[i].camber = c->camber[i] = asin(c->camber[i]);
}

/* ---- the simulator's surface (model.h's last block) ------------------------- */
void vd_wheel_env_apply(const vd_wheel_env *env, int i, double *h, double n[3], double *mu)
{
    if (env->road & (1u << i)) {
        /* z = h(X, Y) with gradient (dzdx, dzdy): normal (-dzdx, -dzdy, 1) / |.| */
        double gx = env->dzdx[i], gy = env->dzdy[i];
        double inv = 1.0 / sqrt(1.0 + gx * gx + gy * gy);
        *h = env->z[i];
        n[0] = -gx * inv;
        n[1] = -gy * inv;
        n[2] = inv;
    }
    if (env->mu & (1u << i))
        *mu = env->mu_v[i];
}
