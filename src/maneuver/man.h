/* vdtest — building blocks that several maneuver types share (private to
 * src/maneuver): speed and curvature holding, the open-loop input tables,
 * a course driven by the VEDYNA driver, the slowly increasing steer. Each
 * block has a parameter part (with a key-table fragment a type puts into its
 * own table) and a state part a type embeds in its own state. */
#ifndef VDTEST_MANEUVER_MAN_H
#define VDTEST_MANEUVER_MAN_H

#include "course.h"
#include "vdtest/driver.h"
#include "vdtest/maneuver.h"
#include "vdtest/util.h"

/* Read a type's parameters from the context. */
#define VD_PARAMS(T, x) ((const T *)(x)->params)

/* ---- speed holding --------------------------------------------------------------- */
/* PI on the speed error with a road-load feed-forward (drag and rolling
 * resistance through the current gear), conditional integration: the
 * throttle [0, 1] that holds v_set [m/s]. */
typedef struct vd_speed_hold {
    double i;      /* integral of the speed error [m] */
    double u_prev; /* the last output (vd_mid_output, util.h) */
    int have;
} vd_speed_hold;
double vd_speed_control(const vd_model *m, vd_speed_hold *h, double v_set, double dt);

/* ---- curvature holding ------------------------------------------------------------ */
/* A steering robot on a circle: feed-forward L/R plus PI on the path
 * curvature error (yaw rate / speed); the steering-wheel angle [rad]. */
typedef struct vd_curv_hold {
    double i;      /* integral of the curvature error [s/m] */
    double u_prev; /* the last output (vd_mid_output, util.h) */
    int have;
} vd_curv_hold;
double vd_curvature_control(const vd_model *m, vd_curv_hold *h, double radius, double dt);

/* 0 before t0, amp after t0 + dur, linear between. */
double vd_ramp(double t, double t0, double dur, double amp);

/* Where (at which time, or distance) a signal sampled at (t0, y0) and
 * (t1, y1) crosses level y, interpolated linearly between the samples (t1
 * when they are equal). An event taken at the first sample past the level
 * is late by up to a step (mean dt/2, first order in dt); interpolated,
 * its error is the signal's curvature over the step, second order
 * (docs/performance.md, "Accuracy per CPU second"). */
double vd_cross_at(double t0, double y0, double t1, double y1, double y);

/* The time and value of the peak of three samples a step h apart, ym at
 * t - h, y at t (the largest) and yp at t + h: the vertex of the parabola
 * through them (the middle sample where they are collinear). */
double vd_peak_refine(double t, double h, double ym, double y, double yp, double *peak);

/* ---- open-loop inputs ------------------------------------------------------------- */
/* A steering robot and a pedal robot (ISO 7401, ISO 21994 and the like):
 *
 *   - the steering wheel from a table against time (steering) or a sine /
 *     linear chirp (steering_sine), not both;
 *   - the speed held at initial_speed (vd_speed_control) until
 *     speed_hold_until, then the pedal inputs: the throttle and brake
 *     tables (a pedal without a table is released), or an acceleration
 *     demand (accel_table, through both pedals: not with a pedal table);
 *     without any of them the pedals are released: the car coasts;
 *   - the gearbox in neutral from neutral_from on (the car rolls free).
 *
 * speed_hold_until not given: the whole run without pedal inputs, 0 with
 * them (a pedal table drives from t = 0, as it always has). The hold also
 * ends at neutral_from: no speed is held in neutral. Tables are read at
 * the run's time t, whenever they take over. */
typedef struct vd_ol_sine {
    double amplitude;     /* steering-wheel angle [rad]; 0: no sine */
    double frequency;     /* [Hz]; a chirp's at its start */
    double frequency_end; /* a linear chirp's at its end [Hz]; 0: a sine at frequency */
    double start;         /* [s] */
    double cycles;        /* whole or half cycles; 0: the duration decides */
    double duration;      /* [s]; 0: cycles decide */
} vd_ol_sine;

typedef struct vd_ol_params {
    vd_table steering;        /* steering-wheel angle [rad] vs time [s]; n = 0: not given */
    vd_ol_sine steering_sine; /* or a sine */
    vd_table throttle_table;  /* [0, 1] vs time */
    vd_table brake_table;     /* [0, 1] vs time */
    vd_table accel_table;     /* longitudinal acceleration demand [m/s^2] vs time */
    double speed_hold_until;  /* [s]; INFINITY: not given */
    double neutral_from;      /* [s]; INFINITY: never */
} vd_ol_params;

void vd_ol_params_defaults(vd_ol_params *op);
/* The cross-key checks (a sine and a table, cycles and duration, an
 * acceleration demand with a pedal table, the hold after neutral): NULL,
 * or the key at fault with msg filled (a type's check hook). */
const char *vd_ol_check(const vd_ol_params *op, char *msg, size_t n);

/* A sine's sweep time T [s] (the chirp's frequency reaches frequency_end
 * at T) and how long after its start it ends [s]: at the last zero
 * crossing at or before its cycles or duration (0: none fits). */
double vd_ol_sine_end(const vd_ol_sine *s, double *sweep);

/* ---- acceleration demand ----------------------------------------------------------- */
/* The pedals that give the car a longitudinal acceleration a [m/s^2]:
 * the force (m + wheel inertia / r^2) a + road load, plus PI feedback on
 * the speed against a reference that integrates the demand from the speed
 * at the first call (never below 0), through the powertrain to throttle
 * while the engine can give it, else through the brake gain to the brake
 * pedal (what the closed-throttle engine drag does not already give):
 * never both pedals. neutral: the gearbox is in neutral (brakes only). */
typedef struct vd_accel_hold {
    int started;
    double v_ref;          /* [m/s] */
    double i;              /* integral of the speed error [m] */
    double u_prev, b_prev; /* the last throttle and brake (vd_mid_output, util.h) */
    int have;
} vd_accel_hold;
void vd_accel_control(const vd_model *m, vd_accel_hold *h, double a, int neutral, double dt,
                      vd_vehicle_inputs *in);

/* What the open-loop inputs keep during a run (zeroed at its start). */
typedef struct vd_ol_state {
    vd_speed_hold speed;
    vd_accel_hold accel;
    int hint[4];       /* the last segment of each table (vd_table_eval) */
    int sine_ready;    /* sine_sweep and sine_end computed */
    double sine_sweep; /* [s] */
    double sine_end;   /* after its start [s] */
} vd_ol_state;

#define VD_SW_ANGLE_RANGE VD_R_CC(-4 * VD_PI, 4 * VD_PI) /* steering wheel: +-720 deg */
#define VD_TIME_RANGE VD_R_CC(0, 1e5)
#define VD_FRACTION_RANGE VD_R_CC(0, 1)

extern const vd_keytab vd_ol_sine_keys; /* steering_sine: {amplitude, frequency, ...} */

/* The open-loop keys of a type whose parameter struct S holds a
 * vd_ol_params at member F (its defaults: vd_ol_params_defaults; its
 * check: vd_ol_check). */
/* clang-format off */
#define VD_OL_KEYS(S, F, DOC_WHEN)                                                         \
    {.name = "steering", .kind = VD_KEY_TABLE, .dim = VD_DIM_TIME,                         \
     .off = offsetof(S, F.steering), .range = VD_TIME_RANGE, .ydim = VD_DIM_ANGLE,         \
     .yrange = VD_SW_ANGLE_RANGE, .min_n = 1,                                              \
     .doc = "steering-wheel angle against time, [[t, angle], ...], any number of "         \
            "points (not with steering_sine)" DOC_WHEN},                                   \
        {.name = "steering_sine", .kind = VD_KEY_MAP, .off = offsetof(S, F.steering_sine), \
         .sub = &vd_ol_sine_keys,                                                          \
         .doc = "the steering wheel as a sine or a linear chirp: {amplitude, frequency, "  \
                "frequency_end, start, cycles or duration}; 0 before start and after "     \
                "its end, a zero crossing (not with steering)" DOC_WHEN},                  \
        {.name = "throttle_table", .kind = VD_KEY_TABLE, .dim = VD_DIM_TIME,               \
         .off = offsetof(S, F.throttle_table), .range = VD_TIME_RANGE,                     \
         .ydim = VD_DIM_NONE, .yrange = VD_FRACTION_RANGE, .min_n = 1,                     \
         .doc = "throttle pedal [0, 1] against time, from speed_hold_until on (released "  \
                "without it)" DOC_WHEN},                                                   \
        {.name = "brake_table", .kind = VD_KEY_TABLE, .dim = VD_DIM_TIME,                  \
         .off = offsetof(S, F.brake_table), .range = VD_TIME_RANGE, .ydim = VD_DIM_NONE,   \
         .yrange = VD_FRACTION_RANGE, .min_n = 1,                                          \
         .doc = "brake pedal [0, 1] against time, from speed_hold_until on (released "     \
                "without it)" DOC_WHEN},                                                   \
        {.name = "accel_table", .kind = VD_KEY_TABLE, .dim = VD_DIM_TIME,                  \
         .off = offsetof(S, F.accel_table), .range = VD_TIME_RANGE, .ydim = VD_DIM_ACCEL,  \
         .yrange = VD_R_CC(-20, 20), .min_n = 1,                                           \
         .doc = "longitudinal acceleration demand against time (+ faster, - slower), "     \
                "from speed_hold_until on, realised through throttle and brake (not with " \
                "throttle_table or brake_table)" DOC_WHEN},                                \
        {.name = "speed_hold_until", .kind = VD_KEY_NUM, .dim = VD_DIM_TIME,               \
         .off = offsetof(S, F.speed_hold_until), .range = VD_R_GE(0),                      \
         .doc = "initial_speed is held until then; then the pedal tables or accel_table, " \
                "or without them the pedals released (default inf: the whole run without " \
                "pedal inputs, 0 with them; neutral_from ends it too)" DOC_WHEN},          \
        {.name = "neutral_from", .kind = VD_KEY_NUM, .dim = VD_DIM_TIME,                   \
         .off = offsetof(S, F.neutral_from), .range = VD_R_GE(0),                          \
         .doc = "the gearbox in neutral from then on: the car rolls free of the engine "   \
                "(default inf: never)" DOC_WHEN}
/* clang-format on */

void vd_ol_inputs(const vd_man_ctx *x, const vd_ol_params *op, vd_ol_state *os, double t,
                  vd_vehicle_inputs *in);

/* ---- a course driven by the VEDYNA driver ------------------------------------------ */
/* What every course type takes: where its test section starts, cones
 * listed explicitly (they replace the generated ones), the cone radius,
 * and the open-loop inputs it is driven with under driver.mode: open-loop. */
typedef struct vd_course_params {
    double start_station; /* station of the first cone / gate [m] */
    int n_cones;
    vd_cone cones[VD_MAX_CONES];
    double cone_radius; /* [m] */
    vd_ol_params ol;
} vd_course_params;

extern const vd_keytab vd_cone_keys; /* {s, r} */

/* clang-format off */
#define VD_COURSE_KEYS(S, F)                                                               \
    {.name = "start_station", .kind = VD_KEY_NUM, .dim = VD_DIM_LENGTH,                    \
     .off = offsetof(S, F.start_station), .range = VD_R_CC(-1e6, 1e6),                     \
     .doc = "station of the first cone or gate; the road before it is for settling"},     \
        {.name = "cones", .kind = VD_KEY_RECORDS, .off = offsetof(S, F.cones),            \
         .sub = &vd_cone_keys, .size = sizeof(vd_cone), .count_off = offsetof(S, F.n_cones), \
         .max_n = VD_MAX_CONES,                                                            \
         .doc = "cones listed as [{s: station, r: offset}, ...]; they replace the "        \
                "generated ones"},                                                         \
        {.name = "cone_radius", .kind = VD_KEY_NUM, .dim = VD_DIM_LENGTH,                  \
         .off = offsetof(S, F.cone_radius), .range = VD_R_CC(0, 1),                        \
         .doc = "cone base radius (a hit: the vehicle footprint comes closer)"},           \
        VD_OL_KEYS(S, F.ol, " (driver.mode: open-loop)")
/* clang-format on */

void vd_course_params_defaults(vd_course_params *cp);

typedef struct vd_course_run {
    vd_course course;
    vd_driver_state drv;
    vd_ol_state ol; /* driven open loop */
    int sp_valid;   /* the set point at the tracked state */
    double sp_t, rd, drd, ddrd;
    int passed_begin;
    double entry_speed, min_speed, max_path_err; /* [m/s], [m/s], [m] */
    int cone_hit[VD_MAX_CONES];
    int n_hits;
    int n_passed, near_first; /* the cone window's ends at the last step (course.h's by_s) */
    int off_road;
    double off_time; /* [s] */
    int throttle_frozen;
    double throttle_hold;
} vd_course_run;

/* After the type has built cr->course (vd_course_* in course.h). */
void vd_course_run_init(const vd_man_ctx *x, vd_course_run *cr);
void vd_course_run_inputs(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr,
                          double t, vd_vehicle_inputs *in);
/* Section, path error, cones (footprint), off-road; 1 when 30 m past the end. */
int vd_course_run_observe(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr);
/* cone_hits, max_path_error_m, entry_speed_kmh, min_speed_kmh and the hit list. */
void vd_course_run_kpis(const vd_course_run *cr, vd_result *res);
/* Off the road, cones hit. */
void vd_course_run_verdict(const vd_man_ctx *x, const vd_course_run *cr, vd_result *res);

/* Hooks for a course type whose parameter struct starts with a
 * vd_course_params and whose state starts with a vd_course_run: the type's
 * init builds state->course and calls vd_course_hook_start (listed cones,
 * cone positions, the driver). */
void vd_course_hook_start(const vd_man_ctx *x, vd_course_run *cr);
void vd_course_hook_inputs(const vd_man_ctx *x, void *state, double t, vd_vehicle_inputs *in);
int vd_course_hook_observe(const vd_man_ctx *x, void *state, const vd_vehicle_inputs *in);
void vd_course_hook_finish(const vd_man_ctx *x, const void *state, vd_result *res);
void vd_course_hook_verdict(const vd_man_ctx *x, const void *state, vd_result *res);
const vd_course *vd_course_hook_course(const void *state, const int **cone_hit);
/* The open-loop inputs' cross-key checks (vd_ol_check). */
const char *vd_course_hook_check(const void *params, char *msg, size_t n);
#define VD_COURSE_HOOKS                                                                         \
    .flags = VD_MAN_DRIVER, .inputs = vd_course_hook_inputs, .observe = vd_course_hook_observe, \
    .verdict = vd_course_hook_verdict, .course = vd_course_hook_course,                         \
    .check = vd_course_hook_check

#define VD_COURSE_KPIS "cone_hits", "max_path_error_m", "entry_speed_kmh", "min_speed_kmh"

/* ---- slowly increasing steer (FMVSS 126 S5.5.1; NHTSA's fishhook) ----------------- */
/* The speed held, then from steer_start the steering wheel turned at rate
 * [rad/s] until |a_y| reaches 0.3 g: that angle is what the sine with
 * dwell and the fishhook scale. */
void vd_sis_inputs(const vd_model *m, vd_speed_hold *sh, double v, double steer_start,
                   double rate, double t, double dt, vd_vehicle_inputs *in);
/* 1 (and *found = the steering-wheel angle) when 0.3 g is reached. */
int vd_sis_observe(const vd_model *m, const vd_vehicle_inputs *in, double *found);
/* The SIS run's KPI (sis_angle_deg) and the angle into the procedure's
 * scratch (a double). */
void vd_sis_finish(const vd_man_ctx *x, double found, vd_result *res);
/* The SIS run of the variant v (its type's hooks in their SIS phase): the
 * angle found [rad] (> 0), or 0 with res failed "slowly increasing steer
 * never reached 0.3 g lateral acceleration". */
vd_status vd_sis_prerun(const vd_man_proc *p, const vd_scenario *v, double *angle,
                        vd_result *res, vd_error *err);

/* ---- procedures of several runs ------------------------------------------------- */
/* A procedure's own KPI (no single run computes it, e.g. the highest entry
 * speed that passes) appended to res and judged against the scenario's
 * criteria on it: NaN, or outside [min, max], fails with "KPI VALUE outside
 * [MIN, MAX] (NOTE)". */
void vd_proc_kpi(const vd_scenario *sc, const char *kpi, double value, const char *note,
                 vd_result *res);
/* dst's criteria := src's without those on kpi (the final run is judged by
 * the others; the procedure judges its own). */
void vd_proc_criteria_without(vd_scenario *dst, const vd_scenario *src, const char *kpi);

#endif
