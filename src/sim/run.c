/* vdtest — one run: set-up, the fixed-step loop, trace rows, verdict. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "live.h"
#include "vdtest/control.h"
#include "vdtest/io.h"
#include "vdtest/maneuver.h"
#include "vdtest/model.h"
#include "vdtest/road.h"
#include "vdtest/sim.h"
#include "vdtest/tire.h"
#include "vdtest/util.h"

/* The trace columns. Names follow the Chalmers thesis's logged-data table
 * where it has one (timer, s, r, yaw, vx, vy, ax, ay, yaw_vel, stw_angle,
 * throttle, eng_torq, engine_rps, gear, X, Y). */
/* clang-format off */
#define W4(n, u, d, def, dec)                                                            \
    {n "_FL", u, d " (front left)", def, dec}, {n "_FR", u, d " (front right)", def, dec}, \
        {n "_RL", u, d " (rear left)", def, dec}, {n "_RR", u, d " (rear right)", def, dec}
/* clang-format on */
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
    {"gear", "1", "gear engaged (0: neutral)", 1, 0},
    W4("Fx", "N", "tire longitudinal force", 1, 1),
    W4("Fy", "N", "tire lateral force", 1, 1),
    W4("Fz", "N", "tire vertical load", 1, 1),
    W4("slip", "1", "longitudinal slip (+ drive, - brake)", 1, 5),
    W4("alpha", "rad", "slip angle", 0, 5),
    W4("omega", "rad/s", "wheel spin", 1, 3),
    W4("p_brake", "Pa", "wheel brake pressure", 0, 0),
    W4("zeta", "m", "suspension travel, + bump", 0, 5),
    W4("lift", "m", "tire off the road: its unloaded circle's gap to the road surface", 0, 4),
    W4("mode", "1",
       "hydraulic unit mode the controllers ask (0 driver, 1 build, 2 hold, 3 dump, 4 pressure)",
       0, 0),
    W4("p_req", "Pa", "wheel pressure a controller requests (mode 4)", 0, 0),
    {"ctl_active", "1", "controllers intervening: bits 1 ABS, 2 ESC, 4 TCS, 8 user", 0, 0},
    {"torq_red", "1", "engine torque reduction a controller asks [0, 1]", 0, 4},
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

static void fill_row(const vd_model *m, const vd_vehicle_inputs *in, vd_man_run *mr, double *row)
{
    const vd_vehicle_state *s = &m->s;
    const vd_vehicle_out *o = &m->out;
    double cg[3], st, off;
    vd_man_run_cg(mr, cg);
    vd_man_run_track(mr, &st, &off);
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
    row[k++] = in->neutral ? 0 : s->gear; /* in neutral no gear is engaged */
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
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = o->w[i].lift;
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = in->ctl.wheel_mode[i];
    for (int i = 0; i < VD_NWHEEL; i++)
        row[k++] = in->ctl.wheel_pressure[i];
    row[k++] = in->ctl.active;
    row[k++] = in->ctl.engine_torque_reduction;
}

/* The trace file with the chosen columns' names, units and resolutions. */
static vd_status open_trace(vd_trace **tr, const char *path, vd_format fmt, const int *cols,
                            int ncol, vd_error *err)
{
    const char *names[NSIG], *units[NSIG];
    int dec[NSIG];
    for (int i = 0; i < ncol; i++) {
        names[i] = signals[cols[i]].name;
        units[i] = signals[cols[i]].unit;
        dec[i] = signals[cols[i]].decimals;
    }
    vd_status st = vd_trace_open(tr, path, fmt, ncol, names, units, err);
    if (st == VD_OK)
        st = vd_trace_set_decimals(*tr, dec, err);
    return st;
}

/* A step of wheel i outside its tire's ranges: one count per kind. */
static void count_ranges(vd_result *res, int i, unsigned bits)
{
    for (int k = 0; k < VD_TIRE_RANGE_KINDS; k++)
        if (bits & (1u << k))
            res->tire_range[i][k]++;
}

/* Is spec s switched off: maneuver.abs (control.abs) off for an ABS, or
 * control: {NAME: off}? */
static int switched_off(const vd_scenario *sc, const vd_ctl_spec *s)
{
    if (sc->maneuver.abs == 0 && (strcmp(s->name, "abs") == 0 || strcmp(s->name, "abs-pi") == 0))
        return 1;
    for (int i = 0; i < sc->n_switch; i++)
        if (!sc->control[i].on && strcmp(sc->control[i].name, s->name) == 0)
            return 1;
    return 0;
}

/* A scenario's controller into the chain all[0..n): just before the
 * vehicle's controller its `before:` names (the loader checked it exists;
 * one switched off keeps its place), else at the end. Returns n + 1. */
static int place(vd_ctl_spec *all, int n, const vd_ctl_spec *s)
{
    int at = n;
    for (int i = 0; s->before[0] && i < n; i++)
        if (all[i].origin != VD_CTL_FROM_SCENARIO && strcmp(all[i].name, s->before) == 0) {
            at = i;
            break;
        }
    memmove(all + at + 1, all + at, (size_t)(n - at) * sizeof *all);
    all[at] = *s;
    return n + 1;
}

/* The run's controller chain (docs/control.md): the vehicle's (its
 * `controllers:` list, or the abs block's PI ABS as maneuver.abs says),
 * then the scenario's (each at the end, or before the vehicle's controller
 * its `before:` names), less those its switches turn off. */
static vd_status make_chain(vd_ctl_chain **chain, const vd_scenario *sc,
                            const vd_vehicle_params *veh, const vd_model *m, double dt,
                            vd_error *err)
{
    vd_ctl_spec all[2 * VD_CTL_MAX_CHAIN], specs[VD_CTL_MAX_CHAIN];
    int abs_on = sc->maneuver.abs < 0 ? veh->abs.enabled : sc->maneuver.abs;
    int n = vd_ctl_vehicle_specs(veh, abs_on, all, VD_CTL_MAX_CHAIN);
    for (int i = 0; i < sc->controllers.n; i++)
        n = place(all, n, &sc->controllers.c[i]);
    int k = 0;
    for (int i = 0; i < n; i++)
        if (!switched_off(sc, &all[i]) && k < VD_CTL_MAX_CHAIN)
            specs[k++] = all[i];
    return vd_ctl_chain_new(chain, specs, k, &sc->sensors, m, dt, err);
}

/* The chain as the summary lists it. */
static void chain_result(const vd_ctl_chain *c, double dt, vd_result *res)
{
    res->n_ctl = vd_ctl_chain_size(c);
    for (int i = 0; i < res->n_ctl; i++) {
        const vd_ctl_spec *s = vd_ctl_chain_spec(c, i);
        snprintf(res->ctl[i].name, sizeof res->ctl[i].name, "%s", s->name);
        res->ctl[i].period = s->period > 0.0 ? s->period : dt;
        res->ctl[i].origin = s->origin;
        res->ctl[i].calls = vd_ctl_chain_calls(c, i);
    }
}

/* Step k (from t = (k - 1) dt): the maneuver's inputs, the controllers'
 * requests into in->ctl, the model's step. The maneuver's time laws are
 * read at the step's midpoint: the model's step takes the mean of its
 * inputs over the step (vd_model_step), and a ramp's or a sine's mean is
 * its midpoint value. */
static vd_status step_once(vd_model *m, vd_man_run *mr, vd_ctl_chain *chain, const vd_live *lv,
                           long long k, double dt, vd_vehicle_inputs *in, vd_error *err)
{
    vd_man_run_inputs(mr, ((double)k - 0.5) * dt, in);
    if (lv) /* the simulator's driver and forces (docs/udp.md) */
        vd_live_inputs(lv, m, in);
    vd_status st = vd_ctl_chain_step(chain, m, in, err);
    if (lv)
        vd_live_actuators(lv, in);
    if (st == VD_OK)
        st = vd_model_step(m, in, dt, err);
    m->s.t = (double)k * dt; /* no drift of the clock */
    return st;
}

/* The trace's columns: the scenario's list, else the default set. */
static int trace_columns(const vd_scenario *sc, int *cols)
{
    int ncol = 0;
    if (sc->simulation.n_signals > 0) {
        for (int i = 0; i < sc->simulation.n_signals && ncol < NSIG; i++)
            cols[ncol++] = sc->simulation.signals[i];
    } else {
        for (int i = 0; i < NSIG; i++)
            if (signals[i].in_default)
                cols[ncol++] = i;
    }
    return ncol;
}

/* The start's row (t = 0) into the trace. */
static vd_status first_row(vd_trace *tr, vd_model *m, const vd_vehicle_inputs *in,
                           vd_man_run *mr, const int *cols, int ncol, vd_error *err)
{
    double all[NSIG], row[NSIG];
    fill_row(m, in, mr, all);
    for (int i = 0; i < ncol; i++)
        row[i] = all[cols[i]];
    return vd_trace_row(tr, row, err);
}

/* Live: exchange 0; when it brought the simulator's first packet, the start
 * is made again under its inputs (its surface, pedals, forces), so that a
 * simulator's road at another height does not drop the car onto it. */
static vd_status live_start(vd_live *lv, vd_model *m, vd_vehicle_inputs *in, vd_man_run *mr,
                            long long nsteps, double dt, vd_error *err)
{
    double all[NSIG];
    fill_row(m, in, mr, all);
    vd_status st = vd_live_begin(lv, m, nsteps, dt, all, err);
    if (st != VD_OK || !vd_live_holding(lv))
        return st;
    vd_live_inputs(lv, m, in);
    vd_live_actuators(lv, in);
    vd_model_equilibrium(m, in);
    vd_man_run_moved(mr);
    vd_live_restart_from(lv, m);
    return VD_OK;
}

/* The live run's part of step k's end: the exchange when one is due, the
 * odometer, the deadline. */
static vd_status live_step(vd_live *lv, vd_model *m, const vd_vehicle_inputs *in, vd_man_run *mr,
                           long long k, double *all, vd_error *err)
{
    vd_status st = VD_OK;
    if (vd_live_due(lv, k)) {
        fill_row(m, in, mr, all);
        st = vd_live_exchange(lv, m, k, all, err);
    }
    vd_live_step_done(lv, m, k);
    return st;
}

/* The model at the start: a YAML road's car at the origin heading +X (its
 * start is the scenario's to place), an OpenDRIVE lane's at the lane's
 * start, heading along it. */
static vd_status start_model(vd_model *m, const vd_vehicle_params *veh, const vd_scenario *sc,
                             const vd_road *road, vd_error *err)
{
    int on_lane = sc->road.ext != NULL;
    return vd_model_init(m, veh, road, on_lane ? road->x0[0] : 0.0, on_lane ? road->y0[0] : 0.0,
                         on_lane ? road->h0[0] : 0.0, sc->maneuver.initial_speed, err);
}

/* A run that completed: the controllers' fini first (one that crashes
 * leaves nothing written: *tr stays for the caller to abort), then the
 * trace and the course committed. */
static vd_status commit_run(vd_ctl_chain *chain, vd_trace **tr, vd_man_run *mr,
                            const char *course_path, vd_error *err)
{
    vd_status st = vd_ctl_chain_finish(chain, err);
    if (st != VD_OK)
        return st;
    if (*tr) {
        st = vd_trace_commit(*tr, err);
        *tr = NULL;
        if (st != VD_OK)
            return st;
    }
    return course_path ? vd_man_run_write_course(mr, course_path, err) : VD_OK;
}

/* One simulation of sc; traced: write the trace and course opt asks for;
 * scratch reaches the maneuver's hooks (a procedure's). */
static vd_status run_once(const vd_scenario *sc, const vd_vehicle_params *veh,
                          const vd_run_options *opt, int traced, void *scratch, vd_result *res,
                          vd_error *err)
{
    memset(res, 0, sizeof *res);
    for (int a = 0; a < 2; a++) /* a tire model with fitted ranges (MF's .tir) */
        res->tire_ranges |= veh->tire[a].model &&
                            ((const vd_tire_def *)veh->tire[a].model)->has_ranges;
    double dt = opt && opt->dt > 0 ? opt->dt : sc->simulation.dt;
    double rate = opt && opt->output_rate > 0 ? opt->output_rate : sc->simulation.output_rate;
    vd_format fmt = opt ? opt->format : sc->simulation.format;
    const char *trace_path = traced && opt ? opt->trace_path : NULL;
    const char *course_path = traced && opt ? opt->course_path : NULL;
    long decim = lround(1.0 / (rate * dt));
    if (decim < 1)
        decim = 1;
    double duration = vd_man_duration(sc);
    long long nsteps = llround(duration / dt);

    vd_road road;
    vd_status rst = vd_road_init(&road, &sc->road);
    vd_model *m = rst == VD_OK ? calloc(1, sizeof *m) : NULL;
    vd_man_run *mr = NULL;
    vd_ctl_chain *chain = NULL;
    vd_trace *tr = NULL;
    vd_live *lv = traced && opt ? opt->live : NULL; /* real time, UDP */
    vd_status st = VD_OK;
    if (!m) {
        st = vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
        goto cleanup;
    }
    if ((st = start_model(m, veh, sc, &road, err)) != VD_OK)
        goto cleanup;
    if ((st = vd_model_check_step(m, dt, err)) != VD_OK) {
        snprintf(res->fail_state, sizeof res->fail_state, "%s", err ? err->msg : "");
        goto cleanup;
    }
    if (!(mr = vd_man_run_new(sc, m, dt, scratch))) {
        st = vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
        goto cleanup;
    }
    if ((st = make_chain(&chain, sc, veh, m, dt, err)) != VD_OK)
        goto cleanup;
    int cols[NSIG], ncol = trace_columns(sc, cols);
    if (trace_path && (st = open_trace(&tr, trace_path, fmt, cols, ncol, err)) != VD_OK)
        goto cleanup;
    double all[NSIG], row[NSIG];
    vd_vehicle_inputs in;
    double c0 = vd_cpu_now();
    vd_man_run_inputs(mr, 0.0, &in);
    vd_model_equilibrium(m, &in); /* the start under the first step's inputs */
    vd_man_run_moved(mr);
    if (lv && (st = live_start(lv, m, &in, mr, nsteps, dt, err)) != VD_OK)
        goto cleanup;
    if (tr && (st = first_row(tr, m, &in, mr, cols, ncol, err)) != VD_OK)
        goto cleanup;
    long long k, next_row = decim; /* rows at k % decim == 0, counted, not divided */
    for (k = 1; k <= nsteps; k++) {
        st = step_once(m, mr, chain, lv, k, dt, &in, err);
        if (st != VD_OK) {
            res->fail_time_s = m->s.t;
            snprintf(res->fail_state, sizeof res->fail_state, "%s", err ? err->msg : "");
            res->steps = k;
            res->sim_time_s = m->s.t;
            goto cleanup;
        }
        if (res->tire_ranges) /* only an MF car has ranges to count */
            for (int i = 0; i < VD_NWHEEL; i++)
                if (m->out.w[i].tire_range)
                    count_ranges(res, i, m->out.w[i].tire_range);
        int done = vd_man_run_observe(mr, &in);
        /* rows only on the sample grid, t = j / rate: a run that ends
         * between grid points (a stop, a rollover) ends its trace at the
         * last grid point it reached; its end time is the summary's */
        int row_due = k == next_row;
        if (row_due)
            next_row += decim;
        if (tr && row_due) {
            fill_row(m, &in, mr, all);
            for (int i = 0; i < ncol; i++)
                row[i] = all[cols[i]];
            if ((st = vd_trace_row(tr, row, err)) != VD_OK)
                goto cleanup;
        }
        if (lv && (st = live_step(lv, m, &in, mr, k, all, err)) != VD_OK) {
            res->steps = k; /* the watchdog stopped it */
            res->sim_time_s = m->s.t;
            goto cleanup;
        }
        if (done) {
            k++;
            break;
        }
    }
    res->steps = k - 1;
    res->sim_time_s = m->s.t;
    if (lv) /* the pacing ends with the loop: its figures, the priority back */
        vd_live_end(lv);
    chain_result(chain, dt, res);
    vd_man_run_finish(mr, res);
    /* CPU time of the loop: model, driver, monitors and the trace rows
     * (formatting and compression); the file's commit (final flush, fsync,
     * rename) is storage, not simulation, and is left out */
    res->cpu_time_s = vd_cpu_now() - c0;
    st = commit_run(chain, &tr, mr, course_path, err);
cleanup:
    if (lv)
        vd_live_end(lv);
    if (tr)
        vd_trace_abort(tr);
    vd_ctl_chain_free(chain);
    vd_man_run_free(mr);
    free(m);
    vd_road_free(&road);
    return st;
}

typedef struct runner {
    const vd_vehicle_params *veh;
    const vd_run_options *opt;
} runner;

static vd_status proc_run(const vd_man_proc *p, const vd_scenario *variant, int traced,
                          void *scratch, vd_result *res, vd_error *err)
{
    const runner *r = p->runner;
    return run_once(variant, r->veh, r->opt, traced, scratch, res, err);
}

vd_status vd_run(const vd_scenario *sc, const vd_vehicle_params *veh, const vd_run_options *opt,
                 vd_result *res, vd_error *err)
{
    const vd_maneuver_def *d = vd_maneuver_of(sc);
    if (!d->procedure)
        return run_once(sc, veh, opt, 1, NULL, res, err);
    runner r = {veh, opt};
    vd_man_proc p = {sc, proc_run, &r};
    return d->procedure(&p, res, err);
}
