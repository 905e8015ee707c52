/* vdtest — internal interfaces between the vehicle subsystems. */
#ifndef VDTEST_VEHICLE_INTERNAL_H
#define VDTEST_VEHICLE_INTERNAL_H

#include "vdtest/model.h"
#include "vdtest/vehicle.h"

/* ---- tire ---------------------------------------------------------------- */
/* Steady-state TMeasy result at one operating point. */
typedef struct vd_tire_force {
    double fx, fy;     /* steady-state forces [N] */
    double f;          /* global slope F/s of the combined characteristic [N] */
    double shx, shy;   /* normalising factors s^x, s^y [-] */
    double mz;         /* aligning torque for this Fy [N m] */
} vd_tire_force;

void vd_tire_prepare(const vd_tire_params *p, vd_tire_coef *c);

/* sx = -(vx - rD Omega)/v*, sy = -vy/v*; fz >= 0; mu the road's friction. */
void vd_tire_steady(const vd_tire_params *p, double fz, double mu, double sx, double sy,
                    vd_tire_force *out);
/* The same with prepared coefficients (the step loop's form). */
void vd_tire_steady_c(const vd_tire_coef *c, double fz, double mu, double sx, double sy,
                      vd_tire_force *out);

/* Lateral slip sy (= tan of the slip angle) at which the pure-lateral
 * characteristic gives the side force fy at load fz and road mu (the
 * inverse of TMeasy's rational part, exact up to the peak); |fy| beyond the
 * peak saturates at the peak slip. Sign follows fy. */
double vd_tire_lateral_slip_for(const vd_tire_coef *c, double fz, double mu, double fy);

/* Pure-slip cornering stiffness dFy/dsy at sy = 0 for load fz [N/rad]. */
double vd_tire_cornering_stiffness(const vd_tire_params *p, double fz);

/* ---- powertrain ------------------------------------------------------------ */
typedef struct vd_drive {
    double engine_torque;  /* [N m] */
    double pump_torque;    /* [N m] */
    double dpump_dwe;      /* dTp/d(engine speed) [N m s] */
    double turbine_torque; /* [N m] */
    double dturb_dwt;      /* dTt/d(turbine speed) [N m s] */
    double turbine_speed;  /* [rad/s] */
    double shaft_torque;   /* at the differential input (after gear, final drive) [N m] */
    double ratio;          /* total ratio gear x final drive [-] */
} vd_drive;

/* Torques at the current state; wheel speeds give the turbine speed. */
void vd_powertrain_eval(const vd_powertrain_params *p, const vd_model_geom *g,
                        const vd_vehicle_state *s, double throttle, int neutral, vd_drive *d,
                        int hint[4]);
/* Engine speed update (semi-implicit) and gear shifting. */
void vd_powertrain_advance(const vd_powertrain_params *p, const vd_model_geom *g,
                           vd_vehicle_state *s, const vd_drive *d, double throttle, double h);
/* Pump capacity 1/K^2 vs speed ratio from the K-factor points. */
void vd_converter_capacity(const vd_converter_params *c, vd_curve *cap);
/* Gear for a turbine speed when starting a run at speed. */
int vd_powertrain_initial_gear(const vd_powertrain_params *p, double wheel_speed);

/* ---- steering ---------------------------------------------------------------- */
/* Advance the rack; returns the mean road-wheel angle; fills the tangents
 * of the two front road-wheel angles (Ackermann). kingpin_moment: sum over the front wheels
 * of the moments about the steering axes from the last step [N m]. */
double vd_steering_step(const vd_vehicle_params *p, vd_vehicle_state *s, double stw_angle,
                        double kingpin_moment, double h, double *tan_left, double *tan_right);

/* ---- brakes / ABS -------------------------------------------------------------- */
/* Update wheel pressures (lag, ABS modulation). slip: practical braking
 * slip per wheel (+ when the wheel is slower than the ground), vref: vehicle
 * speed [m/s]. */
void vd_brakes_step(const vd_vehicle_params *p, vd_vehicle_state *s, double pedal, int abs_on,
                    const double slip[VD_NWHEEL], double vref, double h);

#endif
