/* vdtest — one run: set-up, fixed-step loop, monitors, KPIs, verdict. */
#ifndef VDTEST_SIM_H
#define VDTEST_SIM_H

#include "vdtest/scenario.h"
#include "vdtest/status.h"
#include "vdtest/vehicle.h"

#define VD_MAX_KPIS 48

typedef struct vd_kpi {
    char name[64]; /* name_unit, e.g. "stopping_distance_m" */
    double value;  /* NaN when the maneuver never reached it */
} vd_kpi;

typedef enum vd_verdict { VD_PASS = 0, VD_FAIL = 1 } vd_verdict;

typedef struct vd_result {
    vd_verdict verdict;
    char reason[256]; /* "" on pass; e.g. "stopping_distance_m 45.2 > max 42" */
    int n_kpis;
    vd_kpi kpis[VD_MAX_KPIS];
    int n_hit_cones;
    int hit_cones[128]; /* indices of the cones hit (closed-loop courses) */
    double sim_time_s;
    double cpu_time_s;
    long long steps;
    /* set when the run diverged (status VD_ERR_DIVERGED) */
    double fail_time_s;
    char fail_state[1024];
} vd_result;

typedef struct vd_run_options {
    const char *trace_path; /* NULL: no trace */
    vd_format format;
    double output_rate; /* <= 0: scenario's */
    double dt;          /* <= 0: scenario's */
    /* closed-loop courses: the cones (position, hit) and the CG set point
     * as CSV (kind,x,y,s,r,hit), for plots; NULL: none */
    const char *course_path;
} vd_run_options;

/* Run the scenario with the vehicle. Writes the trace (committed only on
 * success or a failed verdict; aborted on divergence). Returns VD_OK when the
 * run completed (verdict in res), VD_ERR_DIVERGED with res->fail_* set, or
 * another error with err. */
vd_status vd_run(const vd_scenario *sc, const vd_vehicle_params *veh,
                 const vd_run_options *opt, vd_result *res, vd_error *err);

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

#endif
