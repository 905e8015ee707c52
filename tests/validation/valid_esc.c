/* The built-in ESC in the full model: FMVSS 126 sine with dwell (49 CFR
 * 571.126 S5.2) for the sedan and the SUV, without ESC (fails, as the car
 * without it does) and with it (passes every run of the series); the
 * criteria recomputed from the trace with the standard's definitions; the
 * fishhook with ESC (no tip-up for the sedan; the SUV's result). The cars
 * with ESC are the shipped vehicles/NAME-esc.yaml ([esc, abs-pi], the ESC's
 * reference calibrated on the car's own ISO 4138 understeer gradient, which
 * valid_esc_calibration measures); without it, the same file with the
 * switch control: {esc: off}. */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../test.h"
#include "valid_util.h"
#include "vdtest/config.h"
#include "vdtest/control.h"
#include "vdtest/golden.h"

static vd_scenario sc;
static vd_vehicle_params veh;
static vd_result res;

/* Load scenarios/NAME.yaml with the vehicle VEHICLE (vehicles/VEHICLE.yaml)
 * and overrides; 0 on success. */
static int load(const char *name, const char *vehicle, const vd_override *ov, int n)
{
    char path[1024], vpath[1024];
    snprintf(path, sizeof path, "%s/scenarios/%s.yaml", vd_test_srcdir(), name);
    snprintf(vpath, sizeof vpath, "%s/vehicles/%s.yaml", vd_test_srcdir(), vehicle);
    vd_override all[8] = {{"vehicle", vpath}};
    for (int i = 0; i < n && i < 7; i++)
        all[i + 1] = ov[i];
    vd_errlist errs;
    if (vd_config_load(path, all, n + 1, &sc, &veh, &errs) != VD_OK) {
        CHECK_MSG(0, "%s: %s", name, errs.n ? errs.e[0].msg : "?");
        return -1;
    }
    return 0;
}

static int run(const char *trace)
{
    vd_run_options opt = {.trace_path = trace, .format = VD_FMT_CSV, .output_rate = 1000.0};
    vd_error err;
    memset(&err, 0, sizeof err);
    if (vd_run(&sc, &veh, &opt, &res, &err) != VD_OK) {
        CHECK_MSG(0, "%s: %s %s", sc.name, err.msg, res.fail_state);
        return -1;
    }
    return 0;
}

/* The car's understeer gradient [deg/g] from the ISO 4138 steady circle
 * (scenarios/steady-circle-r100.yaml). */
static double measured_understeer(const char *vehicle)
{
    if (load("steady-circle-r100", vehicle, NULL, 0) || run(NULL))
        return NAN;
    return valid_kpi(&res, "understeer_gradient_deg_per_g");
}

/* The loaded car's ESC (in its vehicle file's chain) with its own
 * `enabled` set to 0: in the chain, called at its period, requesting
 * nothing. */
static void esc_disabled_in_chain(void)
{
    const vd_ctl_plugin *d = vd_ctl_builtin_find("esc");
    CHECK(d != NULL);
    int found = 0;
    for (int i = 0; d && i < veh.controllers.n; i++) {
        vd_ctl_spec *c = &veh.controllers.c[i];
        if (strcmp(c->name, "esc") != 0)
            continue;
        for (int k = 0; d->params[k].name; k++)
            if (strcmp(d->params[k].name, "enabled") == 0)
                c->param[k] = 0;
        found = 1;
    }
    CHECK_MSG(found, "no esc in %s's chain", veh.name);
}

/* ---- the criteria from the trace ----------------------------------------------- */
typedef struct swd_figures {
    double yrr1, yrr175, ld; /* [%], [%], [m] */
} swd_figures;

/* Linear interpolation of column y at time tq; the run ends on the row of
 * COS + 1.75 s, which the printed time may put a rounding below tq. */
static double at(const double *t, const double *y, size_t n, double tq)
{
    for (size_t i = 1; i < n; i++)
        if (t[i] >= tq)
            return y[i - 1] + (y[i] - y[i - 1]) * (tq - t[i - 1]) / (t[i] - t[i - 1]);
    return n > 0 && t[n - 1] >= tq - 1e-6 ? y[n - 1] : NAN;
}

/* S5.2 from the trace alone. A row holds the state at its time and the
 * steering-wheel angle of the step that led to it (commanded one step,
 * dt, earlier): the beginning of steer (BOS) is dt before the last row at
 * 0 ahead of the steer, the completion of steer (COS) dt before the last
 * row off 0 after the sign change. Then the first yaw-rate peak after the
 * steering changes sign; the yaw rate at COS + 1.0 s and COS + 1.75 s over
 * it; the CG's lateral position at BOS + 1.07 s from its value at BOS,
 * toward the first steer. */
static swd_figures trace_figures(const vd_tracefile *tf)
{
    swd_figures f = {NAN, NAN, NAN};
    const double *t = vd_tracefile_col(tf, 0);
    const double *d = vd_tracefile_col(tf, vd_tracefile_find(tf, "stw_angle"));
    const double *r = vd_tracefile_col(tf, vd_tracefile_find(tf, "yaw_vel"));
    const double *y = vd_tracefile_col(tf, vd_tracefile_find(tf, "Y"));
    size_t n = tf->nrows, bos = 0, sign = 0, cos_ = 0;
    while (bos < n && d[bos] == 0.0)
        bos++;
    for (size_t i = bos + 1; i < n && !sign; i++)
        if (d[i] * d[bos] < 0)
            sign = i;
    for (size_t i = sign + 1; i < n && !cos_; i++)
        if (d[i] == 0.0)
            cos_ = i;
    if (bos < 2 || !sign || !cos_ || bos >= n)
        return f;
    double dt = t[1] - t[0], t_bos = t[bos - 1] - dt, t_cos = t[cos_ - 1] - dt;
    double dir = d[bos] > 0 ? 1.0 : -1.0, peak = 0.0;
    for (size_t i = sign; i < n && t[i] <= t_cos + 0.5; i++)
        if (fabs(r[i]) > fabs(peak))
            peak = r[i];
    double sp = peak < 0 ? -1.0 : 1.0;
    f.yrr1 = 100.0 * sp * at(t, r, n, t_cos + 1.0) / fabs(peak);
    f.yrr175 = 100.0 * sp * at(t, r, n, t_cos + 1.75) / fabs(peak);
    f.ld = dir * (at(t, y, n, t_bos + 1.07) - at(t, y, n, t_bos));
    return f;
}

/* The FMVSS 126 series of the car, with or without ESC (us: its measured
 * understeer gradient), the traced last run's criteria from the trace. */
static int swd_series(const char *vehicle, int esc, swd_figures *f)
{
    char trace[1024], veh_esc[64];
    snprintf(trace, sizeof trace, "%s/swd.csv", vd_test_tmpdir());
    snprintf(veh_esc, sizeof veh_esc, "%s-esc", vehicle);
    vd_override ov[] = {{"simulation.signals", "[stw_angle, yaw_vel, Y]"},
                        {"control", esc ? "{esc: on}" : "{esc: off}"}};
    if (load("sine-with-dwell", veh_esc, ov, 2))
        return -1;
    if (run(trace))
        return -1;
    vd_tracefile tf;
    vd_error err;
    if (vd_tracefile_read(trace, &tf, &err) != VD_OK) {
        CHECK_MSG(0, "%s", err.msg);
        return -1;
    }
    *f = trace_figures(&tf);
    vd_tracefile_free(&tf);
    return 0;
}

/* The series' figures per amplitude step, counter-clockwise (the
 * procedure's own single runs, sine_scale k/2), reported for the notes. */
static void report_steps(const char *vehicle)
{
    double A = valid_kpi(&res, "sis_angle_deg");
    double fin = fmax(6.5 * A, 270.0);
    for (int k = 3; 0.5 * (k - 1) * A < fin; k++) {
        char scale[32];
        double s = fmin(0.5 * k, fin / A);
        snprintf(scale, sizeof scale, "%.9g", s);
        char veh_esc[64];
        snprintf(veh_esc, sizeof veh_esc, "%s-esc", vehicle);
        vd_override ov[] = {{"maneuver.sine_scale", scale}};
        if (load("sine-with-dwell", veh_esc, ov, 1))
            return;
        if (run(NULL))
            return;
        vd_test_report(
            "%s ESC %4.2f A = %5.1f deg: YRR 1.0 s %6.2f %%, 1.75 s %6.3f %%, LD %.2f m", vehicle,
            s, valid_kpi(&res, "sine_amplitude_deg"), valid_kpi(&res, "yaw_ratio_1s_pct"),
            valid_kpi(&res, "yaw_ratio_175s_pct"), valid_kpi(&res, "lateral_displacement_m"));
    }
}

static void check_fmvss126(const char *vehicle)
{
    swd_figures off, on;
    if (swd_series(vehicle, 0, &off))
        return;
    /* without ESC the series fails: a run spins (a ratio never reached)
     * or keeps yawing past 35 % */
    double off1 = valid_kpi(&res, "max_yaw_ratio_1s_pct");
    CHECK_MSG(res.verdict == VD_FAIL && !(off1 <= 35), "%s without ESC: %s, max YRR 1 s %g",
              vehicle, res.verdict == VD_PASS ? "pass" : "fail", off1);
    double off_failed = valid_kpi(&res, "series_failed_runs");
    if (swd_series(vehicle, 1, &on))
        return;
    /* with ESC every run passes: S5.2.1, S5.2.2 at every amplitude, S5.2.3
     * at 5 A and more */
    CHECK_MSG(res.verdict == VD_PASS, "%s with ESC: %s", vehicle, res.reason);
    CHECK(valid_kpi(&res, "series_failed_runs") == 0);
    CHECK(valid_kpi(&res, "max_yaw_ratio_1s_pct") <= 35);
    CHECK(valid_kpi(&res, "max_yaw_ratio_175s_pct") <= 20);
    CHECK(valid_kpi(&res, "min_lateral_displacement_m") >= 1.83);
    /* the series ran the standard's steps: (final - 1.5 A) / 0.5 A + 1,
     * rounded up, each way */
    double A = valid_kpi(&res, "sis_angle_deg"), fin = fmax(6.5 * A, 270.0);
    int steps = (int)ceil((fin / A - 1.5) / 0.5 - 1e-9) + 1;
    CHECK_NEAR(valid_kpi(&res, "series_runs"), 2.0 * steps, 0);
    /* the traced last run's criteria recomputed from the trace agree with
     * the maneuver's: within one row's change (1 ms: the yaw rate moves by
     * < 0.1 % of its peak per ms after the steer; the CG by < 25 mm) */
    CHECK_NEAR(on.yrr1, valid_kpi(&res, "yaw_ratio_1s_pct"), 0.2);
    CHECK_NEAR(on.yrr175, valid_kpi(&res, "yaw_ratio_175s_pct"), 0.2);
    CHECK_NEAR(on.ld, valid_kpi(&res, "lateral_displacement_m"), 0.025);
    CHECK(on.yrr1 <= 35 && on.yrr175 <= 20 && on.ld >= 1.83);
    vd_test_report("%s: A %.1f deg, %d steps a direction to %.0f deg; "
                   "without ESC %g of %g runs fail; with ESC 0 fail, worst YRR 1.0 s %.2f %%, "
                   "1.75 s %.3f %%, min LD %.2f m; traced %.0f deg run from the trace: %.2f %%, "
                   "%.3f %%, %.2f m",
                   vehicle, A, steps, fin, off_failed, valid_kpi(&res, "series_runs"),
                   valid_kpi(&res, "max_yaw_ratio_1s_pct"),
                   valid_kpi(&res, "max_yaw_ratio_175s_pct"),
                   valid_kpi(&res, "min_lateral_displacement_m"), fin, on.yrr1, on.yrr175, on.ld);
    report_steps(vehicle);
}

TEST(valid_esc_fmvss126_sedan)
{
    check_fmvss126("sedan-1600");
}

TEST(valid_esc_fmvss126_suv)
{
    check_fmvss126("suv-1600");
}

/* The fishhook at NHTSA's four entry speeds, the car with its ESC on or
 * switched off. */
static int fishhook(const char *vehicle, int esc)
{
    char veh_esc[64];
    snprintf(veh_esc, sizeof veh_esc, "%s-esc", vehicle);
    vd_override ov[] = {{"control", esc ? "{esc: on}" : "{esc: off}"}};
    if (load("fishhook", veh_esc, ov, 1))
        return -1;
    return run(NULL);
}

TEST(valid_esc_fishhook)
{
    /* the sedan: SSF = t / 2h = 1.54 / 1.10 = 1.40, no tip-up with or
     * without ESC; without ESC it spins at 50 mph, with ESC it does not */
    if (fishhook("sedan-1600", 1))
        return;
    CHECK(valid_kpi(&res, "tip_up") == 0 && isnan(valid_kpi(&res, "tip_up_speed_kmh")));
    CHECK_MSG(res.verdict == VD_PASS, "sedan with ESC: %s", res.reason);
    CHECK(valid_kpi(&res, "max_sideslip_deg") < 10);
    vd_test_report("sedan + ESC: no tip-up up to %.1f km/h, max lift %.1f mm, max a_y %.2f m/s^2, "
                   "max sideslip %.1f deg",
                   valid_kpi(&res, "entry_speed_kmh"),
                   1e3 * valid_kpi(&res, "max_two_wheel_lift_m"), valid_kpi(&res, "max_ay_mps2"),
                   valid_kpi(&res, "max_sideslip_deg"));
    /* the SUV: SSF 1.5 / 1.34 = 1.12; without ESC it tips up at 45 mph
     * (docs/model.md); with ESC the yaw rate is held to 0.85 mu g / v,
     * so the lateral acceleration and the roll overshoot stay below its
     * tip-up threshold */
    if (fishhook("suv-1600", 0))
        return;
    double off_tip = valid_kpi(&res, "tip_up_speed_kmh"), off_ay = valid_kpi(&res, "max_ay_mps2");
    double off_time = valid_kpi(&res, "tip_up_time_s");
    CHECK(off_tip > 0);
    /* the ESC's own enabled 0 (in the chain, requesting nothing): the run
     * is the car's with it switched off to the last digit */
    if (load("fishhook", "suv-1600-esc", NULL, 0))
        return;
    esc_disabled_in_chain();
    if (run(NULL))
        return;
    CHECK(valid_kpi(&res, "tip_up_speed_kmh") == off_tip);
    CHECK(valid_kpi(&res, "tip_up_time_s") == off_time);
    CHECK(valid_kpi(&res, "max_ay_mps2") == off_ay);
    if (fishhook("suv-1600", 1))
        return;
    CHECK(valid_kpi(&res, "tip_up") == 0);
    CHECK(valid_kpi(&res, "max_ay_mps2") < off_ay);
    double on_ay = valid_kpi(&res, "max_ay_mps2"), on_roll = valid_kpi(&res, "max_roll_deg");
    double on_speed = valid_kpi(&res, "entry_speed_kmh"),
           on_lift = valid_kpi(&res, "max_two_wheel_lift_m");
    /* what a yaw-only ESC cannot do: the paper's overloaded SUV (CG 0.90
     * m, SSF 1.5 / 1.80 = 0.83) still tips up at 35 mph, since the yaw
     * bound 0.85 mu g / v lets through more lateral acceleration than its
     * SSF g */
    vd_override ov90[] = {{"vehicle.cg_height", "0.90"}};
    if (load("fishhook", "suv-1600-esc", ov90, 1) || run(NULL))
        return;
    CHECK(valid_kpi(&res, "tip_up") == 1);
    CHECK_NEAR(valid_kpi(&res, "tip_up_speed_kmh"), 35 * 0.44704 * 3.6, 1e-9);
    vd_test_report("SUV CG 0.90 m + ESC: tip-up at %.1f km/h (max a_y %.2f m/s^2)",
                   valid_kpi(&res, "tip_up_speed_kmh"), valid_kpi(&res, "max_ay_mps2"));
    vd_test_report("SUV: without ESC tip-up at %.1f km/h (max a_y %.2f m/s^2); with ESC none up "
                   "to %.1f km/h, max lift %.1f mm, max a_y %.2f m/s^2, roll %.1f deg",
                   off_tip, off_ay, on_speed, 1e3 * on_lift, on_ay, on_roll);
}

/* The shipped cars' ESC is calibrated on their own understeer gradient:
 * the value in vehicles/NAME-esc.yaml is what the ISO 4138 circle measures
 * on the car today, to the file's two decimals (a changed car model moves
 * it, and the file must follow). */
TEST(valid_esc_calibration)
{
    const char *cars[] = {"sedan-1600", "suv-1600"};
    for (int c = 0; c < 2; c++) {
        double us = measured_understeer(cars[c]);
        CHECK(us > 0 && us < 10); /* understeering (passenger cars: 1-5 deg/g) */
        char veh_esc[64];
        snprintf(veh_esc, sizeof veh_esc, "%s-esc", cars[c]);
        if (load("fishhook", veh_esc, NULL, 0))
            return;
        const vd_ctl_plugin *d = vd_ctl_builtin_find("esc");
        double given = NAN;
        for (int i = 0; i < veh.controllers.n; i++)
            if (strcmp(veh.controllers.c[i].name, "esc") == 0)
                for (int k = 0; d && d->params[k].name; k++)
                    if (strcmp(d->params[k].name, "understeer_gradient") == 0)
                        given = veh.controllers.c[i].param[k];
        CHECK_NEAR(given, us, 0.005 + 1e-9);
        vd_test_report("%s: understeer gradient %.4f deg/g measured, %.2f in %s.yaml", cars[c],
                       us, given, veh_esc);
    }
}
