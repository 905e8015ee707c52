/* vdtest — scenario (maneuver) definition: what is driven, on which road,
 * with which criteria. Filled by the config loader; read-only during a run.
 *
 * YAML keys equal the field names, nested as the structs nest
 * (maneuver.initial_speed, road.mu, simulation.dt, criteria.<kpi>.max). */
#ifndef VDTEST_SCENARIO_H
#define VDTEST_SCENARIO_H

#include <stddef.h>

#include "vdtest/control.h"
#include "vdtest/driver.h"
#include "vdtest/io.h"
#include "vdtest/keys.h"
#include "vdtest/road.h"
#include "vdtest/status.h"
#include "vdtest/vehicle.h"

#define VD_MAX_CRITERIA 32
#define VD_MAX_SPEEDS 32
#define VD_MAX_CONES 128

/* An input table y(x) of any length (the open-loop inputs: a steering
 * robot's program sampled at 1 kHz for a minute is 60 000 points): linear
 * interpolation and constant extrapolation as a vd_curve, the points on
 * the heap. The loader allocates one for each VD_KEY_TABLE key of a
 * maneuver type it binds; the scenario owns them and vd_scenario_free
 * releases them. A copy of a scenario (a procedure's variant, a sweep
 * point's) shares them: it is a view, valid while the original lives, and
 * is never released itself. */
typedef struct vd_table {
    int n;     /* points; 0: not given */
    double *x; /* n strictly increasing abscissae: one allocation ... */
    double *y; /* ... with the n ordinates after them */
} vd_table;

/* t := the n points of xy (2 n doubles, the x values then the y values,
 * x strictly increasing, n >= 1, from malloc), which t now owns; a table t
 * held before is released. */
void vd_table_adopt(vd_table *t, int n, double *xy);
/* t := a copy of the n points (x, y); VD_OK, or VD_ERR_INTERNAL (out of
 * memory, t left empty). For code that builds a scenario by hand. */
vd_status vd_table_set(vd_table *t, int n, const double *x, const double *y);
/* Release t's points; t becomes empty (n = 0). */
void vd_table_free(vd_table *t);
/* y(x). *hint is the caller's (run state, start at 0): the segment found
 * last time. From there the search gallops forward (1, 2, 4, ...
 * segments) and bisects: O(1) while x moves forward by a segment or less
 * a call (time, one step at a time), O(log d) for d segments ahead (a
 * table denser than the step), O(log n) backwards or from anywhere. */
double vd_table_eval(const vd_table *t, double x, int *hint);

/* A cone in the road's track system. */
typedef struct vd_cone {
    double s; /* station [m] */
    double r; /* offset, + left [m] */
} vd_cone;

/* The maneuver: its type (a vd_maneuver_def of the registry, maneuver.h),
 * the keys every type takes, and the type's own parameters -- a struct of
 * the type's file, kept here by value so a scenario stays a plain value
 * (copied for sweeps and procedures). YAML: maneuver: {type: NAME, ...}. */
#define VD_MAN_PARAMS_BYTES 8192
typedef struct vd_maneuver_params {
    const vd_keydef *def; /* the type (vd_maneuver_find(def->name)) */
    double initial_speed; /* [m/s]; 0 starts at rest */
    int abs;              /* -1 = as the vehicle file says, 0 off, 1 on */
    union {
        max_align_t align;
        unsigned char bytes[VD_MAN_PARAMS_BYTES];
    } p; /* the type's parameters */
} vd_maneuver_params;

typedef struct vd_external_params {
    double force[3];  /* at the CG, vehicle (body) axes [N] */
    double moment[3]; /* about the CG, body axes [N m] */
    double start;     /* [s] */
    double end;       /* [s] */
} vd_external_params;

#define VD_MAX_SIGNALS 128

typedef struct vd_sim_params {
    double dt;          /* integration step [s], 2e-5 .. 5e-3 */
    double duration;    /* maximum simulated time [s] */
    double output_rate; /* trace rows per simulated second [Hz] */
    vd_format format;
    /* trace columns: indices into the signal table (vdtest signals), in
     * order; n_signals = 0 means the default set. YAML: simulation.signals,
     * a list of names, or "all" / "default". */
    int n_signals;
    int signals[VD_MAX_SIGNALS];
} vd_sim_params;

typedef struct vd_criterion {
    char kpi[64]; /* KPI name, e.g. "stopping_distance_m" */
    int has_min, has_max;
    double min, max;
    int line, col; /* where it was written, for error messages */
} vd_criterion;

/* control: {NAME: on|off}: a controller of the chain switched (docs/control.md). */
typedef struct vd_ctl_switch {
    char name[64];
    int on;
    int fi, line, col; /* where it was written */
} vd_ctl_switch;

typedef struct vd_scenario {
    char name[128];
    char description[512];
    char path[1024];         /* the scenario file */
    char vehicle_path[1024]; /* resolved against the scenario's directory */
    vd_maneuver_params maneuver;
    vd_road_params road;
    vd_external_params external;
    vd_sim_params simulation;
    int n_criteria;
    vd_criterion criteria[VD_MAX_CRITERIA]; /* YAML: criteria: {kpi: {min:, max:}} */
    double max_sideslip;                    /* spin-out bound on body sideslip [rad] */
    double max_roll;                        /* rollover bound on the roll angle [rad] */
    vd_driver_params driver;
    vd_ctl_list controllers; /* test controllers, run after the vehicle's */
    int n_switch;
    vd_ctl_switch control[VD_CTL_MAX_CHAIN]; /* YAML control: {esc: off} */
    vd_ctl_sensor_setup sensors;             /* YAML sensors: noise, quantum, delay, offset */
} vd_scenario;

void vd_scenario_defaults(vd_scenario *s);
/* Release what the loader allocated for s: the tables of its maneuver's
 * VD_KEY_TABLE keys (which become empty; everything else stays). Whoever
 * loads a scenario (vd_config_load) calls it when done with the scenario
 * and every copy of it -- also after a load that failed, and before
 * loading another scenario into the same struct, which vd_config_load
 * overwrites. s must be loaded or defaulted (vd_scenario_defaults, or
 * zeroed); a second call does nothing. */
void vd_scenario_free(vd_scenario *s);

#endif
