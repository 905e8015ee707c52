/* vdtest — config: the schema (one key table per struct) and the binder.
 *
 * YAML key = struct field name, nested as the structs nest, except where a
 * table says otherwise (suspension.front -> suspension[0], tires.rear ->
 * tire[1], gearbox.ratios -> ratios[] + n_gears). Each numeric key has a
 * dimension (units accepted) and a range; the binder reports every problem
 * with the key path and the position, and keeps going. */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "cfg.h"
#include "vdtest/config.h"
#include "vdtest/util.h"
#include "vdtest/road.h"
#include "vdtest/sim.h"
#include "vdtest/tire.h"
#include "vdtest/maneuver.h"


/* ---- key macros -------------------------------------------------------------- */
#define FSIZE(S, F) sizeof(((S *)0)->F)
/* Keys of the loader's own tables, each with its line of documentation. */
/* clang-format off */
#define DNUM(S, F, D, R, DOC)                                                                  \
    {.name = #F, .kind = K_NUM, .dim = D, .off = offsetof(S, F), .range = R, .doc = DOC}
#define DNUMQ(S, F, D, R, DOC)                                                                 \
    {.name = #F, .kind = K_NUM, .dim = D, .off = offsetof(S, F), .range = R, .required = 1,   \
     .doc = DOC}
#define DSTR(S, F, REQ, DOC)                                                                   \
    {.name = #F, .kind = K_STR, .off = offsetof(S, F), .size = FSIZE(S, F), .required = REQ,  \
     .doc = DOC}
#define DMAP(NAME, OFF, T, DOC) {.name = NAME, .kind = K_MAP, .off = (OFF), .sub = &(T), .doc = DOC}
#define DCURVE(S, F, XD, XR, YD, YR, MIN, DOC)                                                 \
    {.name = #F, .kind = K_CURVE, .dim = XD, .off = offsetof(S, F), .range = XR, .ydim = YD,  \
     .yrange = YR, .min_n = MIN, .max_n = VD_MAX_CURVE, .doc = DOC}
#define TABLE(ARR) {ARR, (int)(sizeof ARR / sizeof ARR[0])}
/* clang-format on */

#define ANGLE_2PI VD_R_CC(-2 * VD_PI, 2 * VD_PI)
#define SW_ANGLE VD_R_CC(-4 * VD_PI, 4 * VD_PI) /* steering-wheel angle: +-720 deg */
#define FRACTION VD_R_CC(0, 1)
#define SPEED_MAX VD_R_CC(0, 120)     /* 432 km/h */
#define ENGINE_SPEED VD_R_OC(0, 2000) /* 19099 rpm */
#define TIME_T VD_R_CC(0, 1e5)
#define INERTIA_R VD_R_OC(0, 1e7)

/* ---- vehicle tables ---------------------------------------------------------- */
typedef vd_tire_params TP;
/* The keys every tire model takes; the model's own (tires.AXLE.model picks
 * it, default tmeasy) come from its definition (include/vdtest/tire.h). */
/* tires.AXLE.tir: read by the binder before the map's other keys
 * (bind.c, bind_tir); bound here as a key so that paths and docs know it. */
static void bind_tir_key(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                         const char *path)
{
    (void)b, (void)k, (void)n, (void)base, (void)path;
}
static const cfg_key tire_common_keys[] = {
    {.name = "tir",
     .kind = K_CUSTOM,
     .fn = bind_tir_key,
     .doc = "a .tir property file (MF 5.2 / PAC2002, 6.1, 6.2), relative to this file: "
            "model mf with the file's coefficients; the keys beside it override them"},
    /* road-vehicle wheels: scooter ~0.2 m to agricultural ~1 m; below 0.1 m
     * the spin and slip equations of a tire stop meaning anything */
    VD_KEY_NUM_(TP, radius, VD_DIM_LENGTH, VD_R_CC(0.1, 2), "unloaded radius"),
    VD_KEY_NUM_(TP, width, VD_DIM_LENGTH, VD_R_OC(0, 1),
                "section width (footprint: the track must exceed two)"),
    VD_KEY_NUM_(TP, cz, VD_DIM_STIFFNESS, VD_R_OC(0, 1e8), "radial stiffness"),
    VD_KEY_NUM_(TP, dz, VD_DIM_DAMPING, VD_R_CC(0, 1e6), "radial damping"),
    VD_KEY_NUM_(TP, cx, VD_DIM_STIFFNESS, VD_R_OC(0, 1e8),
                "longitudinal tread (deflection) stiffness"),
    VD_KEY_NUM_(TP, dx, VD_DIM_DAMPING, VD_R_CC(0, 1e6), "longitudinal tread damping"),
    VD_KEY_NUM_(TP, cy, VD_DIM_STIFFNESS, VD_R_OC(0, 1e8), "lateral tread (deflection) stiffness"),
    VD_KEY_NUM_(TP, dy, VD_DIM_DAMPING, VD_R_CC(0, 1e6), "lateral tread damping"),
    VD_KEY_NUM_(TP, rolling_resistance, VD_DIM_NONE, VD_R_CC(0, 0.1),
                "rolling-resistance coefficient (force per load)"),
    VD_KEY_NUM_(TP, v_n, VD_DIM_SPEED, VD_R_OC(0, 10),
                "slip regularisation speed (slips are taken against rD |Omega| + v_n)"),
};
static const cfg_table t_tire_common = TABLE(tire_common_keys);
static const vd_key_select tire_select = {
    .key = "model",
    .reg = &vd_tire_registry,
    .default_name = VD_TIRE_DEFAULT_MODEL,
    .common = &t_tire_common,
    .sel_off = offsetof(vd_tire_params, model),
    .def_off = offsetof(vd_tire_params, mp),
    .def_room = VD_TIRE_MODEL_BYTES,
};

static const cfg_key tire_axle_keys[] = {
    {.name = "front",
     .kind = VD_KEY_SELECT,
     .off = 0,
     .select = &tire_select,
     .doc = "the front axle's tires"},
    {.name = "rear",
     .kind = VD_KEY_SELECT,
     .off = sizeof(vd_tire_params),
     .select = &tire_select,
     .doc = "the rear axle's tires"},
};
static const cfg_table t_tire_axles = TABLE(tire_axle_keys);

typedef vd_suspension_params SP;
static const cfg_key susp_keys[] = {
    DNUM(SP, spring_rate, VD_DIM_STIFFNESS, VD_R_CC(0, 1e7),
         "spring rate at the wheel (wheel rate); the preload holds the car at its design ride height"),
    DNUM(SP, damper_bump, VD_DIM_DAMPING, VD_R_CC(0, 1e6), "damping in compression, at the wheel"),
    DNUM(SP, damper_rebound, VD_DIM_DAMPING, VD_R_CC(0, 1e6),
         "damping in extension, at the wheel"),
    DNUM(SP, bump_stop_gap, VD_DIM_LENGTH, VD_R_CC(0, 1),
         "compression travel before the bump stop engages"),
    DNUM(SP, bump_stop_rate, VD_DIM_STIFFNESS, VD_R_CC(0, 1e8), "bump-stop stiffness"),
    DNUM(SP, rebound_stop_gap, VD_DIM_LENGTH, VD_R_CC(0, 1),
         "extension travel before the rebound stop engages"),
    DNUM(SP, rebound_stop_rate, VD_DIM_STIFFNESS, VD_R_CC(0, 1e8), "rebound-stop stiffness"),
    DNUM(SP, anti_roll_bar, VD_DIM_ROTSTIFF, VD_R_CC(0, 1e7),
         "roll stiffness of the axle's anti-roll bar"),
    DNUM(SP, roll_center_height, VD_DIM_LENGTH, VD_R_CC(-1, 2),
         "kinematic roll centre above the ground (the carriers move along a direction that puts it there)"),
    DNUM(SP, unsprung_mass, VD_DIM_MASS, VD_R_OC(0, 1000),
         "per wheel: carrier, wheel, tire and brake"),
    DNUM(SP, wheel_inertia, VD_DIM_INERTIA, VD_R_OC(0, 100),
         "spin inertia per wheel, brake disc and the drivetrain's share included"),
    /* kinematics and compliance (docs/model.md#kinematics-and-compliance) */
    DCURVE(SP, camber, VD_DIM_LENGTH, VD_R_CC(-0.5, 0.5), VD_DIM_ANGLE, VD_R_CC(-0.35, 0.35), 2,
           "K&C: camber against the body (+ top outward, ISO 8855) vs wheel travel (+ bump), "
           "[[travel, camber], ...]; the right wheel mirrored"),
    DCURVE(SP, toe, VD_DIM_LENGTH, VD_R_CC(-0.5, 0.5), VD_DIM_ANGLE, VD_R_CC(-0.175, 0.175), 2,
           "K&C: toe-in (+ front of the wheel inward) vs wheel travel (+ bump), [[travel, toe], "
           "...]: static toe and bump steer"),
    DCURVE(SP, roll_center_shift, VD_DIM_LENGTH, VD_R_CC(-0.5, 0.5), VD_DIM_LENGTH,
           VD_R_CC(-1, 1), 2,
           "K&C: change of the kinematic roll-centre height (+ up) vs wheel travel (+ bump), "
           "[[travel, shift], ...], added to roll_center_height: the carrier's path curves"),
    DNUM(SP, roll_steer, VD_DIM_NONE, VD_R_CC(-1, 1),
         "K&C: road-wheel angle (+ left) per suspension roll angle (+ right side down), rad/rad "
         "(= deg/deg); added to the toe table as a bump steer 2 roll_steer / track"),
    DNUM(SP, wheel_path_angle, VD_DIM_ANGLE, VD_R_CC(-0.5, 0.5),
         "K&C: side-view inclination of the wheel's path (+ forward in bump): anti-dive at the "
         "front, anti-lift and anti-squat (negative) at the rear"),
    DNUM(SP, lateral_compliance_steer, VD_DIM_ANGLE_PER_FORCE, VD_R_CC(-1e-4, 1e-4),
         "K&C: steer per lateral tire force of the wheel, + the wheel steers with the force "
         "(front understeer: negative)"),
    DNUM(SP, lateral_compliance_camber, VD_DIM_ANGLE_PER_FORCE, VD_R_CC(-1e-4, 1e-4),
         "K&C: camber (+ top outward) per lateral tire force toward the car's centre"),
    DNUM(SP, aligning_compliance_steer, VD_DIM_ANGLE_PER_TORQUE, VD_R_CC(-1e-3, 1e-3),
         "K&C: steer per aligning torque of the wheel, + the wheel steers with the torque"),
};
static const cfg_table t_susp = TABLE(susp_keys);

static const cfg_key susp_axle_keys[] = {
    DMAP("front", 0, t_susp, "the front axle's suspension"),
    DMAP("rear", sizeof(vd_suspension_params), t_susp, "the rear axle's suspension"),
};
static const cfg_table t_susp_axles = TABLE(susp_axle_keys);

typedef vd_steering_params STP;
static const cfg_key steering_keys[] = {
    DNUM(STP, ratio, VD_DIM_NONE, VD_R_OC(0, 100),
         "steering-wheel angle over the mean road-wheel angle"),
    DNUM(STP, ackermann, VD_DIM_NONE, FRACTION,
         "Ackermann share of the front wheels' toe-out in a turn: 0 parallel, 1 full Ackermann"),
    DNUM(STP, max_wheel_angle, VD_DIM_ANGLE, VD_R_OC(0, VD_PI / 2),
         "stop on the mean road-wheel angle"),
    DNUM(STP, column_stiffness, VD_DIM_ROTSTIFF, VD_R_OC(0, 1e7),
         "torsion bar and power assist of the column, at the steering wheel (the aligning moments wind it up)"),
    DNUM(STP, caster_trail, VD_DIM_LENGTH, VD_R_CC(-0.2, 0.2),
         "mechanical trail: the side force's lever about the kingpin"),
    DNUM(STP, time_constant, VD_DIM_TIME, VD_R_CC(0, 1),
         "first-order lag of the rack behind the steering wheel"),
};
static const cfg_table t_steering = TABLE(steering_keys);

typedef vd_engine_params EP;
static const cfg_key engine_keys[] = {
    DCURVE(EP, full_load, VD_DIM_ANGVEL, VD_R_CC(0, 2000), VD_DIM_TORQUE, VD_R_CC(0, 1e5), 2,
           "full-load torque against engine speed, [[speed, torque], ...]"),
    DCURVE(EP, drag, VD_DIM_ANGVEL, VD_R_CC(0, 2000), VD_DIM_TORQUE, VD_R_CC(-1e5, 0), 2,
           "closed-throttle (friction) torque against engine speed, <= 0"),
    DNUM(EP, idle_speed, VD_DIM_ANGVEL, ENGINE_SPEED, "idle speed, held by an idle governor"),
    DNUM(EP, max_speed, VD_DIM_ANGVEL, ENGINE_SPEED, "rev limiter: the fuel is cut above it"),
    DNUM(EP, inertia, VD_DIM_INERTIA, VD_R_OC(0, 100), "crankshaft, flywheel and converter pump"),
};
static const cfg_table t_engine = TABLE(engine_keys);

typedef vd_converter_params CP;
static const cfg_key converter_keys[] = {
    DCURVE(
        CP, k_factor, VD_DIM_NONE, VD_R_CC(0, 100), VD_DIM_NONE, VD_R_OC(0, 1e5), 2,
        "capacity factor K against the speed ratio turbine/pump: pump torque = (pump speed / K)^2"),
    DCURVE(CP, torque_ratio, VD_DIM_NONE, VD_R_CC(0, 100), VD_DIM_NONE, VD_R_OC(0, 10), 2,
           "turbine over pump torque against the speed ratio"),
    DNUM(CP, turbine_inertia, VD_DIM_INERTIA, VD_R_OC(0, 100),
         "turbine and gearbox input (they turn with the driven wheels)"),
};
static const cfg_table t_converter = TABLE(converter_keys);

typedef vd_gearbox_params GP;
static const cfg_key gearbox_keys[] = {
    {.name = "ratios",
     .kind = K_NUMLIST,
     .dim = VD_DIM_NONE,
     .off = offsetof(GP, ratios),
     .range = VD_R_OC(0, 100),
     .count_off = offsetof(GP, n_gears),
     .min_n = 1,
     .max_n = VD_MAX_GEARS,
     .doc = "forward gear ratios, first gear first"},
    /* cars 2.5-5, trucks up to ~7, with hub reduction ~12 */
    DNUM(GP, final_drive, VD_DIM_NONE, VD_R_CC(1, 20), "final drive ratio"),
    DNUM(GP, efficiency, VD_DIM_NONE, VD_R_OC(0, 1), "gearbox and final drive together"),
    DNUM(GP, upshift_speed_full, VD_DIM_ANGVEL, ENGINE_SPEED,
         "upshift at this turbine speed at full throttle"),
    DNUM(GP, upshift_speed_light, VD_DIM_ANGVEL, ENGINE_SPEED,
         "upshift at this turbine speed at zero throttle (interpolated with the throttle)"),
    DNUM(GP, downshift_speed, VD_DIM_ANGVEL, ENGINE_SPEED,
         "downshift below this turbine speed (earlier at more throttle: kickdown)"),
    DNUM(GP, shift_time, VD_DIM_TIME, VD_R_CC(0, 10),
         "least time between two shifts (a shift itself is instantaneous; the converter absorbs it)"),
};
static const cfg_table t_gearbox = TABLE(gearbox_keys);

static void set_layout(void *f, int v)
{
    *(vd_layout *)f = (vd_layout)v;
}
static const char *const layout_names[] = {"fwd", "rwd", "awd", NULL};
static const int layout_values[] = {VD_FWD, VD_RWD, VD_AWD};

typedef vd_powertrain_params PP;
static const cfg_key powertrain_keys[] = {
    {.name = "layout",
     .kind = K_ENUM,
     .off = offsetof(PP, layout),
     .enum_names = layout_names,
     .enum_values = layout_values,
     .enum_set = set_layout,
     .doc = "driven axles: fwd, rwd or awd (open differentials; a fixed split for awd)"},
    DNUM(PP, front_share, VD_DIM_NONE, FRACTION,
         "awd: share of the drive torque on the front axle"),
    DMAP("engine", offsetof(PP, engine), t_engine, "the engine"),
    DMAP("converter", offsetof(PP, converter), t_converter, "the torque converter"),
    DMAP("gearbox", offsetof(PP, gearbox), t_gearbox, "the automatic gearbox and final drive"),
};
static const cfg_table t_powertrain = TABLE(powertrain_keys);

typedef vd_brake_params BP;
static const cfg_key brake_keys[] = {
    DNUM(BP, max_pressure, VD_DIM_PRESSURE, VD_R_OC(0, 1e8),
         "master-cylinder pressure at full pedal"),
    DNUM(BP, max_torque, VD_DIM_TORQUE, VD_R_OC(0, 1e6),
         "brake torque of all four wheels together at max_pressure"),
    DNUM(BP, front_share, VD_DIM_NONE, FRACTION, "share of max_torque on the front axle"),
    DNUM(BP, time_constant, VD_DIM_TIME, VD_R_CC(0, 10),
         "first-order lag of the wheel pressures behind the master cylinder"),
    DNUM(BP, build_rate, VD_DIM_PRESSURE_RATE, VD_R_OC(0, 1e9),
         "hydraulic unit: the fastest rise of a wheel's pressure while a controller builds "
         "(mode BUILD; docs/control.md)"),
    DNUM(BP, dump_rate, VD_DIM_PRESSURE_RATE, VD_R_OC(0, 1e9),
         "hydraulic unit: the fall of a wheel's pressure while a controller dumps (mode DUMP)"),
};
static const cfg_table t_brakes = TABLE(brake_keys);

typedef vd_abs_params AP;
static const cfg_key abs_keys[] = {
    {.name = "enabled",
     .kind = K_BOOL,
     .off = offsetof(AP, enabled),
     .doc = "ABS fitted and on (a scenario's maneuver.abs overrides it)"},
    DNUM(AP, target_slip, VD_DIM_NONE, VD_R_OO(0, 1), "braking slip the controller holds"),
    DNUM(AP, kp, VD_DIM_NONE, VD_R_CC(0, 1e6),
         "proportional gain: share of the pedal pressure taken away per unit slip error"),
    DNUM(AP, ki, VD_DIM_FREQ, VD_R_CC(0, 1e6), "integral gain"),
    DNUM(AP, min_speed, VD_DIM_SPEED, SPEED_MAX, "the controller is off below this vehicle speed"),
    DNUM(AP, yaw_moment_rate, VD_DIM_PRESSURE_RATE, VD_R_CC(0, 1e9),
         "yaw-moment build-up delay: the front wheels' pressure difference grows at most this fast after the pedal is applied (0: individual control)"),
};
static const cfg_table t_abs = TABLE(abs_keys);

typedef vd_aero_params AEP;
static const cfg_key aero_keys[] = {
    DNUM(AEP, drag_coefficient, VD_DIM_NONE, VD_R_CC(0, 5), "drag coefficient cD"),
    DNUM(AEP, frontal_area, VD_DIM_AREA, VD_R_CC(0, 100), "frontal area"),
    DNUM(AEP, lift_front, VD_DIM_NONE, VD_R_CC(-10, 10),
         "lift coefficient share at the front axle"),
    DNUM(AEP, lift_rear, VD_DIM_NONE, VD_R_CC(-10, 10), "lift coefficient share at the rear axle"),
    DNUM(AEP, air_density, VD_DIM_DENSITY, VD_R_OC(0, 10), "air density"),
};
static const cfg_table t_aero = TABLE(aero_keys);

typedef vd_dimensions DP;
static const cfg_key dims_keys[] = {
    DNUM(DP, length, VD_DIM_LENGTH, VD_R_OC(0, 50), "overall length"),
    DNUM(DP, width, VD_DIM_LENGTH, VD_R_OC(0, 10),
         "overall width without mirrors (the footprint for cone hits; ISO 3888 lane widths)"),
    DNUM(DP, front_overhang, VD_DIM_LENGTH, VD_R_CC(0, 10), "front axle to front bumper"),
    DNUM(DP, rear_overhang, VD_DIM_LENGTH, VD_R_CC(0, 10), "rear axle to rear bumper"),
};
static const cfg_table t_dims = TABLE(dims_keys);

typedef vd_inertia_params IP;
static const cfg_key inertia_keys[] = {
    DNUM(IP, roll, VD_DIM_INERTIA, INERTIA_R, "sprung-mass roll inertia Ixx about its CG"),
    DNUM(IP, pitch, VD_DIM_INERTIA, INERTIA_R, "sprung-mass pitch inertia Iyy about its CG"),
    DNUM(IP, yaw, VD_DIM_INERTIA, INERTIA_R, "sprung-mass yaw inertia Izz about its CG"),
    DNUM(IP, xz, VD_DIM_INERTIA, VD_R_CC(-1e7, 1e7), "sprung-mass product of inertia Ixz"),
};
static const cfg_table t_inertia = TABLE(inertia_keys);

typedef vd_vehicle_params VP;
static const cfg_key vehicle_keys[] = {
    DSTR(VP, name, 1, "the vehicle's name (reports, summaries)"),
    DSTR(VP, description, 0, "one line for people"),
    DNUMQ(VP, mass, VD_DIM_MASS, VD_R_OC(0, 1e5), "total mass, the unsprung masses included"),
    DNUMQ(VP, cg_height, VD_DIM_LENGTH, VD_R_OC(0, 5),
          "total-vehicle CG above the ground at rest"),
    DNUMQ(VP, wheelbase, VD_DIM_LENGTH, VD_R_OC(0.5, 20), "wheelbase"),
    DNUMQ(VP, cg_to_front_axle, VD_DIM_LENGTH, VD_R_OC(0, 20),
          "horizontal distance of the CG behind the front axle"),
    DNUMQ(VP, track_front, VD_DIM_LENGTH, VD_R_OC(0, 5), "front track width"),
    DNUMQ(VP, track_rear, VD_DIM_LENGTH, VD_R_OC(0, 5), "rear track width"),
    DMAP("inertia", offsetof(VP, inertia), t_inertia, "the sprung mass's inertia tensor"),
    DMAP("dimensions", offsetof(VP, dimensions), t_dims, "the body's outline"),
    DMAP("suspension", offsetof(VP, suspension), t_susp_axles, "per axle: front, rear"),
    DMAP("tires", offsetof(VP, tire), t_tire_axles, "per axle: front, rear"),
    DMAP("steering", offsetof(VP, steering), t_steering, "steering column, rack and geometry"),
    DMAP("powertrain", offsetof(VP, powertrain), t_powertrain,
         "engine, converter, gearbox, differentials"),
    DMAP("brakes", offsetof(VP, brakes), t_brakes, "brake system"),
    DMAP("abs", offsetof(VP, abs), t_abs,
         "the PI-servo ABS (built-in abs-pi) of a vehicle without a controllers list"),
    {.name = "controllers",
     .kind = K_CUSTOM,
     .off = offsetof(VP, controllers),
     .fn = cfg_bind_vehicle_ctls,
     .doc = "the car's chassis controllers in order: {builtin: NAME | library: PATH, period, "
            "budget, params} (docs/control.md)"},
    DMAP("aero", offsetof(VP, aero), t_aero, "aerodynamics"),
};
const cfg_table cfg_vehicle_table = TABLE(vehicle_keys);

/* ---- scenario: custom keys ------------------------------------------------------- */
static void bind_vehicle_path(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                              const char *path)
{
    (void)k;
    vd_scenario *sc = base;
    const char *s = cfg_get_text(b, n, path, sizeof sc->vehicle_path);
    if (!s)
        return;
    if (cfg_scalar_is_null(n) || s[0] == '\0') {
        cfg_bind_error(b, n, "%s: expected the path of a vehicle file, found no value", path);
        return;
    }
    /* relative to the file that wrote it (a base: file may be elsewhere) */
    const char *from = n->fi >= 0 && n->fi < b->errs->nfiles ? b->errs->files[n->fi].name
                       : b->scenario_path                    ? b->scenario_path
                                                             : "";
    if (cfg_path_resolve(from, s, n->ov >= 0, sc->vehicle_path, sizeof sc->vehicle_path) != 0) {
        cfg_bind_error(b, n, "%s: path too long", path);
        sc->vehicle_path[0] = '\0';
        return;
    }
    b->vehicle_node = n;
}

/* A road friction value: a number in (0, 3] or a surface preset. */
static const struct {
    const char *name;
    double mu;
} mu_presets[] = {
    {"dry", 1.0},  /* dry asphalt: the tire characteristics' own (mu_nom) */
    {"wet", 0.7},  /* wet asphalt */
    {"snow", 0.3}, /* packed snow */
    {"icy", 0.1},  /* wet ice */
};

static void bind_mu(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    double *out = (double *)((char *)base + k->off);
    if (n->kind == CFG_SCALAR && !cfg_scalar_is_null(n)) {
        for (size_t i = 0; i < sizeof mu_presets / sizeof mu_presets[0]; i++)
            if (strlen(mu_presets[i].name) == n->len &&
                memcmp(mu_presets[i].name, n->text, n->len) == 0) {
                *out = mu_presets[i].mu;
                return;
            }
    }
    if (n->kind == CFG_SCALAR && n->len > 0 &&
        ((n->text[0] >= 'a' && n->text[0] <= 'z') || (n->text[0] >= 'A' && n->text[0] <= 'Z')) &&
        !(n->len >= 3 && (memcmp(n->text, "nan", 3) == 0 || memcmp(n->text, "inf", 3) == 0))) {
        cfg_bind_error(b, n,
                       "%s: unknown surface '%.*s' (a friction value in (0, 3] or one of "
                       "dry, wet, snow, icy)",
                       path, (int)(n->len < 40 ? n->len : 40), n->text);
        return;
    }
    const cfg_range r = {0, 3, 1, 1, 1, 0};
    double v;
    if (cfg_get_number(b, n, VD_DIM_NONE, &r, path, path, 0, &v) != 0)
        return;
    *out = v;
}
/* clang-format off */
#define DMU(S, F, DOC)                                                                         \
    {.name = #F, .kind = K_CUSTOM, .off = offsetof(S, F), .fn = bind_mu, .doc = DOC}
/* clang-format on */

/* Friction zone as written: mu sets both sides. */
typedef struct zone_in {
    double from, to, mu_left, mu_right, mu;
} zone_in;

static const cfg_key zone_keys[] = {
    DNUMQ(zone_in, from, VD_DIM_LENGTH, VD_R_CC(-1e6, 1e6), "station where the zone begins"),
    DNUMQ(zone_in, to, VD_DIM_LENGTH, VD_R_CC(-1e6, 1e6), "station where it ends"),
    DMU(zone_in, mu_left, "friction left of the centre line"),
    DMU(zone_in, mu_right, "friction right of the centre line"),
    DMU(zone_in, mu, "friction on both sides"),
};
static const cfg_table t_zone = TABLE(zone_keys);

static void bind_zones(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    (void)k;
    vd_road_params *r = base;
    if (cfg_expect_seq(b, n, path, "of zones {from, to, mu} or {from, to, mu_left, mu_right}") !=
        0)
        return;
    if (n->n > VD_MAX_ZONES) {
        cfg_bind_error(b, n, "%s: too many zones (%d; at most %d)", path, n->n, VD_MAX_ZONES);
        return;
    }
    vd_friction_zone z[VD_MAX_ZONES];
    int valid[VD_MAX_ZONES] = {0};
    int bad = 0;
    for (int i = 0; i < n->n; i++) {
        cfg_node *zn = n->e[i].val;
        char zp[300];
        zone_in in = {NAN, NAN, NAN, NAN, NAN};
        if (cfg_bind_item(b, &t_zone, n, i, &in, path, zp, sizeof zp) != 0) {
            bad = 1;
            continue;
        }
        const cfg_entry *emu = cfg_map_find(zn, "mu");
        const cfg_entry *el = cfg_map_find(zn, "mu_left");
        const cfg_entry *er = cfg_map_find(zn, "mu_right");
        if (emu && (el || er)) {
            cfg_bind_error(b, emu->key,
                           "%s: give either mu (both sides) or mu_left and mu_right, not both",
                           zp);
            bad = 1;
            continue;
        }
        if (!emu && !(el && er)) {
            cfg_bind_error(b, zn, "%s: missing %s (or give mu for both sides)", zp,
                           el   ? "mu_right"
                           : er ? "mu_left"
                                : "mu");
            bad = 1;
            continue;
        }
        z[i].from = in.from;
        z[i].to = in.to;
        z[i].mu_left = emu ? in.mu : in.mu_left;
        z[i].mu_right = emu ? in.mu : in.mu_right;
        if (!(in.to > in.from)) {
            const cfg_entry *eto = cfg_map_find(zn, "to");
            cfg_bind_error(b, eto ? eto->val : zn,
                           "%s.to: must be greater than from (got from %.6g m, to %.6g m)", zp,
                           in.from, in.to);
            bad = 1;
            continue;
        }
        valid[i] = 1;
        for (int j = 0; j < i; j++)
            if (valid[j] && z[i].from < z[j].to && z[j].from < z[i].to) {
                cfg_bind_error(b, zn, "%s: overlaps %s[%d] (%.6g..%.6g m)", zp, path, j,
                               z[j].from, z[j].to);
                bad = 1;
                break;
            }
    }
    if (bad)
        return;
    r->n_zones = n->n;
    memcpy(r->zones, z, (size_t)n->n * sizeof z[0]);
}

/* A curvature [1/m]: a plain number (the loader has no unit for 1/m, so a
 * suffix, "%" included, is refused rather than misread). */
static void bind_curvature(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                           const char *path)
{
    static const cfg_range kr = VD_R_CC(-1, 1);
    if (n->kind == CFG_SCALAR && !n->quoted && !memchr(n->text, '\0', n->len)) {
        cfg_uparse u;
        cfg_ures res = cfg_units_parse(n->text, VD_DIM_NONE, &u);
        if ((res == CFG_U_OK || res == CFG_U_UNKNOWN_UNIT || res == CFG_U_WRONG_DIM) &&
            u.has_unit) {
            cfg_bind_error(b, n,
                           "%s: expected a plain number in 1/m (a curvature takes no unit), "
                           "found '%.40s'",
                           path, n->text);
            return;
        }
    }
    double v;
    if (cfg_get_number(b, n, VD_DIM_NONE, &kr, path, k->name, 0, &v) == 0)
        *(double *)((char *)base + k->off) = v;
}

/* road.centerline: a segment as written (arc: curvature or radius). */
typedef struct seg_in {
    int type;
    double length, curvature_start, curvature_end, curvature, radius;
} seg_in;

static void set_seg_type(void *f, int v)
{
    *(int *)f = v;
}
static const char *const seg_type_names[] = {"line", "arc", "clothoid", NULL};
static const int seg_type_values[] = {VD_SEG_LINE, VD_SEG_ARC, VD_SEG_CLOTHOID};

/* clang-format off */
#define DCURV(F, DOC)                                                                          \
    {.name = #F, .kind = K_CUSTOM, .off = offsetof(seg_in, F), .fn = bind_curvature, .doc = DOC}
/* clang-format on */
static const cfg_key seg_keys[] = {
    {.name = "type",
     .kind = K_ENUM,
     .required = 1,
     .off = offsetof(seg_in, type),
     .enum_names = seg_type_names,
     .enum_values = seg_type_values,
     .enum_set = set_seg_type,
     .doc = "line, arc or clothoid"},
    DNUMQ(seg_in, length, VD_DIM_LENGTH, VD_R_OC(0, 1e6), "arc length of the segment"),
    DCURV(curvature_start,
          "clothoid: curvature at its start, + left (default: where the previous segment ends)"),
    DCURV(curvature_end, "clothoid: curvature at its end, + left"),
    DCURV(curvature, "arc: curvature, + left (or give radius)"),
    DNUM(seg_in, radius, VD_DIM_LENGTH, VD_R_CC(-1e9, 1e9),
         "arc: radius, + left (or give curvature)"),
};
#undef DCURV
static const cfg_table t_seg = TABLE(seg_keys);

/* road.centerline: [{type: line, length}, {type: arc, length, radius | curvature},
 * {type: clothoid, length, curvature_start (default: where the previous
 * segment ends), curvature_end}, ...]; curvature + = left. */
static void bind_centerline(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                            const char *path)
{
    (void)k;
    vd_road_params *r = base;
    if (cfg_expect_seq(b, n, path, "of segments {type: line|arc|clothoid, length, ...}") != 0)
        return;
    if (n->n > VD_MAX_SEGMENTS) {
        cfg_bind_error(b, n, "%s: too many segments (%d; at most %d)", path, n->n,
                       VD_MAX_SEGMENTS);
        return;
    }
    vd_road_segment sg[VD_MAX_SEGMENTS];
    int bad = 0;
    double kprev = 0.0; /* curvature where the previous segment ends */
    for (int i = 0; i < n->n; i++) {
        cfg_node *sn = n->e[i].val;
        char sp[300];
        seg_in in = {-1, NAN, NAN, NAN, NAN, NAN};
        if (cfg_bind_item(b, &t_seg, n, i, &in, path, sp, sizeof sp) != 0) {
            bad = 1;
            continue;
        }
        const cfg_entry *eks = cfg_map_find(sn, "curvature_start");
        const cfg_entry *eke = cfg_map_find(sn, "curvature_end");
        const cfg_entry *ek = cfg_map_find(sn, "curvature");
        const cfg_entry *er = cfg_map_find(sn, "radius");
        const cfg_entry *extra;
        vd_road_segment *s = &sg[i];
        s->type = (vd_segment_type)in.type;
        s->length = in.length;
        if (in.type == VD_SEG_LINE) {
            extra = eks ? eks : eke ? eke : ek ? ek : er;
            if (extra) {
                cfg_bind_error(b, extra->key,
                               "%s.%s: a line has no curvature (use type arc or "
                               "clothoid)",
                               sp, extra->key->text);
                bad = 1;
                continue;
            }
            s->curvature_start = s->curvature_end = 0.0;
        } else if (in.type == VD_SEG_ARC) {
            extra = eks ? eks : eke;
            if (extra) {
                cfg_bind_error(b, extra->key,
                               "%s.%s: an arc takes curvature or radius "
                               "(curvature_start/curvature_end are for clothoids)",
                               sp, extra->key->text);
                bad = 1;
                continue;
            }
            if (ek && er) {
                cfg_bind_error(b, er->key, "%s: give either curvature or radius, not both", sp);
                bad = 1;
                continue;
            }
            if (!ek && !er) {
                cfg_bind_error(b, sn, "%s: an arc needs curvature or radius", sp);
                bad = 1;
                continue;
            }
            if (er && in.radius == 0.0) {
                cfg_bind_error(b, er->val,
                               "%s.radius: must not be zero (a straight segment is "
                               "type: line)",
                               sp);
                bad = 1;
                continue;
            }
            if (er && fabs(in.radius) < 1.0) {
                cfg_bind_error(b, er->val,
                               "%s.radius: must be at least 1 m either way, "
                               "|curvature| <= 1 1/m (got %.6g m)",
                               sp, in.radius);
                bad = 1;
                continue;
            }
            s->curvature_start = s->curvature_end = er ? 1.0 / in.radius : in.curvature;
        } else {
            extra = ek ? ek : er;
            if (extra) {
                cfg_bind_error(b, extra->key,
                               "%s.%s: a clothoid takes curvature_start and "
                               "curvature_end",
                               sp, extra->key->text);
                bad = 1;
                continue;
            }
            if (!eke) {
                cfg_bind_error(b, sn,
                               "%s: missing curvature_end (a clothoid goes from "
                               "curvature_start, default the previous segment's end, "
                               "to curvature_end)",
                               sp);
                bad = 1;
                continue;
            }
            s->curvature_start = eks ? in.curvature_start : kprev;
            s->curvature_end = in.curvature_end;
        }
        kprev = s->curvature_end;
    }
    if (bad)
        return;
    r->n_segments = n->n;
    memcpy(r->segments, sg, (size_t)n->n * sizeof sg[0]);
}

/* road.bumps: raised-cosine bumps (height > 0) and dips (< 0). */
typedef struct bump_in {
    double station, offset, length, width, height;
} bump_in;

static const cfg_key bump_keys[] = {
    DNUMQ(bump_in, station, VD_DIM_LENGTH, VD_R_CC(-1e6, 1e6), "station of the centre"),
    DNUM(bump_in, offset, VD_DIM_LENGTH, VD_R_CC(-1e4, 1e4), "offset of the centre, + left"),
    DNUMQ(bump_in, length, VD_DIM_LENGTH, VD_R_OC(0, 1e4), "base length along the road"),
    DNUMQ(bump_in, width, VD_DIM_LENGTH, VD_R_OC(0, 1e4), "base width across the road"),
    DNUMQ(bump_in, height, VD_DIM_LENGTH, VD_R_CC(-1, 1), "height (+ a bump, - a dip)"),
};
static const cfg_table t_bump = TABLE(bump_keys);

static void bind_bumps(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    (void)k;
    vd_road_params *r = base;
    if (cfg_expect_seq(b, n, path, "of bumps {station, offset, length, width, height}") != 0)
        return;
    if (n->n > VD_MAX_BUMPS) {
        cfg_bind_error(b, n, "%s: too many bumps (%d; at most %d)", path, n->n, VD_MAX_BUMPS);
        return;
    }
    vd_bump bu[VD_MAX_BUMPS];
    int bad = 0;
    for (int i = 0; i < n->n; i++) {
        char bp[300];
        bump_in in = {NAN, 0.0, NAN, NAN, NAN};
        if (cfg_bind_item(b, &t_bump, n, i, &in, path, bp, sizeof bp) != 0) {
            bad = 1;
            continue;
        }
        bu[i].station = in.station;
        bu[i].offset = in.offset;
        bu[i].length = in.length;
        bu[i].width = in.width;
        bu[i].height = in.height;
    }
    if (bad)
        return;
    r->n_bumps = n->n;
    memcpy(r->bumps, bu, (size_t)n->n * sizeof bu[0]);
}

/* Is the KPI name one the maneuver computes? 1, or 0 (reported with a
 * did-you-mean). */
static int known_kpi(cfg_binder *b, const cfg_node *key, const char *path,
                     const vd_maneuver_def *md)
{
    const char *kpis[VD_MAX_KPIS];
    int nk = vd_maneuver_kpi_names(md, kpis, VD_MAX_KPIS);
    const char *name = key->text;
    for (int j = 0; j < nk; j++)
        if (strcmp(kpis[j], name) == 0)
            return 1;
    /* once errors are only counted, skip the did-you-mean search */
    const char *s = b->errs->n >= CFG_MAX_STORED_ERRORS ? NULL : cfg_suggest(name, kpis, nk);
    char list[700];
    cfg_list_names(kpis, nk, list, sizeof list);
    char what[160];
    cfg_def_phrase(&vd_maneuvers, &md->kd, what, sizeof what);
    if (s)
        cfg_bind_error(b, key, "%s: unknown KPI '%.80s' for %s (did you mean '%s'?)", path, name,
                       what, s);
    else
        cfg_bind_error(b, key, "%s: unknown KPI '%.80s' for %s (it computes: %s)", path, name,
                       what, nk ? list : "no KPIs");
    return 0;
}

/* A criterion's limits {min: X, max: Y} at v (cp: its path); 0, or -1
 * (reported). */
/* A limit in the KPI's unit: a plain number is in that unit; a number with
 * a unit of the KPI's dimension is converted ("40 m", "80 km/h", "25 %"). */
static int limit_value(cfg_binder *b, cfg_node *n, const char *path, const char *label,
                       const char *kpi, double *out)
{
    vd_dim dim;
    double si_per_unit;
    vd_kpi_unit(kpi, &dim, &si_per_unit);
    double x;
    if (cfg_get_number(b, n, dim, NULL, path, label, 0, &x) != 0)
        return -1;
    cfg_uparse u;
    if (cfg_units_parse(n->text, dim, &u) == CFG_U_OK && u.has_unit)
        x = x / si_per_unit;
    *out = x;
    return 0;
}

static int criterion_limits(cfg_binder *b, cfg_node *v, const char *cp, const char *kpi,
                            vd_criterion *c)
{
    char what[128];
    if (v->kind != CFG_MAP) {
        cfg_node_describe(v, what, sizeof what);
        cfg_bind_error(b, v, "%s: expected a mapping {min: X, max: Y}, found %s", cp, what);
        return -1;
    }
    int ok = 1;
    for (int j = 0; j < v->n; j++) {
        cfg_entry *f = &v->e[j];
        if (f->dup)
            continue;
        int is_min = cfg_scalar_is(f->key, "min"), is_max = cfg_scalar_is(f->key, "max");
        if (!is_min && !is_max) {
            cfg_node_describe(f->key, what, sizeof what);
            cfg_bind_error(b, f->key, "unknown key %s in %s (valid keys: min, max)", what, cp);
            ok = 0;
            continue;
        }
        f->val->bound = 1;
        char fp[300];
        snprintf(fp, sizeof fp, "%s.%s", cp, is_min ? "min" : "max");
        double x;
        if (limit_value(b, f->val, fp, is_min ? "min" : "max", kpi, &x) != 0) {
            ok = 0;
            continue;
        }
        if (is_min) {
            c->has_min = 1;
            c->min = x;
        } else {
            c->has_max = 1;
            c->max = x;
        }
    }
    if (!ok)
        return -1;
    if (!c->has_min && !c->has_max) {
        cfg_bind_error(b, v, "%s: give min, max or both", cp);
        return -1;
    }
    if (c->has_min && c->has_max && !(c->min <= c->max)) {
        cfg_bind_error(b, v, "%s: min %.6g is greater than max %.6g", cp, c->min, c->max);
        return -1;
    }
    return 0;
}

static void bind_criteria(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                          const char *path)
{
    (void)k;
    vd_scenario *sc = base;
    char what[128];
    if (n->kind != CFG_MAP) {
        cfg_node_describe(n, what, sizeof what);
        cfg_bind_error(b, n, "%s: expected a mapping KPI: {min: X, max: Y}, found %s", path,
                       what);
        return;
    }
    /* the KPI names are checked when the maneuver type is known */
    const vd_maneuver_def *md =
        (const vd_maneuver_def *)(const void *)cfg_binder_chosen(b, &vd_maneuver_select);
    sc->n_criteria = 0;
    int count = 0;
    for (int i = 0; i < n->n; i++) {
        cfg_entry *e = &n->e[i];
        if (e->dup)
            continue;
        e->val->bound = 1;
        if (e->key->kind != CFG_SCALAR || memchr(e->key->text, '\0', e->key->len)) {
            cfg_node_describe(e->key, what, sizeof what);
            cfg_bind_error(b, e->key, "%s: KPI names must be plain names, found %s", path, what);
            continue;
        }
        const char *name = e->key->text;
        char cp[256];
        snprintf(cp, sizeof cp, "%s.%.120s", path, name);
        int ok = 1;
        if (e->key->len >= sizeof sc->criteria[0].kpi) {
            cfg_bind_error(b, e->key, "%s: KPI name too long", path);
            ok = 0;
        } else if (md) {
            ok = known_kpi(b, e->key, path, md);
        }
        vd_criterion c;
        memset(&c, 0, sizeof c);
        if (e->val->kind == CFG_SCALAR && cfg_scalar_is(e->val, "off")) {
            /* off: no criterion on this KPI (one a base file or the
             * scenario gave); --set criteria.X=off for one it never had is
             * a mistake */
            if (ok && e->key->ov >= 0)
                cfg_bind_error(b, e->key,
                               "%s: the scenario has no criterion on %s to switch off", cp, name);
            continue;
        }
        if (criterion_limits(b, e->val, cp, name, &c) != 0 || !ok)
            continue;
        if (count >= VD_MAX_CRITERIA) {
            cfg_bind_error(b, e->key, "%s: too many criteria (at most %d)", path,
                           VD_MAX_CRITERIA);
            continue;
        }
        snprintf(c.kpi, sizeof c.kpi, "%s", name);
        c.line = e->key->ov >= 0 ? 0 : e->key->line;
        c.col = e->key->ov >= 0 ? 0 : e->key->col;
        sc->criteria[count++] = c;
    }
    sc->n_criteria = count;
}

static void set_driver_mode(void *f, int v)
{
    *(vd_driver_mode *)f = (vd_driver_mode)v;
}
static const char *const driver_mode_names[] = {"open-loop", "vedyna", NULL};
static const int driver_mode_values[] = {VD_DRIVER_OPEN_LOOP, VD_DRIVER_VEDYNA};
static void set_throttle_mode(void *f, int v)
{
    *(vd_throttle_mode *)f = (vd_throttle_mode)v;
}
static const char *const throttle_mode_names[] = {"control", "hold", "coast", NULL};
static const int throttle_mode_values[] = {VD_THROTTLE_CONTROL, VD_THROTTLE_HOLD,
                                           VD_THROTTLE_COAST};

typedef vd_driver_params DRP;
static const cfg_key driver_keys[] = {
    {.name = "mode",
     .kind = K_ENUM,
     .off = offsetof(DRP, mode),
     .enum_names = driver_mode_names,
     .enum_values = driver_mode_values,
     .enum_set = set_driver_mode,
     .doc =
         "open-loop (the maneuver's own inputs or tables) or vedyna (the CG position controller follows the course)"},
    DNUM(DRP, omega_lat, VD_DIM_ANGVEL, VD_R_OC(0, 100),
         "natural frequency of the lateral error dynamics"),
    DNUM(DRP, zeta_lat, VD_DIM_NONE, VD_R_OC(0, 10),
         "damping ratio of the lateral error dynamics"),
    DNUM(DRP, omega_lon, VD_DIM_ANGVEL, VD_R_OC(0, 100),
         "natural frequency of the longitudinal (station) error dynamics"),
    DNUM(DRP, zeta_lon, VD_DIM_NONE, VD_R_OC(0, 10),
         "damping ratio of the longitudinal error dynamics"),
    DNUM(DRP, yaw_damping, VD_DIM_FREQ, VD_R_CC(0, 100),
         "yaw-rate feedback that damps the zero dynamics (the yaw mode)"),
    DNUM(DRP, max_stw_angle, VD_DIM_ANGLE, VD_R_OC(0, 4 * VD_PI), "steering-wheel angle limit"),
    DNUM(DRP, max_stw_rate, VD_DIM_ANGVEL, VD_R_OC(0, 100), "steering-wheel rate limit"),
    DNUM(DRP, max_pedal_rate, VD_DIM_FREQ, VD_R_OC(0, 1000),
         "throttle and brake pedal rate limit"),
    DNUM(DRP, delay, VD_DIM_TIME, VD_R_CC(0, 0.4),
         "reaction (transport) delay of the commands; a whole number of steps (the default "
         "rounds to one)"),
    DNUM(DRP, sample_time, VD_DIM_TIME, VD_R_CC(0, 0.05),
         "sample period of the control law (0: every step); a whole number of steps (the "
         "default 5 ms rounds to the nearest: 6 ms at dt = 2 ms)"),
    {.name = "online_speed",
     .kind = K_BOOL,
     .off = offsetof(DRP, online_speed),
     .doc =
         "speed set point from the path curvature 1 s ahead and the friction (capped at initial_speed)"},
    DNUM(DRP, ay_fraction, VD_DIM_NONE, VD_R_OC(0, 1.5),
         "online speed: the share of mu g it plans with"),
    {.name = "throttle",
     .kind = K_ENUM,
     .off = offsetof(DRP, throttle_mode),
     .enum_names = throttle_mode_names,
     .enum_values = throttle_mode_values,
     .enum_set = set_throttle_mode,
     .doc =
         "the pedals in the test section: control (the driver holds the speed), hold (frozen), coast (released)"},
};
static const cfg_table t_driver = TABLE(driver_keys);

typedef vd_road_params RP;
/* road.start: where the centre line begins and its heading */
static const cfg_key road_start_keys[] = {
    {.name = "x",
     .kind = K_NUM,
     .dim = VD_DIM_LENGTH,
     .off = offsetof(RP, x0),
     .range = VD_R_CC(-1e7, 1e7),
     .doc = "where the centre line begins, X"},
    {.name = "y",
     .kind = K_NUM,
     .dim = VD_DIM_LENGTH,
     .off = offsetof(RP, y0),
     .range = VD_R_CC(-1e7, 1e7),
     .doc = "where the centre line begins, Y"},
    {.name = "heading",
     .kind = K_NUM,
     .dim = VD_DIM_ANGLE,
     .off = offsetof(RP, heading),
     .range = ANGLE_2PI,
     .doc = "its heading, from +X counter-clockwise"},
};
static const cfg_table t_road_start = TABLE(road_start_keys);

/* road.opendrive: the .xodr, resolved against the file that names it
 * (loaded by check_opendrive once the road and lane keys are bound) */
static void bind_opendrive(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                           const char *path)
{
    (void)k;
    vd_road_params *r = base;
    const char *s = cfg_get_text(b, n, path, sizeof r->opendrive);
    if (!s)
        return;
    if (cfg_scalar_is_null(n) || s[0] == '\0') {
        cfg_bind_error(b, n, "%s: expected the path of an OpenDRIVE (.xodr) file", path);
        return;
    }
    const char *from = n->fi >= 0 && n->fi < b->errs->nfiles ? b->errs->files[n->fi].name
                       : b->scenario_path                    ? b->scenario_path
                                                             : "";
    if (cfg_path_resolve(from, s, n->ov >= 0, r->opendrive, sizeof r->opendrive) != 0) {
        cfg_bind_error(b, n, "%s: path too long", path);
        r->opendrive[0] = '\0';
    }
}

/* road.route: road ids in driving order, kept in odr_route joined by
 * newlines (vd_odr_load's route form) */
static void bind_route(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    (void)k;
    vd_road_params *r = base;
    if (cfg_expect_seq(b, n, path, "of road ids [ID, ID, ...]") != 0)
        return;
    if (n->n < 2) {
        cfg_bind_error(b, n, "%s: a route joins two roads or more (one road: road.road)", path);
        return;
    }
    size_t o = 0;
    for (int i = 0; i < n->n; i++) {
        cfg_node *v = n->e[i].val;
        v->bound = 1;
        if (v->kind != CFG_SCALAR || v->len == 0 || memchr(v->text, '\n', v->len) ||
            memchr(v->text, '\0', v->len) || o + v->len + 2 > sizeof r->odr_route) {
            cfg_bind_error(b, v, "%s: expected a road id (the route at most %zu characters)",
                           path, sizeof r->odr_route - 2);
            return;
        }
        memcpy(r->odr_route + o, v->text, v->len);
        o += v->len;
        r->odr_route[o++] = i + 1 < n->n ? '\n' : '\0';
    }
}

static const cfg_key road_keys[] = {
    DMU(RP, mu,
        "friction outside the zones: a value in (0, 3] or dry (1.0), wet (0.7), snow (0.3), icy (0.1)"),
    DMAP("start", 0, t_road_start, "where the centre line begins and its heading"),
    {.name = "centerline",
     .kind = K_CUSTOM,
     .fn = bind_centerline,
     .sub = &t_seg,
     .doc =
         "segments [{type: line|arc|clothoid, length, ...}, ...]; after the last the line goes on straight"},
    DNUM(RP, half_width, VD_DIM_LENGTH, VD_R_OC(0, 1e4),
         "paved half width: a CG farther than this from the centre line is off the road"),
    DNUM(RP, grade, VD_DIM_NONE, VD_R_CC(-0.5, 0.5), "longitudinal slope dz/ds (+ uphill)"),
    DNUM(RP, crossfall, VD_DIM_NONE, VD_R_CC(-0.5, 0.5),
         "transverse slope dz/dr (+ the left side higher)"),
    {.name = "bumps",
     .kind = K_CUSTOM,
     .fn = bind_bumps,
     .sub = &t_bump,
     .doc = "raised-cosine bumps and dips [{station, offset, length, width, height}, ...]"},
    {.name = "friction_zones",
     .kind = K_CUSTOM,
     .fn = bind_zones,
     .sub = &t_zone,
     .doc =
         "station ranges of other friction [{from, to, mu}] or [{from, to, mu_left, mu_right}]"},
    {.name = "closed",
     .kind = K_BOOL,
     .off = offsetof(RP, closed),
     .doc =
         "the centre line is a lap (it must end where it starts, with the same heading); stations wrap"},
    {.name = "opendrive",
     .kind = K_CUSTOM,
     .fn = bind_opendrive,
     .doc = "an OpenDRIVE 1.4-1.8 file (.xodr) whose road replaces centerline, start, grade, "
            "crossfall, half_width and friction_zones (docs/model.md, OpenDRIVE roads)"},
    {.name = "road",
     .kind = K_STR,
     .off = offsetof(RP, odr_road),
     .size = sizeof(((RP *)0)->odr_road),
     .doc = "with opendrive: the road's id (default: the file's only road)"},
    {.name = "route",
     .kind = K_CUSTOM,
     .fn = bind_route,
     .doc = "with opendrive, instead of road: the road ids in driving order, each joined to the "
            "next by their links (a junction's connecting road by its id); lane is the first "
            "road's"},
    {.name = "lane",
     .kind = K_INT,
     .off = offsetof(RP, odr_lane),
     .range = VD_R_CC(-100, 100),
     .doc = "with opendrive: the lane whose centre the driver follows (+ left, - right of the "
            "reference line; 0 the reference line itself)"},
};
static const cfg_table t_road = TABLE(road_keys);

/* road.closed: the centre line must be a lap -- end where it starts, with
 * the same heading -- within 1 mm and 1e-6 rad (a lap made by hand from
 * lengths and radii written to 12 digits closes to ~1e-9 m; a real mistake
 * is metres or degrees off). Checked on the geometry as the road evaluates
 * it (vd_road_init). */
#define CLOSE_TOL_M 1e-3
#define CLOSE_TOL_RAD 1e-6
static void check_closed_road(cfg_binder *b, const cfg_node *root, const vd_scenario *sc)
{
    const vd_road_params *rp = &sc->road;
    const cfg_entry *er = cfg_map_find(root, "road");
    const cfg_entry *ec = er && er->val->kind == CFG_MAP ? cfg_map_find(er->val, "closed") : NULL;
    if (!rp->closed || !ec)
        return;
    if (rp->n_segments <= 0) {
        cfg_bind_error(b, ec->val,
                       "road.closed: a closed course needs road.centerline "
                       "(segments that end where they start)");
        return;
    }
    vd_road *r = malloc(sizeof *r);
    if (!r) {
        cfg_bind_error(b, ec->val, "road.closed: out of memory");
        return;
    }
    vd_road_init(r, rp);
    int n = r->n;
    double gap = hypot(r->x0[n] - r->x0[0], r->y0[n] - r->y0[0]);
    double turn = r->h0[n] - r->h0[0], laps = round(turn / (2.0 * VD_PI));
    double dh = turn - 2.0 * VD_PI * laps;
    if (!(gap <= CLOSE_TOL_M) || !(fabs(dh) <= CLOSE_TOL_RAD) || laps == 0.0)
        cfg_bind_error(b, ec->val,
                       "road.closed: the centre line does not close: it ends %.6g m from its "
                       "start and turns %.9g deg in all (expected the start point within 1 mm "
                       "and a whole, non-zero number of turns within 1e-6 rad)",
                       gap, turn * 180.0 / VD_PI);
    vd_road_free(r);
    free(r);
}

/* road.opendrive: load the road (once per process: vd_odr_load's cache);
 * its errors at the .xodr's FILE:LINE:COL, a missing road at road.road */
static void check_opendrive(cfg_binder *b, const cfg_node *root, vd_scenario *sc)
{
    vd_road_params *rp = &sc->road;
    const cfg_entry *er = cfg_map_find(root, "road");
    const cfg_node *rm = er && er->val->kind == CFG_MAP ? er->val : NULL;
    const cfg_entry *eo = rm ? cfg_map_find(rm, "opendrive") : NULL;
    if (!eo || !rp->opendrive[0])
        return;
    const cfg_entry *eroad = cfg_map_find(rm, "road"), *eroute = cfg_map_find(rm, "route");
    if (eroad && eroute) {
        cfg_bind_error(b, eroute->key, "road.route: give road.road or road.route, not both");
        return;
    }
    static const char *const replaced[] = {"centerline", "start",      "grade",
                                           "crossfall",  "half_width", "friction_zones",
                                           "bumps",      "closed",     NULL};
    for (int i = 0; replaced[i]; i++) {
        const cfg_entry *x = cfg_map_find(rm, replaced[i]);
        if (x)
            cfg_bind_error(b, x->key,
                           "road.%s: the OpenDRIVE road (road.opendrive) gives the road; "
                           "road.%s cannot go with it",
                           replaced[i], replaced[i]);
    }
    const char *data = NULL;
    size_t len = 0;
    if (strncmp(rp->opendrive, "embedded:", 9) == 0 &&
        vd_embedded_find(rp->opendrive + 9, &data, &len) != 0) {
        cfg_bind_error(b, eo->val, "road.opendrive: cannot read '%s': no such built-in file",
                       rp->opendrive);
        return;
    }
    vd_error err;
    char note[1400];
    memset(&err, 0, sizeof err);
    vd_status st = vd_odr_load(rp->opendrive, data, len,
                               rp->odr_route[0] ? rp->odr_route : rp->odr_road, rp->odr_lane,
                               &rp->ext, &err, note, sizeof note);
    for (char *l = note, *nl; l && *l; l = nl) { /* a note a line */
        nl = strchr(l, '\n');
        fprintf(stderr, "vdtest: note: %.*s\n", nl ? (int)(nl - l) : (int)strlen(l), l);
        nl = nl ? nl + 1 : NULL;
    }
    if (st == VD_OK)
        return;
    if (err.file[0] == '\0') { /* the road is not in the file */
        const cfg_entry *ek = eroad ? eroad : eroute;
        cfg_bind_error(b, ek ? ek->val : eo->val, "road.%s: %s", eroute ? "route" : "road",
                       err.msg);
        return;
    }
    if (st == VD_ERR_IO) {
        cfg_bind_error(b, eo->val, "road.opendrive: %s (resolved to %s)", err.msg, rp->opendrive);
        return;
    }
    int rank = eo->val->fi >= 0 ? b->errs->files[eo->val->fi].rank : 0;
    int fi = cfg_errs_file(b->errs, err.file, rank);
    cfg_errs_add(b->errs, fi, err.line, err.col, "%s", err.msg);
    b->errors++;
}

static void set_format(void *f, int v)
{
    *(vd_format *)f = (vd_format)v;
}
static const char *const format_names[] = {"csv", "csv.gz", NULL};
static const int format_values[] = {VD_FMT_CSV, VD_FMT_CSV_GZ};

/* simulation.signals: "all", "default", or a list of signal names (each
 * once; "timer" is always the first column and added when missing). */
static void bind_signals(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                         const char *path)
{
    (void)k;
    vd_sim_params *sp = base;
    int ns = vd_signal_count();
    const char *names[VD_MAX_SIGNALS];
    for (int i = 0; i < ns && i < VD_MAX_SIGNALS; i++)
        names[i] = vd_signal_get(i)->name;
    if (n->kind == CFG_SCALAR && !cfg_scalar_is_null(n)) {
        if (n->len == 3 && memcmp(n->text, "all", 3) == 0) {
            sp->n_signals = ns;
            for (int i = 0; i < ns; i++)
                sp->signals[i] = i;
            return;
        }
        if (n->len == 7 && memcmp(n->text, "default", 7) == 0) {
            sp->n_signals = 0;
            return;
        }
        cfg_bind_error(b, n,
                       "%s: expected \"all\", \"default\" or a list of signal names "
                       "(see vdtest signals)",
                       path);
        return;
    }
    if (cfg_expect_seq(b, n, path, "of signal names (see vdtest signals)") != 0)
        return;
    int cnt = 0, seen[VD_MAX_SIGNALS] = {0};
    sp->signals[cnt++] = 0; /* timer */
    seen[0] = 1;
    for (int i = 0; i < n->n; i++) {
        cfg_node *e = n->e[i].val;
        e->bound = 1;
        if (e->kind != CFG_SCALAR || cfg_scalar_is_null(e) || memchr(e->text, '\0', e->len)) {
            cfg_bind_error(b, e, "%s[%d]: expected a signal name", path, i);
            continue;
        }
        int found = -1;
        for (int j = 0; j < ns; j++)
            if (strlen(names[j]) == e->len && memcmp(names[j], e->text, e->len) == 0)
                found = j;
        if (found < 0) {
            char word[128];
            snprintf(word, sizeof word, "%.*s", (int)(e->len < 100 ? e->len : 100), e->text);
            const char *sug = cfg_suggest(word, names, ns);
            if (sug)
                cfg_bind_error(b, e, "%s: unknown signal '%s' (did you mean '%s'?)", path, word,
                               sug);
            else
                cfg_bind_error(b, e, "%s: unknown signal '%s' (vdtest signals lists them)", path,
                               word);
            continue;
        }
        if (seen[found]) {
            if (found != 0)
                cfg_bind_error(b, e, "%s: signal '%s' listed twice", path, names[found]);
            continue;
        }
        seen[found] = 1;
        sp->signals[cnt++] = found;
    }
    sp->n_signals = cnt;
}

typedef vd_sim_params SIM;
static const cfg_key sim_keys[] = {
    {.name = "signals",
     .kind = K_CUSTOM,
     .fn = bind_signals,
     .doc = "trace columns: all, default, or a list of names (vdtest signals)"},
    DNUM(SIM, dt, VD_DIM_TIME, VD_R_CC(2e-5, 5e-3), "integration step"),
    DNUM(SIM, duration, VD_DIM_TIME, VD_R_OC(0, 1e5),
         "longest simulated time (a maneuver may end sooner)"),
    DNUM(SIM, output_rate, VD_DIM_FREQ, VD_R_OC(0, 1e4), "trace rows per simulated second"),
    {.name = "format",
     .kind = K_ENUM,
     .off = offsetof(SIM, format),
     .enum_names = format_names,
     .enum_values = format_values,
     .enum_set = set_format,
     .doc = "trace file: csv.gz or csv"},
};
static const cfg_table t_sim = TABLE(sim_keys);

typedef vd_external_params XP;
static const cfg_key external_keys[] = {
    {.name = "force",
     .kind = K_VEC3,
     .dim = VD_DIM_FORCE,
     .off = offsetof(XP, force),
     .range = VD_R_CC(-1e7, 1e7),
     .doc = "external force at the CG, vehicle axes [x, y, z]"},
    {.name = "moment",
     .kind = K_VEC3,
     .dim = VD_DIM_TORQUE,
     .off = offsetof(XP, moment),
     .range = VD_R_CC(-1e7, 1e7),
     .doc = "external moment about the CG, vehicle axes [x, y, z]"},
    DNUM(XP, start, VD_DIM_TIME, TIME_T, "when it starts to act"),
    DNUM(XP, end, VD_DIM_TIME, TIME_T, "when it stops"),
};
static const cfg_table t_external = TABLE(external_keys);

typedef vd_scenario SC;
static const cfg_key scenario_keys[] = {
    DSTR(SC, name, 1, "the scenario's name (output directory, reports, golden directory)"),
    DSTR(SC, description, 0, "one line for people"),
    {.name = "vehicle",
     .kind = K_CUSTOM,
     .required = 1,
     .fn = bind_vehicle_path,
     .doc = "the vehicle file, relative to the scenario file"},
    {.name = "maneuver",
     .kind = K_SELECT,
     .off = offsetof(SC, maneuver),
     .select = &vd_maneuver_select,
     .doc = "what is driven: type and the type's keys (see the maneuver types)"},
    DMAP("road", offsetof(SC, road), t_road, "the road"),
    DMAP("simulation", offsetof(SC, simulation), t_sim, "step, duration and trace"),
    DMAP("external", offsetof(SC, external), t_external,
         "an external force and moment at the CG over a time window"),
    {.name = "criteria",
     .kind = K_CUSTOM,
     .fn = bind_criteria,
     .doc = "the verdict: KPI: {min: X, max: Y} for KPIs of the maneuver type"},
    DNUM(SC, max_sideslip, VD_DIM_ANGLE, VD_R_OC(0, VD_PI),
         "spin-out monitor: body sideslip beyond this ends the run as a spin"),
    DNUM(SC, max_roll, VD_DIM_ANGLE, VD_R_OC(0, VD_PI),
         "rollover monitor: roll beyond this is a rollover"),
    DMAP("driver", offsetof(SC, driver), t_driver,
         "the VEDYNA driver (maneuver types that drive a course)"),
    {.name = "controllers",
     .kind = K_CUSTOM,
     .off = offsetof(SC, controllers),
     .fn = cfg_bind_scenario_ctls,
     .doc = "test controllers run after the vehicle's, as a vehicle's controllers list"},
    {.name = "control",
     .kind = K_CUSTOM,
     .fn = cfg_bind_control,
     .doc = "switches of the chain's controllers by name: {esc: off} (abs: maneuver.abs)"},
    {.name = "sensors",
     .kind = K_CUSTOM,
     .fn = cfg_bind_sensors,
     .doc = "the sensor bus's disturbances: NAME: {offset, noise, quantum, delay}, and seed"},
};
const cfg_table cfg_scenario_table = TABLE(scenario_keys);

/* ---- entry points ------------------------------------------------------------ */
void cfg_bind_vehicle(cfg_binder *b, cfg_node *root, vd_vehicle_params *veh)
{
    cfg_bind_map(b, &cfg_vehicle_table, root, veh, "vehicle", "vehicle");
}

/* The entry of a dotted key path (steering_sine.cycles) under map n, or
 * NULL when a part of it is not written. */
static const cfg_entry *find_path(const cfg_node *n, const char *path)
{
    char part[128];
    const cfg_entry *e = NULL;
    while (n && n->kind == CFG_MAP && *path) {
        size_t len = strcspn(path, ".");
        if (len >= sizeof part)
            return NULL;
        snprintf(part, sizeof part, "%.*s", (int)len, path);
        e = cfg_map_find(n, part);
        path += len + (path[len] == '.');
        n = e ? e->val : NULL;
        if (!e || !*path)
            return e;
    }
    return NULL;
}

/* The maneuver type's cross-key check, at the key it names (or at the
 * maneuver key when that key is not written). Not after an error: a value
 * refused has not been bound, and the check would blame its neighbours. */
static void check_maneuver(cfg_binder *b, const cfg_node *root, const vd_scenario *sc)
{
    vd_error e;
    memset(&e, 0, sizeof e);
    if (b->errors > 0 || vd_maneuver_check(sc, &e) == VD_OK)
        return;
    char key[128] = "";
    const char *colon = strstr(e.msg, ": ");
    if (colon && (size_t)(colon - e.msg) < sizeof key)
        snprintf(key, sizeof key, "%.*s", (int)(colon - e.msg), e.msg);
    /* the key's value when it is written, else the maneuver key */
    const cfg_entry *em = cfg_map_find(root, "maneuver");
    const char *sub = strncmp(key, "maneuver.", 9) == 0 ? key + 9 : NULL;
    const cfg_entry *ek = em && sub ? find_path(em->val, sub) : NULL;
    cfg_bind_error(b, ek ? ek->val : em ? em->key : root, "%s", e.msg);
}

/* The driver section drives a course: a maneuver that makes its own
 * inputs (braking, a step steer, ...) would ignore it. */
static void check_driver_applies(cfg_binder *b, const cfg_node *root, const vd_maneuver_def *md)
{
    const cfg_entry *ed = cfg_map_find(root, "driver");
    if (!ed || (md->flags & VD_MAN_DRIVER))
        return;
    const char *names[64];
    int nn = 0;
    for (int i = 0; i < vd_maneuvers.n && nn < 64; i++) {
        const vd_maneuver_def *d = (const vd_maneuver_def *)(const void *)vd_maneuvers.defs[i];
        if (d->flags & VD_MAN_DRIVER)
            names[nn++] = d->kd.name;
    }
    char list[400], what[160];
    cfg_list_names(names, nn, list, sizeof list);
    cfg_def_phrase(&vd_maneuvers, &md->kd, what, sizeof what);
    cfg_bind_error(b, ed->key,
                   "driver: %s makes its own inputs and has no use for a driver (the VEDYNA "
                   "driver drives %s)",
                   what, list);
}

void cfg_bind_scenario(cfg_binder *b, cfg_node *root, vd_scenario *sc)
{
    cfg_bind_map(b, &cfg_scenario_table, root, sc, "", "scenario");
    if (root->kind != CFG_MAP)
        return;
    check_closed_road(b, root, sc);
    check_opendrive(b, root, sc);
    const vd_maneuver_def *md =
        (const vd_maneuver_def *)(const void *)cfg_binder_chosen(b, &vd_maneuver_select);
    if (md) {
        check_maneuver(b, root, sc);
        check_driver_applies(b, root, md);
    }
    const cfg_entry *ex = cfg_map_find(root, "external");
    if (ex && ex->val->kind == CFG_MAP && !(sc->external.end >= sc->external.start)) {
        const cfg_entry *ee = cfg_map_find(ex->val, "end");
        const cfg_entry *es = cfg_map_find(ex->val, "start");
        cfg_bind_error(b,
                       ee   ? ee->val
                       : es ? es->val
                            : ex->val,
                       "external.end: must not be before external.start (got start %.6g s, "
                       "end %.6g s)",
                       sc->external.start, sc->external.end);
    }
}

/* ---- --set paths ------------------------------------------------------------ */
/* criteria.KPI[.min|.max]: the KPI name is checked when binding, where the
 * maneuver type is known. */
static int check_criteria_path(const char *sofar, char *const *comp, int rest, char *why,
                               size_t wn)
{
    if (rest > 2) {
        snprintf(why, wn, "%s.%s has only the keys min and max", sofar, comp[0]);
        return -1;
    }
    if (rest == 2 && strcmp(comp[1], "min") != 0 && strcmp(comp[1], "max") != 0) {
        const char *mm[] = {"min", "max"};
        const char *s = cfg_suggest(comp[1], mm, 2);
        if (s)
            snprintf(why, wn, "unknown key '%s' in %s.%s (did you mean '%s'?)", comp[1], sofar,
                     comp[0], s);
        else
            snprintf(why, wn, "unknown key '%s' in %s.%s (valid keys: min, max)", comp[1], sofar,
                     comp[0]);
        return -1;
    }
    return 0;
}

int cfg_schema_check_path(const cfg_table *t, const char *prefix, char *const *comp, int n,
                          char *why, size_t wn)
{
    char where[256];
    snprintf(where, sizeof where, "%s", prefix[0] ? prefix : "scenario");
    char sofar[256];
    snprintf(sofar, sizeof sofar, "%s", prefix);
    const vd_key_select *sel = NULL; /* the map at this level is a SELECT map */
    for (int i = 0; i < n; i++) {
        const cfg_key *k = sel ? cfg_select_find(sel, comp[i]) : cfg_table_find(t, comp[i]);
        int is_selector = sel && strcmp(comp[i], sel->key) == 0;
        if (!k && !is_selector) {
            const char *names[256];
            int nn = 0;
            if (sel)
                nn = cfg_select_names(sel, names, 256);
            else
                for (int j = 0; j < t->n && nn < 256; j++)
                    names[nn++] = t->keys[j].name;
            cfg_unknown_key_msg(comp[i], where, names, nn, why, wn);
            return -1;
        }
        char next[256];
        cfg_join_path(next, sizeof next, sofar, comp[i]);
        snprintf(sofar, sizeof sofar, "%s", next);
        if (i == n - 1)
            return 0;
        if (is_selector) {
            snprintf(why, wn, "%s takes a name and has no key '%s'", sofar, comp[i + 1]);
            return -1;
        }
        sel = NULL;
        if (k->kind == K_MAP || k->kind == K_SELECT) {
            t = k->sub;
            sel = k->kind == K_SELECT ? k->select : NULL;
            snprintf(where, sizeof where, "%s", sofar);
            continue;
        }
        if (k->kind == K_CUSTOM && k->fn == bind_criteria)
            return check_criteria_path(sofar, comp + i + 1, n - i - 1, why, wn);
        /* control.NAME and sensors.NAME.FIELD (sensors.seed): their binders
         * check the names against the chain and the bus, at the --set */
        if (k->kind == K_CUSTOM && k->fn == cfg_bind_control && n - i - 1 == 1)
            return 0;
        if (k->kind == K_CUSTOM && k->fn == cfg_bind_sensors && n - i - 1 <= 2)
            return 0;
        snprintf(why, wn, "%s takes %s and has no key '%s'", sofar, cfg_key_kind_text(k),
                 comp[i + 1]);
        return -1;
    }
    snprintf(why, wn, "empty path");
    return -1;
}
