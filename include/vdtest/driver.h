/* vdtest — the VEDYNA virtual driver: nonlinear position control of the CG
 * on the road (Chucholowski et al., the VEDYNA paper; docs/model.md, "Virtual
 * driver").
 *
 * A set point travels along the nominal path: station s_d(t) at the speed
 * set point, offset r_d(s) from the course. Linear error dynamics are
 * imposed on station and offset (natural frequency, damping); the wanted
 * CG acceleration is taken into body axes and decoupled with a single-track
 * model: the rear axle's side force is a state (the model's, measured), so
 * the front axle must supply the rest; the front slip angle that gives it
 * comes from inverting the tire characteristic at the front wheels' load
 * and friction (saturated at the peak), the road-wheel angle from the front
 * axle's kinematics, the steering-wheel angle from the ratio and the column
 * compliance. The longitudinal force becomes throttle through the engine
 * map, converter and gear, or brake pressure through the brake gain.
 * Steering and pedal rates, the steering-wheel angle and a transport delay
 * are limited like a driver's. */
#ifndef VDTEST_DRIVER_H
#define VDTEST_DRIVER_H

#include "vdtest/model.h"
#include "vdtest/road.h"

typedef enum vd_driver_mode { VD_DRIVER_OPEN_LOOP = 0, VD_DRIVER_VEDYNA = 1 } vd_driver_mode;
typedef enum vd_throttle_mode {
    VD_THROTTLE_CONTROL = 0, /* the driver controls the speed throughout */
    VD_THROTTLE_HOLD = 1,    /* throttle frozen when the test section starts */
    VD_THROTTLE_COAST = 2    /* throttle released when the test section starts */
} vd_throttle_mode;

/* The VEDYNA driver: nonlinear position control of the CG in the road's
 * track system with linear error dynamics (natural frequency, damping)
 * laterally and longitudinally; limits on what a driver can do. */
typedef struct vd_driver_params {
    vd_driver_mode mode;   /* YAML: driver.mode: open-loop | vedyna */
    double omega_lat;      /* lateral error dynamics natural frequency [rad/s] */
    double zeta_lat;       /* lateral damping ratio [-] */
    double omega_lon;      /* longitudinal (station) error dynamics [rad/s] */
    double zeta_lon;       /* [-] */
    double yaw_damping;    /* yaw-rate feedback that damps the zero dynamics [1/s] */
    double max_stw_angle;  /* steering-wheel angle limit [rad] */
    double max_stw_rate;   /* steering-wheel rate limit [rad/s] */
    double max_pedal_rate; /* throttle/brake pedal rate limit [1/s] */
    double delay;          /* reaction/transport delay of the commands [s] */
    double sample_time;    /* the control law's sample period [s] (0: every step) */
    /* written by the user (a file or --set): then each must be a whole number
     * of steps (checked by the loader and by run --dt); the defaults are
     * rounded to the nearest whole number of steps (vd_driver_init) */
    int delay_given, sample_time_given;
    int online_speed;   /* 1: speed set point from path curvature and mu */
    double ay_fraction; /* online speed: use this fraction of mu*g [-] */
    vd_throttle_mode throttle_mode;
} vd_driver_params;

#define VD_DRIVER_DELAY_MAX 4096

typedef struct vd_driver_target {
    double s, off;     /* where the CG is: station and offset (vd_road_project) */
    double r, dr, ddr; /* set-point offset and its derivatives in station */
    double v;          /* speed set point [m/s] */
    double dv;         /* its time derivative [m/s^2] */
    int control_speed; /* 0: leave the pedals to the caller */
} vd_driver_target;

typedef struct vd_driver_state {
    int started;
    double s_d;                  /* set-point station [m] */
    double stw, throttle, brake; /* last commands (after limits), at the step's end */
    double stw_mean;             /* the last steering command before the delay line: the rate
                                  * limiter's mean over the step, what the step applies */
    double stw_raw;              /* last steering-wheel angle before the rack-lag lead */
    int have_raw;
    int hint;         /* road segment hint */
    int every, count; /* the law runs every `every` steps (period = every dt) */
    double period;    /* its sample period [s] */
    int had_pedals;   /* control_speed at the last step */
    double want_stw, want_thr, want_brk; /* the law's last output, before limits */
    int n_delay, head;                   /* delay line of commands */
    double buf[VD_DRIVER_DELAY_MAX][3];
    /* diagnostics of the last step */
    double s, r, r_d, ds, dr;
    double fy_front_wanted;
} vd_driver_state;

void vd_driver_init(const vd_driver_params *dp, double dt, vd_driver_state *ds);

/* Commands for the next step from the model's current state. */
void vd_driver_step(const vd_driver_params *dp, const vd_road *road, const vd_model *m,
                    const vd_driver_target *tg, double dt, vd_driver_state *ds,
                    vd_vehicle_inputs *in);

#endif
