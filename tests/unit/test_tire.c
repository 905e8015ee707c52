/* TMeasy tire: the characteristic has the shape Rill's equations define
 * (REFERENCE.md s.1), checked against values computed by hand from the
 * parameters, not against the code's own output. */
#include <math.h>
#include <string.h>

#include "../../src/vehicle/internal.h"
#include "../test.h"

static vd_tire_params generic(void)
{
    vd_vehicle_params v;
    vd_vehicle_defaults(&v);
    return v.tire[0];
}

/* Pure longitudinal slip at Fz = Fn: initial slope dfx0_1*Fn, peak fxm_1*Fn
 * at sxm_1, sliding fxs_1*Fn beyond sxs_1. */
TEST(tire_pure_longitudinal_shape)
{
    vd_tire_params t = generic();
    double fn = t.fz_nom;
    vd_tire_force f;
    /* slope: F(1e-5)/1e-5; the curve's curvature makes the secant lower by
     * ~sigma*(dF0 sM/FM - 2) = 6e-5 relative: 1e-4 covers it */
    vd_tire_steady(&t, fn, 1.0, 1e-5, 0.0, &f);
    CHECK_REL(f.fx / 1e-5, t.dfx0_1 * fn, 1e-4);
    CHECK_NEAR(f.fy, 0.0, 1e-9);
    /* the peak: value and location (scan, step 1e-4) */
    double best = 0.0, at = 0.0;
    for (double s = 0.0; s < 1.5; s += 1e-4) {
        vd_tire_steady(&t, fn, 1.0, s, 0.0, &f);
        if (f.fx > best) {
            best = f.fx;
            at = s;
        }
    }
    CHECK_REL(best, t.fxm_1 * fn, 1e-6);
    CHECK_NEAR(at, t.sxm_1, 2e-4);
    /* sliding */
    vd_tire_steady(&t, fn, 1.0, 5.0, 0.0, &f);
    CHECK_REL(f.fx, t.fxs_1 * fn, 1e-9);
    /* braking is the mirror image */
    vd_tire_steady(&t, fn, 1.0, -0.05, 0.0, &f);
    double neg = f.fx;
    vd_tire_steady(&t, fn, 1.0, 0.05, 0.0, &f);
    CHECK_NEAR(neg, -f.fx, 1e-9);
    /* a real friction peak: the peak is above the sliding value by > 20 % */
    CHECK(best > 1.2 * t.fxs_1 * fn);
}

/* Load degression: at 2 Fn the peak force is fxm_2 * 2 Fn (the law passes
 * through both reference points), and the friction coefficient falls with
 * load. */
TEST(tire_load_degression)
{
    vd_tire_params t = generic();
    double fn = t.fz_nom;
    vd_tire_force f;
    double best2 = 0.0;
    for (double s = 0.0; s < 1.0; s += 1e-4) {
        vd_tire_steady(&t, 2.0 * fn, 1.0, 0.0, s, &f);
        if (f.fy > best2)
            best2 = f.fy;
    }
    CHECK_REL(best2, t.fym_2 * 2.0 * fn, 1e-5);
    /* cornering stiffness at 1.5 Fn from the parabola through (Fn, Y1),
     * (2Fn, Y2) and the origin, computed here by Lagrange interpolation */
    double y1 = t.dfy0_1 * fn, y2 = t.dfy0_2 * 2.0 * fn, r = 1.5;
    double expect = y1 * r * (r - 2.0) / (1.0 * (1.0 - 2.0)) + y2 * r * (r - 1.0) / (2.0 * 1.0);
    CHECK_REL(vd_tire_cornering_stiffness(&t, 1.5 * fn), expect, 1e-12);
    CHECK(best2 / (2.0 * fn) < t.fym_1);
}

/* Road friction scales peak and sliding forces, not the initial slope. */
TEST(tire_mu_scaling)
{
    vd_tire_params t = generic();
    double fn = t.fz_nom;
    vd_tire_force f;
    vd_tire_steady(&t, fn, 0.3, 5.0, 0.0, &f);
    CHECK_REL(f.fx, 0.3 * t.fxs_1 * fn, 1e-9);
    vd_tire_steady(&t, fn, 0.3, 1e-6, 0.0, &f);
    CHECK_REL(f.fx / 1e-6, t.dfx0_1 * fn, 1e-3);
}

/* Combined slip: the resultant never exceeds the larger peak, and adding
 * longitudinal slip reduces the side force (friction ellipse). */
TEST(tire_combined_slip)
{
    vd_tire_params t = generic();
    double fn = t.fz_nom;
    vd_tire_force f;
    vd_tire_steady(&t, fn, 1.0, 0.0, 0.1, &f);
    double fy_pure = f.fy;
    vd_tire_steady(&t, fn, 1.0, 0.1, 0.1, &f);
    CHECK(f.fy < fy_pure);
    CHECK(f.fx > 0.0);
    double fpk = fmax(t.fxm_1, t.fym_1) * fn;
    for (double a = 0.0; a < 6.3; a += 0.1)
        for (double s = 0.01; s < 2.0; s *= 1.5) {
            vd_tire_steady(&t, fn, 1.0, s * cos(a), s * sin(a), &f);
            CHECK_MSG(hypot(f.fx, f.fy) <= fpk * (1 + 1e-9), "|F| %.1f > %.1f at s %.3f",
                      hypot(f.fx, f.fy), fpk, s);
        }
    /* no load, no force */
    vd_tire_steady(&t, 0.0, 1.0, 0.1, 0.1, &f);
    CHECK(f.fx == 0.0 && f.fy == 0.0);
}

/* Aligning torque: Mz = -L (n/L) Fy; at small slip n/L -> ntrail0_1 and
 * L = contact_length at Fn, so Mz/Fy -> -0.178 * 0.14 m. */
TEST(tire_aligning_torque)
{
    vd_tire_params t = generic();
    vd_tire_force f;
    vd_tire_steady(&t, t.fz_nom, 1.0, 0.0, 1e-4, &f);
    CHECK_REL(f.mz / f.fy, -t.ntrail0_1 * t.contact_length, 1e-3);
    /* the trail changes sign past sy0: large slip gives a (small) positive
     * torque for positive side force, and none beyond syE */
    vd_tire_steady(&t, t.fz_nom, 1.0, 0.0, 0.5, &f);
    CHECK(f.mz * f.fy > 0.0);
    vd_tire_steady(&t, t.fz_nom, 1.0, 0.0, 0.9, &f);
    CHECK_NEAR(f.mz, 0.0, 1e-9);
}

/* The driver's inverse of the pure-lateral characteristic: the slip it
 * returns gives back the asked force through the forward model (a round
 * trip, accurate to round-off below the peak), and beyond the peak it
 * saturates at the peak slip sym. Also at a load far above 2 Fn, where
 * the load laws are held at their vertex. */
TEST(tire_lateral_inverse)
{
    vd_tire_params t = generic();
    vd_tire_coef c;
    vd_tire_prepare(&t, &c);
    const double loads[] = {0.5 * t.fz_nom, t.fz_nom, 1.7 * t.fz_nom, 4.0 * t.fz_nom};
    for (int l = 0; l < 4; l++) {
        double fz = loads[l];
        vd_tire_force pk;
        /* the peak force at this load, by a scan of the forward model */
        double fpk = 0.0, spk = 0.0;
        for (double s = 0.0; s < 1.0; s += 1e-4) {
            vd_tire_steady_c(&c, fz, 1.0, 0.0, s, &pk);
            if (pk.fy > fpk) {
                fpk = pk.fy;
                spk = s;
            }
        }
        for (double frac = -0.95; frac <= 0.951; frac += 0.05) {
            double want = frac * fpk;
            double sy = vd_tire_lateral_slip_for(&c, fz, 1.0, want);
            vd_tire_force f;
            vd_tire_steady_c(&c, fz, 1.0, 0.0, sy, &f);
            CHECK_MSG(fabs(f.fy - want) <= 1e-6 * fpk, "fz %.0f: asked %.3f N, got %.3f N (sy %.5f)",
                      fz, want, f.fy, sy);
        }
        /* beyond the peak: the peak slip (the scan's, to its step) */
        double sat = vd_tire_lateral_slip_for(&c, fz, 1.0, 2.0 * fpk);
        CHECK_NEAR(sat, spk, 2e-4);
        CHECK_NEAR(vd_tire_lateral_slip_for(&c, fz, 1.0, -2.0 * fpk), -sat, 1e-15);
    }
    /* on ice (mu 0.1) the same force needs more slip than on dry asphalt,
     * and vanishing forces the same (mu does not scale the initial slope):
     * the slips differ by the curve's bend, ~ sigma (a_ice - a_dry) with
     * a = dF0 sM / FM - 2 (0.7 dry, 27 on ice): 2.5e-5 at 0.01 N */
    double s_dry = vd_tire_lateral_slip_for(&c, t.fz_nom, 1.0, 300.0);
    double s_ice = vd_tire_lateral_slip_for(&c, t.fz_nom, 0.1, 300.0);
    CHECK(s_ice > s_dry);
    CHECK_REL(vd_tire_lateral_slip_for(&c, t.fz_nom, 0.1, 0.01),
              vd_tire_lateral_slip_for(&c, t.fz_nom, 1.0, 0.01), 1e-4);
}
