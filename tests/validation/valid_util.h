/* vdtest — helpers shared by the physics validation tests (tests/validation).
 *
 * Everything an expected value is computed from is written here again, on
 * purpose, instead of calling the model: the TMeasy load laws and
 * characteristic curve, the static geometry of the car (sprung mass, its CG,
 * static loads and radii). The model's functions are only used to produce
 * the measured side of each comparison. */
#ifndef VDTEST_VALID_UTIL_H
#define VDTEST_VALID_UTIL_H

#include "vdtest/model.h"
#include "vdtest/road.h"
#include "vdtest/scenario.h"
#include "vdtest/sim.h"
#include "vdtest/tire.h"
#include "vdtest/vehicle.h"

#define VG 9.80665 /* standard gravity [m/s^2] */
#define VPI 3.14159265358979323846
#define VDEG (180.0 / VPI)

/* The shipped vehicles every validation runs for. */
#define VALID_NVEH 2
extern const char *const valid_vehicle_names[VALID_NVEH]; /* "sedan-1600", "suv-1600" */

/* Load vehicles/<name>.yaml (validated). Falls back to vd_vehicle_defaults()
 * only when the file does not exist (reported); a file that exists but does
 * not load is a test failure. Returns 0 on success. */
int valid_vehicle(int k, vd_vehicle_params *p);
/* The same car without its kinematics and compliance (camber, toe, roll
 * steer, wheel paths, compliances): for the tests whose independent
 * calculation describes the K&C-free model (each says why). */
void valid_strip_kc(vd_vehicle_params *p);
/* Load scenarios/<name>.yaml with its vehicle; then, when veh_k >= 0,
 * replace the vehicle by shipped vehicle veh_k. Returns 0 on success. */
int valid_scenario(const char *name, int veh_k, vd_scenario *sc, vd_vehicle_params *p);
/* KPI by name from a result (NaN when absent). */
double valid_kpi(const vd_result *r, const char *name);
/* Own linear interpolation of a K&C table (held at its ends; 0 without
 * one), written again here instead of calling the model's lookup. */
double valid_table_at(const vd_curve *c, double x);

/* ---- own TMeasy pieces (Rill, Road Vehicle Dynamics, 2012; docs/model.md) ---- */
double valid_degressive(double y1_abs, double y2_abs, double fz, double fn);
/* A TMeasy parameter of tire t by its key (fz_nom, dfx0_1, ...). */
double valid_tire(const vd_tire_params *t, const char *key);
double valid_linear(double y1, double y2, double fz, double fn);
/* Pure-slip characteristic F(s) for dF0, sM, FM, sS, FS. */
double valid_tmeasy_curve(double s, double df0, double sm, double fm, double ss, double fs);

/* ---- own static geometry ------------------------------------------------------- */
typedef struct valid_geom {
    double m, ms;          /* total, sprung mass [kg] */
    double a, b, L;        /* CG to front / rear axle, wheelbase [m] */
    double xs;             /* sprung CG ahead of the total CG [m] */
    double hs;             /* sprung CG height [m] */
    double fz[VD_NWHEEL];  /* static wheel loads [N] */
    double rs[VD_NWHEEL];  /* static loaded radius r0 - Fz/cz [m] */
    double rd[VD_NWHEEL];  /* dynamic radius (2 r0 + rs)/3 [m] */
    double x[VD_NWHEEL];   /* wheel x from the sprung CG [m] */
    double y[VD_NWHEEL];   /* wheel y [m] */
    double dz[VD_NWHEEL];  /* wheel-centre height minus sprung CG height [m] */
    double mu_[VD_NWHEEL]; /* unsprung mass per wheel [kg] */
} valid_geom;
void valid_geom_compute(const vd_vehicle_params *p, valid_geom *g);
int valid_axle(int i);

/* Straight flat road with uniform friction. */
void valid_flat_road(vd_road_params *rp, vd_road *road, double mu);

/* FNV-1a 64-bit over bytes. */
unsigned long long valid_fnv1a(const void *data, unsigned long n, unsigned long long h);

#define VALID_TRACE_MAXROW 40000 /* rows read at most */
#define VALID_TRACE_NCOL 64

typedef struct valid_trace {
    int n, ncol;
    char name[VALID_TRACE_NCOL][32];
    double *v; /* n x ncol */
} valid_trace;
/* Read a CSV trace of vd_run (header, units row, rows; t->v allocated,
 * the caller frees it); 0 on success. */
int valid_trace_read(const char *path, valid_trace *t);
/* Column of a signal by name, -1 when absent. */
int valid_trace_col(const valid_trace *t, const char *name);
/* Value at a row and column (NaN for column -1). */
double valid_trace_at(const valid_trace *t, int row, int col);

#endif
