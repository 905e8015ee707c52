/* vdtest — one run: set-up, the fixed-step loop, the trace; the maneuver
 * (maneuver.h) gives the inputs, monitors, KPIs and verdict. */
#ifndef VDTEST_SIM_H
#define VDTEST_SIM_H

#include "vdtest/io.h"
#include "vdtest/maneuver.h"
#include "vdtest/scenario.h"
#include "vdtest/status.h"
#include "vdtest/vehicle.h"


typedef struct vd_run_options {
    const char *trace_path; /* NULL: no trace */
    vd_format format;
    double output_rate; /* <= 0: scenario's */
    double dt;          /* <= 0: scenario's */
    /* closed-loop courses: the cones (position, hit) and the CG set point
     * as CSV (kind,x,y,s,r,hit), for plots; NULL: none */
    const char *course_path;
    /* real time and UDP (vd_live below); NULL: a batch run without either */
    struct vd_live *live;
} vd_run_options;

/* Run the scenario with the vehicle. Writes the trace (committed only on
 * success or a failed verdict; aborted on divergence). Returns VD_OK when the
 * run completed (verdict in res), VD_ERR_DIVERGED with res->fail_* set, or
 * another error with err. */
vd_status vd_run(const vd_scenario *sc, const vd_vehicle_params *veh, const vd_run_options *opt,
                 vd_result *res, vd_error *err);

/* The signals a trace carries, in column order. */
typedef struct vd_signal_info {
    const char *name;
    const char *unit;
    const char *description;
    int in_default; /* part of the default trace (thesis-style core) */
    int decimals;   /* trace resolution 10^-decimals in the signal's unit */
} vd_signal_info;

int vd_signal_count(void);
const vd_signal_info *vd_signal_get(int i);

/* ---- real time and UDP streaming (issue 14; docs/udp.md) -------------------
 * `vdtest run --realtime [--speed F] [--udp HOST:PORT] [--udp-rate HZ]
 * [--udp-in [HOST:]PORT] [--udp-watchdog S]`. The CLI opens a vd_live
 * (sockets resolved and bound: a bad address is exit 2 before anything is
 * written) and hands it to vd_run through vd_run_options.live; the run
 * paces its steps, sends and receives at the exchange instants t_j = j /
 * rate, and the statistics go into summary.json (vd_live_summary). For a
 * maneuver with a procedure only the run that writes the trace is live. */
typedef struct vd_live_options {
    int realtime;       /* pace the steps to CLOCK_MONOTONIC */
    double speed;       /* wall-clock speed factor (1: real time) */
    const char *udp_to; /* "HOST:PORT" of the VDM -> simulator stream; NULL: none */
    double rate;        /* exchange rate [Hz] (both directions) */
    const char *udp_in; /* "[HOST:]PORT" to receive simulator -> VDM packets on; NULL: none */
    double watchdog;    /* longest time without a fresh input packet [s] */
} vd_live_options;

typedef struct vd_live vd_live;

/* Open the sockets of o (copied). VD_ERR_USAGE with err for an address
 * that does not resolve or a port that cannot be bound. */
vd_status vd_live_open(vd_live **out, const vd_live_options *o, vd_error *err);
void vd_live_free(vd_live *l);
/* The live part of summary.json ("realtime", "udp_out", "udp_in") into
 * j's open object; nothing for NULL. */
void vd_live_summary(vd_json *j, const vd_live *l);

#endif
