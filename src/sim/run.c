/* vdtest — one run: set-up, the fixed-step loop, trace rows, verdict. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "../maneuver/driver.h"
#include "vdtest/io.h"
#include "vdtest/model.h"
#include "vdtest/road.h"
#include "vdtest/sim.h"

/* The trace columns. Names follow the Chalmers thesis's logged-data table
 * where it has one (timer, s, r, yaw, vx, vy, ax, ay, yaw_vel, stw_angle,
 * throttle, eng_torq, engine_rps, gear, X, Y). */
#define W4(n, u, d, def, dec)                                                            \
    {n "_FL", u, d " (front left)", def, dec}, {n "_FR", u, d " (front right)", def, dec}, \
        {n "_RL", u, d " (rear left)", def, dec}, {n "_RR", u, d " (rear right)", def, dec}
static const vd_signal_info signals[] = {
    {"timer", "s", "simulated time", 1, 4},
    {"s", "m", "station of the CG along the road centre line", 1, 3},
    {"r", "m", "lateral offset of the CG from the centre line, + left", 1, 3},
    {"X", "m", "CG position, inertial X", 1, 3},
    {"Y", "m", "CG position, inertial Y", 1, 3},
    {"Z", "m", "CG height", 0, 4},
    {"yaw", "rad", "yaw angle, + counter-clockwise", 1, 5},
    {"roll", "rad", "roll angle, + right side down (ISO 8855)", 1, 5},
    {"pitch", "rad", "pitch angle, + nose down", 1, 5},
    {"vx", "m/s", "longitudinal velocity, body axes", 1, 4},
    {"vy", "m/s", "lateral velocity, body axes", 1, 4},
    {"speed", "m/s", "horizontal speed", 0, 4},
    {"ax", "m/s^2", "longitudinal acceleration of the CG, body axes", 1, 3},
    {"ay", "m/s^2", "lateral acceleration of the CG, body axes", 1, 3},
    {"yaw_vel", "rad/s", "yaw rate", 1, 5},
    {"roll_vel", "rad/s", "roll rate", 0, 5},
    {"sideslip", "rad", "body sideslip angle atan(vy/vx)", 1, 5},
    {"stw_angle", "rad", "steering-wheel angle, + left", 1, 5},
    {"stw_torq", "N*m", "steering-wheel torque held by the driver", 0, 2},
    {"steer_FL", "rad", "road-wheel angle, front left", 0, 5},
    {"steer_FR", "rad", "road-wheel angle, front right", 0, 5},
    {"throttle", "1", "accelerator pedal [0, 1]", 1, 4},
    {"brake_pedal", "1", "brake pedal [0, 1]", 1, 4},
    {"eng_torq", "N*m", "engine torque", 1, 2},
    {"engine_rps", "rad/s", "engine speed", 1, 3},
    {"gear", "1", "gear engaged", 1, 0},
    W4("Fx", "N", "tire longitudinal force", 1, 1),
    W4("Fy", "N", "tire lateral force", 1, 1),
    W4("Fz", "N", "tire vertical load", 1, 1),
    W4("slip", "1", "longitudinal slip (+ drive, - brake)", 1, 5),
    W4("alpha", "rad", "slip angle", 0, 5),
    W4("omega", "rad/s", "wheel spin", 1, 3),
    W4("p_brake", "Pa", "wheel brake pressure", 0, 0),
    W4("zeta", "m", "suspension travel, + bump", 0, 5),
};
#define NSIG ((int)(sizeof signals / sizeof signals[0]))

int vd_signal_count(void)
{
    return NSIG;
}

const vd_signal_info *vd_signal_get(int i)
{
    return i >= 0 && i < NSIG ? &signals[i] : NULL;
}

static void fill_row(const vd_model *m, const vd_vehicle_inputs *in, vd_man_state *ms,
                     double *row)
{
    const vd_vehicle_state *s = &m->s;
    const vd_vehicle_out *o = &m->out;
    double cg[3], st, off;
    vd_model_cg(m, cg);
    vd_man_track(m, ms, &st, &off);
    int k = 0;
    row[k++] = s->t;
    row[k++] = st;
    row[k++] = off;
    row[k++] = cg[0];
    row[k++] = cg[1];
    row[k++] = cg[2];
    row[k++] = s->ang[2];
    row[k++] = s->ang[0];
    row[k++] = s->ang[1];
    row[k++] = s->vel[0];
    row[k++] = s->vel[1];
    row[k++] = o->speed;
    row[k++] = o->acc_body[0];
    row[k++] = o->acc_body[1];
    row[k++] = s->rate[2];
    row[k++] = s->rate[0];
    row[k++] = o->sideslip;
    row[k++] = in->stw_angle;
    row[k++] = o->stw_torque;
    row[k++] = vd_wheel_steer(&o->w[0]);
    row[k++] = vd_wheel_steer(&o->w[1]);
    row[k++] = in->throttle;
    row[k++] = in->brake_pedal;
    row[k++] = o->engine_torque;
    row[k++] = s->engine_speed;
    row[k++] = s->gear;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = o->w[i].fx;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = o->w[i].fy;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = o->w[i].fz;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = o->w[i].slip;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = vd_wheel_alpha(&o->w[i]);
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = s->w[i].omega;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = s->w[i].p_brake;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = s->w[i].zeta;
}

static double cpu_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* One simulation; pre carries what a preliminary run found; sis_out (if
 * not NULL) receives the SIS angle of a sine-with-dwell preliminary run. */
static vd_status run_once(const vd_scenario *sc, const vd_vehicle_params *veh,
                          const vd_run_options *opt, vd_result *res, vd_error *err,
                          const vd_man_pre *pre, double *sis_out)
{
    memset(res, 0, sizeof *res);
    double dt = opt && opt->dt > 0 ? opt->dt : sc->simulation.dt;
    double rate = opt && opt->output_rate > 0 ? opt->output_rate : sc->simulation.output_rate;
    vd_format fmt = opt ? opt->format : sc->simulation.format;
    long decim = lround(1.0 / (rate * dt));
    if (decim < 1)
        decim = 1;
    double duration = vd_man_duration(sc);
    long long nsteps = llround(duration / dt);

    vd_road road;
    vd_road_init(&road, &sc->road);
    vd_model *m = calloc(1, sizeof *m);
    vd_man_state *ms = calloc(1, sizeof *ms);
    vd_trace *tr = NULL;
    vd_status st = VD_OK;
    if (!m || !ms) {
        st = vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
        goto cleanup;
    }
    st = vd_model_init(m, veh, &road, 0.0, 0.0, 0.0, sc->maneuver.initial_speed, err);
    if (st != VD_OK)
        goto cleanup;
    if ((st = vd_model_check_step(m, dt, err)) != VD_OK) {
        snprintf(res->fail_state, sizeof res->fail_state, "%s", err ? err->msg : "");
        goto cleanup;
    }
    vd_man_init(sc, m, ms, dt, pre);
    /* the trace's columns: the scenario's list, else the default set */
    int cols[NSIG], ncol = 0;
    if (sc->simulation.n_signals > 0) {
        for (int i = 0; i < sc->simulation.n_signals && ncol < NSIG; i++)
            cols[ncol++] = sc->simulation.signals[i];
    } else {
        for (int i = 0; i < NSIG; i++)
            if (signals[i].in_default)
                cols[ncol++] = i;
    }
    if (opt && opt->trace_path) {
        const char *names[NSIG], *units[NSIG];
        for (int i = 0; i < ncol; i++) {
            names[i] = signals[cols[i]].name;
            units[i] = signals[cols[i]].unit;
        }
        st = vd_trace_open(&tr, opt->trace_path, fmt, ncol, names, units, err);
        if (st != VD_OK)
            goto cleanup;
        int dec[NSIG];
        for (int i = 0; i < ncol; i++)
            dec[i] = signals[cols[i]].decimals;
        if ((st = vd_trace_set_decimals(tr, dec, err)) != VD_OK)
            goto cleanup;
    }
    double all[NSIG], row[NSIG];
    vd_vehicle_inputs in;
    double c0 = cpu_now();
    vd_man_inputs(sc, m, ms, 0.0, dt, &in);
    if (tr) {
        fill_row(m, &in, ms, all);
        for (int i = 0; i < ncol; i++)
            row[i] = all[cols[i]];
        if ((st = vd_trace_row(tr, row, err)) != VD_OK)
            goto cleanup;
    }
    long long k;
    for (k = 1; k <= nsteps; k++) {
        double t = (double)(k - 1) * dt;
        vd_man_inputs(sc, m, ms, t, dt, &in);
        st = vd_model_step(m, &in, dt, err);
        m->s.t = (double)k * dt; /* no drift of the clock */
        if (st != VD_OK) {
            res->fail_time_s = m->s.t;
            snprintf(res->fail_state, sizeof res->fail_state, "%s", err ? err->msg : "");
            res->steps = k;
            res->sim_time_s = m->s.t;
            goto cleanup;
        }
        int done = vd_man_observe(sc, m, ms, &in, dt);
        if (tr && (k % decim == 0 || done)) {
            fill_row(m, &in, ms, all);
            for (int i = 0; i < ncol; i++)
                row[i] = all[cols[i]];
            if ((st = vd_trace_row(tr, row, err)) != VD_OK)
                goto cleanup;
        }
        if (done) {
            k++;
            break;
        }
    }
    res->steps = k - 1;
    res->sim_time_s = m->s.t;
    vd_man_finish(sc, m, ms, res);
    if (sis_out)
        *sis_out = vd_man_sis_angle(ms);
    /* CPU time of the loop: model, driver, monitors and the trace rows
     * (formatting and compression); the file's commit (final flush, fsync,
     * rename) is storage, not simulation, and is left out */
    res->cpu_time_s = cpu_now() - c0;
    if (tr) {
        st = vd_trace_commit(tr, err);
        tr = NULL;
        if (st != VD_OK)
            goto cleanup;
    }
    if (opt && opt->course_path)
        st = vd_man_write_course(ms, &road, opt->course_path, err);
cleanup:
    if (tr)
        vd_trace_abort(tr);
    free(ms);
    free(m);
    return st;
}

/* ISO 3888-2 entry-speed procedure: the course at each of maneuver.speeds
 * (no trace), the highest entry speed without a cone hit; the traced run
 * at that speed (at the lowest speed when none passes). */
static vd_status entry_speed_search(const vd_scenario *sc, const vd_vehicle_params *veh,
                                    const vd_run_options *opt, vd_result *res, vd_error *err)
{
    vd_scenario *s2 = malloc(sizeof *s2);
    if (!s2)
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
    *s2 = *sc;
    vd_run_options quiet = {0};
    if (opt) {
        quiet = *opt;
        quiet.trace_path = NULL;
        quiet.course_path = NULL;
    }
    double best = -1.0, cpu = 0.0;
    int tried = 0;
    vd_status st = VD_OK;
    for (int i = 0; i < sc->maneuver.n_speeds; i++) {
        s2->maneuver.initial_speed = sc->maneuver.speeds[i];
        s2->n_criteria = 0;
        st = run_once(s2, veh, &quiet, res, err, NULL, NULL);
        if (st != VD_OK)
            goto done;
        cpu += res->cpu_time_s;
        tried++;
        if (res->verdict == VD_PASS && sc->maneuver.speeds[i] > best)
            best = sc->maneuver.speeds[i];
    }
    /* the traced run is judged by the scenario's criteria except the
     * procedure's own, which is judged below */
    s2->n_criteria = 0;
    for (int c = 0; c < sc->n_criteria; c++)
        if (strcmp(sc->criteria[c].kpi, "max_pass_speed_kmh") != 0)
            s2->criteria[s2->n_criteria++] = sc->criteria[c];
    s2->maneuver.initial_speed = best > 0 ? best : sc->maneuver.speeds[0];
    st = run_once(s2, veh, opt, res, err, NULL, NULL);
    res->cpu_time_s += cpu;
    if (st == VD_OK && res->n_kpis < VD_MAX_KPIS) {
        /* the procedure's result joins the KPIs (and its criterion) */
        vd_kpi *k = &res->kpis[res->n_kpis++];
        snprintf(k->name, sizeof k->name, "max_pass_speed_kmh");
        k->value = best > 0 ? best * 3.6 : NAN;
        for (int c = 0; c < sc->n_criteria; c++) {
            const vd_criterion *cr = &sc->criteria[c];
            if (strcmp(cr->kpi, "max_pass_speed_kmh") != 0)
                continue;
            if (!(best > 0) || (cr->has_min && k->value < cr->min) ||
                (cr->has_max && k->value > cr->max)) {
                size_t len = strlen(res->reason);
                snprintf(res->reason + len, sizeof res->reason - len,
                         "%smax_pass_speed_kmh %.4g outside [%g, %g] (%d speeds tried)",
                         len ? "; " : "", k->value, cr->has_min ? cr->min : -INFINITY,
                         cr->has_max ? cr->max : INFINITY, tried);
                res->verdict = VD_FAIL;
            }
        }
    }
done:
    free(s2);
    return st;
}

vd_status vd_run(const vd_scenario *sc, const vd_vehicle_params *veh, const vd_run_options *opt,
                 vd_result *res, vd_error *err)
{
    if (sc->maneuver.type == VD_MAN_ISO3888_2 && sc->maneuver.n_speeds > 0)
        return entry_speed_search(sc, veh, opt, res, err);
    if (sc->maneuver.type != VD_MAN_SINE_DWELL)
        return run_once(sc, veh, opt, res, err, NULL, NULL);
    /* FMVSS 126: first the slowly increasing steer finds the steering-wheel
     * angle of 0.3 g (no trace), then the sine with dwell runs with
     * sine_scale times that angle */
    vd_run_options quiet = {0};
    if (opt) {
        quiet = *opt;
        quiet.trace_path = NULL;
        quiet.course_path = NULL;
    }
    vd_man_pre pre = {1, 0.0};
    double sis = 0.0;
    vd_status st = run_once(sc, veh, &quiet, res, err, &pre, &sis);
    if (st != VD_OK)
        return st;
    double cpu = res->cpu_time_s;
    if (!(sis > 0.0)) {
        res->verdict = VD_FAIL;
        snprintf(res->reason, sizeof res->reason,
                 "slowly increasing steer never reached 0.3 g lateral acceleration");
        return VD_OK;
    }
    pre.sis_phase = 0;
    pre.sis_angle = sis;
    st = run_once(sc, veh, opt, res, err, &pre, NULL);
    res->cpu_time_s += cpu;
    return st;
}
