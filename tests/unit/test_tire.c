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
