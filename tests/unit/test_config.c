/* vdtest — unit tests of the configuration loader (src/config/, src/status.c).
 *
 * Each error class is provoked by a small YAML file written to the test's
 * scratch directory, and the exact FILE:LINE:COL plus a message fragment is
 * checked. Hostile inputs (deep nesting, alias bomb, 100 MB file) must fail
 * fast, which the tests time. */
#include <errno.h>
#include <fcntl.h>
#include <glob.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "../../src/config/cfg.h"
#include "../test.h"
#include "vdtest/config.h"
#include "vdtest/maneuver.h"
#include "vdtest/scenario.h"
#include "vdtest/vehicle.h"

#define PI 3.14159265358979323846

/* ---- helpers ---------------------------------------------------------------- */
typedef struct fixture {
    vd_scenario sc;
    vd_vehicle_params veh;
    vd_errlist errs;
    char buf[2048];
} fixture;

static fixture *fx_new(void)
{
    fixture *f = calloc(1, sizeof *f);
    if (!f) {
        fprintf(stderr, "out of memory\n");
        abort();
    }
    return f;
}

/* Release the fixture and what the loader allocated for its scenario. */
static void fx_free(fixture *f)
{
    vd_scenario_free(&f->sc);
    free(f);
}

/* Path of name in this test's scratch directory (a few in rotation). */
static const char *tmp_path(const char *name)
{
    static char bufs[8][1024];
    static int k;
    char *b = bufs[k++ % 8];
    snprintf(b, sizeof bufs[0], "%s/%s", vd_test_tmpdir(), name);
    return b;
}

static const char *write_bytes(const char *name, const void *data, size_t len)
{
    const char *p = tmp_path(name);
    /* create parent directories of name */
    char dir[1024];
    snprintf(dir, sizeof dir, "%s", p);
    for (char *s = dir + strlen(vd_test_tmpdir()) + 1; (s = strchr(s, '/')); s++) {
        *s = '\0';
        mkdir(dir, 0755);
        *s = '/';
    }
    FILE *f = fopen(p, "wb");
    if (!f) {
        vd_test_fail(__FILE__, __LINE__, "cannot write %s: %s", p, strerror(errno));
        return p;
    }
    fwrite(data, 1, len, f);
    fclose(f);
    return p;
}

static const char *write_text(const char *name, const char *text)
{
    return write_bytes(name, text, strlen(text));
}

static double now_s(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static void dump_errs(const vd_errlist *e)
{
    char line[2048];
    for (int i = 0; i < e->n; i++) {
        vd_error_format(&e->e[i], line, sizeof line);
        vd_test_report("error %d: %s", i, line);
    }
    if (e->dropped)
        vd_test_report("(%d more)", e->dropped);
}

/* Index of the error with this file (NULL: any), line and col (-1: any)
 * whose message contains frag, or -1. */
static int find_err(const vd_errlist *e, const char *file, int line, int col, const char *frag)
{
    for (int i = 0; i < e->n; i++) {
        const vd_error *x = &e->e[i];
        if (file && strcmp(x->file, file) != 0)
            continue;
        if (line >= 0 && x->line != line)
            continue;
        if (col >= 0 && x->col != col)
            continue;
        if (strstr(x->msg, frag))
            return i;
    }
    return -1;
}

static const char *or_any(const char *s)
{
    return s ? s : "*";
}

#define EXPECT_ERR(errs, file, line, col, frag)                                     \
    do {                                                                            \
        if (find_err(&(errs), (file), (line), (col), (frag)) < 0) {                 \
            vd_test_fail(__FILE__, __LINE__, "no error %s:%d:%d containing \"%s\"", \
                         or_any(file), (line), (col), (frag));                      \
            dump_errs(&(errs));                                                     \
        }                                                                           \
    } while (0)

#define EXPECT_OK(st, errs)                                                                 \
    do {                                                                                    \
        if ((st) != VD_OK) {                                                                \
            vd_test_fail(__FILE__, __LINE__, "expected VD_OK, got %s", vd_status_name(st)); \
            dump_errs(&(errs));                                                             \
        }                                                                                   \
    } while (0)

/* The smallest valid vehicle: the required keys, lines 1..7. */
#define VEH_MIN "name: test car\n" VEH_REST
/* ... and without its name line */
#define VEH_REST                 \
    "mass: 1600 kg\n"            \
    "cg_height: 0.55 m\n"        \
    "wheelbase: 2.6 m\n"         \
    "cg_to_front_axle: 1.05 m\n" \
    "track_front: 1.54 m\n"      \
    "track_rear: 1.54 m\n"

/* A braking scenario using car.yaml beside it, lines 1..7. */
#define SCEN_MIN                  \
    "name: brake test\n"          \
    "vehicle: car.yaml\n"         \
    "maneuver:\n"                 \
    "  type: braking\n"           \
    "  initial_speed: 100 km/h\n" \
    "criteria:\n"                 \
    "  stopping_distance_m: {max: 42}\n"

static vd_status load_vehicle_text(fixture *f, const char *name, const char *text,
                                   const char **path)
{
    const char *p = write_text(name, text);
    if (path)
        *path = p;
    return vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
}

/* ---- status.c ------------------------------------------------------------------ */
TEST(config_error_format)
{
    vd_error e;
    char buf[256];
    CHECK(vd_error_set(&e, VD_ERR_INPUT, "a.yaml", 12, 14, "vehicle.mass: must be > %d kg", 0) ==
          VD_ERR_INPUT);
    vd_error_format(&e, buf, sizeof buf);
    CHECK_MSG(strcmp(buf, "a.yaml:12:14: vehicle.mass: must be > 0 kg") == 0, "got '%s'", buf);
    vd_error_set(&e, VD_ERR_INPUT, "a.yaml", 0, 5, "empty document");
    vd_error_format(&e, buf, sizeof buf);
    CHECK_MSG(strcmp(buf, "a.yaml: empty document") == 0, "got '%s'", buf);
    CHECK(e.col == 0);
    vd_error_set(&e, VD_ERR_IO, NULL, 0, 0, "plain");
    vd_error_format(&e, buf, sizeof buf);
    CHECK_MSG(strcmp(buf, "plain") == 0, "got '%s'", buf);
    /* truncation stays terminated */
    vd_error_set(&e, VD_ERR_INPUT, "f", 1, 1, "%s", "0123456789");
    vd_error_format(&e, buf, 8);
    CHECK(strlen(buf) == 7);
    CHECK(vd_error_set(NULL, VD_ERR_IO, "x", 0, 0, "x") == VD_ERR_IO);
    CHECK(strcmp(vd_status_name(VD_OK), "ok") == 0);
    CHECK(strcmp(vd_status_name(VD_ERR_INPUT), vd_status_name(VD_ERR_IO)) != 0);
}

/* ---- units ---------------------------------------------------------------------- */
TEST(config_units_table)
{
    static const struct {
        const char *text;
        vd_dim dim;
        double si;
    } ok[] = {
        {"12.5", VD_DIM_NONE, 12.5},
        {"50 %", VD_DIM_NONE, 0.5},
        {"7%", VD_DIM_NONE, 0.07},
        {"+1e-3", VD_DIM_NONE, 0.001},
        {".5", VD_DIM_NONE, 0.5},
        {"5.", VD_DIM_NONE, 5.0},
        {"2.6", VD_DIM_LENGTH, 2.6},
        {"2.6 m", VD_DIM_LENGTH, 2.6},
        {"250 mm", VD_DIM_LENGTH, 0.25},
        {"12 cm", VD_DIM_LENGTH, 0.12},
        {"3 km", VD_DIM_LENGTH, 3000.0},
        {"  7 m  ", VD_DIM_LENGTH, 7.0},
        {"1600 kg", VD_DIM_MASS, 1600.0},
        {"500 g", VD_DIM_MASS, 0.5},
        {"1.5 t", VD_DIM_MASS, 1500.0},
        {"-5 t", VD_DIM_MASS, -5000.0},
        {"1 ms", VD_DIM_TIME, 0.001},
        {"0.5s", VD_DIM_TIME, 0.5},
        {"2 min", VD_DIM_TIME, 120.0},
        {"1 h", VD_DIM_TIME, 3600.0},
        {"55 km/h", VD_DIM_SPEED, 15.277777777777779},
        {"55 kph", VD_DIM_SPEED, 15.277777777777779},
        {"10 mph", VD_DIM_SPEED, 4.4704},
        {"3 m/s", VD_DIM_SPEED, 3.0},
        {"9.81 m/s^2", VD_DIM_ACCEL, 9.81},
        {"9.81 m/s2", VD_DIM_ACCEL, 9.81},
        {"9.81 m/s\xc2\xb2", VD_DIM_ACCEL, 9.81}, /* m/s² */
        {"0.5 g", VD_DIM_ACCEL, 4.903325},
        {"8deg", VD_DIM_ANGLE, 0.13962634015954636},
        {"-3.5 deg", VD_DIM_ANGLE, -0.061086523819801536},
        {"90\xc2\xb0", VD_DIM_ANGLE, PI / 2}, /* 90° */
        {"0.1 rad", VD_DIM_ANGLE, 0.1},
        {"5 mrad", VD_DIM_ANGLE, 0.005},
        {"6000 rpm", VD_DIM_ANGVEL, 628.31853071795865},
        {"180 deg/s", VD_DIM_ANGVEL, PI},
        {"10 rad/s", VD_DIM_ANGVEL, 10.0},
        {"2 kN", VD_DIM_FORCE, 2000.0},
        {"150 N", VD_DIM_FORCE, 150.0},
        {"1.5e3 N*m", VD_DIM_TORQUE, 1500.0},
        {"370 Nm", VD_DIM_TORQUE, 370.0},
        {"370 N m", VD_DIM_TORQUE, 370.0},
        {"370 N\xc2\xb7m", VD_DIM_TORQUE, 370.0}, /* N·m */
        {"0.37 kN*m", VD_DIM_TORQUE, 370.0},
        {"2.1 bar", VD_DIM_PRESSURE, 210000.0},
        {"150 kPa", VD_DIM_PRESSURE, 150000.0},
        {"1.5 MPa", VD_DIM_PRESSURE, 1.5e6},
        {"101325 Pa", VD_DIM_PRESSURE, 101325.0},
        {"30 kN/m", VD_DIM_STIFFNESS, 30000.0},
        {"30 N/mm", VD_DIM_STIFFNESS, 30000.0},
        {"1.8 kN*s/m", VD_DIM_DAMPING, 1800.0},
        {"1786 Ns/m", VD_DIM_DAMPING, 1786.0},
        {"1786 N\xc2\xb7s/m", VD_DIM_DAMPING, 1786.0},
        {"145 kN*m/rad", VD_DIM_ROTSTIFF, 145000.0},
        {"1000 Nm/deg", VD_DIM_ROTSTIFF, 57295.779513082323},
        {"1.7 kg*m^2", VD_DIM_INERTIA, 1.7},
        {"1.7 kg m^2", VD_DIM_INERTIA, 1.7},
        {"1.7 kgm2", VD_DIM_INERTIA, 1.7},
        {"2059 kg\xc2\xb7m\xc2\xb2", VD_DIM_INERTIA, 2059.0}, /* kg·m² */
        {"2.2 m^2", VD_DIM_AREA, 2.2},
        {"2.2 m\xc2\xb2", VD_DIM_AREA, 2.2},
        {"1.2 kg/m^3", VD_DIM_DENSITY, 1.2},
        {"100 Hz", VD_DIM_FREQ, 100.0},
        {"100 1/s", VD_DIM_FREQ, 100.0},
        {"1 kHz", VD_DIM_FREQ, 1000.0},
        {"0.2 1/deg", VD_DIM_PER_ANGLE, 11.459155902616464},
        {"20 1/rad", VD_DIM_PER_ANGLE, 20.0},
    };
    for (size_t i = 0; i < sizeof ok / sizeof ok[0]; i++) {
        double v = -12345;
        char why[256];
        vd_status st = vd_units_parse(ok[i].text, ok[i].dim, &v, why, sizeof why);
        CHECK_MSG(st == VD_OK, "'%s': %s", ok[i].text, why);
        if (st == VD_OK && ok[i].si != 0.0)
            CHECK_MSG(fabs(v - ok[i].si) <= 1e-12 * fabs(ok[i].si),
                      "'%s' = %.17g, expected %.17g", ok[i].text, v, ok[i].si);
    }
    static const struct {
        const char *text;
        vd_dim dim;
        const char *why;
    } bad[] = {
        {"55 kmh", VD_DIM_SPEED, "unit 'kmh' is not a speed; use m/s, km/h, kph or mph"},
        {"2.6 km/h", VD_DIM_LENGTH, "'km/h' is a speed, not a length; use m, mm, cm or km"},
        {"5 kg", VD_DIM_NONE, "'kg' is a mass"},
        {"nan", VD_DIM_NONE, "value must be finite"},
        {".nan", VD_DIM_NONE, "value must be finite"},
        {".NaN", VD_DIM_LENGTH, "value must be finite"},
        {".inf", VD_DIM_NONE, "value must be finite"},
        {"-.inf", VD_DIM_NONE, "value must be finite"},
        {"inf", VD_DIM_SPEED, "value must be finite"},
        {"-Infinity", VD_DIM_NONE, "value must be finite"},
        {"1e999", VD_DIM_NONE, "value must be finite"},
        {"1e308 km", VD_DIM_LENGTH, "value must be finite"},
        {"abc", VD_DIM_NONE, "'abc' is not a number"},
        {"-", VD_DIM_NONE, "is not a number"},
        {"", VD_DIM_NONE, "empty"},
        {"0x10", VD_DIM_NONE, "unit 'x10'"},
        {"1.5e", VD_DIM_NONE, "unit 'e'"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        double v = 42;
        char why[256] = "";
        vd_status st = vd_units_parse(bad[i].text, bad[i].dim, &v, why, sizeof why);
        CHECK_MSG(st == VD_ERR_INPUT, "'%s' accepted (%g)", bad[i].text, v);
        CHECK_MSG(strstr(why, bad[i].why), "'%s': why = '%s', expected '%s'", bad[i].text, why,
                  bad[i].why);
        CHECK(v == 42);
    }
    CHECK(strcmp(vd_dim_si_unit(VD_DIM_SPEED), "m/s") == 0);
    CHECK(strcmp(vd_dim_si_unit(VD_DIM_TORQUE), "N*m") == 0);
    CHECK(strcmp(vd_dim_si_unit(VD_DIM_NONE), "") == 0);
    for (int d = 0; d < VD_DIM_COUNT; d++)
        CHECK(vd_dim_si_unit((vd_dim)d) != NULL);
}

/* ---- internals: did-you-mean, paths ------------------------------------------------ */
TEST(config_suggest_and_paths)
{
    const char *keys[] = {"name", "mass", "cg_height", "wheelbase", "cg_to_front_axle"};
    CHECK(cfg_edit_distance("wheelbse", "wheelbase") == 1);
    CHECK(cfg_edit_distance("cg_heigth", "cg_height") == 1); /* transposition */
    CHECK(cfg_edit_distance("abc", "abc") == 0);
    const char *s = cfg_suggest("wheelbse", keys, 5);
    CHECK(s && strcmp(s, "wheelbase") == 0);
    s = cfg_suggest("Mass", keys, 5);
    CHECK(s && strcmp(s, "mass") == 0);
    s = cfg_suggest("cg_to_front", keys, 5); /* prefix */
    CHECK(s && strcmp(s, "cg_to_front_axle") == 0);
    CHECK(cfg_suggest("zzzzzz", keys, 5) == NULL);
    CHECK(cfg_suggest("mu", keys, 5) == NULL); /* short words: no wild guesses */

    char out[256];
    CHECK(cfg_path_normalize("a/b/../c", out, sizeof out) == 0 && strcmp(out, "a/c") == 0);
    CHECK(cfg_path_normalize("./a//./b/", out, sizeof out) == 0 && strcmp(out, "a/b") == 0);
    CHECK(cfg_path_normalize("../../x", out, sizeof out) == 0 && strcmp(out, "../../x") == 0);
    CHECK(cfg_path_normalize("/../x", out, sizeof out) == 0 && strcmp(out, "/x") == 0);
    CHECK(cfg_path_normalize("a/..", out, sizeof out) == 0 && strcmp(out, ".") == 0);
    CHECK(cfg_path_normalize("abcdef", out, 4) == -1);
    CHECK(cfg_path_resolve("scenarios/x.yaml", "../vehicles/y.yaml", 0, out, sizeof out) == 0 &&
          strcmp(out, "vehicles/y.yaml") == 0);
    CHECK(cfg_path_resolve("/w/s/x.yaml", "v.yaml", 0, out, sizeof out) == 0 &&
          strcmp(out, "/w/s/v.yaml") == 0);
    CHECK(cfg_path_resolve("x.yaml", "v.yaml", 0, out, sizeof out) == 0 &&
          strcmp(out, "v.yaml") == 0);
    CHECK(cfg_path_resolve("s/x.yaml", "/abs/v.yaml", 0, out, sizeof out) == 0 &&
          strcmp(out, "/abs/v.yaml") == 0);
    CHECK(cfg_path_resolve("s/x.yaml", "v.yaml", 1, out, sizeof out) == 0 &&
          strcmp(out, "v.yaml") == 0);
    CHECK(cfg_path_resolve("embedded:scenarios/x.yaml", "../vehicles/y.yaml", 0, out,
                           sizeof out) == 0 &&
          strcmp(out, "embedded:vehicles/y.yaml") == 0);
    CHECK_MSG(strcmp(out, "embedded:vehicles/y.yaml") == 0, "got '%s'", out);
}

/* ---- loading good files ----------------------------------------------------------- */
TEST(config_load_minimal)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("scen.yaml", SCEN_MIN);
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->errs.n == 0);
    CHECK(strcmp(f->sc.name, "brake test") == 0);
    CHECK(strcmp(f->sc.path, sp) == 0);
    CHECK_MSG(strcmp(f->sc.vehicle_path, tmp_path("car.yaml")) == 0, "vehicle_path '%s'",
              f->sc.vehicle_path);
    CHECK(strcmp(f->sc.maneuver.def->name, "braking") == 0);
    CHECK_NEAR(f->sc.maneuver.initial_speed, 100.0 / 3.6, 1e-12);
    CHECK(f->sc.maneuver.abs == -1); /* absent: as the vehicle says */
    CHECK(f->sc.n_criteria == 1);
    CHECK(strcmp(f->sc.criteria[0].kpi, "stopping_distance_m") == 0);
    CHECK(f->sc.criteria[0].has_max && !f->sc.criteria[0].has_min);
    CHECK(f->sc.criteria[0].max == 42.0);
    CHECK(f->sc.criteria[0].line == 7 && f->sc.criteria[0].col == 3);
    CHECK(strcmp(f->veh.name, "test car") == 0);
    CHECK(f->veh.mass == 1600.0);
    CHECK(f->veh.cg_height == 0.55);
    /* everything else from the defaults */
    vd_vehicle_params *d = calloc(1, sizeof *d);
    vd_scenario *ds = calloc(1, sizeof *ds);
    vd_vehicle_defaults(d);
    vd_scenario_defaults(ds);
    CHECK(f->veh.steering.ratio == d->steering.ratio);
    CHECK(f->veh.powertrain.gearbox.n_gears == d->powertrain.gearbox.n_gears);
    CHECK(*vd_tire_param(&f->veh.tire[1], "fxm_1") == *vd_tire_param(&d->tire[1], "fxm_1"));
    CHECK(f->veh.powertrain.engine.full_load.n == d->powertrain.engine.full_load.n);
    CHECK(f->sc.simulation.dt == ds->simulation.dt);
    CHECK(f->sc.road.mu == ds->road.mu);
    free(d);
    free(ds);
    fx_free(f);
}

TEST(config_load_full_vehicle)
{
    fixture *f = fx_new();
    const char *text = VEH_MIN
        "description: |\n"
        "  A test car, every section given.\n"
        "inertia: {roll: 550 kg*m^2, pitch: 2300, yaw: 2500 kg\xc2\xb7m\xc2\xb2, xz: -20}\n"
        "dimensions: {length: 4500 mm, width: 1.8, front_overhang: 0.9, rear_overhang: 1}\n"
        "suspension:\n"
        "  front: {spring_rate: 30 kN/m, damper_bump: 2.5 kN*s/m, anti_roll_bar: 30 kN*m/rad}\n"
        "  rear:\n"
        "    spring_rate: 28 N/mm\n"
        "    unsprung_mass: 40 kg\n"
        "    roll_center_height: 120 mm\n"
        "tires:\n"
        "  front: {radius: 316 mm, dfy0_1: 0.26 1/deg}\n"
        "  rear: {radius: 0.33}\n"
        "steering: {ratio: 16, max_wheel_angle: 35 deg, time_constant: 20 ms}\n"
        "powertrain:\n"
        "  layout: rwd\n"
        "  front_share: 40 %\n"
        "  engine:\n"
        "    full_load: [[1000 rpm, 237 N*m], [1600 rpm, 370 N*m], [6000 rpm, 294 Nm]]\n"
        "    drag: [[800 rpm, -15], [6500 rpm, -45 N m]]\n"
        "    idle_speed: 750 rpm\n"
        "    max_speed: 6500 rpm\n"
        "  converter:\n"
        "    k_factor: [[0, 14], [0.9, 22], [1, 1000]]\n"
        "    torque_ratio: [[0, 2.0], [0.9, 1.0]]\n"
        "  gearbox:\n"
        "    ratios: [3.77, 2.04, 1.28, 0.94, 0.78, 0.67]\n"
        "    final_drive: 5.0\n"
        "    efficiency: 92 %\n"
        "    upshift_speed_full: 6000 rpm\n"
        "    downshift_speed: 900 rpm\n"
        "brakes: {max_pressure: 150 bar, max_torque: 4.9 kN*m, front_share: 0.7, "
        "time_constant: 30 ms}\n"
        "abs: {enabled: off, target_slip: 0.15, kp: 10, ki: 2, min_speed: 5 km/h}\n"
        "aero: {drag_coefficient: 0.3, frontal_area: 2.2 m^2, air_density: 1.2 kg/m^3}\n";
    vd_status st = load_vehicle_text(f, "full.yaml", text, NULL);
    EXPECT_OK(st, f->errs);
    vd_vehicle_params *v = &f->veh;
    CHECK(strcmp(v->description, "A test car, every section given.\n") == 0);
    CHECK(v->inertia.roll == 550 && v->inertia.pitch == 2300 && v->inertia.yaw == 2500);
    CHECK(v->inertia.xz == -20);
    CHECK_NEAR(v->dimensions.length, 4.5, 1e-12);
    CHECK(v->suspension[0].spring_rate == 30000);
    CHECK(v->suspension[0].damper_bump == 2500);
    CHECK(v->suspension[0].anti_roll_bar == 30000);
    CHECK(v->suspension[1].spring_rate == 28000);
    CHECK(v->suspension[1].unsprung_mass == 40);
    CHECK_NEAR(v->suspension[1].roll_center_height, 0.12, 1e-12);
    CHECK_NEAR(v->tire[0].radius, 0.316, 1e-12);
    CHECK_NEAR(*vd_tire_param(&v->tire[0], "dfy0_1"), 0.26 * 180 / PI, 1e-9);
    CHECK(v->tire[1].radius == 0.33);
    CHECK_NEAR(v->steering.max_wheel_angle, 35 * PI / 180, 1e-12);
    CHECK_NEAR(v->steering.time_constant, 0.02, 1e-15);
    CHECK(v->powertrain.layout == VD_RWD);
    CHECK_NEAR(v->powertrain.front_share, 0.4, 1e-15);
    const vd_curve *fl = &v->powertrain.engine.full_load;
    CHECK(fl->n == 3);
    CHECK_NEAR(fl->x[0], 1000 * PI / 30, 1e-9);
    CHECK_NEAR(fl->x[2], 6000 * PI / 30, 1e-9);
    CHECK(fl->y[1] == 370 && fl->y[2] == 294);
    CHECK(v->powertrain.engine.drag.n == 2 && v->powertrain.engine.drag.y[1] == -45);
    CHECK_NEAR(v->powertrain.engine.idle_speed, 750 * PI / 30, 1e-9);
    CHECK(v->powertrain.converter.k_factor.n == 3 &&
          v->powertrain.converter.k_factor.y[2] == 1000);
    CHECK(v->powertrain.converter.torque_ratio.n == 2);
    CHECK(v->powertrain.gearbox.n_gears == 6);
    CHECK(v->powertrain.gearbox.ratios[0] == 3.77 && v->powertrain.gearbox.ratios[5] == 0.67);
    CHECK_NEAR(v->powertrain.gearbox.efficiency, 0.92, 1e-15);
    CHECK(v->brakes.max_pressure == 150e5);
    CHECK_NEAR(v->brakes.max_torque, 4900, 1e-9);
    CHECK(v->abs.enabled == 0);
    CHECK_NEAR(v->abs.min_speed, 5 / 3.6, 1e-12);
    CHECK(v->aero.frontal_area == 2.2);
    fx_free(f);
}

TEST(config_load_full_scenario)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text(
        "s.yaml",
        "name: open loop\n"
        "description: every scenario section\n"
        "vehicle: ./car.yaml\n"
        "maneuver:\n"
        "  type: open-loop\n"
        "  initial_speed: 80 km/h\n"
        "  abs: false\n"
        "  steering: [[0, 0], [1 s, 90 deg], [1500 ms, -1 rad]]\n"
        "  throttle_table: [[0, 20 %]]\n"
        "  brake_table: [[0, 0], [2, 1]]\n"
        "road:\n"
        "  mu: 0.9\n"
        "  friction_zones:\n"
        "    - {from: 10 m, to: 60 m, mu: 0.3}\n"
        "    - {from: 60, to: 0.1 km, mu_left: 0.2, mu_right: 1.0}\n"
        "simulation: {dt: 0.5 ms, duration: 1 min, output_rate: 50 Hz, format: csv}\n"
        "external: {force: [0, 500 N, 0], moment: [0, 0, 1 kN*m], start: 2 s, end: 3 s}\n"
        "criteria:\n"
        "  max_ay_mps2: {min: 1, max: 9.5}\n"
        "  max_roll_deg: {max: 6}\n"
        "max_sideslip: 20 deg\n");
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    vd_scenario *s = &f->sc;
    CHECK(strcmp(s->description, "every scenario section") == 0);
    CHECK(strcmp(s->maneuver.def->name, "open-loop") == 0);
    CHECK(s->maneuver.abs == 0);
    const vd_table *steer = vd_maneuver_field(&s->maneuver, "steering");
    const vd_table *thr = vd_maneuver_field(&s->maneuver, "throttle_table");
    const vd_table *brk = vd_maneuver_field(&s->maneuver, "brake_table");
    CHECK(steer && thr && brk);
    CHECK(steer->n == 3);
    CHECK_NEAR(steer->y[1], PI / 2, 1e-12);
    CHECK_NEAR(steer->x[2], 1.5, 1e-12);
    CHECK(thr->n == 1 && thr->y[0] == 0.2);
    CHECK(brk->n == 2);
    CHECK(vd_maneuver_field(&s->maneuver, "speeds") == NULL); /* not an open-loop key */
    CHECK(s->road.mu == 0.9);
    CHECK(s->road.n_zones == 2);
    CHECK(s->road.zones[0].from == 10 && s->road.zones[0].to == 60);
    CHECK(s->road.zones[0].mu_left == 0.3 && s->road.zones[0].mu_right == 0.3);
    CHECK(s->road.zones[1].to == 100 && s->road.zones[1].mu_left == 0.2 &&
          s->road.zones[1].mu_right == 1.0);
    CHECK_NEAR(s->simulation.dt, 0.5e-3, 1e-15);
    CHECK(s->simulation.duration == 60);
    CHECK(s->simulation.output_rate == 50);
    CHECK(s->simulation.format == VD_FMT_CSV);
    CHECK(s->external.force[1] == 500 && s->external.moment[2] == 1000);
    CHECK(s->external.start == 2 && s->external.end == 3);
    CHECK(s->n_criteria == 2);
    CHECK(s->criteria[0].has_min && s->criteria[0].min == 1 && s->criteria[0].max == 9.5);
    CHECK(strcmp(s->criteria[1].kpi, "max_roll_deg") == 0 && !s->criteria[1].has_min);
    CHECK_NEAR(s->max_sideslip, 20 * PI / 180, 1e-12);
    fx_free(f);
}

/* ---- strictness -------------------------------------------------------------------- */
TEST(config_unknown_key)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "name: x\n"
                                     "mass: 1600\n"
                                     "cg_height: 0.5\n"
                                     "wheelbse: 2.6\n"
                                     "cg_to_front_axle: 1.1\n"
                                     "track_front: 1.5\n"
                                     "track_rear: 1.5\n"
                                     "Steering: {ratio: 15}\n"
                                     "suspension:\n"
                                     "  front: {sprng_rate: 1}\n"
                                     "zzzzzz: 1\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 4, 1, "unknown key 'wheelbse' in vehicle (did you mean 'wheelbase'?)");
    EXPECT_ERR(f->errs, p, 8, 1, "unknown key 'Steering' in vehicle (did you mean 'steering'?)");
    EXPECT_ERR(f->errs, p, 10, 11,
               "unknown key 'sprng_rate' in vehicle.suspension.front (did you mean "
               "'spring_rate'?)");
    EXPECT_ERR(f->errs, p, 11, 1,
               "unknown key 'zzzzzz' in vehicle (valid keys: name, description, mass,");
    /* the typo's "did you mean" says it: no second error for the missing key */
    CHECK(find_err(&f->errs, p, -1, -1, "missing required key 'wheelbase'") < 0);
    CHECK(f->errs.n == 4);
    /* the full line as `vdtest validate` prints it */
    vd_error_format(&f->errs.e[find_err(&f->errs, p, 4, 1, "wheelbse")], f->buf, sizeof f->buf);
    char want[1200];
    snprintf(want, sizeof want,
             "%s:4:1: unknown key 'wheelbse' in vehicle (did you mean 'wheelbase'?)", p);
    CHECK_MSG(strcmp(f->buf, want) == 0, "got '%s'", f->buf);
    fx_free(f);
}

TEST(config_duplicate_key)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     VEH_MIN "mass: 1500\n"
                                             "abs:\n"
                                             "  kp: 1\n"
                                             "  kp: 2\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 8, 1, "duplicate key 'mass' (first at 2:1)");
    EXPECT_ERR(f->errs, p, 11, 3, "duplicate key 'kp' (first at 10:3)");
    CHECK(f->errs.n == 2);
    fx_free(f);
}

TEST(config_missing_required)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "# a comment first\n"
                                     "name: x\n"
                                     "cg_height: 0.5\n"
                                     "wheelbase: 2.6\n"
                                     "cg_to_front_axle: 1.1\n"
                                     "track_front: 1.5\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 2, 1, "missing required key 'mass' in vehicle");
    EXPECT_ERR(f->errs, p, 2, 1, "missing required key 'track_rear' in vehicle");
    CHECK(f->errs.n == 2);

    /* scenario: maneuver.type, and the vehicle */
    memset(&f->errs, 0, sizeof f->errs);
    const char *sp = write_text("s.yaml", "name: s\n"
                                          "maneuver:\n"
                                          "  initial_speed: 10\n");
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, sp, 3, 3, "missing required key 'type' in maneuver");
    EXPECT_ERR(f->errs, sp, 1, 1, "missing required key 'vehicle' in scenario");
    /* an empty name is no name */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "v2.yaml", "name: ''\n" VEH_REST, &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 7, "name: must not be empty");
    fx_free(f);
}

TEST(config_wrong_type)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "name: [a, b]\n"              /* 1 */
                                     "mass: {value: 1600}\n"       /* 2 */
                                     "cg_height: \"0.55\"\n"       /* 3 */
                                     "wheelbase: abc\n"            /* 4 */
                                     "cg_to_front_axle: [1.1]\n"   /* 5 */
                                     "track_front: \n"             /* 6 */
                                     "track_rear: 1.5\n"           /* 7 */
                                     "suspension: [1, 2]\n"        /* 8 */
                                     "abs: {enabled: maybe}\n"     /* 9 */
                                     "powertrain: {layout: 4wd}\n" /* 10 */
                                     "tires: {front: 3}\n",        /* 11 */
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 7, "vehicle.name: expected text, found a list");
    EXPECT_ERR(f->errs, p, 2, 7, "vehicle.mass: expected a number in kg, found a mapping");
    EXPECT_ERR(f->errs, p, 3, 12,
               "vehicle.cg_height: expected a number in m, found the string \"0.55\"");
    EXPECT_ERR(f->errs, p, 4, 12, "vehicle.wheelbase: expected a number in m, found 'abc'");
    EXPECT_ERR(f->errs, p, 5, 19,
               "vehicle.cg_to_front_axle: expected a number in m, found a list");
    EXPECT_ERR(f->errs, p, 6, -1, "vehicle.track_front: expected a number in m, found no value");
    EXPECT_ERR(f->errs, p, 8, 13, "vehicle.suspension: expected a mapping, found a list");
    EXPECT_ERR(f->errs, p, 9, 16, "vehicle.abs.enabled: expected true or false, found 'maybe'");
    EXPECT_ERR(f->errs, p, 10, 22,
               "vehicle.powertrain.layout: unknown value '4wd' (did you mean 'fwd'?)");
    EXPECT_ERR(f->errs, p, 11, 16, "vehicle.tires.front: expected a mapping, found '3'");
    CHECK(f->errs.n == 10);
    fx_free(f);
}

TEST(config_out_of_range)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "name: x\n"
                                     "mass: -5\n"
                                     "cg_height: 6 m\n"
                                     "wheelbase: 0.5\n"
                                     "cg_to_front_axle: 1.1\n"
                                     "track_front: 1.5\n"
                                     "track_rear: 1.5\n"
                                     "powertrain: {gearbox: {efficiency: 110 %, ratios: []}}\n"
                                     "steering: {max_wheel_angle: 100 deg}\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 2, 7,
               "vehicle.mass: must be > 0 kg (got -5); allowed: (0, 100000] kg");
    EXPECT_ERR(f->errs, p, 3, 12, "vehicle.cg_height: must be <= 5 m (got 6 m = 6 m)");
    EXPECT_ERR(f->errs, p, 4, 12, "vehicle.wheelbase: must be > 0.5 m (got 0.5)");
    EXPECT_ERR(
        f->errs, p, 8, 36,
        "vehicle.powertrain.gearbox.efficiency: must be <= 1 (got 110 % = 1.1); allowed: (0, 1]");
    EXPECT_ERR(f->errs, p, 8, 51,
               "vehicle.powertrain.gearbox.ratios: needs 1 to 10 values, found 0");
    EXPECT_ERR(
        f->errs, p, 9, 29,
        "vehicle.steering.max_wheel_angle: must be <= 1.5708 rad (got 100 deg = 1.74533 rad)");
    CHECK_MSG(f->errs.n == 6, "%d errors, 6 expected", f->errs.n); /* and no others */

    memset(&f->errs, 0, sizeof f->errs);
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", SCEN_MIN "simulation: {dt: 10 ms}\n"
                                                   "road: {mu: 0}\n"
                                                   "max_sideslip: -1 deg\n");
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(
        f->errs, sp, 8, 18,
        "simulation.dt: must be <= 0.005 s (got 10 ms = 0.01 s); allowed: [2e-05, 0.005] s");
    EXPECT_ERR(f->errs, sp, 9, 12, "road.mu: must be > 0 (got 0)");
    EXPECT_ERR(f->errs, sp, 10, 15, "max_sideslip: must be > 0 rad");
    fx_free(f);
}

TEST(config_non_finite)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "name: x\n"
                                     "mass: .nan\n"
                                     "cg_height: .inf\n"
                                     "wheelbase: 1e999\n"
                                     "cg_to_front_axle: nan\n"
                                     "track_front: -.inf m\n"
                                     "track_rear: inf\n"
                                     "powertrain: {engine: {full_load: [[0, 1], [.NaN, 2]]}}\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 2, 7, "vehicle.mass: value must be finite (got '.nan')");
    EXPECT_ERR(f->errs, p, 3, 12, "vehicle.cg_height: value must be finite");
    EXPECT_ERR(f->errs, p, 4, 12, "vehicle.wheelbase: value must be finite (got '1e999')");
    EXPECT_ERR(f->errs, p, 5, 19, "vehicle.cg_to_front_axle: value must be finite");
    EXPECT_ERR(f->errs, p, 6, 14, "vehicle.track_front: value must be finite");
    EXPECT_ERR(f->errs, p, 7, 13, "vehicle.track_rear: value must be finite");
    EXPECT_ERR(f->errs, p, 8, 44,
               "vehicle.powertrain.engine.full_load[1][0]: value must be finite (got '.NaN')");
    CHECK(f->errs.n == 7);
    fx_free(f);
}

TEST(config_wrong_unit)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(
        f, "v.yaml",
        "name: x\n"
        "mass: 1600 kgs\n"
        "cg_height: 0.5\n"
        "wheelbase: 2.6 km/h\n"
        "cg_to_front_axle: 1.1\n"
        "track_front: 1.5\n"
        "track_rear: 1.5\n"
        "powertrain: {front_share: 3 kg, engine: {full_load: [[1000 N*m, 200], [2000 rpm, 300]]}}\n",
        &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 4, 12,
               "vehicle.wheelbase: 'km/h' is a speed; wheelbase takes a length: m, mm, cm, km");
    EXPECT_ERR(f->errs, p, 2, 7, "vehicle.mass: unknown unit 'kgs'; mass takes a mass: kg, g, t");
    EXPECT_ERR(
        f->errs, p, 8, 27,
        "vehicle.powertrain.front_share: 'kg' is a mass; front_share takes a plain number (or %)");
    EXPECT_ERR(
        f->errs, p, 8, 55,
        "vehicle.powertrain.engine.full_load[0][0]: 'N*m' is a torque; full_load x takes an angular velocity: rad/s, deg/s, rpm");
    fx_free(f);
}

/* ---- hostile and broken input -------------------------------------------------------- */
TEST(config_non_utf8)
{
    fixture *f = fx_new();
    const char *p;
    /* "café" in Latin-1 */
    vd_status st = load_vehicle_text(f, "v.yaml", "mass: 1\nname: caf\xe9\n", &p);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(
        f->errs, p, 2, 10,
        "while reading the file as UTF-8 text: incomplete UTF-8 octet sequence (the file must be UTF-8 encoded)");
    fx_free(f);
}

TEST(config_binary_garbage)
{
    fixture *f = fx_new();
    unsigned char junk[4096];
    unsigned x = 12345;
    for (size_t i = 0; i < sizeof junk; i++) {
        x = x * 1103515245u + 12345u;
        junk[i] = (unsigned char)(x >> 16);
    }
    memcpy(junk,
           "\x7f"
           "ELF\x02\x01\x01\x00",
           8);
    const char *p = write_bytes("v.bin", junk, sizeof junk);
    double t0 = now_s();
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(now_s() - t0 < 0.5);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(
        f->errs, p, 1, 1,
        "while reading the file as UTF-8 text: control characters are not allowed #x7F (is this a binary file?)");
    /* NUL bytes in otherwise fine text */
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(write_bytes("nul.yaml", "name: a\0b\n", 10), NULL, 0, &f->veh,
                                &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, NULL, 1, 8, "control characters are not allowed #x00");
    fx_free(f);
}

TEST(config_empty_and_truncated)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "empty.yaml", "", &p);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(f->errs, p, 1, 1, "empty document (expected a mapping)");
    vd_error_format(&f->errs.e[0], f->buf, sizeof f->buf);
    char want[1200];
    snprintf(want, sizeof want, "%s:1:1: empty document (expected a mapping)", p);
    CHECK_MSG(strcmp(f->buf, want) == 0, "got '%s'", f->buf);

    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "comments.yaml", "# only a comment\n\n---\n", &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 1, "empty document (expected a mapping)");

    /* cut in a flow list */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "cut.yaml",
                           "name: x\nmass: 1600\npowertrain:\n  gearbox:\n    ratios: [3.7, 2.1,",
                           &p);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(f->errs, p, 5, 23,
               "while parsing a flow node at 5:23: did not find expected node content");
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "cut1.yaml",
                           "name: x\nmass: 1600\npowertrain:\n  gearbox:\n    ratios: [3.7, 2.1\n",
                           &p);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(f->errs, p, 6, 1,
               "while parsing a flow sequence at 5:13: did not find expected ',' or ']'");
    /* cut in a quoted string */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "cut2.yaml", "name: \"test ca", &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, -1,
               "while scanning a quoted scalar at 1:7: found unexpected end of stream");
    /* bad indentation */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "indent.yaml", "name: x\n  mass: 1\n", &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 2, 7, "mapping values are not allowed in this context");
    /* top level not a mapping, two documents */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "list.yaml", "- 1\n- 2\n", &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 1, "expected a mapping of keys at the top level, found a list");
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "two.yaml", VEH_MIN "---\nname: y\n", &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 8, 1, "a second YAML document starts here");
    /* not there, a directory */
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(tmp_path("nope.yaml"), NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, tmp_path("nope.yaml"), 0, 0, "cannot open: No such file or directory");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(vd_test_tmpdir(), NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, vd_test_tmpdir(), 0, 0, "Is a directory");
    fx_free(f);
}

TEST(config_deep_nesting)
{
    fixture *f = fx_new();
    size_t n = 10000;
    char *text = malloc(n + 8);
    memcpy(text, "a: ", 3);
    memset(text + 3, '[', n);
    text[3 + n] = '\n';
    const char *p = write_bytes("deep.yaml", text, n + 4);
    free(text);
    double t0 = now_s();
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    double dt = now_s() - t0;
    CHECK(st == VD_ERR_INPUT);
    /* a bound only against the unguarded path (a parser recursing 10 000
     * levels deep): 0.46 s under valgrind on a loaded machine, so 10 s */
    CHECK_MSG(dt < 10.0, "took %.3f s", dt);
    CHECK(f->errs.n == 1);
    /* the root mapping is level 1, the 32nd '[' (column 35) would be 33 */
    EXPECT_ERR(f->errs, p, 1, 35, "nesting deeper than 32 levels of mappings and lists");
    /* 32 levels are fine (as YAML; the schema then rejects the key) */
    memset(&f->errs, 0, sizeof f->errs);
    char ok[128] = "zz: ";
    for (int i = 0; i < 31; i++)
        strcat(ok, "[");
    for (int i = 0; i < 31; i++)
        strcat(ok, "]");
    strcat(ok, "\n");
    st = load_vehicle_text(f, "ok.yaml", ok, &p);
    EXPECT_ERR(f->errs, p, 1, 1, "unknown key 'zz' in vehicle");
    CHECK(find_err(&f->errs, NULL, -1, -1, "nesting") < 0);
    fx_free(f);
}

TEST(config_alias_bomb)
{
    fixture *f = fx_new();
    /* "billion laughs": 10 levels of 10 aliases = 10^10 nodes expanded */
    char text[4096] = "name: x\n";
    strcat(text, "a0: &a0 [lol, lol, lol, lol, lol, lol, lol, lol, lol, lol]\n");
    for (int l = 1; l < 10; l++) {
        char line[256];
        int o = snprintf(line, sizeof line, "a%d: &a%d [", l, l);
        for (int k = 0; k < 10; k++)
            o += snprintf(line + o, sizeof line - (size_t)o, "%s*a%d", k ? ", " : "", l - 1);
        snprintf(line + o, sizeof line - (size_t)o, "]\n");
        strcat(text, line);
    }
    const char *p;
    double t0 = now_s();
    vd_status st = load_vehicle_text(f, "bomb.yaml", text, &p);
    double dt = now_s() - t0;
    CHECK(st == VD_ERR_INPUT);
    /* a bound only against expanding the 10^10 nodes (hours): the node
     * budget stops it in ~10 ms, 0.46 s under valgrind on a loaded
     * machine, so 10 s; the message below says which guard stopped it */
    CHECK_MSG(dt < 10.0, "took %.3f s", dt);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(
        f->errs, p, 6, -1,
        "too many YAML nodes (more than 100000, aliases counted as the nodes they expand to; an alias bomb?)");
    vd_test_report("alias bomb rejected in %.1f ms", dt * 1e3);

    /* plain aliases: a shared tire, overridden on one axle only */
    memset(&f->errs, 0, sizeof f->errs);
    const char *vp = write_text("alias.yaml",
                                VEH_MIN "tires:\n"
                                        "  front: &tire {radius: 0.33 m, width: 205 mm}\n"
                                        "  rear: *tire\n"
                                        "track: &tr 1.6 m\n");
    st = vd_config_load_vehicle(vp, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT); /* 'track' is no key: the alias itself was fine */
    EXPECT_ERR(f->errs, vp, 11, 1,
               "unknown key 'track' in vehicle (did you mean 'track_front'?)");
    vp = write_text("alias2.yaml", VEH_MIN "tires:\n"
                                           "  front: &tire {radius: 0.33 m, width: 205 mm}\n"
                                           "  rear: *tire\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(vp, NULL, 0, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.tire[0].radius == 0.33 && f->veh.tire[1].radius == 0.33);
    CHECK_NEAR(f->veh.tire[1].width, 0.205, 1e-15);
    vd_override ov = {"vehicle.tires.rear.radius", "350 mm"};
    st = vd_config_load_vehicle(vp, &ov, 1, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.tire[0].radius == 0.33);
    CHECK_NEAR(f->veh.tire[1].radius, 0.35, 1e-15);
    /* an alias to nothing, an alias inside its own anchor */
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "undef.yaml", "name: *nope\n", &p);
    EXPECT_ERR(f->errs, p, 1, 7, "alias '*nope' has no anchor '&nope' before it");
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "rec.yaml", "name: &r [1, *r]\n", &p);
    EXPECT_ERR(f->errs, p, 1, 14, "recursive alias");
    fx_free(f);
}

TEST(config_huge_file)
{
    fixture *f = fx_new();
    const char *p = tmp_path("huge.yaml");
    int fd = open(p, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    CHECK(fd >= 0);
    if (fd >= 0) {
        CHECK(ftruncate(fd, 100L * 1024 * 1024) == 0); /* sparse: no disk, no time */
        close(fd);
    }
    double t0 = now_s();
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    double dt = now_s() - t0;
    CHECK(st == VD_ERR_INPUT);
    /* a bound only against reading and parsing the 100 MB (the message
     * says the size check refused it); generous for valgrind */
    CHECK_MSG(dt < 5.0, "took %.3f s", dt);
    EXPECT_ERR(f->errs, p, 1, 1, "file too large (104857600 bytes or more; at most 1048576)");
    /* validate takes the same path */
    memset(&f->errs, 0, sizeof f->errs);
    CHECK(vd_config_validate_file(p, &f->errs) == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 1, "file too large");
    /* a stream that is not a regular file stops at the limit */
    if (access("/dev/zero", R_OK) == 0) {
        memset(&f->errs, 0, sizeof f->errs);
        t0 = now_s();
        st = vd_config_load_vehicle("/dev/zero", NULL, 0, &f->veh, &f->errs);
        CHECK(st == VD_ERR_INPUT);
        CHECK(now_s() - t0 < 0.5);
        EXPECT_ERR(f->errs, "/dev/zero", 1, 1, "file too large (1048577 bytes or more");
    }
    /* just below the limit is read (and then judged as YAML) */
    memset(&f->errs, 0, sizeof f->errs);
    size_t n = 1024 * 1024;
    char *big = malloc(n);
    memset(big, ' ', n);
    memcpy(big, VEH_MIN, strlen(VEH_MIN));
    big[n - 1] = '\n';
    st = vd_config_load_vehicle(write_bytes("big.yaml", big, n), NULL, 0, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    free(big);
    fx_free(f);
}

TEST(config_many_errors_sorted)
{
    fixture *f = fx_new();
    char text[8192] = "track_rear: -1\n" /* line 1: bound after mass, reported first */
                      "name: x\n"
                      "mass: -1\n"
                      "cg_height: 0.5\n"
                      "wheelbase: 2.6\n"
                      "cg_to_front_axle: 1.1\n"
                      "track_front: 1.5\n";
    const char *p = write_text("v.yaml", text);
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 2);
    CHECK(f->errs.e[0].line == 1 && f->errs.e[1].line == 3);
    for (int i = 0; i < 40; i++) {
        char line[64];
        snprintf(line, sizeof line, "zz%02d: 1\n", i);
        strcat(text, line);
    }
    memset(&f->errs, 0, sizeof f->errs);
    p = write_text("v2.yaml", text);
    st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == VD_MAX_ERRORS);
    CHECK_MSG(f->errs.dropped == 42 - VD_MAX_ERRORS, "dropped %d", f->errs.dropped);
    for (int i = 1; i < f->errs.n; i++)
        CHECK(f->errs.e[i].line > f->errs.e[i - 1].line);
    fx_free(f);
}

/* ---- curves, lists, zones, criteria, enums ------------------------------------------------ */
TEST(config_curves_and_lists)
{
    fixture *f = fx_new();
    char text[16384] = VEH_MIN
        "powertrain:\n"                                                  /* 8 */
        "  engine:\n"                                                    /* 9 */
        "    full_load: [[1000 rpm, 200], [900 rpm, 300]]\n"             /* 10 */
        "    drag: [[0, -10]]\n"                                         /* 11 */
        "  converter:\n"                                                 /* 12 */
        "    k_factor: [[0, 1], [1, 2, 3]]\n"                            /* 13 */
        "    torque_ratio: {a: 1}\n"                                     /* 14 */
        "  gearbox:\n"                                                   /* 15 */
        "    ratios: [4, 3, 2, 1, 0.9, 0.8, 0.7, 0.6, 0.5, 0.4, 0.3]\n"; /* 16 */
    const char *p = write_text("v.yaml", text);
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(
        f->errs, p, 10, 35,
        "vehicle.powertrain.engine.full_load[1][0]: x must be strictly increasing (got 94.2478 after 104.72)");
    EXPECT_ERR(f->errs, p, 11, 11,
               "vehicle.powertrain.engine.drag: needs at least 2 points [x, y], found 1");
    EXPECT_ERR(
        f->errs, p, 13, 24,
        "vehicle.powertrain.converter.k_factor[1]: expected a point [x, y], found a list of 3");
    EXPECT_ERR(
        f->errs, p, 14, 19,
        "vehicle.powertrain.converter.torque_ratio: expected a list of [x, y] points, found a mapping");
    EXPECT_ERR(f->errs, p, 16, 13,
               "vehicle.powertrain.gearbox.ratios: needs 1 to 10 values, found 11");
    CHECK(f->errs.n == 5);
    /* 65 points is one too many */
    strcpy(text, VEH_MIN "powertrain: {engine: {full_load: [");
    for (int i = 0; i <= VD_MAX_CURVE; i++) {
        char pt[32];
        snprintf(pt, sizeof pt, "%s[%d, 100]", i ? ", " : "", 100 + i);
        strcat(text, pt);
    }
    strcat(text, "]}}\n");
    memset(&f->errs, 0, sizeof f->errs);
    p = write_text("v2.yaml", text);
    st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 8, 34, "full_load: too many points (65; at most 64)");
    /* a one-point table is fine for a scenario; a zero-point one is not */
    write_text("car.yaml", VEH_MIN);
    const char *sp =
        write_text("s.yaml",
                   "name: s\nvehicle: car.yaml\n"
                   "maneuver: {type: open-loop, throttle_table: [[0, 0.5]], brake_table: []}\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    EXPECT_ERR(f->errs, sp, 3, 70,
               "maneuver.brake_table: needs at least 1 point [x, y], found 0");
    const vd_table *thr = vd_maneuver_field(&f->sc.maneuver, "throttle_table");
    CHECK(thr && thr->n == 1 && thr->y[0] == 0.5);
    fx_free(f);
}

TEST(config_zones_and_external)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", SCEN_MIN
                                "road:\n"                                          /* 8 */
                                "  friction_zones:\n"                              /* 9 */
                                "    - {from: 0, to: 10, mu: 0.3, mu_left: 0.2}\n" /* 10 */
                                "    - {from: 20, to: 10, mu: 0.3}\n"              /* 11 */
                                "    - {from: 30, to: 40, mu_left: 0.3}\n"         /* 12 */
                                "    - {from: 50, to: 60, mu: 0.3, muu: 1}\n"      /* 13 */
                                "    - {from: 70, to: 80, mu: 0.3}\n"              /* 14 */
                                "    - {from: 75, to: 90, mu: 0.5}\n"              /* 15 */
                                "external: {start: 5, end: 2, force: [1, 2]}\n");  /* 16 */
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(
        f->errs, sp, 10, 25,
        "road.friction_zones[0]: give either mu (both sides) or mu_left and mu_right, not both");
    EXPECT_ERR(f->errs, sp, 11, 22,
               "road.friction_zones[1].to: must be greater than from (got from 20 m, to 10 m)");
    EXPECT_ERR(f->errs, sp, 12, 7,
               "road.friction_zones[2]: missing mu_right (or give mu for both sides)");
    EXPECT_ERR(f->errs, sp, 13, 35,
               "unknown key 'muu' in road.friction_zones[3] (did you mean 'mu'?)");
    EXPECT_ERR(f->errs, sp, 15, 7,
               "road.friction_zones[5]: overlaps road.friction_zones[4] (70..80 m)");
    EXPECT_ERR(f->errs, sp, 16, 37, "external.force: expected 3 values [x, y, z], found 2");
    EXPECT_ERR(f->errs, sp, 16, 27, "external.end: must not be before external.start");
    fx_free(f);
}

TEST(config_criteria)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", "name: s\n"
                                          "vehicle: car.yaml\n"
                                          "maneuver: {type: braking}\n"
                                          "criteria:\n"
                                          "  stoping_distance_m: {max: 40}\n" /* 5 */
                                          "  mfdd_mps2: {}\n"                 /* 6 */
                                          "  time_to_stop_s: {max: 3 kg}\n"   /* 7 */
                                          "  max_ay_mps2: {min: 5, max: 2}\n" /* 8 */
                                          "  final_speed_kmh: {mx: 1}\n"      /* 9 */
                                          "  qqqqqqqqq: {max: 1}\n");         /* 10 */
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(
        f->errs, sp, 5, 3,
        "criteria: unknown KPI 'stoping_distance_m' for a braking maneuver (did you mean 'stopping_distance_m'?)");
    EXPECT_ERR(f->errs, sp, 6, 14, "criteria.mfdd_mps2: give min, max or both");
    EXPECT_ERR(f->errs, sp, 7, 25,
               "criteria.time_to_stop_s.max: 'kg' is a mass; max takes a time: s, ms, min, h");
    EXPECT_ERR(f->errs, sp, 8, 16, "criteria.max_ay_mps2: min 5 is greater than max 2");
    EXPECT_ERR(f->errs, sp, 9, 21,
               "unknown key 'mx' in criteria.final_speed_kmh (valid keys: min, max)");
    EXPECT_ERR(
        f->errs, sp, 10, 3,
        "criteria: unknown KPI 'qqqqqqqqq' for a braking maneuver (it computes: stopping_distance_m,");
    CHECK(f->errs.n == 6);
    /* limits with a unit are converted to the KPI's unit (the suffix of its
     * name); a plain number is in that unit; off removes a criterion */
    sp = write_text("s3.yaml", "name: s\nvehicle: car.yaml\nmaneuver: {type: braking}\n"
                               "criteria:\n"
                               "  brake_speed_kmh: {min: 27 m/s, max: 110}\n"
                               "  stopping_distance_m: {max: 4000 cm}\n"
                               "  max_yaw_deg: {max: 0.1 rad}\n"
                               "  abs_slip_mean: {max: 25 %}\n"
                               "  time_to_stop_s: off\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->sc.n_criteria == 4);
    CHECK_NEAR(f->sc.criteria[0].min, 27 * 3.6, 1e-9);
    CHECK(f->sc.criteria[0].max == 110);
    CHECK_NEAR(f->sc.criteria[1].max, 40, 1e-12);
    CHECK_NEAR(f->sc.criteria[2].max, 0.1 * 180 / PI, 1e-9);
    CHECK_NEAR(f->sc.criteria[3].max, 0.25, 1e-15);
    /* --set criteria.X=off on a criterion the scenario never had */
    vd_override off = {"criteria.mfdd_mps2", "off"};
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, &off, 1, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set criteria.mfdd_mps2=off", 0, 0,
               "criteria.mfdd_mps2: the scenario has no criterion on mfdd_mps2 to switch off");
    vd_override off2 = {"criteria.stopping_distance_m", "off"};
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, &off2, 1, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->sc.n_criteria == 3);
    /* KPIs depend on the maneuver type */
    sp = write_text("s2.yaml", "name: s\nvehicle: car.yaml\nmaneuver: {type: acceleration}\n"
                               "criteria: {t_0_100_kmh_s: {max: 12}, max_roll_deg: {max: 5}}\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->sc.n_criteria == 2 && f->sc.criteria[0].max == 12);
    fx_free(f);
}

TEST(config_enums_and_booleans)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN "abs: {enabled: yes}\npowertrain: {layout: awd}\n");
    const char *sp = write_text("s.yaml", "name: s\n"
                                          "vehicle: car.yaml\n"
                                          "maneuver: {type: step-steer, abs: on}\n"
                                          "simulation: {format: csv.gz}\n");
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.abs.enabled == 1);
    CHECK(f->veh.powertrain.layout == VD_AWD);
    CHECK(strcmp(f->sc.maneuver.def->name, "step-steer") == 0);
    CHECK(f->sc.maneuver.abs == 1);
    CHECK(f->sc.simulation.format == VD_FMT_CSV_GZ);
    sp = write_text("s2.yaml", "name: s\n"
                               "vehicle: car.yaml\n"
                               "maneuver: {type: brakeing, abs: \"true\"}\n"
                               "simulation: {format: gz}\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, sp, 3, 18,
               "maneuver.type: unknown maneuver type 'brakeing' (did you mean 'braking'?)");
    EXPECT_ERR(f->errs, sp, 3, 33,
               "maneuver.abs: expected true or false, found the string \"true\"");
    EXPECT_ERR(f->errs, sp, 4, 22,
               "simulation.format: unknown value 'gz' (expected one of csv, csv.gz)");
    fx_free(f);
}

TEST(config_strings)
{
    fixture *f = fx_new();
    char text[1024] = "name: ";
    for (int i = 0; i < 130; i++)
        strcat(text, "x");
    strcat(text, "\n");
    strcat(text, VEH_REST);
    const char *p = write_text("v.yaml", text);
    vd_status st = vd_config_load_vehicle(p, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 7, "vehicle.name: too long (130 bytes; at most 127)");
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "v2.yaml", "name: \"a\\0b\"\n" VEH_REST, &p);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, p, 1, 7, "vehicle.name: text contains a NUL byte");
    memset(&f->errs, 0, sizeof f->errs);
    st = load_vehicle_text(f, "v3.yaml", "name: 320i\n" VEH_REST, &p);
    EXPECT_OK(st, f->errs);
    CHECK(strcmp(f->veh.name, "320i") == 0);
    fx_free(f);
}

/* ---- files: vehicle path, vehicle errors, vehicle check, validate ------------------------ */
TEST(config_vehicle_path)
{
    fixture *f = fx_new();
    write_text("vehicles/car.yaml", VEH_MIN);
    const char *sp = write_text("scenarios/sub/s.yaml",
                                "name: s\n"
                                "vehicle: ../.././vehicles/../vehicles/car.yaml\n"
                                "maneuver: {type: braking}\n");
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    char want[1100];
    snprintf(want, sizeof want, "%s/vehicles/car.yaml", vd_test_tmpdir());
    CHECK_MSG(strcmp(f->sc.vehicle_path, want) == 0, "vehicle_path '%s'", f->sc.vehicle_path);

    /* a missing vehicle file is reported at the scenario's key */
    sp = write_text("scenarios/s2.yaml", "name: s\n"
                                         "vehicle: ../vehicles/x.yaml\n"
                                         "maneuver: {type: braking}\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    char msg[1400];
    snprintf(msg, sizeof msg,
             "vehicle: cannot open '../vehicles/x.yaml' (resolved to %s/vehicles/x.yaml): No such "
             "file or directory",
             vd_test_tmpdir());
    if (vd_test_tmpdir()[0] == '/')
        EXPECT_ERR(f->errs, sp, 2, 10, msg);
    else
        EXPECT_ERR(f->errs, sp, 2, 10,
                   "vehicle: cannot open '../vehicles/x.yaml' (resolved to /");

    /* errors inside the vehicle file carry the vehicle file's name */
    write_text("vehicles/bad.yaml", VEH_MIN "mass: 1\n");
    sp = write_text("scenarios/s3.yaml", "name: s\n"
                                         "vehicle: ../vehicles/bad.yaml\n"
                                         "maneuver: {type: braking, initial_speed: -1}\n");
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 2);
    snprintf(want, sizeof want, "%s/vehicles/bad.yaml", vd_test_tmpdir());
    EXPECT_ERR(f->errs, sp, 3, 42, "maneuver.initial_speed: must be >= 0 m/s (got -1)");
    EXPECT_ERR(f->errs, want, 8, 1, "duplicate key 'mass' (first at 2:1)");
    CHECK(strcmp(f->errs.e[0].file, sp) == 0); /* the scenario's errors first */
    fx_free(f);
}

TEST(config_vehicle_check_position)
{
    fixture *f = fx_new();
    const char *p;
    vd_status st = load_vehicle_text(f, "v.yaml",
                                     "name: x\n"
                                     "mass: 1600\n"
                                     "cg_height: 0.5\n"
                                     "wheelbase: 2.6\n"
                                     "cg_to_front_axle: 2.8\n"
                                     "track_front: 1.5\n"
                                     "track_rear: 1.5\n",
                                     &p);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == 1);
    /* vd_vehicle_check names the key; the loader finds its position */
    EXPECT_ERR(f->errs, p, 5, 19, "vehicle.cg_to_front_axle:");
    fx_free(f);
}

TEST(config_validate_file)
{
    fixture *f = fx_new();
    const char *vp = write_text("car.yaml", VEH_MIN);
    CHECK(vd_config_validate_file(vp, &f->errs) == VD_OK);
    CHECK(f->errs.n == 0);
    const char *sp = write_text("s.yaml", SCEN_MIN);
    CHECK(vd_config_validate_file(sp, &f->errs) == VD_OK);
    const char *bp = write_text("bad.yaml", SCEN_MIN "  bogus_kpi: {max: 1}\n");
    CHECK(vd_config_validate_file(bp, &f->errs) == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, bp, 8, 3, "unknown KPI 'bogus_kpi'");
    const char *np = write_text("neither.yaml", "name: x\nfoo: 1\n");
    CHECK(vd_config_validate_file(np, &f->errs) == VD_ERR_INPUT);
    EXPECT_ERR(
        f->errs, np, 1, 1,
        "cannot tell whether this is a vehicle or a scenario file (no 'maneuver' or 'mass' key)");
    const char *wp = write_text("wb.yaml", "name: x\nwheelbase: 2.6\n");
    CHECK(vd_config_validate_file(wp, &f->errs) == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, wp, 1, 1, "missing required key 'mass' in vehicle");
    fx_free(f);
}

/* ---- overrides ----------------------------------------------------------------------------- */
TEST(config_override_good)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN "suspension: {front: {spring_rate: 25000}}\n");
    const char *other = write_text("other.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", SCEN_MIN);
    vd_override ov[] = {
        {"vehicle.suspension.front.spring_rate", "30 kN/m"}, /* replace */
        {"vehicle.suspension.rear.spring_rate", "28 N/mm"},  /* insert */
        {"vehicle.cg_height", "0.9 m"},
        {"vehicle.powertrain.gearbox.ratios", "[3, 2, 1.5]"},
        {"maneuver.initial_speed", "55 km/h"},
        {"simulation.dt", "0.5 ms"},
        {"criteria.stopping_distance_m.max", "40"},
        {"criteria.mfdd_mps2", "{min: 8}"},
        {"road.mu", "30 %"},
        {"road.friction_zones", "[{from: 10, to: 20, mu: 0.2}]"},
        {"maneuver.abs", "off"},
    };
    int n = (int)(sizeof ov / sizeof ov[0]);
    vd_status st = vd_config_load(sp, ov, n, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.suspension[0].spring_rate == 30000);
    CHECK(f->veh.suspension[1].spring_rate == 28000);
    CHECK(f->veh.cg_height == 0.9);
    CHECK(f->veh.powertrain.gearbox.n_gears == 3 && f->veh.powertrain.gearbox.ratios[2] == 1.5);
    CHECK_NEAR(f->sc.maneuver.initial_speed, 55 / 3.6, 1e-12);
    CHECK_NEAR(f->sc.simulation.dt, 0.5e-3, 1e-15);
    CHECK(f->sc.n_criteria == 2);
    CHECK(strcmp(f->sc.criteria[0].kpi, "stopping_distance_m") == 0 &&
          f->sc.criteria[0].max == 40);
    CHECK(strcmp(f->sc.criteria[1].kpi, "mfdd_mps2") == 0 && f->sc.criteria[1].min == 8);
    CHECK(f->sc.criteria[1].line == 0);
    CHECK_NEAR(f->sc.road.mu, 0.3, 1e-15);
    CHECK(f->sc.road.n_zones == 1 && f->sc.road.zones[0].mu_right == 0.2);
    CHECK(f->sc.maneuver.abs == 0);
    /* the vehicle path: --set vehicle=PATH is relative to the working directory */
    vd_override ov2 = {"vehicle", other};
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load(sp, &ov2, 1, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK_MSG(strcmp(f->sc.vehicle_path, other) == 0, "'%s'", f->sc.vehicle_path);
    /* a vehicle file alone */
    vd_override ov3 = {"vehicle.mass", "1.2 t"};
    st = vd_config_load_vehicle(other, &ov3, 1, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.mass == 1200);
    fx_free(f);
}

TEST(config_override_bad_path)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", SCEN_MIN);
    vd_override ov[] = {
        {"vehicle.cg_heigth", "0.5"},
        {"maneuver.initial_sped", "1"},
        {"vehicle.mass.x", "1"},
        {"vehicle.suspension.middle.spring_rate", "1"},
        {"criteria.stopping_distance_m.maxx", "1"},
        {"road..mu", "1"},
        {"", "1"},
    };
    int n = (int)(sizeof ov / sizeof ov[0]);
    vd_status st = vd_config_load(sp, ov, n, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    CHECK(f->errs.n == n);
    EXPECT_ERR(f->errs, "--set vehicle.cg_heigth", 0, 0,
               "unknown key 'cg_heigth' in vehicle (did you mean 'cg_height'?)");
    EXPECT_ERR(f->errs, "--set maneuver.initial_sped", 0, 0,
               "unknown key 'initial_sped' in maneuver (did you mean 'initial_speed'?)");
    EXPECT_ERR(f->errs, "--set vehicle.mass.x", 0, 0,
               "vehicle.mass takes a number and has no key 'x'");
    EXPECT_ERR(f->errs, "--set vehicle.suspension.middle.spring_rate", 0, 0,
               "unknown key 'middle' in vehicle.suspension (valid keys: front, rear)");
    EXPECT_ERR(f->errs, "--set criteria.stopping_distance_m.maxx", 0, 0, "(did you mean 'max'?)");
    EXPECT_ERR(f->errs, "--set road..mu", 0, 0, "not a key path");
    EXPECT_ERR(f->errs, "--set ", 0, 0, "empty path");
    int i = find_err(&f->errs, "--set vehicle.cg_heigth", 0, 0, "unknown");
    if (i >= 0) {
        vd_error_format(&f->errs.e[i], f->buf, sizeof f->buf);
        CHECK_MSG(strcmp(f->buf, "--set vehicle.cg_heigth: unknown key 'cg_heigth' in vehicle "
                                 "(did you mean 'cg_height'?)") == 0,
                  "got '%s'", f->buf);
    }
    /* scenario paths make no sense for a vehicle file alone */
    vd_override ov2 = {"maneuver.initial_speed", "1"};
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(tmp_path("car.yaml"), &ov2, 1, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set maneuver.initial_speed", 0, 0, "only a vehicle file is loaded");
    fx_free(f);
}

TEST(config_override_bad_value)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN "inertia: 5\n");
    const char *sp = write_text("s.yaml", SCEN_MIN);
    vd_override ov[] = {
        {"vehicle.mass", "-1"},
        {"maneuver.initial_speed", "55 kg"},
        {"simulation.dt", "[1"},
        {"criteria.stoping_distance_m.max", "3"},
        {"road.mu", "0.5"},
        {"road.mu", "0.6"},
        {"vehicle.inertia.roll", "100"},
        {"vehicle.tires", "{front: {radius: 0.3}}"},
        {"vehicle.tires.front.width", "0.2"},
    };
    int n = (int)(sizeof ov / sizeof ov[0]);
    vd_status st = vd_config_load(sp, ov, n, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    int i = find_err(&f->errs, "--set vehicle.mass=-1", 0, 0, "vehicle.mass");
    CHECK(i >= 0);
    if (i >= 0) {
        vd_error_format(&f->errs.e[i], f->buf, sizeof f->buf);
        const char *want = "--set vehicle.mass=-1: vehicle.mass: must be > 0 kg (got -1)";
        CHECK_MSG(strncmp(f->buf, want, strlen(want)) == 0, "got '%s'", f->buf);
    }
    EXPECT_ERR(
        f->errs, "--set maneuver.initial_speed=55 kg", 0, 0,
        "maneuver.initial_speed: 'kg' is a mass; initial_speed takes a speed: m/s, km/h, kph, mph");
    EXPECT_ERR(f->errs, "--set simulation.dt=[1", 0, 0, "while parsing a flow sequence");
    EXPECT_ERR(
        f->errs, "--set criteria.stoping_distance_m.max=3", 0, 0,
        "criteria: unknown KPI 'stoping_distance_m' for a braking maneuver (did you mean 'stopping_distance_m'?)");
    EXPECT_ERR(f->errs, "--set road.mu", 0, 0, "given twice");
    EXPECT_ERR(f->errs, "--set vehicle.inertia.roll=100", 0, 0, "cannot apply: ");
    EXPECT_ERR(f->errs, "--set vehicle.tires.front.width", 0, 0,
               "conflicts with --set vehicle.tires");
    char want[1200];
    snprintf(want, sizeof want, "%s", tmp_path("car.yaml"));
    EXPECT_ERR(f->errs, want, 8, 10, "vehicle.inertia: expected a mapping, found '5'");
    /* vd_vehicle_check's complaint about an overridden value goes to the --set */
    vd_override ov2 = {"vehicle.cg_to_front_axle", "3 m"};
    memset(&f->errs, 0, sizeof f->errs);
    st = vd_config_load_vehicle(write_text("ok.yaml", VEH_MIN), &ov2, 1, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set vehicle.cg_to_front_axle=3 m", 0, 0, "vehicle.cg_to_front_axle:");
    fx_free(f);
}

/* ---- embedded and the real files of the repository ----------------------------------------- */
TEST(config_embedded)
{
    const char *data;
    size_t len;
    const char *demo = vd_embedded_demo;
    if (strncmp(demo, "embedded:", 9) != 0 || vd_embedded_find(demo + 9, &data, &len) != 0) {
        vd_test_report("note: no embedded demo scenario yet; skipped");
        return;
    }
    fixture *f = fx_new();
    vd_status st = vd_config_load(demo, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK_MSG(strncmp(f->sc.vehicle_path, "embedded:", 9) == 0, "vehicle_path '%s'",
              f->sc.vehicle_path);
    CHECK(strcmp(f->sc.path, demo) == 0);
    memset(&f->errs, 0, sizeof f->errs);
    CHECK(vd_config_validate_file(demo, &f->errs) == VD_OK);
    memset(&f->errs, 0, sizeof f->errs);
    CHECK(vd_config_load_vehicle("embedded:vehicles/no-such-car.yaml", NULL, 0, &f->veh,
                                 &f->errs) == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "embedded:vehicles/no-such-car.yaml", 0, 0, "no such embedded file");
    fx_free(f);
}

static int validate_glob(const char *pattern, int *count)
{
    char pat[2048];
    snprintf(pat, sizeof pat, "%s/%s", vd_test_srcdir(), pattern);
    glob_t g;
    int bad = 0;
    if (glob(pat, 0, NULL, &g) != 0)
        return 0;
    fixture *f = fx_new();
    for (size_t i = 0; i < g.gl_pathc; i++) {
        memset(&f->errs, 0, sizeof f->errs);
        vd_status st = vd_config_validate_file(g.gl_pathv[i], &f->errs);
        (*count)++;
        if (st != VD_OK) {
            vd_test_fail(__FILE__, __LINE__, "%s does not load", g.gl_pathv[i]);
            dump_errs(&f->errs);
            bad++;
        }
    }
    fx_free(f);
    globfree(&g);
    return bad;
}

TEST(config_real_files)
{
    int nv = 0, ns = 0;
    validate_glob("vehicles/*.yaml", &nv);
    validate_glob("scenarios/*.yaml", &ns);
    if (nv == 0 && ns == 0)
        vd_test_report("note: no vehicles/*.yaml or scenarios/*.yaml yet; skipped");
    else
        vd_test_report("validated %d vehicle and %d scenario files", nv, ns);
}

/* ---- variants: base: files, merge keys, '*' in --set, the effective set ---------- */
/* The value listed for path in pl, or NULL. */
static const vd_param *param_of(const vd_param_list *pl, const char *path)
{
    for (int i = 0; i < pl->n; i++)
        if (strcmp(pl->v[i].path, path) == 0)
            return &pl->v[i];
    return NULL;
}

TEST(config_base_deep_merge)
{
    fixture *f = fx_new();
    /* the base: a whole car; the variant changes one nested key, replaces a
     * list and adds a key the base leaves at its default */
    write_text("base/car.yaml",
               VEH_MIN "suspension:\n"
                       "  front: {spring_rate: 25 kN/m, damper_bump: 2000 N*s/m}\n"
                       "  rear: {spring_rate: 22 kN/m}\n"
                       "powertrain:\n"
                       "  gearbox: {ratios: [3.5, 2.1, 1.4, 1.0, 0.8], final_drive: 3.9}\n");
    const char *vp = write_text("stiff.yaml", "base: base/car.yaml\n"
                                              "name: stiff car\n"
                                              "suspension:\n"
                                              "  front: {spring_rate: 40 kN/m}\n"
                                              "powertrain:\n"
                                              "  gearbox: {ratios: [3, 1.8, 1.2]}\n"
                                              "aero: {drag_coefficient: 0.35}\n");
    vd_param_list pl = {0};
    vd_status st = vd_config_load_vehicle_params(vp, NULL, 0, &f->veh, &pl, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(strcmp(f->veh.name, "stiff car") == 0);
    CHECK(f->veh.mass == 1600.0);                       /* from the base */
    CHECK(f->veh.suspension[0].spring_rate == 40000.0); /* merged: changed */
    CHECK(f->veh.suspension[0].damper_bump == 2000.0);  /* merged: kept */
    CHECK(f->veh.suspension[1].spring_rate == 22000.0);
    /* a list is replaced, not merged item by item */
    CHECK(f->veh.powertrain.gearbox.n_gears == 3 && f->veh.powertrain.gearbox.ratios[2] == 1.2);
    CHECK(f->veh.powertrain.gearbox.final_drive == 3.9);
    CHECK(f->veh.aero.drag_coefficient == 0.35);
    /* each value's source is the file (and line) that gave it */
    const vd_param *p = param_of(&pl, "vehicle.suspension.front.spring_rate");
    CHECK(p && strcmp(p->value, "40000") == 0 && strcmp(p->unit, "N/m") == 0);
    snprintf(f->buf, sizeof f->buf, "%s:4:24", vp);
    CHECK_MSG(p && strcmp(p->source, f->buf) == 0, "source '%s'", p ? p->source : "-");
    p = param_of(&pl, "vehicle.suspension.front.damper_bump");
    snprintf(f->buf, sizeof f->buf, "%s:9:46", tmp_path("base/car.yaml"));
    CHECK_MSG(p && strcmp(p->source, f->buf) == 0, "source '%s'", p ? p->source : "-");
    p = param_of(&pl, "vehicle.steering.ratio");
    CHECK(p && strcmp(p->source, "default") == 0);
    vd_param_list_free(&pl);
    free(f);
}

TEST(config_base_scenario_vehicle_path)
{
    /* a scenario's vehicle path is relative to the file that writes it: a
     * variant in another directory keeps the base's car */
    fixture *f = fx_new();
    write_text("suite/car.yaml", VEH_MIN);
    write_text("suite/brake.yaml", SCEN_MIN);
    const char *sp = write_text("variants/wet/brake-wet.yaml", "base: ../../suite/brake.yaml\n"
                                                               "name: brake wet\n"
                                                               "road: {mu: wet}\n");
    vd_status st = vd_config_load(sp, NULL, 0, &f->sc, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK_MSG(strcmp(f->sc.vehicle_path, tmp_path("suite/car.yaml")) == 0, "'%s'",
              f->sc.vehicle_path);
    CHECK(strcmp(f->sc.name, "brake wet") == 0);
    CHECK(f->sc.road.mu == 0.7);
    CHECK(f->sc.n_criteria == 1 && f->sc.criteria[0].max == 42.0);
    CHECK(vd_config_validate_file(sp, &f->errs) == VD_OK);
    free(f);
}

TEST(config_base_errors)
{
    fixture *f = fx_new();
    /* a cycle of three files: reported where the cycle closes */
    const char *a = write_text("cyc/a.yaml", "base: b.yaml\nmass: 1000\n");
    write_text("cyc/b.yaml", "name: b\nbase: c.yaml\n");
    const char *c = write_text("cyc/c.yaml", "base: a.yaml\n");
    vd_status st = vd_config_load_vehicle(a, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, c, 1, 7, "base: 'a.yaml' starts from itself");
    EXPECT_ERR(f->errs, c, 1, 7, "a.yaml -> ");
    /* a file that is its own base */
    const char *self = write_text("self.yaml", VEH_MIN "base: self.yaml\n");
    st = vd_config_load_vehicle(self, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, self, 8, 7, "starts from itself");
    /* a missing base: at the key that names it */
    const char *miss = write_text("miss.yaml", "name: x\nbase: nowhere.yaml\n");
    st = vd_config_load_vehicle(miss, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, miss, 2, 7, "base: cannot open 'nowhere.yaml'");
    /* not a path */
    const char *bad = write_text("badbase.yaml", VEH_MIN "base: [a.yaml]\n");
    st = vd_config_load_vehicle(bad, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, bad, 8, 7, "base: expected the path of the file");
    /* an error inside the base file is reported in the base file */
    write_text("typo-base.yaml", VEH_MIN "wheelbse: 2.7\n");
    const char *d = write_text("typo.yaml", "base: typo-base.yaml\n");
    st = vd_config_load_vehicle(d, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, tmp_path("typo-base.yaml"), 8, 1, "unknown key 'wheelbse'");
    free(f);
}

TEST(config_merge_keys)
{
    fixture *f = fx_new();
    /* YAML merge keys: the mapping's own keys win, then the first source */
    const char *vp = write_text("mk.yaml", VEH_MIN
                                "suspension:\n"
                                "  front: &f {spring_rate: 31 kN/m, damper_bump: 2100 N*s/m}\n"
                                "  rear:\n"
                                "    <<: [*f, {spring_rate: 1, anti_roll_bar: 7 kN*m/rad}]\n"
                                "    damper_bump: 1900 N*s/m\n");
    vd_status st = vd_config_load_vehicle(vp, NULL, 0, &f->veh, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(f->veh.suspension[1].spring_rate == 31000.0); /* *f before the inline map */
    CHECK(f->veh.suspension[1].damper_bump == 1900.0);  /* its own key */
    CHECK(f->veh.suspension[1].anti_roll_bar == 7000.0);
    CHECK(f->veh.suspension[0].damper_bump == 2100.0);
    /* the merged value is the anchor's: an error in it is reported there */
    const char *bad = write_text("mkbad.yaml", VEH_MIN "suspension:\n"
                                                       "  front: &f {spring_rate: -5}\n"
                                                       "  rear: {<<: *f}\n");
    st = vd_config_load_vehicle(bad, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, bad, 9, 27, "vehicle.suspension.rear.spring_rate: must be >= 0");
    /* a merge key on something that is not a mapping */
    const char *nm = write_text("mknm.yaml", VEH_MIN "suspension:\n  front:\n    <<: 12\n");
    st = vd_config_load_vehicle(nm, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, nm, 10, 9, "merge key '<<' takes a mapping or a list of mappings");
    const char *nl = write_text("mknl.yaml",
                                VEH_MIN "x: &x [1]\nsuspension: {front: {<<: [*x]}}\n");
    st = vd_config_load_vehicle(nl, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, nl, 9, 26, "item 1 of the list is a list, not a mapping");
    /* quoted, "<<" is an ordinary key: unknown here */
    const char *q = write_text("mkq.yaml", VEH_MIN "suspension: {front: {\"<<\": {}}}\n");
    st = vd_config_load_vehicle(q, NULL, 0, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, q, 8, 22, "unknown key '<<'");
    free(f);
}

TEST(config_override_wildcard)
{
    fixture *f = fx_new();
    /* rear is an alias of front: '*' sets both, each in its own copy */
    write_text("car.yaml", VEH_MIN "tires:\n  front: &t {mu_nom: 1.0, radius: 0.31 m}\n"
                                   "  rear: *t\n");
    const char *sp = write_text("s.yaml", SCEN_MIN);
    vd_override ov[] = {{"vehicle.tires.*.mu_nom", "0.9"},
                        {"vehicle.suspension.*.spring_rate", "30 kN/m"}};
    vd_param_list pl = {0};
    vd_status st = vd_config_load_params(sp, ov, 1, &f->sc, &f->veh, &pl, &f->errs);
    EXPECT_OK(st, f->errs);
    CHECK(*vd_tire_param(&f->veh.tire[0], "mu_nom") == 0.9);
    CHECK(*vd_tire_param(&f->veh.tire[1], "mu_nom") == 0.9);
    CHECK(f->veh.tire[1].radius == 0.31);
    const vd_param *p = param_of(&pl, "vehicle.tires.rear.mu_nom");
    CHECK(p && strcmp(p->source, "--set vehicle.tires.*.mu_nom=0.9") == 0);
    vd_param_list_free(&pl);
    /* a pattern matching no key the file gives: an error at the argument */
    st = vd_config_load(sp, ov + 1, 1, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set vehicle.suspension.*.spring_rate", 0, 0, "'*' matches no key");
    /* a misspelt key before the '*', a wrong key after it */
    vd_override bad[] = {{"vehicle.tyres.*.mu_nom", "1"}, {"vehicle.tires.*.mu_nomm", "1"}};
    st = vd_config_load(sp, bad, 2, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set vehicle.tyres.*.mu_nom", 0, 0, "(did you mean 'tires'?)");
    EXPECT_ERR(f->errs, "--set vehicle.tires.*.mu_nomm", 0, 0, "(did you mean 'mu_nom'?)");
    /* the same key through '*' and by name would replace one another */
    vd_override both[] = {{"vehicle.tires.*.mu_nom", "0.9"}, {"vehicle.tires.rear.mu_nom", "1"}};
    st = vd_config_load(sp, both, 2, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set vehicle.tires.rear.mu_nom", 0, 0,
               "conflicts with --set vehicle.tires.*.mu_nom");
    /* a '*' for the whole file or a top-level key */
    vd_override top[] = {{"vehicle.*", "1"}};
    st = vd_config_load(sp, top, 1, &f->sc, &f->veh, &f->errs);
    CHECK(st == VD_ERR_INPUT);
    EXPECT_ERR(f->errs, "--set vehicle.*", 0, 0, "not for a whole file or a top-level key");
    free(f);
}

TEST(config_effective_parameters)
{
    fixture *f = fx_new();
    write_text("car.yaml", VEH_MIN);
    const char *sp = write_text("s.yaml", SCEN_MIN);
    vd_override ov[] = {{"vehicle.mass", "1.5 t"}};
    vd_param_list pl = {0};
    vd_status st = vd_config_load_params(sp, ov, 1, &f->sc, &f->veh, &pl, &f->errs);
    EXPECT_OK(st, f->errs);
    /* SI values, the unit, the source and the text as written */
    const vd_param *p = param_of(&pl, "maneuver.initial_speed");
    /* 100 km/h in the file: 100/3.6 m/s (1e-12: the unit table's factor is
     * 1000/3600 in another order of operations), listed so that it reads
     * back to the bound double exactly */
    CHECK(p && p->number && fabs(strtod(p->value, NULL) - 100 / 3.6) < 1e-12);
    CHECK(p && strtod(p->value, NULL) == f->sc.maneuver.initial_speed);
    CHECK(p && strcmp(p->unit, "m/s") == 0 && p->as_written &&
          strcmp(p->as_written, "100 km/h") == 0);
    snprintf(f->buf, sizeof f->buf, "%s:5:18", sp);
    CHECK_MSG(p && strcmp(p->source, f->buf) == 0, "'%s'", p ? p->source : "-");
    p = param_of(&pl, "vehicle.mass");
    CHECK(p && strcmp(p->value, "1500") == 0 &&
          strcmp(p->source, "--set vehicle.mass=1.5 t") == 0);
    p = param_of(&pl, "criteria.stopping_distance_m.max");
    CHECK(p && strcmp(p->value, "42") == 0 && strcmp(p->unit, "m") == 0);
    p = param_of(&pl, "maneuver.type");
    CHECK(p && strcmp(p->value, "braking") == 0);
    /* VEH_MIN's 0.55 m, listed as the shortest text that reads back to it */
    p = param_of(&pl, "vehicle.cg_height");
    CHECK(p && strcmp(p->value, "0.55") == 0 && strtod(p->value, NULL) == f->veh.cg_height);
    /* the defaults are listed too: VEH_MIN writes 6 vehicle keys, the
     * vehicle tables (tires, suspension, steering, powertrain, brakes,
     * ABS, aero) have well over 150 */
    int nveh = 0;
    for (int i = 0; i < pl.n; i++)
        nveh += strncmp(pl.v[i].path, "vehicle.", 8) == 0;
    CHECK_MSG(nveh > 150, "%d vehicle parameters", nveh);
    vd_param_list_free(&pl);
    fx_free(f);
}

/* ---- the parsed-once cache (a sweep worker's) ------------------------------------ */
/* A load through cache and a fresh one of the same inputs: the same status,
 * errors (file, line, column, message) and effective parameters (path,
 * value, source). */
static void same_as_fresh(vd_config_cache *cache, const char *sp, const vd_override *ov, int n)
{
    fixture *f = fx_new(), *g = fx_new();
    vd_param_list a = {0}, b = {0};
    vd_status sa = vd_config_load_cached(cache, sp, ov, n, &f->sc, &f->veh, &a, &f->errs);
    vd_status sb = vd_config_load_params(sp, ov, n, &g->sc, &g->veh, &b, &g->errs);
    CHECK_MSG(sa == sb, "%s: cached %d, fresh %d", n ? ov[0].path : "-", (int)sa, (int)sb);
    CHECK(f->errs.n == g->errs.n);
    for (int i = 0; i < f->errs.n && i < g->errs.n; i++) {
        const vd_error *x = &f->errs.e[i], *y = &g->errs.e[i];
        CHECK_MSG(strcmp(x->file, y->file) == 0 && x->line == y->line && x->col == y->col &&
                      strcmp(x->msg, y->msg) == 0,
                  "%s:%d:%d: %s | %s:%d:%d: %s", x->file, x->line, x->col, x->msg, y->file,
                  y->line, y->col, y->msg);
    }
    CHECK(a.n == b.n);
    for (int i = 0; i < a.n && i < b.n; i++)
        CHECK_MSG(strcmp(a.v[i].path, b.v[i].path) == 0 &&
                      strcmp(a.v[i].value, b.v[i].value) == 0 &&
                      strcmp(a.v[i].source, b.v[i].source) == 0,
                  "%s=%s (%s) | %s=%s (%s)", a.v[i].path, a.v[i].value, a.v[i].source,
                  b.v[i].path, b.v[i].value, b.v[i].source);
    vd_param_list_free(&a);
    vd_param_list_free(&b);
    vd_scenario_free(&f->sc);
    vd_scenario_free(&g->sc);
    free(f);
    free(g);
}

TEST(config_cache_loads_as_fresh)
{
    /* a variant vehicle (its base: file replayed from the cache), then
     * overrides deep in the base's mappings, bad values, and no override
     * at all last: the kept trees must not have changed */
    write_text("base/car.yaml",
               VEH_MIN "suspension:\n"
                       "  front: {spring_rate: 25 kN/m, damper_bump: 2000 N*s/m}\n"
                       "  rear: {spring_rate: 22 kN/m}\n");
    write_text("car.yaml", "base: base/car.yaml\nname: variant\nmass: 1500 kg\n");
    const char *sp = write_text("s.yaml", SCEN_MIN);
    static const vd_override sets[][2] = {
        {{"vehicle.suspension.front.spring_rate", "40 kN/m"},
         {"maneuver.initial_speed", "80 km/h"}},
        {{"vehicle.mass", "-3"}, {"maneuver.initial_speed", "90 km/h"}},
        {{"vehicle.suspension.rear.spring_rate", "abc"}, {"maneuver.type", "step-steer"}},
        {{"vehicle.suspension.front.damper_bump", "3000 N*s/m"}, {"vehicle.name", "other"}},
    };
    vd_config_cache *cache = vd_config_cache_new();
    CHECK(cache != NULL);
    same_as_fresh(cache, sp, NULL, 0);
    for (size_t i = 0; i < sizeof sets / sizeof sets[0]; i++)
        same_as_fresh(cache, sp, sets[i], 2);
    same_as_fresh(cache, sp, NULL, 0);
    vd_config_cache_free(cache);
}
