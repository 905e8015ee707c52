/* vdtest — physics validation: the tires' forces follow the road's local
 * normal, so a hill and a banked road change the wheel loads as statics
 * says (valid_road_grade_loads, valid_road_crossfall_loads). */
#include <math.h>
#include <string.h>

#include "../test.h"
#include "valid_util.h"

/* The car held by its brakes (full pedal) on a plane road, 3 s to settle.
 * Returns the summed wheel loads per wheel in out[4]. */
static int settle(const vd_vehicle_params *p, double grade, double crossfall, double out[4])
{
    static vd_road_params rp;
    static vd_road road;
    static vd_model m;
    memset(&rp, 0, sizeof rp);
    rp.mu = 1.0;
    rp.grade = grade;
    rp.crossfall = crossfall;
    rp.half_width = 1e4;
    vd_road_init(&road, &rp);
    vd_error err;
    if (vd_model_init(&m, p, &road, 0.0, 0.0, 0.0, 0.0, &err) != VD_OK)
        return -1;
    vd_vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.brake_pedal = 1.0;
    in.neutral = 1;
    for (int k = 0; k < 3000; k++)
        if (vd_model_step(&m, &in, 1e-3, &err) != VD_OK)
            return -1;
    for (int i = 0; i < VD_NWHEEL; i++)
        out[i] = m.out.w[i].fz;
    return 0;
}

/* On a grade of slope angle theta (car facing uphill), statics about the
 * rear contact line gives N_front = m g (b cos(theta) - h sin(theta)) / L,
 * N_rear = m g cos(theta) - N_front, the loads normal to the road: the
 * front unloads by m g h sin(theta) / L. Tolerance 2 % of the axle load:
 * the suspension lets the body sit a few millimetres downhill and pitch,
 * which moves the CG relative to the axles by ~ h * pitch ~ 1 cm. */
TEST(valid_road_grade_loads)
{
    for (int k = 0; k < VALID_NVEH; k++) {
        static vd_vehicle_params p;
        if (valid_vehicle(k, &p) != 0)
            continue;
        double grade = 0.15, th = atan(grade), fz[4];
        CHECK(settle(&p, grade, 0.0, fz) == 0);
        double L = p.wheelbase, a = p.cg_to_front_axle, b = L - a, h = p.cg_height;
        double nf = p.mass * VG * (b * cos(th) - h * sin(th)) / L;
        double nr = p.mass * VG * cos(th) - nf;
        double mf = fz[VD_FL] + fz[VD_FR], mr = fz[VD_RL] + fz[VD_RR];
        vd_test_report("%s on a %.0f %% grade: front %.1f N (statics %.1f, %+.2f %%), rear %.1f N "
                       "(%.1f, %+.2f %%); level-road front share %.4f",
                       valid_vehicle_names[k], 100 * grade, mf, nf, 100 * (mf / nf - 1), mr, nr,
                       100 * (mr / nr - 1), b / L);
        CHECK_REL(mf, nf, 0.02);
        CHECK_REL(mr, nr, 0.02);
        CHECK_REL(mf + mr, p.mass * VG * cos(th), 0.005);
    }
}

/* On a crossfall of angle phi (left side higher), the lateral load
 * transfer to the lower (right) wheels is m g h sin(phi) / t (per axle in
 * proportion to its static load, for equal tracks), the total normal
 * m g cos(phi). Tolerance 3 % of the side's load: the roll compliance moves
 * the CG downhill by h * roll (~ 1 cm). */
TEST(valid_road_crossfall_loads)
{
    for (int k = 0; k < VALID_NVEH; k++) {
        static vd_vehicle_params p;
        if (valid_vehicle(k, &p) != 0)
            continue;
        double cf = 0.08, ph = atan(cf), fz[4];
        CHECK(settle(&p, 0.0, cf, fz) == 0);
        double t = 0.5 * (p.track_front + p.track_rear), h = p.cg_height;
        double tot = p.mass * VG * cos(ph);
        double left = 0.5 * tot - p.mass * VG * h * sin(ph) / t;
        double ml = fz[VD_FL] + fz[VD_RL], mr = fz[VD_FR] + fz[VD_RR];
        vd_test_report("%s on a %.0f %% crossfall: left %.1f N (statics %.1f, %+.2f %%), right "
                       "%.1f N (%.1f, %+.2f %%)",
                       valid_vehicle_names[k], 100 * cf, ml, left, 100 * (ml / left - 1), mr,
                       tot - left, 100 * (mr / (tot - left) - 1));
        CHECK_REL(ml, left, 0.03);
        CHECK_REL(mr, tot - left, 0.03);
        CHECK_REL(ml + mr, tot, 0.005);
    }
}
