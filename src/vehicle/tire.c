/* vdtest — TMeasy tire: load-dependent characteristic, combined slip,
 * aligning torque (G. Rill, Road Vehicle Dynamics, 2012; REFERENCE.md s.1). */
#include <math.h>

#include "internal.h"

/* Degressive load law through (Fn, Y1) and (2Fn, Y2): Y = r[2Y1 - Y2/2 -
 * (Y1 - Y2/2) r], r = Fz/Fn; Y1, Y2 absolute. */
static double degressive(double y1, double y2, double r)
{
    return r * (2.0 * y1 - 0.5 * y2 - (y1 - 0.5 * y2) * r);
}

static double linear(double y1, double y2, double r)
{
    return y1 + (y2 - y1) * (r - 1.0);
}

/* out: {dF0, sM, FM, sS, FS} with forces in N. */
void vd_tire_char(const vd_tire_params *p, double fz, double mu, double ox[5], double oy[5])
{
    double fn = p->fz_nom, r = fz / fn;
    double ms = mu / p->mu_nom;
    ox[0] = degressive(p->dfx0_1 * fn, p->dfx0_2 * 2.0 * fn, r);
    ox[1] = linear(p->sxm_1, p->sxm_2, r) * ms;
    ox[2] = degressive(p->fxm_1 * fn, p->fxm_2 * 2.0 * fn, r) * ms;
    ox[3] = linear(p->sxs_1, p->sxs_2, r) * ms;
    ox[4] = degressive(p->fxs_1 * fn, p->fxs_2 * 2.0 * fn, r) * ms;
    oy[0] = degressive(p->dfy0_1 * fn, p->dfy0_2 * 2.0 * fn, r);
    oy[1] = linear(p->sym_1, p->sym_2, r) * ms;
    oy[2] = degressive(p->fym_1 * fn, p->fym_2 * 2.0 * fn, r) * ms;
    oy[3] = linear(p->sys_1, p->sys_2, r) * ms;
    oy[4] = degressive(p->fys_1 * fn, p->fys_2 * 2.0 * fn, r) * ms;
}

double vd_tire_cornering_stiffness(const vd_tire_params *p, double fz)
{
    double r = fz / p->fz_nom;
    return degressive(p->dfy0_1 * p->fz_nom, p->dfy0_2 * 2.0 * p->fz_nom, r);
}

/* Characteristic curve F(s) and the global slope F/s. */
static double tmeasy_curve(double s, double df0, double sm, double fm, double ss, double fs,
                           double *slope)
{
    double F;
    if (s <= sm) {
        double sig = s / sm;
        double den = 1.0 + sig * (sig + df0 * sm / fm - 2.0);
        *slope = df0 / den;
        return df0 * s / den;
    }
    if (s <= ss) {
        double sig = (s - sm) / (ss - sm);
        F = fm - (fm - fs) * sig * sig * (3.0 - 2.0 * sig);
    } else {
        F = fs;
    }
    *slope = F / s;
    return F;
}

void vd_tire_steady(const vd_tire_params *p, double fz, double mu, double sx, double sy,
                    vd_tire_force *out)
{
    if (fz <= 0.0) {
        out->fx = out->fy = out->mz = 0.0;
        out->f = 0.0;
        out->shx = out->shy = 1.0;
        return;
    }
    double cx[5], cy[5];
    vd_tire_char(p, fz, mu, cx, cy);
    /* normalising factors (Rill eq. for combined slip) */
    double ax = cx[2] / cx[0], ay = cy[2] / cy[0];
    double shx = cx[1] / (cx[1] + cy[1]) + ax / (ax + ay);
    double shy = cy[1] / (cx[1] + cy[1]) + ay / (ax + ay);
    double sxn = sx / shx, syn = sy / shy;
    double s = sqrt(sxn * sxn + syn * syn);
    double cphi, sphi;
    if (s > 1e-12) {
        cphi = sxn / s;
        sphi = syn / s;
    } else {
        /* direction undefined at zero slip: take the mean of both slopes */
        cphi = sphi = 0.70710678118654752;
    }
    double a = cx[0] * shx * cphi, b = cy[0] * shy * sphi;
    double df0 = sqrt(a * a + b * b);
    a = cx[2] * cphi;
    b = cy[2] * sphi;
    double fm = sqrt(a * a + b * b);
    a = cx[4] * cphi;
    b = cy[4] * sphi;
    double fs = sqrt(a * a + b * b);
    a = cx[1] * cphi / shx;
    b = cy[1] * sphi / shy;
    double sm = sqrt(a * a + b * b);
    a = cx[3] * cphi / shx;
    b = cy[3] * sphi / shy;
    double ss = sqrt(a * a + b * b);
    double slope;
    double F = tmeasy_curve(s, df0, sm, fm, ss, fs, &slope);
    out->f = slope;
    out->shx = shx;
    out->shy = shy;
    if (s > 1e-12) {
        out->fx = F * cphi;
        out->fy = F * sphi;
    } else {
        out->fx = out->fy = 0.0;
    }
    /* aligning torque: pneumatic trail n/L as a function of |sy| */
    double r = fz / p->fz_nom;
    double nl0 = linear(p->ntrail0_1, p->ntrail0_2, r);
    double sy0 = linear(p->sy0_1, p->sy0_2, r);
    double sye = linear(p->sye_1, p->sye_2, r);
    double asy = fabs(sy), nl;
    if (asy <= sy0) {
        double w = sy0 / sye, sg = asy / sy0;
        nl = nl0 * ((1.0 - w) * (1.0 - sg) + w * (1.0 - (3.0 - 2.0 * sg) * sg * sg));
    } else if (asy <= sye) {
        double w = sy0 / sye, q = (sye - asy) / (sye - sy0);
        nl = -nl0 * (1.0 - w) * (asy - sy0) / sy0 * q * q;
    } else {
        nl = 0.0;
    }
    double len = p->contact_length * sqrt(r);
    out->mz = -len * nl * out->fy;
}
