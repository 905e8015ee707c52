/* vdtest — TMeasy tire: load-dependent characteristic, combined slip,
 * aligning torque (G. Rill, Road Vehicle Dynamics, 2012; REFERENCE.md s.1). */
#include <math.h>

#include "internal.h"

/* Characteristic curve F(s) and the global slope F/s. Divisions are
 * shared through reciprocals: a division costs several multiplications,
 * and this runs four times a step. */
static double tmeasy_curve(double s, double df0, double sm, double fm, double ss, double fs,
                           double *slope)
{
    double F;
    if (s <= sm) {
        double ism = 1.0 / sm, sig = s * ism;
        double den = 1.0 + sig * (sig + df0 * sm / fm - 2.0);
        *slope = df0 / den;
        return *slope * s;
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

/* Combined slip (Rill): normalised slips, the combined characteristic's
 * parameters, the force, its global slope, and the aligning torque. */
static void combined(const double cx[5], const double cy[5], double nl0, double sy0, double sye,
                     double len, double sx, double sy, vd_tire_force *out)
{
    /* normalising factors (Rill eq. for combined slip) */
    double ax = cx[2] / cx[0], ay = cy[2] / cy[0];
    double i1 = 1.0 / (cx[1] + cy[1]), i2 = 1.0 / (ax + ay);
    double shx = cx[1] * i1 + ax * i2;
    double shy = cy[1] * i1 + ay * i2;
    double ishx = 1.0 / shx, ishy = 1.0 / shy;
    double sxn = sx * ishx, syn = sy * ishy;
    double s = sqrt(sxn * sxn + syn * syn);
    double cphi, sphi;
    if (s > 1e-12) {
        double is = 1.0 / s;
        cphi = sxn * is;
        sphi = syn * is;
    } else {
        /* direction undefined at zero slip: take the mean of both slopes */
        cphi = sphi = 0.70710678118654752;
    }
    double a = cx[0] * shx * cphi, b = cy[0] * shy * sphi;
    double df0 = sqrt(a * a + b * b);
    a = cx[2] * cphi;
    b = cy[2] * sphi;
    double fm = sqrt(a * a + b * b);
    double cxn = cphi * ishx, cyn = sphi * ishy;
    a = cx[1] * cxn;
    b = cy[1] * cyn;
    double sm = sqrt(a * a + b * b);
    /* the sliding part's parameters only where the slip is past the peak */
    double fs = fm, ss = sm;
    if (s > sm) {
        a = cx[4] * cphi;
        b = cy[4] * sphi;
        fs = sqrt(a * a + b * b);
        a = cx[3] * cxn;
        b = cy[3] * cyn;
        ss = sqrt(a * a + b * b);
    }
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
    out->mz = -len * nl * out->fy;
}

/* Load laws through (Fn, Y1) and (2 Fn, Y2), as polynomials in Fz:
 * degressive Y = r [2 Y1 - Y2/2 - (Y1 - Y2/2) r], r = Fz/Fn, linear
 * Y = Y1 + (Y2 - Y1)(r - 1). Road friction scales the peak and sliding
 * forces (mu / mu_nom) but not the initial slope and not the slips: on a
 * slippery road the tire saturates at a lower force with the same
 * stiffness (a flat-topped curve), as measured ice/snow characteristics
 * show; the peak then stays where an ABS slip target of ~0.15 is on its
 * stable side. Where mu > mu_nom the peak force rises and dF0 >= 2 FM/sM
 * may fail: the curve then peaks before sM (still smooth). */
void vd_tire_prepare(const vd_tire_params *p, vd_tire_coef *c)
{
    double fn = p->fz_nom;
    const double deg1[6] = {p->dfx0_1, p->fxm_1, p->fxs_1, p->dfy0_1, p->fym_1, p->fys_1};
    const double deg2[6] = {p->dfx0_2, p->fxm_2, p->fxs_2, p->dfy0_2, p->fym_2, p->fys_2};
    const double lin1[7] = {p->sxm_1, p->sxs_1, p->sym_1, p->sys_1, p->ntrail0_1, p->sy0_1, p->sye_1};
    const double lin2[7] = {p->sxm_2, p->sxs_2, p->sym_2, p->sys_2, p->ntrail0_2, p->sy0_2, p->sye_2};
    for (int k = 0; k < 6; k++) {
        /* Y = r (2 Y1 - Y2/2 - (Y1 - Y2/2) r), Y1 = y1 Fn, Y2 = 2 y2 Fn, r = Fz/Fn */
        double y1 = deg1[k] * fn, y2 = 2.0 * deg2[k] * fn;
        c->da[k] = (2.0 * y1 - 0.5 * y2) / fn;
        c->db[k] = -(y1 - 0.5 * y2) / (fn * fn);
        c->fzcap[k] = c->db[k] < 0.0 ? -c->da[k] / (2.0 * c->db[k]) : 1e30;
    }
    for (int k = 0; k < 7; k++) {
        c->ld[k] = (lin2[k] - lin1[k]) / fn;
        c->lc[k] = lin1[k] - (lin2[k] - lin1[k]);
    }
    c->mu_nom = p->mu_nom;
    c->len_per_sqrt_fz = p->contact_length / sqrt(fn);
}

/* Degressive law k at load fz: Fz (a + b Fz) up to the parabola's vertex,
 * its maximum beyond (a tire far above twice its nominal load, e.g. the
 * outer front wheel of a car on two wheels, keeps its peak force instead
 * of a parabola that would fall to zero and below). */
static inline double deg_law(const vd_tire_coef *c, int k, double fz)
{
    double f = fz < c->fzcap[k] ? fz : c->fzcap[k];
    return f * (c->da[k] + c->db[k] * f);
}

void vd_tire_steady_c(const vd_tire_coef *c, double fz, double mu, double sx, double sy,
                      vd_tire_force *out)
{
    if (fz <= 0.0) {
        out->fx = out->fy = out->mz = 0.0;
        out->f = 0.0;
        out->shx = out->shy = 1.0;
        return;
    }
    double ms = mu / c->mu_nom;
    double cx[5], cy[5];
    cx[0] = deg_law(c, 0, fz);
    cx[1] = c->lc[0] + c->ld[0] * fz;
    cx[2] = deg_law(c, 1, fz) * ms;
    cx[3] = c->lc[1] + c->ld[1] * fz;
    cx[4] = deg_law(c, 2, fz) * ms;
    cy[0] = deg_law(c, 3, fz);
    cy[1] = c->lc[2] + c->ld[2] * fz;
    cy[2] = deg_law(c, 4, fz) * ms;
    cy[3] = c->lc[3] + c->ld[3] * fz;
    cy[4] = deg_law(c, 5, fz) * ms;
    double nl0 = c->lc[4] + c->ld[4] * fz;
    double sy0 = c->lc[5] + c->ld[5] * fz;
    double sye = c->lc[6] + c->ld[6] * fz;
    combined(cx, cy, nl0, sy0, sye, c->len_per_sqrt_fz * sqrt(fz), sx, sy, out);
}

void vd_tire_steady(const vd_tire_params *p, double fz, double mu, double sx, double sy,
                    vd_tire_force *out)
{
    vd_tire_coef c;
    vd_tire_prepare(p, &c);
    vd_tire_steady_c(&c, fz, mu, sx, sy, out);
}

double vd_tire_lateral_slip_for(const vd_tire_coef *c, double fz, double mu, double fy)
{
    if (fz <= 0.0 || fy == 0.0)
        return 0.0;
    double ms = mu / c->mu_nom;
    double df0 = deg_law(c, 3, fz);
    double sm = c->lc[2] + c->ld[2] * fz;
    double fm = deg_law(c, 4, fz) * ms;
    double F = fabs(fy);
    if (F >= fm)
        return fy > 0 ? sm : -sm;
    /* F (1 + s^2/sM^2 + a s/sM) = dF0 s, a = dF0 sM/FM - 2: the smaller root */
    double a = df0 * sm / fm - 2.0;
    double A = F / (sm * sm), B = F * a / sm - df0, C = F;
    double disc = B * B - 4.0 * A * C;
    if (disc < 0.0)
        disc = 0.0;
    /* -B > 0; the stable form of the smaller root: 2C / (-B + sqrt(disc)) */
    double sy = 2.0 * C / (-B + sqrt(disc));
    if (sy > sm)
        sy = sm;
    return fy > 0 ? sy : -sy;
}

double vd_tire_cornering_stiffness(const vd_tire_params *p, double fz)
{
    vd_tire_coef c;
    vd_tire_prepare(p, &c);
    return deg_law(&c, 3, fz);
}
