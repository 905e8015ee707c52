/* The maneuvers' event helpers (src/maneuver/blocks.c): a crossing between
 * two samples and a peak between three, against signals whose crossing and
 * vertex are known in closed form. */
#include <math.h>

#include "../../src/maneuver/man.h"
#include "../test.h"

/* y = 3 + 2 t: exactly linear, so the interpolated crossing is exact */
TEST(man_cross_at_linear_signal)
{
    double t0 = 1.0, t1 = 1.5, y0 = 3.0 + 2.0 * t0, y1 = 3.0 + 2.0 * t1;
    /* 3 + 2 t = 5.5 at t = 1.25 */
    CHECK_NEAR(vd_cross_at(t0, y0, t1, y1, 5.5), 1.25, 1e-15);
    /* falling (a speed against distance): 4.2 at 1.4 */
    CHECK_NEAR(vd_cross_at(t0, 6.0 - 2.0 * t0, t1, 6.0 - 2.0 * t1, 3.2), 1.4, 1e-15);
    /* a level outside the samples stays within the step, at its nearer end */
    CHECK(vd_cross_at(t0, y0, t1, y1, 100.0) == t1);
    CHECK(vd_cross_at(t0, y0, t1, y1, -100.0) == t0);
    /* equal samples: the later one */
    CHECK(vd_cross_at(t0, 2.0, t1, 2.0, 2.0) == t1);
}

/* y = 7 - 4 (t - 0.28)^2 sampled at 0.15, 0.25, 0.35: the parabola through
 * three samples of a parabola is that parabola, so its vertex (0.28, 7) is
 * found to rounding */
TEST(man_peak_refine_parabola)
{
    double tv = 0.28, h = 0.1, t = 0.25, peak;
#define Y(x) (7.0 - 4.0 * ((x)-tv) * ((x)-tv))
    double tp = vd_peak_refine(t, h, Y(t - h), Y(t), Y(t + h), &peak);
    CHECK_NEAR(tp, tv, 1e-12);
    CHECK_NEAR(peak, 7.0, 1e-12);
#undef Y
    /* collinear samples (no curvature): the middle sample as it is */
    tp = vd_peak_refine(t, h, 1.0, 2.0, 3.0, &peak);
    CHECK(tp == t && peak == 2.0);
}
