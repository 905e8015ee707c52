/* vdtest — the course of a closed-loop maneuver: cones and the CG set-point
 * offset r_d(s) from the road centre line, built from the standard's
 * numbers and the vehicle's width. */
#ifndef VDTEST_MANEUVER_COURSE_H
#define VDTEST_MANEUVER_COURSE_H

#include "vdtest/road.h"
#include "vdtest/scenario.h"
#include "vdtest/vehicle.h"

#define VD_COURSE_MAX_PIECES 16
#define VD_COURSE_MAX_KNOTS 160

typedef struct vd_course {
    int n_cones;
    vd_cone cones[VD_MAX_CONES];
    double cx[VD_MAX_CONES], cy[VD_MAX_CONES]; /* cone positions, inertial [m] */
    /* the cones by station (vd_course_place): by_s[j] is the index of the
     * j-th lowest (ties by index), s_sorted[j] its station, last_of[j] the
     * highest index among by_s[0..j]; the monitors look only at the cones
     * near the car's station instead of all of them every step */
    int by_s[VD_MAX_CONES], last_of[VD_MAX_CONES];
    double s_sorted[VD_MAX_CONES];
    double s_begin, s_end; /* test section (entry gate .. exit) [m] */
    /* slalom: the set point passes cone i (stations ps[i], increasing) at
     * pr[i] = its offset + A (-1)^i, with a half cosine between cones, and
     * enters/leaves over one spacing (quintic, see vd_course_offset) */
    int slalom;
    int n_path;
    double ps[VD_MAX_CONES], pr[VD_MAX_CONES];
    /* piecewise offset: holds r = hr[i] on [hs0[i], hs1[i]], quintic
     * transitions between consecutive holds */
    int n_holds;
    double hs0[VD_COURSE_MAX_PIECES], hs1[VD_COURSE_MAX_PIECES], hr[VD_COURSE_MAX_PIECES];
    /* planned line (vd_course_plan_line): a uniform cubic B-spline,
     * control points kc[0..n_knots-1], knot j at k_s0 + j k_h; straight
     * (r' = r'' = 0) at both ends, constant beyond */
    int n_knots;
    double k_s0, k_h;
    double kc[VD_COURSE_MAX_KNOTS];
    /* explicit offset table (path maneuver) */
    const vd_curve *table;
    double lap; /* closed course: the table is the lap's, station modulo lap [m]; else 0 */
} vd_course;

/* Pieces a type builds its course from (after memset to 0): a cone, a
 * gated lane [s0, s1] centred at rc with width w between the cones' inner
 * edges (cone pairs at both ends and about every 3 m), a hold of the set
 * point at offset r over [s0, s1] (quintic transitions between holds). */
void vd_course_add_cone(vd_course *c, double s, double r);
void vd_course_add_lane(vd_course *c, double s0, double s1, double rc, double w, double rad);
void vd_course_add_hold(vd_course *c, double s0, double s1, double r);
/* Last: listed cones (n_listed > 0) replace the generated ones; every
 * cone's inertial position. */
void vd_course_place(vd_course *c, int n_listed, const vd_cone *listed, const vd_road *road);

/* Stations of a lane's cone pairs: s0 + (s1 - s0) i / n, i = 0..n. */
int vd_course_lane_gates(double s0, double s1);

/* The planned line: a lane [s0, s1] with free edges lo < hi (between the
 * cones' inner edges, + left), and the body it must keep inside them. */
typedef struct vd_lane {
    double s0, s1, lo, hi;
} vd_lane;
typedef struct vd_line_body {
    double hw;         /* half width [m] */
    double xf, xr;     /* CG to the front and rear ends [m] */
    double margin;     /* kept between the body and every cone [m] */
    double rad;        /* cone radius [m] */
    double transition; /* the line's curvature reverses over this length at the quickest [m] */
} vd_line_body;
/* The minimum-curvature line through the lanes (line.c): the straight
 * approach at the first lane's entry, the line straight again `tail` after
 * the last lane's exit; 0, or -1 when it did not converge (the course is
 * left without a line). */
int vd_course_plan_line(vd_course *c, const vd_lane *lanes, int n, const vd_line_body *b,
                        double tail);
/* The B-spline's weights at s: r = sum w[k] kc[i0 + k] (k = 0..3), and its
 * first and second derivatives in station; 0 outside the knots (r constant). */
int vd_course_spline_basis(const vd_course *c, double s, int *i0, double w[4], double dw[4],
                           double ddw[4]);

/* Set-point offset and its first and second derivatives in station. */
void vd_course_offset(const vd_course *c, double s, double *r, double *dr, double *ddr);

/* ISO 3888-2 (iso3888-2.c): the standard's three lanes for a vehicle of
 * width w from station a, and the whole course (cones, planned line) for
 * a vehicle, with the cone radius, the line's margin and its transition
 * length (vd_line_body). */
void vd_iso3888_2_lanes(double w, double a, vd_lane lanes[3]);
void vd_iso3888_2_course(vd_course *c, const vd_vehicle_params *p, double a, double rad,
                         double margin, double transition);

#endif
