/* vdtest — vehicle parameters (read-only during a run), state and step.
 *
 * VEDYNA-class full-car model in minimal coordinates: chassis (6 DOF),
 * four wheel carriers (vertical travel, 1 DOF each), four wheels (spin,
 * 1 DOF each) = 9 rigid bodies; tires (TMeasy by default, any model behind
 * include/vdtest/tire.h) with first-order deflection dynamics; steering, powertrain (engine, torque converter, automatic
 * gearbox, open differentials), brakes with pressure lag, ABS.
 *
 * Axes: ISO 8855 (x forward, y left, z up). Units: SI. Wheel index order
 * everywhere: 0 FL, 1 FR, 2 RL, 3 RR. Axle index: 0 front, 1 rear.
 *
 * The YAML key of every parameter is the field name, nested as the structs
 * nest (e.g. vehicle.suspension.front.spring_rate). */
#ifndef VDTEST_VEHICLE_H
#define VDTEST_VEHICLE_H

#include <stddef.h>

#include "vdtest/controller.h"
#include "vdtest/keys.h"
#include "vdtest/status.h"

#define VD_NWHEEL 4
#define VD_MAX_CURVE 64 /* points in a tabulated curve or input table */
#define VD_MAX_GEARS 10

enum { VD_FL = 0, VD_FR = 1, VD_RL = 2, VD_RR = 3 };

/* A tabulated curve y(x), linear interpolation, constant extrapolation. */
typedef struct vd_curve {
    int n;                  /* number of points, 2..VD_MAX_CURVE */
    double x[VD_MAX_CURVE]; /* strictly increasing */
    double y[VD_MAX_CURVE];
} vd_curve;

double vd_curve_eval(const vd_curve *c, double x);
/* Value and slope dy/dx of the segment x lies on (0 outside the table). */
double vd_curve_eval_d(const vd_curve *c, double x, double *dydx);
/* The same, starting the search at *hint (the segment found last time,
 * updated): O(1) when x moves little from call to call. */
double vd_curve_eval_hs(const vd_curve *c, double x, double *dydx, int *hint);
/* vd_curve_eval_hs with its common case inline (x strictly inside the
 * hinted segment, where the search would stop at once): the K&C tables and
 * the powertrain curves ask 12 times a step. The same numbers either way. */
static inline double vd_curve_eval_h(const vd_curve *c, double x, double *dydx, int *hint)
{
    int lo = *hint;
    if (lo >= 0 && lo <= c->n - 2 && x > c->x[lo] && x < c->x[lo + 1]) {
        double s = (c->y[lo + 1] - c->y[lo]) / (c->x[lo + 1] - c->x[lo]);
        *dydx = s;
        return c->y[lo] + s * (x - c->x[lo]);
    }
    return vd_curve_eval_hs(c, x, dydx, hint);
}

/* ---- tire ----------------------------------------------------------------- */
/* What every tire model has (the rest of the model reads these), then the
 * model's own parameters: TMeasy's characteristic values (fz_nom, mu_nom,
 * dfx0_1 ...) are declared in its file and reached by key through
 * vd_tire_param (include/vdtest/tire.h), which is also the interface the
 * model computes tire forces through. */
#define VD_TIRE_MODEL_BYTES \
    4096 /* room for a model's own parameters (an MF 6.2 .tir has ~250) */
typedef struct vd_tire_params {
    const vd_keydef *model;    /* the tire model (a vd_tire_def, tire.h); YAML
                             * tires.AXLE.model, default "tmeasy" */
    double radius;             /* unloaded radius r0 [m] */
    double width;              /* section width [m] (footprint, tilted contact) */
    double cz;                 /* radial stiffness [N/m] */
    double dz;                 /* radial damping [N s/m] */
    double cx;                 /* longitudinal tread (deflection) stiffness [N/m] */
    double dx;                 /* longitudinal tread damping [N s/m] */
    double cy;                 /* lateral tread stiffness [N/m] */
    double dy;                 /* lateral tread damping [N s/m] */
    double rolling_resistance; /* coefficient fr [-] */
    double v_n;                /* slip regularisation speed vN [m/s] */
    union {
        max_align_t align;
        unsigned char bytes[VD_TIRE_MODEL_BYTES];
    } mp; /* the model's own parameters */
} vd_tire_params;

/* ---- suspension, per axle ---------------------------------------------- */
typedef struct vd_suspension_params {
    double spring_rate;        /* wheel rate of the spring [N/m] */
    double damper_bump;        /* damping in compression at the wheel [N s/m] */
    double damper_rebound;     /* damping in extension at the wheel [N s/m] */
    double bump_stop_gap;      /* compression travel before the bump stop [m] */
    double bump_stop_rate;     /* bump stop stiffness [N/m] */
    double rebound_stop_gap;   /* extension travel before the rebound stop [m] */
    double rebound_stop_rate;  /* rebound stop stiffness [N/m] */
    double anti_roll_bar;      /* roll stiffness of the bar [N m/rad] */
    double roll_center_height; /* kinematic roll centre above ground [m] */
    double unsprung_mass;      /* per wheel: carrier + wheel + brake [kg] */
    double wheel_inertia;      /* spin inertia per wheel incl. brake disc
                                * and drivetrain share [kg m^2] */
    /* Kinematics and compliance (K&C), per wheel of the axle, the right
     * wheel mirrored; all zero (tables empty): none, the wheel stays normal
     * to the road as before. Signs: docs/model.md#kinematics-and-compliance. */
    vd_curve camber;            /* camber [rad, + top outward] vs travel [m, + bump] */
    vd_curve toe;               /* toe-in [rad, + front of the wheel inward] vs travel [m] */
    vd_curve roll_center_shift; /* roll-centre height change [m, + up] vs travel [m]:
                                 * h_rc(travel) = roll_center_height + the table */
    double roll_steer;          /* road-wheel angle per suspension roll [rad/rad, ISO] */
    double wheel_path_angle;    /* side-view inclination of the wheel's path,
                                       * + the wheel moves forward in bump [rad] */
    double lateral_compliance_steer; /* steer per lateral tire force, + with the force [rad/N] */
    double lateral_compliance_camber; /* camber per lateral force toward the car's centre,
                                       * + top outward [rad/N] */
    double aligning_compliance_steer; /* steer per aligning torque, + with the torque [rad/(N m)] */
} vd_suspension_params;

/* ---- steering ----------------------------------------------------------- */
typedef struct vd_steering_params {
    double ratio;            /* steering-wheel angle / mean road-wheel angle [-] */
    double ackermann;        /* 0 parallel, 1 full Ackermann [-] */
    double max_wheel_angle;  /* stop on the mean road-wheel angle [rad] */
    double column_stiffness; /* torsion-bar + assist stiffness at the wheel [N m/rad] */
    double caster_trail;     /* mechanical trail [m] */
    double time_constant;    /* rack response lag [s] */
} vd_steering_params;

/* ---- powertrain ---------------------------------------------------------- */
typedef enum vd_layout { VD_FWD = 0, VD_RWD = 1, VD_AWD = 2 } vd_layout;

typedef struct vd_engine_params {
    vd_curve full_load; /* torque [N m] vs engine speed [rad/s] */
    vd_curve drag;      /* closed-throttle (friction) torque [N m, <= 0] vs speed [rad/s] */
    double idle_speed;  /* [rad/s] */
    double max_speed;   /* rev limiter [rad/s] */
    double inertia;     /* crank + flywheel + converter pump [kg m^2] */
} vd_engine_params;

typedef struct vd_converter_params {
    /* Torque converter: pump torque Tp = (w_p / K(SR))^2, turbine torque
     * Tt = TR(SR) * Tp, SR = w_t / w_p. The capacity 1/K^2 is interpolated
     * linearly between the K points (so a large last K means ~no torque at
     * SR = 1). The turbine (with the gearbox input) turns with the driven
     * wheels; its inertia is added to theirs through the total ratio. */
    vd_curve k_factor;      /* capacity factor K [rad/s/sqrt(N m)] vs speed ratio SR */
    vd_curve torque_ratio;  /* TR [-] vs speed ratio SR */
    double turbine_inertia; /* [kg m^2] */
} vd_converter_params;

typedef struct vd_gearbox_params {
    int n_gears;                 /* forward gears */
    double ratios[VD_MAX_GEARS]; /* gear ratios [-] */
    double final_drive;          /* [-] */
    double efficiency;           /* gearbox + final drive [-] */
    double upshift_speed_full; /* upshift at this engine-side (turbine) speed at full throttle [rad/s] */
    double upshift_speed_light; /* ... at zero throttle [rad/s] */
    double downshift_speed;     /* downshift below this turbine speed after the shift [rad/s] */
    double shift_time;          /* minimum time between two shifts [s] (shifts themselves
                                  * are instantaneous ratio changes; the converter
                                  * absorbs the speed step) */
} vd_gearbox_params;

typedef struct vd_powertrain_params {
    vd_layout layout;
    double front_share; /* AWD: fraction of drive torque to the front axle [-] */
    vd_engine_params engine;
    vd_converter_params converter;
    vd_gearbox_params gearbox;
} vd_powertrain_params;

/* ---- brakes and ABS ------------------------------------------------------ */
typedef struct vd_brake_params {
    double max_pressure;  /* master-cylinder pressure at full pedal [Pa] */
    double max_torque;    /* total brake torque of all four wheels at max pressure [N m] */
    double front_share;   /* fraction of max_torque on the front axle [-] */
    double time_constant; /* wheel-pressure lag behind its target [s] */
    /* the hydraulic unit (ABS/ESC modulator) under a controller's valve
     * modes (controller.h, docs/control.md): */
    double build_rate; /* VD_CTL_BUILD: the wheel pressure rises at most this fast [Pa/s] */
    double dump_rate;  /* VD_CTL_DUMP: the wheel pressure falls at this rate [Pa/s] */
} vd_brake_params;

typedef struct vd_abs_params {
    int enabled;            /* 0/1; a scenario may override */
    double target_slip;     /* desired longitudinal slip (braking, positive) [-] */
    double kp;              /* proportional gain [1/slip] */
    double ki;              /* integral gain [1/(slip s)] */
    double min_speed;       /* controller off below this vehicle speed [m/s] */
    double yaw_moment_rate; /* yaw-moment build-up delay ("GMA"): the front
                             * wheels' pressure difference may grow at most
                             * this fast after the pedal is applied [Pa/s];
                             * 0 = individual control without delay */
} vd_abs_params;

/* ---- chassis controllers (control.h, docs/control.md) --------------------- */
#define VD_CTL_MAX_CHAIN 8   /* controllers of one run: the vehicle's and the scenario's */
#define VD_CTL_MAX_PARAMS 32 /* parameters of one controller */

/* Where a controller of the chain came from (summary.json). */
enum { VD_CTL_FROM_ABS_BLOCK = 0, VD_CTL_FROM_VEHICLE = 1, VD_CTL_FROM_SCENARIO = 2 };

/* One controller as a file names it: a built-in or a plug-in library, its
 * period, budget and parameter values (checked against its declarations
 * when the file was loaded; in SI, in the order of its vd_ctl_param_def
 * list, the defaults filled in). */
typedef struct vd_ctl_spec {
    const vd_ctl_plugin *def; /* a definition given directly (tests, tools); NULL: the
                               * built-in called name, or the library */
    char name[64];            /* the built-in's name, or the library's as it declares itself */
    char library[1024];       /* the plug-in's path, resolved; "" for a built-in */
    double period;            /* [s]; 0: every step */
    double budget;            /* CPU time per call [s]; 0: none */
    int origin;               /* VD_CTL_FROM_* */
    int n_param;              /* values in param */
    double param[VD_CTL_MAX_PARAMS];
    unsigned long given; /* bit k: the file set param[k] (the others are defaults:
                               * for abs-pi, the abs block's values) */
    int fi, line, col;   /* where the loader read it (file index; line 0: made by the program) */
    char before[64];     /* a scenario's entry: runs just before the vehicle's controller of this
                      * name ("": after the vehicle's whole chain) */
    int bline, bcol;     /* where `before:` was written */
} vd_ctl_spec;

/* A `controllers:` list. given: the file had the key (an empty list means
 * "no controllers", not "the abs block's ABS"). */
typedef struct vd_ctl_list {
    int given;
    int n;
    vd_ctl_spec c[VD_CTL_MAX_CHAIN];
} vd_ctl_list;

typedef struct vd_aero_params {
    double drag_coefficient; /* cD [-] */
    double frontal_area;     /* [m^2] */
    double lift_front;       /* lift coefficient share at the front axle [-] */
    double lift_rear;        /* [-] */
    double air_density;      /* [kg/m^3] */
} vd_aero_params;

typedef struct vd_dimensions {
    double length;         /* overall [m] */
    double width;          /* overall, without mirrors [m] */
    double front_overhang; /* front axle to front bumper [m] */
    double rear_overhang;  /* rear axle to rear bumper [m] */
} vd_dimensions;

typedef struct vd_inertia_params {
    double roll;  /* sprung mass Ixx about its CG [kg m^2] */
    double pitch; /* Iyy [kg m^2] */
    double yaw;   /* Izz [kg m^2] */
    double xz;    /* product of inertia Ixz [kg m^2] */
} vd_inertia_params;

typedef struct vd_vehicle_params {
    char name[128];
    char description[512];
    double mass;             /* total mass incl. unsprung [kg] */
    double cg_height;        /* total-vehicle CG above ground at rest [m] */
    double wheelbase;        /* [m] */
    double cg_to_front_axle; /* horizontal, CG behind front axle [m] */
    double track_front;      /* [m] */
    double track_rear;       /* [m] */
    vd_inertia_params inertia;
    vd_dimensions dimensions;
    vd_suspension_params suspension[2]; /* YAML: suspension.front / suspension.rear */
    vd_tire_params tire[2];             /* YAML: tires.front / tires.rear */
    vd_steering_params steering;
    vd_powertrain_params powertrain;
    vd_brake_params brakes;
    vd_abs_params abs;       /* the PI-servo ABS (built-in abs-pi) when no list is given */
    vd_ctl_list controllers; /* the car's chassis controllers, in order */
    vd_aero_params aero;
} vd_vehicle_params;

/* Fill with a plausible mid-size car; the loader overlays the YAML. */
void vd_vehicle_defaults(vd_vehicle_params *p);

/* Physical consistency checks beyond single-value ranges (e.g. CG inside the
 * wheelbase, sprung mass positive; each tire model's own, e.g. TMeasy's
 * dF0 >= 2 FM / sM). Returns
 * VD_ERR_INPUT with a message naming the offending key path. */
vd_status vd_vehicle_check(const vd_vehicle_params *p, vd_error *err);

#endif
