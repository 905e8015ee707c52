/* vdtest — scenario (maneuver) definition: what is driven, on which road,
 * with which criteria. Filled by the config loader; read-only during a run.
 *
 * YAML keys equal the field names, nested as the structs nest
 * (maneuver.initial_speed, road.mu, simulation.dt, criteria.<kpi>.max). */
#ifndef VDTEST_SCENARIO_H
#define VDTEST_SCENARIO_H

#include "vdtest/status.h"
#include "vdtest/vehicle.h"

#define VD_MAX_ZONES 16
#define VD_MAX_CRITERIA 32
#define VD_MAX_SPEEDS 32

typedef enum vd_maneuver_type {
    VD_MAN_OPEN_LOOP = 0,    /* "open-loop": steering/throttle/brake tables */
    VD_MAN_ACCELERATION = 1, /* "acceleration": full throttle from standstill */
    VD_MAN_BRAKING = 2,      /* "braking": straight-line full braking */
    VD_MAN_STEP_STEER = 3,   /* "step-steer": ISO 7401 */
    VD_MAN_STEADY_CIRCLE = 4, /* "steady-circle": ISO 4138 constant radius */
    VD_MAN_SLALOM = 5,        /* "slalom": cones on the centre line, CG on a sine */
    VD_MAN_ISO3888_1 = 6,     /* "iso3888-1": double lane change */
    VD_MAN_ISO3888_2 = 7,     /* "iso3888-2": obstacle avoidance */
    VD_MAN_SINE_DWELL = 8,    /* "sine-with-dwell": FMVSS 126 */
    VD_MAN_BRAKING_TURN = 9,  /* "braking-in-turn": ISO 7975 */
    VD_MAN_PATH = 10          /* "path": follow the road centre line (+ offset table) */
} vd_maneuver_type;

#define VD_MAX_CONES 128

/* A cone in the road's track system. */
typedef struct vd_cone {
    double s; /* station [m] */
    double r; /* offset, + left [m] */
} vd_cone;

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
    vd_driver_mode mode;  /* YAML: driver.mode: open-loop | vedyna */
    double omega_lat;     /* lateral error dynamics natural frequency [rad/s] */
    double zeta_lat;      /* lateral damping ratio [-] */
    double omega_lon;     /* longitudinal (station) error dynamics [rad/s] */
    double zeta_lon;      /* [-] */
    double yaw_damping;   /* yaw-rate feedback that damps the zero dynamics [1/s] */
    double max_stw_angle; /* steering-wheel angle limit [rad] */
    double max_stw_rate;  /* steering-wheel rate limit [rad/s] */
    double max_pedal_rate; /* throttle/brake pedal rate limit [1/s] */
    double delay;         /* reaction/transport delay of the commands [s] */
    double sample_time;   /* the control law's sample period [s] (0: every step) */
    int online_speed;     /* 1: speed set point from path curvature and mu */
    double ay_fraction;   /* online speed: use this fraction of mu*g [-] */
    vd_throttle_mode throttle_mode;
} vd_driver_params;

#define VD_MAX_SEGMENTS 64
#define VD_MAX_BUMPS 16

/* Friction zone: station range along the centre line, left (offset r > 0)
 * and right (r < 0) side separately. */
typedef struct vd_friction_zone {
    double from;     /* station [m] */
    double to;       /* station [m] */
    double mu_left;  /* [-] */
    double mu_right; /* [-] */
} vd_friction_zone;

/* Centre-line segment: curvature linear in arc length from curvature_start
 * to curvature_end (line: both 0; arc: both equal; clothoid: different).
 * Curvature + = turning left. */
typedef enum vd_segment_type { VD_SEG_LINE = 0, VD_SEG_ARC = 1, VD_SEG_CLOTHOID = 2 } vd_segment_type;
typedef struct vd_road_segment {
    vd_segment_type type; /* YAML: type: line | arc | clothoid */
    double length;          /* [m] > 0 */
    double curvature_start; /* [1/m]; arc: "curvature" or "radius" (signed) */
    double curvature_end;   /* [1/m] */
} vd_road_segment;

/* A bump (height > 0) or dip (< 0): raised-cosine in station and offset,
 * centred at (station, offset), full length/width at the base. */
typedef struct vd_bump {
    double station; /* [m] */
    double offset;  /* [m] */
    double length;  /* along the road [m] */
    double width;   /* across [m] */
    double height;  /* [m] */
} vd_bump;

typedef struct vd_road_params {
    double mu; /* friction everywhere outside zones [-] */
    int n_zones;
    vd_friction_zone zones[VD_MAX_ZONES]; /* YAML: road.friction_zones (list) */
    /* centre line: starts at (x0, y0) heading `heading` (rad, from +X,
     * counter-clockwise); after the last segment (or with none) it goes on
     * straight. YAML: road.start: {x, y, heading}, road.centerline: [...] */
    double x0, y0, heading;
    int n_segments;
    vd_road_segment segments[VD_MAX_SEGMENTS];
    double half_width; /* paved half width: beyond it the car is off the road [m] */
    double grade;      /* longitudinal slope dz/ds [-] (+ uphill) */
    double crossfall;  /* transverse slope dz/dr [-] (+ left side higher: a left-hand banked curve) */
    int n_bumps;
    vd_bump bumps[VD_MAX_BUMPS];
    /* 1: the centre line is a closed course (a lap): it must end where it
     * starts with the same heading (checked at load, 1 mm / 1e-6 rad), there
     * are no straight continuations, and stations wrap modulo the lap
     * length. YAML: road.closed: true */
    int closed;
} vd_road_params;

typedef struct vd_maneuver_params {
    vd_maneuver_type type;
    double initial_speed; /* [m/s]; 0 starts at rest */
    int abs;              /* -1 = as the vehicle file says, 0 off, 1 on */

    /* braking */
    double brake_start; /* time the pedal starts to move [s] */
    double brake_pedal; /* pedal fraction held [-] */
    double brake_ramp;  /* pedal application time 0 -> brake_pedal [s] */

    /* acceleration */
    double throttle; /* pedal fraction [-] */

    /* step steer */
    double steer_start;     /* [s] */
    double steer_amplitude; /* steering-wheel angle [rad] */
    double steer_ramp;      /* [s] */

    /* steady circle */
    double radius;          /* [m] */
    int n_speeds;
    double speeds[VD_MAX_SPEEDS]; /* [m/s] */
    double hold_time;             /* settle + measure per speed point [s] */

    /* open-loop tables, time [s] -> value (steering-wheel angle [rad],
     * throttle [-], brake pedal [-]); n = 0 means "not given" */
    vd_curve steering;
    vd_curve throttle_table;
    vd_curve brake_table;

    /* closed-loop course: where the test section starts on the road */
    double start_station; /* station of the first cone / gate [m] */
    /* slalom */
    double cone_spacing; /* [m] */
    int n_slalom_cones;  /* YAML: cones_count */
    double amplitude;    /* CG set-point amplitude at the cones [m] */
    /* ISO 3888: lane offset of the avoidance lane [m] */
    double lane_offset;
    /* cones listed explicitly (replace the generated ones) */
    int n_cones;
    vd_cone cones[VD_MAX_CONES];
    double cone_radius; /* [m] */
    /* path: set-point offset vs station (n = 0: the centre line) */
    vd_curve path_offset;
    /* sine with dwell */
    double sine_frequency;  /* [Hz] */
    double dwell;           /* [s] */
    double sine_scale;      /* amplitude = sine_scale x the 0.3 g steering angle [-] */
    double sis_rate;        /* slowly increasing steer rate [rad/s] */
    /* braking in turn */
    double brake_decel;     /* target deceleration of the brake step [m/s^2] */
} vd_maneuver_params;

typedef struct vd_external_params {
    double force[3];  /* at the CG, vehicle (body) axes [N] */
    double moment[3]; /* about the CG, body axes [N m] */
    double start;     /* [s] */
    double end;       /* [s] */
} vd_external_params;

typedef enum vd_format { VD_FMT_CSV_GZ = 0, VD_FMT_CSV = 1 } vd_format;

#define VD_MAX_SIGNALS 128

typedef struct vd_sim_params {
    double dt;          /* integration step [s], 0.1e-3 .. 2e-3 */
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
    double max_sideslip; /* spin-out bound on body sideslip [rad] */
    double max_roll;     /* rollover bound on the roll angle [rad] */
    vd_driver_params driver;
} vd_scenario;

void vd_scenario_defaults(vd_scenario *s);

#endif
