/* vdtest — the full-car model: state, inputs, outputs and the step.
 *
 * Generalised coordinates: chassis position X,Y,Z (inertial, of the sprung
 * mass CG) and ZYX Euler angles (yaw psi, pitch theta, roll phi); carrier
 * travel zeta_i (along the suspension's motion direction, + = bump);
 * generalised velocities: body-frame u,v,w,p,q,r, carrier rates, wheel
 * spins. Wheel order FL, FR, RL, RR. */
#ifndef VDTEST_MODEL_H
#define VDTEST_MODEL_H

#include "vdtest/controller.h"
#include "vdtest/road.h"
#include "vdtest/status.h"
#include "vdtest/tire.h"
#include "vdtest/vehicle.h"

/* The step's stages, in the order vd_model_step runs them. After each a
 * finite check names the stage and the variable that went bad. */
typedef enum vd_stage {
    VD_STAGE_NONE = 0,
    VD_STAGE_STEERING,   /* rack, road-wheel angles */
    VD_STAGE_CONTACT,    /* wheel positions/velocities, road, vertical tire force */
    VD_STAGE_BRAKES,     /* the hydraulic unit: wheel pressures */
    VD_STAGE_POWERTRAIN, /* engine, converter, gearbox */
    VD_STAGE_TIRES,      /* tire forces, wheel spin and tire deflection */
    VD_STAGE_SUSPENSION, /* struts, anti-roll bars */
    VD_STAGE_AERO,       /* drag, lift */
    VD_STAGE_BODIES,     /* mass matrix, accelerations, integration */
    VD_STAGE_COUNT
} vd_stage;

/* "steering", "contact", ... as the divergence messages name them. */
const char *vd_model_stage_name(int stage);
/* Number of outputs stage's finite check covers (a per-wheel variable
 * counts four times): the range of vd_model_switches.inject_nan_var. */
int vd_model_stage_outputs(int stage);

/* Test configuration switches (all 0 in normal runs). */
typedef struct vd_model_switches {
    int no_tire_forces; /* tangential tire forces off (vertical stays) */
    int no_damping;     /* suspension dampers and tire radial damping off */
    /* tests of the guards: right after stage inject_nan_stage (a vd_stage,
     * 0 = off) ran, its checked output number inject_nan_var (0 ..
     * vd_model_stage_outputs - 1) is set to NaN, and the step fails with
     * that stage's message ("test hook: output N escapes the check" if the
     * stage's own check missed it) */
    int inject_nan_stage;
    int inject_nan_var;
} vd_model_switches;

typedef struct vd_wheel_state {
    double zeta;     /* carrier travel, + bump [m] */
    double zeta_dot; /* [m/s] */
    double omega;    /* spin, + forward rolling [rad/s] */
    double xe, ye;   /* tire deflection, longitudinal/lateral [m] */
    double p_brake;  /* wheel brake pressure [Pa] */
} vd_wheel_state;

typedef struct vd_vehicle_state {
    double t;       /* [s] */
    double pos[3];  /* sprung CG, inertial [m] */
    double ang[3];  /* roll phi, pitch theta, yaw psi [rad] */
    double vel[3];  /* sprung-CG velocity, body axes u,v,w [m/s] */
    double rate[3]; /* body angular velocity p,q,r [rad/s] */
    vd_wheel_state w[VD_NWHEEL];
    double engine_speed; /* [rad/s] */
    int gear;            /* 1..n (0 = neutral) */
    double shift_timer;  /* time since the last shift [s] */
    double rack_angle;   /* mean road-wheel angle state [rad] */
} vd_vehicle_state;

typedef struct vd_vehicle_inputs {
    double stw_angle;   /* steering-wheel angle, + left [rad] */
    double throttle;    /* [0,1] */
    double brake_pedal; /* [0,1] */
    int neutral;        /* gearbox in neutral (parked car, tests) */
    double f_ext[3];    /* external force at the CG, body axes [N] */
    double m_ext[3];    /* external moment, body axes [N m] */
    /* the chassis controllers' requests to the hydraulic unit and the
     * engine (controller.h; written by the controller chain, control.h).
     * All zero: every wheel VD_CTL_DRIVER, no torque reduction. */
    vd_ctl_actuators ctl;
    /* the simulator's surface under the wheels (the block at the end of
     * this file); NULL: the road's */
    const struct vd_wheel_env *env;
} vd_vehicle_inputs;

/* Per-step outputs (derived, for traces, monitors and tests). */
typedef struct vd_wheel_out {
    double fx, fy, fz;   /* tire forces in the wheel/contact frame [N] */
    double mz;           /* aligning torque [N m] */
    double slip;         /* longitudinal slip sx (+ drive, - brake) [-] */
    double vx, vy;       /* contact-point velocity in the contact frame [m/s] */
    double steer_tan;    /* tangent of the road-wheel angle (vd_wheel_steer gives it) [-] */
    double brake_torque; /* applied [N m] */
    double drive_torque; /* [N m] */
    double contact[3];   /* contact point, inertial [m] */
    double lift;         /* how far the unloaded tread's lowest shoulder is off the
                           * road along the normal (0 while in contact) [m] */
    double mu;           /* road friction at the contact [-] */
    double tilt;         /* sine of the wheel's inclination to the road normal,
                          * + top left, on every axle (the contact geometry) [-] */
    double camber;       /* the inclination the tire gets, asin(tilt) on an axle
                          * with K&C, 0 without [rad] */
    double kc_steer;     /* the K&C's share of the road-wheel angle (toe, roll and
                          * compliance steer) [rad] */
    int locked;          /* wheel held by the brake this step */
    unsigned tire_range; /* the tire outside its data's ranges (VD_TIRE_RANGE_*, tire.h) */
} vd_wheel_out;

typedef struct vd_vehicle_out {
    vd_wheel_out w[VD_NWHEEL];
    double acc_body[3];   /* acceleration of the total-vehicle CG, body axes [m/s^2] */
    double speed;         /* |horizontal velocity| of the sprung CG [m/s] */
    double sideslip;      /* atan2(v, u) [rad] */
    double engine_torque; /* [N m] */
    double turbine_speed; /* [rad/s] */
    double stw_torque;    /* steering-wheel torque the driver holds [N m] */
} vd_vehicle_out;

/* Derived, constant per run (computed once from the parameters). */
typedef struct vd_model_geom {
    double ms;                        /* sprung mass [kg] */
    double mu_[VD_NWHEEL];            /* unsprung mass per wheel [kg] */
    double hs;                        /* sprung CG height at rest [m] */
    double r_wheel[VD_NWHEEL][3];     /* wheel centre at rest, body frame rel. sprung CG [m] */
    double e_dir[VD_NWHEEL][3];       /* carrier motion direction per unit travel, body [-] */
    double fz_static[VD_NWHEEL];      /* static wheel loads [N] */
    double spring_preload[VD_NWHEEL]; /* spring force at zeta = 0 [N] */
    double r_static[VD_NWHEEL];       /* static loaded radius [m] */
    double brake_gain[VD_NWHEEL];     /* torque per pressure [N m/Pa] */
    double iw[VD_NWHEEL];             /* spin inertia [kg m^2] */
    double drive_share[VD_NWHEEL];    /* fraction of driveshaft torque per wheel [-] */
    vd_tire tire[2];                  /* the tires per axle, prepared for the run (tire.h) */
    vd_curve conv_cap;                /* converter pump capacity 1/K^2 vs speed ratio */
    double cg_offset[3];              /* total CG - sprung CG at rest, body axes [m] */
    /* reciprocals and products the step would otherwise divide for */
    double inv_mass;       /* 1 / total mass [1/kg] */
    double arb_k[2];       /* anti-roll bar rate / track^2 per axle [N/m] */
    double fmax_per_mu[2]; /* cap of the deflection forces per load and road mu,
                                   * per axle (vd_tire_force_cap_per_mu) [-] */
    double inv_ratio;      /* 1 / steering ratio [-] */
    /* kinematics and compliance (kinematics.c) */
    int kc[2];          /* the axle has K&C: toe, steer and camber per wheel */
    double toe_gain[2]; /* roll steer as a toe-in gain, 2 roll_steer / track [rad/m] */
} vd_model_geom;

/* Factorised reduced mass matrix, refreshed when a carrier has moved by
 * more than VD_MASS_REFRESH_TRAVEL since the last factorisation: the
 * carriers' share of the chassis inertia changes by m_u * 2 rho * dzeta,
 * below 1e-4 of the roll inertia per millimetre. */
#define VD_MASS_REFRESH_TRAVEL 1e-3
typedef struct vd_mass_cache {
    int valid;
    double zeta[VD_NWHEEL];  /* carrier travel the factor was made at [m] */
    double L[6][6];          /* Cholesky factor (lower) of the reduced 6x6 matrix */
    double b[VD_NWHEEL][6];  /* carrier coupling columns */
    double d[VD_NWHEEL];     /* carrier diagonal m_i |e_i|^2 */
    double bd[VD_NWHEEL][6]; /* b / d */
    double inv_d[VD_NWHEEL]; /* 1 / d */
    double inv_l[6];         /* 1 / L[i][i] (the solves multiply) */
} vd_mass_cache;

typedef struct vd_model {
    const vd_vehicle_params *p;
    const vd_road *road;
    vd_model_switches sw;
    vd_model_geom g;
    vd_vehicle_state s;
    vd_vehicle_out out;
    vd_mass_cache mc;
    /* rotation matrix (body -> inertial) and sin/cos of roll and pitch for
     * the angles in rot_ang; recomputed when s.ang differs */
    double rot_ang[3], rot[3][3], rot_trig[4];
    int rot_valid;
    int curve_hint[4];         /* last segments of the powertrain curves (lookup cache) */
    int road_hint[VD_NWHEEL];  /* road segment each wheel was last on */
    int kc_hint[VD_NWHEEL][2]; /* last segments of the camber and toe tables */
    /* the test hook armed: NaN at sw.inject_nan_stage, 0 elsewhere (added
     * to each stage's check sum, so the hook costs no branch of its own) */
    double stage_bias[VD_STAGE_COUNT];
    int stage_bias_for;
    /* the midpoint step's memory of the step before (model.c): its
     * accelerations at its midpoint (chassis u' .. r', carriers), the mean
     * rates of the wheel spins and the engine speed over it, and its
     * outputs at its midpoint; none (have_mid = 0) after vd_model_init, the
     * start equilibrium or vd_model_forget */
    double acc_mid[6], zdd_mid[VD_NWHEEL], spin_rate[VD_NWHEEL + 1];
    vd_vehicle_out out_mid;
    int have_mid;
} vd_model;

/* Forget the step before: for a state set from outside (a reset to the
 * start, a test's state), whose rates the step must not extrapolate from
 * the last step's. */
void vd_model_forget(vd_model *m);

/* Road-wheel angle [rad] (kept as its tangent in the step: no trig there). */
double vd_wheel_steer(const vd_wheel_out *w);

/* Slip angle from the contact velocities (ISO 8855 sign: positive when the
 * contact point moves to the left of the wheel heading) [rad]. */
double vd_wheel_alpha(const vd_wheel_out *w);

/* Set up geometry and put the car at static equilibrium on the road at
 * (x0, y0) heading yaw0, moving forward at speed v0 (wheels rolling,
 * a gear chosen for v0). */
vd_status vd_model_init(vd_model *m, const vd_vehicle_params *p, const vd_road *road, double x0,
                        double y0, double yaw0, double v0, vd_error *err);

/* Put the car into the equilibrium of its start on the road under it
 * (equilibrium.c): chassis height, roll and pitch, carrier travels, tire
 * deflections and wheel spins, with the model's own forces, so that the
 * first step starts with the accelerations ~0. X, Y and yaw stay as given.
 * in: the inputs of the first step (NULL: none, gearbox in neutral). At
 * rest with the brake pedal on, the wheel pressures are set to the pedal's
 * and the tread deflections carry the car (downhill, crossfall); otherwise
 * the free directions keep the acceleration the forces give (a car moving
 * or rolling away starts in the pose of that acceleration). vd_model_init
 * calls it with NULL; a run calls it again with its first inputs. Returns
 * the largest remaining rate [m/s^2, rad/s^2, m/s] (below 1e-7 when solved;
 * INFINITY without a road, the state then unchanged). */
double vd_model_equilibrium(vd_model *m, const vd_vehicle_inputs *in);

/* Before a run: the explicit part of the step (the chassis and carriers
 * at the predicted midpoint) is stable only while dt * omega stays below
 * ~1 for its stiffest mode, the wheel hop (carrier on tire + spring + bump
 * stop), and dt * c / m below 1/2 for the carrier's damping. Returns
 * VD_ERR_DIVERGED with a message naming the axle, the mode's frequency and
 * the largest usable dt when dt is too large for the parameters. */
vd_status vd_model_check_step(const vd_model *m, double dt, vd_error *err);

/* Advance by dt: the explicit midpoint step (docs/model.md#integration):
 * the stages at the state of t + dt/2 (the chassis' and carriers' pose
 * from the step's start, their velocities from the last step's midpoint
 * accelerations; the lagged states, spins and tread deflections solved
 * linearly implicitly over the first half), the accelerations there
 * carried over the whole step, the lagged states extrapolated to its end;
 * second order in dt. The inputs are the step's: its mean (the maneuvers
 * evaluate their laws at t + dt/2). Returns VD_ERR_DIVERGED when a value becomes non-finite
 * or absurd, err naming the stage that computed it (or first computed
 * from it) and the variable: "t=%.4f s: STAGE: NAME not finite" (NAME_FL
 * .. NAME_RR for a wheel's), "t=... s: tires: wheel spin above 2000
 * rad/s", ... */
vd_status vd_model_step(vd_model *m, const vd_vehicle_inputs *in, double dt, vd_error *err);

/* Total mechanical energy [J]: kinetic (chassis, carriers, wheel spin) +
 * gravity (relative to Z = 0) + springs, bars, stops and tire radial springs.
 * For energy tests. */
double vd_model_energy(const vd_model *m);

/* Total-vehicle CG position, inertial [m]. */
void vd_model_cg(const vd_model *m, double out[3]);
/* sin and cos of roll and pitch of the state now (sin phi, cos phi,
 * sin theta, cos theta): the model's cached values for this attitude, the
 * same vd_sincos the step uses. */
void vd_model_attitude_trig(const vd_model *m, double trig[4]);

/* ---- the simulator's surface under the wheels (issue 14, --udp-in) ---------
 * A driving simulator that owns the road gives, per wheel, the height and
 * the slopes of the surface under it and its friction (the thesis's packet,
 * docs/udp.md); the contact stage then takes them instead of the road's. */
typedef struct vd_wheel_env {
    unsigned road;          /* bit i: wheel i on z, dzdx, dzdy instead of the road */
    unsigned mu;            /* bit i: wheel i's friction is mu_v[i] instead */
    double z[VD_NWHEEL];    /* surface height under the wheel centre, inertial Z [m] */
    double dzdx[VD_NWHEEL]; /* its slope along inertial X [-] */
    double dzdy[VD_NWHEEL]; /* along inertial Y [-] */
    double mu_v[VD_NWHEEL]; /* friction [-] */
} vd_wheel_env;

/* Wheel i's surface (h, unit normal n, mu), replaced where env says so. */
void vd_wheel_env_apply(const vd_wheel_env *env, int i, double *h, double n[3], double *mu);

#endif
