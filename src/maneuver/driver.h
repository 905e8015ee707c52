/* vdtest — maneuver logic: open-loop driver inputs per step, KPI
 * accumulation and the verdict. Internal to src/maneuver and src/sim. */
#ifndef VDTEST_MANEUVER_DRIVER_H
#define VDTEST_MANEUVER_DRIVER_H

#include "course.h"
#include "vdtest/driver.h"
#include "vdtest/maneuver.h"
#include "vdtest/model.h"
#include "vdtest/sim.h"

#define VD_MAN_MAX_POINTS VD_MAX_SPEEDS

typedef struct vd_man_point { /* steady-circle: one speed point's means */
    double n, delta, stw, ay, roll, beta, r, v;
} vd_man_point;

/* What a maneuver learnt in a preliminary run (sine with dwell: the
 * steering-wheel angle of 0.3 g from the slowly increasing steer). */
typedef struct vd_man_pre {
    int sis_phase;     /* 1: this run is the slowly increasing steer */
    double sis_angle;  /* from the SIS run [rad] */
} vd_man_pre;

typedef struct vd_man_state {
    vd_man_pre pre;
    /* sine with dwell */
    double sis_found, sd_amp, sd_t_sign, sd_t_end, sd_peak, sd_r10, sd_r175, sd_y107, sd_y0;
    int sd_have10, sd_have175, sd_have107;
    /* braking in a turn */
    int bt_started, bt_done;
    double bt_t0, bt_r0, bt_ay0, bt_beta0, bt_v0, bt_r1, bt_ay1, bt_beta1, bt_v1, bt_cx, bt_cy,
        bt_dev;
    /* closed loop: course, driver, monitors */
    vd_course course;
    vd_driver_state drv;
    int hint;
    int passed_begin;
    double entry_speed, min_speed, max_path_err, lift_time;
    int cone_hit[VD_MAX_CONES];
    int n_hits, last_cone;
    int rolled, off_road;
    double roll_time, roll_station, off_time;
    int roll_cone;
    /* where the CG is on the road and the set point there, for the state
     * at time at_t (observe after a step computes it, the next step's
     * inputs reuse it: one projection per step) */
    int at_valid;
    double at_t, at_s, at_r, at_rd, at_drd, at_ddrd, at_cg[3];
    /* speed controller */
    double i_speed, throttle_hold, stw_hold;
    int throttle_frozen;
    /* curvature controller (steady circle) */
    double i_curv;
    /* common */
    double max_ay, max_roll, max_r, max_beta;
    int spun;
    double spin_time;
    /* acceleration */
    double t60, t100, t80, t120, t402, vmax;
    /* braking */
    int braking, stopped;
    double tb, xb, yb, yawb, vb, t_stop, x_stop;
    double s08, s01;
    int have08, have01;
    double max_dyaw, max_dy, lock_time, slip_sum, slip_n, slip_max;
    int abs_seen;
    /* step steer */
    double r_peak, t_peak, t90, ss_n, ss_r, ss_ay, ss_beta, ss_roll, ss_delta, ss_v;
    int n_hist;
    double hist_dt;       /* sample interval of r_hist [s] (>= 1 ms) */
    double next_hist;     /* time of the next sample [s] */
    double r_hist[16384]; /* yaw rate after the 50 % steer point */
    /* steady circle */
    int point;
    vd_man_point pts[VD_MAN_MAX_POINTS];
    double max_rad_err;
} vd_man_state;

void vd_man_init(const vd_scenario *sc, const vd_model *m, vd_man_state *ms, double dt,
                 const vd_man_pre *pre);
/* Driver inputs for the step that starts at time t. */
void vd_man_inputs(const vd_scenario *sc, const vd_model *m, vd_man_state *ms, double t,
                   double dt, vd_vehicle_inputs *in);
/* After a step: accumulate KPIs; returns 1 when the maneuver is complete. */
int vd_man_observe(const vd_scenario *sc, const vd_model *m, vd_man_state *ms,
                   const vd_vehicle_inputs *in, double dt);
/* KPIs and verdict. */
void vd_man_finish(const vd_scenario *sc, const vd_model *m, const vd_man_state *ms,
                   vd_result *res);
/* Sine with dwell, SIS run: the angle found (0 when 0.3 g was not reached). */
double vd_man_sis_angle(const vd_man_state *ms);
/* The CG's station (continuous over the laps of a closed course) and
 * offset on the road, computed once per state and shared with the driver
 * and the monitors. */
void vd_man_track(const vd_model *m, vd_man_state *ms, double *s, double *r);

/* The course of a closed-loop maneuver as CSV, written atomically:
 *   kind,x,y,s,r,hit
 *   cone,X,Y,S,R,0|1            one row per cone (inertial position, station,
 *                               offset; hit by the footprint)
 *   setpoint,X,Y,S,R,           the CG set point every 0.5 m over the test
 *                               section and 20 m either side
 * Returns 0 without writing anything when the maneuver has no course. */
vd_status vd_man_write_course(const vd_man_state *ms, const vd_road *road, const char *path,
                              vd_error *err);

/* Simulated time the maneuver needs at most (duration, or the sum of the
 * steady-circle points). */
double vd_man_duration(const vd_scenario *sc);

#endif
