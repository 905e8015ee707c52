/* vdtest — physics validation of the built-in valve ABS (`abs`) and TCS
 * (`tcs`) in the full model, on the shipped scenarios and both shipped
 * vehicles. The car's controller list is set here (the vehicle's
 * `controllers:` as a file would give it); the locked and controller-off
 * runs are the same scenarios without it. The runs' traces (every signal,
 * 1 kHz) are read back to count the pressure cycles, take the slip and the
 * front pressure difference; the tire's peak slip is TMeasy's sM at the
 * wheel's mean load during control, from the tire's parameters. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "valid_util.h"
#include "vdtest/control.h"

/* the car's controller list: the named built-ins at period (0: every step) */
static void ca_controllers(vd_vehicle_params *p, const char *const *names, int n, double period)
{
    p->controllers.given = 1;
    p->controllers.n = n;
    for (int i = 0; i < n; i++)
        vd_ctl_spec_builtin(&p->controllers.c[i], vd_ctl_builtin_find(names[i]), period,
                            VD_CTL_FROM_VEHICLE);
}

/* run sc with veh; the trace (all signals, 1 kHz, CSV) into tr when given */
static int ca_run(vd_scenario *sc, const vd_vehicle_params *veh, vd_result *res, valid_trace *tr)
{
    char path[4096];
    static int nrun;
    const char *keep = getenv("VDTEST_CTL_TRACES"); /* a directory: keep every trace */
    if (keep)
        snprintf(path, sizeof path, "%s/run%d.csv", keep, nrun++);
    else
        snprintf(path, sizeof path, "%s/trace.csv", vd_test_tmpdir());
    sc->simulation.n_signals = vd_signal_count();
    for (int i = 0; i < sc->simulation.n_signals; i++)
        sc->simulation.signals[i] = i;
    vd_run_options opt = {tr ? path : NULL, VD_FMT_CSV, 1000.0, 0.0, NULL, NULL};
    vd_error err;
    memset(&err, 0, sizeof err);
    if (vd_run(sc, veh, &opt, res, &err) != VD_OK) {
        vd_test_report("run failed: %s", err.msg);
        return -1;
    }
    return tr ? valid_trace_read(path, tr) : 0;
}

/* What a braking trace shows, per wheel, from the first pressure drop of
 * any wheel (the ABS's first dump) while the car is above 3 m/s (the ABS
 * hands back at 2 m/s). */
typedef struct ca_abs {
    double t_brake, t0, t1; /* pedal on; the control window */
    int cycles[4];          /* pressure maxima followed by a drop of >= 5 bar */
    double slip[4];         /* mean braking slip in the window */
    double fz[4];           /* mean load in the window [N] */
    double peak[4];         /* the tire's peak slip at that load on mu 1 */
    double dp_rate;         /* mean growth of |p_FL - p_FR| over the first second [Pa/s] */
} ca_abs;

static const char *const ca_w[4] = {"FL", "FR", "RL", "RR"};

static int ca_wcol(const valid_trace *t, const char *sig, int i)
{
    char nm[32];
    snprintf(nm, sizeof nm, "%s_%s", sig, ca_w[i]);
    return valid_trace_col(t, nm);
}

/* the control window: first drop of any wheel's pressure by 2 bar below its
 * running maximum, to the last row above 3 m/s */
static void ca_window(const valid_trace *t, ca_abs *o)
{
    int ct = valid_trace_col(t, "timer"), cb = valid_trace_col(t, "brake_pedal"),
        cv = valid_trace_col(t, "vx");
    double pmax[4] = {0};
    o->t_brake = o->t0 = o->t1 = NAN;
    for (int r = 0; r < t->n; r++) {
        double tt = valid_trace_at(t, r, ct);
        if (isnan(o->t_brake) && valid_trace_at(t, r, cb) > 0.0)
            o->t_brake = tt;
        for (int i = 0; i < 4 && isnan(o->t0); i++) {
            double p = valid_trace_at(t, r, ca_wcol(t, "p_brake", i));
            pmax[i] = fmax(pmax[i], p);
            if (pmax[i] - p > 2e5)
                o->t0 = tt;
        }
        if (valid_trace_at(t, r, cv) > 3.0)
            o->t1 = tt;
    }
}

static void ca_analyse(const valid_trace *t, const vd_vehicle_params *veh, ca_abs *o)
{
    memset(o, 0, sizeof *o);
    ca_window(t, o);
    int ct = valid_trace_col(t, "timer");
    for (int i = 0; i < 4; i++) {
        int cp = ca_wcol(t, "p_brake", i), cs = ca_wcol(t, "slip", i), cz = ca_wcol(t, "Fz", i);
        double hi = 0.0, n = 0.0;
        int rising = 1;
        for (int r = 0; r < t->n; r++) {
            double tt = valid_trace_at(t, r, ct), p = valid_trace_at(t, r, cp);
            if (tt < o->t0 || tt > o->t1)
                continue;
            o->slip[i] += -valid_trace_at(t, r, cs);
            o->fz[i] += valid_trace_at(t, r, cz);
            n += 1.0;
            if (rising && p < hi - 5e5) {
                o->cycles[i]++;
                rising = 0;
                hi = p;
            } else if (!rising && p > hi + 5e5) {
                rising = 1;
            }
            hi = rising ? fmax(hi, p) : fmin(hi, p);
        }
        o->slip[i] /= n;
        o->fz[i] /= n;
        /* TMeasy's pure longitudinal characteristic peaks at sM by
         * construction, sM linear in the load between its values at Fz_N
         * and 2 Fz_N (Rill 2012, ch. 3; valid_util's own TMeasy pieces, not
         * the model's code) */
        const vd_tire_params *tp = &veh->tire[i < 2 ? 0 : 1];
        o->peak[i] = valid_linear(valid_tire(tp, "sxm_1"), valid_tire(tp, "sxm_2"), o->fz[i],
                                  valid_tire(tp, "fz_nom"));
    }
    for (int r = 0; r < t->n; r++)
        if (valid_trace_at(t, r, ct) >= o->t_brake + 1.0) {
            o->dp_rate = fabs(valid_trace_at(t, r, ca_wcol(t, "p_brake", 0)) -
                              valid_trace_at(t, r, ca_wcol(t, "p_brake", 1)));
            break;
        }
}

static void ca_report(const char *what, const ca_abs *o, double d, double d_ref)
{
    double T = o->t1 - o->t0;
    vd_test_report("%s: %.2f m vs %.2f m (ratio %.3f); control %.2f..%.2f s", what, d, d_ref,
                   d / d_ref, o->t0, o->t1);
    for (int i = 0; i < 4; i++)
        vd_test_report("  %s: %d cycles (%.1f Hz), mean slip %.3f, tire peak slip %.3f at %.0f N",
                       ca_w[i], o->cycles[i], o->cycles[i] / T, o->slip[i], o->peak[i], o->fz[i]);
    vd_test_report("  |p_FL - p_FR| 1 s after the pedal: %.1f bar", o->dp_rate / 1e5);
}

static const char *const ca_abs_only[] = {"abs"};

/* the car's own yaw-moment build-up rate (its abs block's, as the vehicle
 * file gives it to the valve ABS) */
static int ca_abs_vehicle_params(vd_vehicle_params *veh)
{
    const vd_ctl_plugin *d = vd_ctl_builtin_find("abs");
    for (int k = 0; d->params[k].name; k++)
        if (!strcmp(d->params[k].name, "yaw_rate"))
            veh->controllers.c[0].param[k] = veh->abs.yaw_moment_rate;
    return 0;
}

/* one ABS run of scenario name with vehicle k: the distance and the trace's figures */
static double ca_abs_run(const char *name, int k, ca_abs *o, vd_result *res)
{
    vd_scenario sc;
    vd_vehicle_params veh;
    valid_trace tr;
    if (valid_scenario(name, k, &sc, &veh) || (ca_controllers(&veh, ca_abs_only, 1, 0.0), 0) ||
        ca_abs_vehicle_params(&veh) || ca_run(&sc, &veh, res, &tr)) {
        CHECK(0);
        return NAN;
    }
    ca_analyse(&tr, &veh, o);
    free(tr.v);
    return valid_kpi(res, "stopping_distance_m");
}

/* the same scenario without any controller (locked wheels); the locked
 * car on split mu spins, so the spin-out monitor is off for it (sideslip
 * bound pi) and the stop is the distance it slides, spinning */
static double ca_locked_run(const char *name, int k, vd_result *res)
{
    vd_scenario sc;
    vd_vehicle_params veh;
    if (valid_scenario(name, k, &sc, &veh) || ((sc.maneuver.abs = 0), 0) ||
        ((sc.max_sideslip = VPI), 0) || ca_run(&sc, &veh, res, NULL)) {
        CHECK(0);
        return NAN;
    }
    vd_test_report("locked %s: max yaw %.1f deg, max sideslip %.1f deg", name,
                   valid_kpi(res, "max_yaw_deg"), valid_kpi(res, "max_sideslip_deg"));
    return valid_kpi(res, "stopping_distance_m");
}

/* Dry asphalt, both cars: >= 10 % shorter than locked (issue 13), a few
 * pressure cycles per second on every wheel (production ABS 5-12 per
 * second on asphalt: BMW ASC5 description; bound 2-15 Hz), and the mean
 * slip within 0.06 of the tire's own peak slip (the valve cycle sweeps the
 * slip from below the peak to past it; TMeasy's curve is within ~3 % of its
 * peak force over that band, docs/control.md). */
TEST(valid_ctl_abs_dry)
{
    static vd_result res;
    for (int k = 0; k < VALID_NVEH; k++) {
        ca_abs o;
        double d_locked = ca_locked_run("braking-100-0-locked", k, &res);
        double d = ca_abs_run("braking-100-0-abs", k, &o, &res);
        char what[64];
        snprintf(what, sizeof what, "%s dry", valid_vehicle_names[k]);
        ca_report(what, &o, d, d_locked);
        CHECK(d <= 0.9 * d_locked);
        for (int i = 0; i < 4; i++) {
            double f = o.cycles[i] / (o.t1 - o.t0);
            CHECK_MSG(f >= 2.0 && f <= 15.0, "%s %s: %.1f Hz", what, ca_w[i], f);
            CHECK_MSG(fabs(o.slip[i] - o.peak[i]) <= 0.06, "%s %s: slip %.3f, peak %.3f", what,
                      ca_w[i], o.slip[i], o.peak[i]);
        }
    }
}

/* Split mu (left 1.0, right 0.3) and the mu steps, both cars, steering held
 * straight: no spin (the frame's spin-out monitor at 20 deg of sideslip did
 * not stop the run, the heading stays within the scenario's limits), the
 * valve ABS stops in <= 0.95 of the locked distance on the same road, and
 * on split mu the yaw-moment build-up delay shows in the trace: 1 s after
 * the pedal the front pressure difference is at most yaw_delta0 + yaw_rate
 * * 1 s = 30 bar above the low-mu wheel's lock pressure (~20 bar:
 * 0.3 * 1.1 * 6.5 kN * 0.316 m / 19 N m/bar), < 60 bar, where the dry
 * wheel alone could take ~110 bar. */
TEST(valid_ctl_abs_split_and_steps)
{
    static const char *const names[] = {"braking-split-mu-abs", "braking-mu-step-high-low",
                                        "braking-mu-step-low-high"};
    static const double max_yaw[] = {30.0, 5.0, 5.0}; /* the scenarios' criteria */
    static vd_result res;
    for (int k = 0; k < VALID_NVEH; k++)
        for (int s = 0; s < 3; s++) {
            ca_abs o;
            double d_locked = ca_locked_run(names[s], k, &res);
            double d = ca_abs_run(names[s], k, &o, &res);
            char what[96];
            snprintf(what, sizeof what, "%s %s", valid_vehicle_names[k], names[s]);
            ca_report(what, &o, d, d_locked);
            double yaw = valid_kpi(&res, "max_yaw_deg"),
                   beta = valid_kpi(&res, "max_sideslip_deg");
            vd_test_report("  max yaw %.2f deg, max sideslip %.2f deg, lock time %.3f s", yaw,
                           beta, valid_kpi(&res, "wheel_lock_time_s"));
            CHECK_MSG(!strstr(res.reason, "spin"), "%s: %s", what, res.reason);
            CHECK_MSG(yaw <= max_yaw[s], "%s: yaw %.2f deg", what, yaw);
            CHECK_MSG(d <= 0.95 * d_locked, "%s: %.2f m vs locked %.2f m", what, d, d_locked);
            if (s == 0)
                CHECK_MSG(o.dp_rate < 60e5, "%s: %.1f bar", what, o.dp_rate / 1e5);
        }
}

/* speed at 5 s and the front (driven on both cars: FWD sedan, AWD SUV) wheels'
 * mean drive slip and slip difference over 1..5 s of a run */
static void ca_launch_figures(const valid_trace *t, double *v5, double *slip, double *diff)
{
    int ct = valid_trace_col(t, "timer"), cv = valid_trace_col(t, "vx");
    double sum = 0.0, dsum = 0.0, n = 0.0;
    *v5 = NAN;
    for (int r = 0; r < t->n; r++) {
        double tt = valid_trace_at(t, r, ct);
        if (tt < 1.0 || tt > 5.0)
            continue;
        double s0 = valid_trace_at(t, r, ca_wcol(t, "slip", 0)),
               s1 = valid_trace_at(t, r, ca_wcol(t, "slip", 1));
        sum += 0.5 * (s0 + s1);
        dsum += fabs(s0 - s1);
        n += 1.0;
        *v5 = valid_trace_at(t, r, cv);
    }
    *slip = sum / n;
    *diff = dsum / n;
}

static const char *const ca_tcs_only[] = {"tcs"};

/* accel-full-throttle on mu 0.3 (both sides) and on split mu (left 1.0,
 * right 0.3), both cars, TCS at 10 ms against none:
 *  - mu 0.3: the front wheels' mean drive slip held near the 0.10 target
 *    (bound 0.04-0.16: the engine loop acts on the common spin through the
 *    powertrain's lags), where without TCS they spin far beyond the tire's
 *    peak (0.15-0.2); the speed at 5 s at least the same (the tire is past
 *    its peak when spinning, and the AWD SUV's rear axle is not controlled
 *    by the brake loop);
 *  - split mu: the brake loop keeps the two front slips within 0.15 of
 *    each other on average, and the car is at least as fast at 5 s. */
TEST(valid_ctl_tcs_launch)
{
    static vd_result res;
    for (int k = 0; k < VALID_NVEH; k++)
        for (int split = 0; split < 2; split++) {
            double v5[2], sl[2], df[2];
            for (int on = 0; on < 2; on++) {
                vd_scenario sc;
                vd_vehicle_params veh;
                valid_trace tr;
                if (valid_scenario("accel-full-throttle", k, &sc, &veh)) {
                    CHECK(0);
                    return;
                }
                sc.road.mu = split ? 1.0 : 0.3;
                sc.road.n_zones = split;
                sc.road.zones[0] = (vd_friction_zone){-100.0, 1e4, 1.0, 0.3};
                sc.simulation.duration = 5.5;
                if (on)
                    ca_controllers(&veh, ca_tcs_only, 1, 0.01);
                if (ca_run(&sc, &veh, &res, &tr)) {
                    CHECK(0);
                    return;
                }
                ca_launch_figures(&tr, &v5[on], &sl[on], &df[on]);
                free(tr.v);
            }
            vd_test_report("%s %s: TCS off %.2f m/s at 5 s (front drive slip %.3f, difference "
                           "%.3f); on %.2f m/s (%.3f, %.3f)",
                           valid_vehicle_names[k], split ? "split mu" : "mu 0.3", v5[0], sl[0],
                           df[0], v5[1], sl[1], df[1]);
            CHECK(v5[1] >= v5[0]);
            if (!split)
                CHECK(sl[1] >= 0.04 && sl[1] <= 0.16);
            else
                CHECK(df[1] <= 0.15);
        }
}
