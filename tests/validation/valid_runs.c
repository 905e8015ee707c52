/* vdtest — validation of the numerics: step-size convergence of the
 * scenario KPIs (valid_convergence) and run-to-run determinism
 * (valid_determinism). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "../test.h"
#include "valid_util.h"
#include "vdtest/control.h"

static const char *const conv_scenarios[] = {"braking-100-0-abs", "braking-100-0-locked",
                                             "accel-full-throttle", "step-steer-80",
                                             "steady-circle-r100"};
#define N_CONV ((int)(sizeof conv_scenarios / sizeof conv_scenarios[0]))

static int ends_with(const char *s, const char *suf)
{
    size_t n = strlen(s), m = strlen(suf);
    return n >= m && strcmp(s + n - m, suf) == 0;
}

/* Absolute floor of the KPI comparison, by unit (the KPI name's suffix):
 * below it a KPI carries no information, so 1 % of it is meaningless.
 *  - angles 0.05 deg, angular rates 0.1 deg/s, accelerations 0.05 m/s^2:
 *    sensor-grade resolution of a real test (and 1 % of the smallest
 *    non-trivial values in these maneuvers: a 5 deg yaw limit, a 4 m/s^2
 *    step steer);
 *  - lengths 0.01 m (lateral deviation in a straight stop is ~0);
 *  - times 2 ms: an event time is found to one step, i.e. 1 ms at the
 *    coarse step, so two runs may differ by a step either way;
 *  - speeds 0.1 km/h (final speed of a stop is 0);
 *  - percentages 0.5 %-points (overshoot and radius error are themselves
 *    small differences of two quantities: 0.5 points is 0.5 % of the
 *    reference quantity);
 *  - slips 0.005 (ABS slip KPIs are ~0.15; only a locked run has none);
 *  - gradients per g: 0.01 deg/g (1/100 of a typical understeer gradient);
 *  - everything else: 1e-9 (pure relative). */
static double kpi_floor(const char *name)
{
    if (ends_with(name, "_deg_per_g"))
        return 0.01;
    if (ends_with(name, "_deg"))
        return 0.05;
    if (ends_with(name, "_dps"))
        return 0.1;
    if (ends_with(name, "_mps2"))
        return 0.05;
    if (ends_with(name, "_m"))
        return 0.01;
    if (ends_with(name, "_s"))
        return 0.002;
    if (ends_with(name, "_kmh"))
        return 0.1;
    if (ends_with(name, "_pct"))
        return 0.5;
    if (strstr(name, "slip"))
        return 0.005;
    return 1e-9;
}

/* valid_convergence
 *
 * Numerics: the loop is the explicit midpoint step at a fixed step; its
 * error is O(h^2) where no event quantises it (valid_second_order below).
 * Halving the step from 1 ms to 0.5 ms must change every KPI of the
 * braking (ABS and locked), acceleration, step-steer and steady-circle
 * scenarios by less than 1 % (issue; DESIGN: "halving the step changes the
 * KPIs of the ISO scenarios by less than 1 %"), i.e. the default 1 ms is in
 * the asymptotic range and the KPIs are converged to ~1 %. A KPI near zero
 * is compared against an absolute floor instead (kpi_floor, per unit):
 * |K(0.5 ms) - K(1 ms)| <= max(0.01 |K(1 ms)|, floor). Both vehicles. A KPI
 * that is NaN must be NaN at both steps. */
TEST(valid_convergence)
{
    for (int k = 0; k < VALID_NVEH; k++) {
        for (int s = 0; s < N_CONV; s++) {
            static vd_vehicle_params p;
            static vd_scenario sc;
            if (valid_scenario(conv_scenarios[s], k, &sc, &p) != 0)
                continue;
            vd_result r1, r2;
            vd_error err;
            vd_run_options o;
            memset(&o, 0, sizeof o);
            o.dt = 1e-3;
            vd_status st1 = vd_run(&sc, &p, &o, &r1, &err);
            o.dt = 0.5e-3;
            vd_status st2 = vd_run(&sc, &p, &o, &r2, &err);
            if (st1 != VD_OK || st2 != VD_OK) {
                CHECK_MSG(0, "%s / %s: vd_run failed: %s", conv_scenarios[s],
                          valid_vehicle_names[k], err.msg);
                continue;
            }
            CHECK(r1.n_kpis == r2.n_kpis);
            double worst = 0.0;
            const char *worst_name = "";
            char line[2048];
            int n = 0;
            line[0] = '\0';
            for (int i = 0; i < r1.n_kpis && i < r2.n_kpis; i++) {
                const char *name = r1.kpis[i].name;
                double a = r1.kpis[i].value, b = r2.kpis[i].value;
                CHECK(strcmp(name, r2.kpis[i].name) == 0);
                if (isnan(a) || isnan(b)) {
                    CHECK_MSG(isnan(a) && isnan(b), "%s / %s: %s is %g at 1 ms, %g at 0.5 ms",
                              conv_scenarios[s], valid_vehicle_names[k], name, a, b);
                    continue;
                }
                double tol = fmax(0.01 * fabs(a), kpi_floor(name));
                double used = fabs(b - a) / tol; /* share of the allowance */
                if (used > worst) {
                    worst = used;
                    worst_name = name;
                }
                if (n < (int)sizeof line - 100)
                    n += snprintf(line + n, sizeof line - (size_t)n, " %s %.5g/%.5g", name, a, b);
                CHECK_MSG(fabs(b - a) <= tol,
                          "%s / %s: %s = %.6g at 1 ms, %.6g at 0.5 ms: change %.3g > %.3g",
                          conv_scenarios[s], valid_vehicle_names[k], name, a, b, fabs(b - a),
                          tol);
            }
            vd_test_report("%s / %s: worst KPI %s uses %.0f %% of its allowance; 1 ms/0.5 ms:%s",
                           conv_scenarios[s], valid_vehicle_names[k], worst_name, 100.0 * worst,
                           line);
        }
    }
}

/* valid_second_order
 *
 * The step is the explicit midpoint rule (docs/model.md#integration):
 * second order, where no event (a shift, a controller's threshold)
 * quantises the result. On the open-loop step steer (ISO 7401, no
 * controller in the loop) the transient peaks of yaw rate, sideslip,
 * lateral acceleration and roll are run at 5, 2.5 and 1.25 ms against a
 * 0.05 ms reference: their errors must fall by at least 2.7 per halving
 * of the step (order >= 1.43; a first-order scheme halves them, 2.0, as
 * the semi-implicit Euler step it replaced did: 31 / 15 / 7.1 times the
 * overshoot's tolerance at 2 / 1 / 0.5 ms). The reference's own error is
 * (0.05 / 1.25)^2 = 0.16 % of the 1.25 ms run's at second order, and the
 * errors are far above rounding (>= 1e-6 relative at 1.25 ms, asserted). */
TEST(valid_second_order)
{
    static const char *const kpi[] = {"max_yaw_rate_dps", "max_sideslip_deg", "max_ay_mps2",
                                      "max_roll_deg"};
    static const double dts[] = {5e-3, 2.5e-3, 1.25e-3, 0.05e-3};
    static vd_vehicle_params p;
    static vd_scenario sc;
    if (valid_scenario("step-steer-80", 0, &sc, &p) != 0) {
        CHECK_MSG(0, "step-steer-80 / sedan-1600: cannot load");
        return;
    }
    double v[4][4];
    for (int j = 0; j < 4; j++) {
        static vd_result r;
        vd_error err;
        vd_run_options o;
        memset(&o, 0, sizeof o);
        o.dt = dts[j];
        if (vd_run(&sc, &p, &o, &r, &err) != VD_OK) {
            CHECK_MSG(0, "step-steer-80 at %g ms: %s", dts[j] * 1e3, err.msg);
            return;
        }
        for (int q = 0; q < 4; q++) {
            v[j][q] = NAN;
            for (int i = 0; i < r.n_kpis; i++)
                if (strcmp(r.kpis[i].name, kpi[q]) == 0)
                    v[j][q] = r.kpis[i].value;
        }
    }
    for (int q = 0; q < 4; q++) {
        double e5 = fabs(v[0][q] - v[3][q]), e25 = fabs(v[1][q] - v[3][q]);
        double e125 = fabs(v[2][q] - v[3][q]);
        vd_test_report("%s: %.7g at 0.05 ms; errors %.3g, %.3g, %.3g at 5, 2.5, 1.25 ms: "
                       "ratios %.2f, %.2f (order %.2f, %.2f)",
                       kpi[q], v[3][q], e5, e25, e125, e5 / e25, e25 / e125, log2(e5 / e25),
                       log2(e25 / e125));
        CHECK_MSG(e125 >= 1e-6 * fabs(v[3][q]), "%s: error %.3g at 1.25 ms is at rounding",
                  kpi[q], e125);
        CHECK_MSG(e5 >= 2.7 * e25 && e25 >= 2.7 * e125,
                  "%s: errors %.3g, %.3g, %.3g: not second order", kpi[q], e5, e25, e125);
    }
}

/* ======================================================================== */
/* A model-level run exercising everything at once: split-mu road, speed,
 * a steering input, then ABS braking; returns the FNV-1a hash of the whole
 * final state (vd_vehicle_state bytes: vd_model_init zeroes the model, so
 * padding is zero) and of the last step's outputs. */
static unsigned long long model_run_hash(const vd_vehicle_params *p, int steps)
{
    vd_road_params rp;
    memset(&rp, 0, sizeof rp);
    rp.mu = 1.0;
    rp.n_zones = 1;
    rp.zones[0].from = 30.0;
    rp.zones[0].to = 1000.0;
    rp.zones[0].mu_left = 1.0;
    rp.zones[0].mu_right = 0.3;
    vd_road road;
    vd_road_init(&road, &rp);
    static vd_model m;
    vd_error err;
    if (vd_model_init(&m, p, &road, 0.0, 0.0, 0.0, 25.0, &err) != VD_OK)
        return 0;
    /* the abs block's ABS (abs-pi) in the loop, as a run has it */
    vd_ctl_spec spec[VD_CTL_MAX_CHAIN];
    int nc = vd_ctl_vehicle_specs(p, 1, spec, VD_CTL_MAX_CHAIN);
    vd_ctl_chain *chain = NULL;
    if (vd_ctl_chain_new(&chain, spec, nc, NULL, &m, 1e-3, &err) != VD_OK)
        return 0;
    vd_vehicle_inputs in;
    memset(&in, 0, sizeof in);
    for (int n = 0; n < steps; n++) {
        double t = n * 1e-3;
        memset(&in.ctl, 0, sizeof in.ctl);
        in.throttle = t < 1.0 ? 0.3 : 0.0;
        in.stw_angle = t > 0.5 && t < 1.5 ? 0.3 * sin(2.0 * VPI * (t - 0.5)) : 0.0;
        in.brake_pedal = t > 1.5 ? fmin(1.0, (t - 1.5) / 0.2) : 0.0;
        if (vd_ctl_chain_step(chain, &m, &in, &err) != VD_OK ||
            vd_model_step(&m, &in, 1e-3, &err) != VD_OK) {
            vd_ctl_chain_free(chain);
            return 0;
        }
    }
    vd_ctl_chain_free(chain);
    unsigned long long h = 14695981039346656037ULL;
    h = valid_fnv1a(&m.s, sizeof m.s, h);
    h = valid_fnv1a(&m.out, sizeof m.out, h);
    return h;
}

static unsigned long long file_hash(const char *path)
{
    FILE *f = fopen(path, "rb");
    if (!f)
        return 0;
    unsigned long long h = 14695981039346656037ULL;
    unsigned char buf[65536];
    size_t n;
    while ((n = fread(buf, 1, sizeof buf, f)) > 0)
        h = valid_fnv1a(buf, n, h);
    fclose(f);
    return h;
}

static unsigned long long kpi_hash(const vd_result *r)
{
    unsigned long long h = 14695981039346656037ULL;
    for (int i = 0; i < r->n_kpis; i++) {
        h = valid_fnv1a(r->kpis[i].name, strlen(r->kpis[i].name), h);
        h = valid_fnv1a(&r->kpis[i].value, sizeof r->kpis[i].value, h);
    }
    return valid_fnv1a(&r->steps, sizeof r->steps, h);
}

/* valid_determinism
 *
 * One run is a value (DESIGN): no globals, no allocation-dependent or
 * uninitialised state, fixed-order arithmetic. So:
 *  1. the model driven through 4 s of speed, steering and ABS braking on
 *     split mu ends in bit-identical states (hash of the whole
 *     vd_vehicle_state and the outputs) when run twice in one process,
 *     and again after the other vehicle was run in between (nothing leaks
 *     from one run to the next);
 *  2. vd_run of a shipped scenario twice gives bit-identical KPIs and a
 *     byte-identical trace file (CSV).
 * The hashes are reported: they are stable for a given build of the model
 * (with -ffp-contract=off also across -O levels), so they can be stored to
 * detect unintended changes. */
TEST(valid_determinism)
{
    static vd_vehicle_params p, q;
    if (valid_vehicle(0, &p) != 0 || valid_vehicle(1, &q) != 0)
        return;
    unsigned long long h1 = model_run_hash(&p, 4000);
    unsigned long long h2 = model_run_hash(&p, 4000);
    unsigned long long hq = model_run_hash(&q, 4000);
    unsigned long long h3 = model_run_hash(&p, 4000);
    vd_test_report("model state hash %s: %016llx %016llx %016llx (%s in between: %016llx)",
                   valid_vehicle_names[0], h1, h2, h3, valid_vehicle_names[1], hq);
    CHECK(h1 != 0);
    CHECK(h1 == h2);
    CHECK(h1 == h3);
    CHECK(hq != h1);

    static vd_scenario sc;
    if (valid_scenario("braking-split-mu-abs", -1, &sc, &p) != 0)
        return;
    char path[2][4200];
    vd_result r[2];
    unsigned long long th[2], kh[2];
    for (int i = 0; i < 2; i++) {
        snprintf(path[i], sizeof path[i], "%s/det%d.csv", vd_test_tmpdir(), i);
        vd_run_options o;
        memset(&o, 0, sizeof o);
        o.trace_path = path[i];
        o.format = VD_FMT_CSV;
        vd_error err;
        if (vd_run(&sc, &p, &o, &r[i], &err) != VD_OK) {
            CHECK_MSG(0, "vd_run failed: %s", err.msg);
            return;
        }
        th[i] = file_hash(path[i]);
        kh[i] = kpi_hash(&r[i]);
    }
    vd_test_report("braking-split-mu-abs: KPI hash %016llx / %016llx, trace hash %016llx / "
                   "%016llx, %lld steps",
                   kh[0], kh[1], th[0], th[1], r[0].steps);
    CHECK(th[0] != 0);
    CHECK(th[0] == th[1]);
    CHECK(kh[0] == kh[1]);
    for (int i = 0; i < 2; i++)
        remove(path[i]);
}
