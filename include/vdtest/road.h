/* vdtest — the road (VEDYNA-style): a centre line whose curvature is
 * piecewise linear in arc length (lines, arcs, clothoids), the track
 * system (station s, offset r, as OpenDRIVE's s/t), a transverse profile
 * (grade, crossfall, bumps and dips) and friction zones by station and side.
 * Each tire contact asks the road for height, normal and friction. */
#ifndef VDTEST_ROAD_H
#define VDTEST_ROAD_H

#include <stddef.h>

#include "vdtest/status.h"

/* ---- the road as a scenario describes it (YAML road.*) ---------------- */
#define VD_MAX_ZONES 16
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
typedef enum vd_segment_type {
    VD_SEG_LINE = 0,
    VD_SEG_ARC = 1,
    VD_SEG_CLOTHOID = 2
} vd_segment_type;
typedef struct vd_road_segment {
    vd_segment_type type;   /* YAML: type: line | arc | clothoid */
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

/* An OpenDRIVE road (src/road/odr.c): the chosen lane's centre as a chain
 * of segments, the profiles, the lane edges and materials. Loaded once,
 * immutable, shared by every copy of the scenario (sweeps copy it by
 * value) and freed by vd_odr_release_all at the end of the process. */
typedef struct vd_road_ext vd_road_ext;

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
    double crossfall; /* transverse slope dz/dr [-] (+ left side higher: a left-hand banked curve) */
    int n_bumps;
    vd_bump bumps[VD_MAX_BUMPS];
    /* 1: the centre line is a closed course (a lap): it must end where it
     * starts with the same heading (checked at load, 1 mm / 1e-6 rad), there
     * are no straight continuations, and stations wrap modulo the lap
     * length. YAML: road.closed: true */
    int closed;
    /* OpenDRIVE (YAML road.opendrive, road.road, road.lane): the file
     * (resolved against the scenario), the road id ("" = the file's only
     * road) or the route, the lane id (+ left, - right of the reference
     * line; on a route, the first road's). When ext
     * is set it replaces centerline, start, grade, crossfall, half_width
     * and friction_zones (the loader refuses those next to opendrive). */
    char opendrive[1024];
    char odr_road[256];
    char odr_route[256]; /* YAML road.route: the ids joined by newlines ("" none) */
    int odr_lane;
    const vd_road_ext *ext;
} vd_road_params;

/* ---- the road as evaluated ------------------------------------------------ */
#define VD_ROAD_MAX_KNOTS 1024 /* piece ends inside arcs and clothoids, all segments together */

/* Derived data of one segment, precomputed by vd_road_init (road.c) and
 * read-only afterwards; [n] holds the end pose's cos/sin. */
typedef struct vd_road_seg {
    int kind; /* evaluation: 0 line, 1 arc (closed form), 2 clothoid (series from knots) */
    int knot0, nknot;  /* arc, clothoid: knots knot0 .. knot0 + nknot - 1 (start .. end) */
    double dstep;      /* knot spacing [m] */
    double idstep;     /* 1 / dstep [1/m] */
    double len;        /* [m] */
    double c, sn;      /* cos, sin of the start heading h0 */
    double k0, dk;     /* curvature at the start [1/m] and its rate along s [1/m^2] */
    double cx, cy;     /* arc: centre of curvature [m] */
    double bx, by, br; /* a circle containing the segment [m] */
    double clear; /* line: a foot nearer than this is the nearest point of the whole line [m] */
} vd_road_seg;

/* Exact pose at a piece end; clear as for vd_road_seg, for the piece that
 * starts here. */
typedef struct vd_road_knot {
    double x, y, h, c, sn; /* position [m], heading [rad], its cos and sin */
    double clear;          /* [m] */
} vd_road_knot;

typedef struct vd_road {
    const vd_road_params *p;
    int n;      /* segments */
    double *s0; /* [n + 1] station at each segment start (s0[n] = total length) */
    double *x0; /* [n + 1] pose at each segment start */
    double *y0;
    double *h0; /* heading [rad] */
    /* derived at init (see road.c) */
    vd_road_seg *seg;                 /* [n + 1] */
    double clear_before, clear_after; /* clear of the straight continuations [m] */
    int flat;                         /* no grade, crossfall or bumps: z = 0, normal +Z */
    int nknots;
    vd_road_knot *knot;
    /* the storage: a YAML road (at most VD_MAX_SEGMENTS segments) uses the
     * buffers below, a longer one (OpenDRIVE) heap arrays (heap = 1) that
     * vd_road_free releases. The pointers point into the struct: a vd_road
     * is never copied. */
    int heap;
    double b_s0[VD_MAX_SEGMENTS + 1], b_x0[VD_MAX_SEGMENTS + 1];
    double b_y0[VD_MAX_SEGMENTS + 1], b_h0[VD_MAX_SEGMENTS + 1];
    vd_road_seg b_seg[VD_MAX_SEGMENTS + 1];
    vd_road_knot b_knot[VD_ROAD_MAX_KNOTS];
    int closed; /* a closed course (p->closed and at least one segment) */
    double lap; /* closed: the lap length s0[n] [m]; else 0 */
} vd_road;

/* Precompute the segment start poses (exact: Fresnel-type integrals by
 * quadrature to well below a millimetre). p may be NULL: a flat straight
 * road along +X from the origin, mu 1. p must outlive r (r->p points to
 * it). A YAML road: no allocation, a few ms at most (64 segments, all
 * knots used). An OpenDRIVE road (p->ext): its segments come from the
 * loaded road and the arrays are allocated (VD_ERR_INTERNAL when memory
 * runs out: r is then the flat straight road); call vd_road_free. */
vd_status vd_road_init(vd_road *r, const vd_road_params *p);
void vd_road_free(vd_road *r);

/* The road edges at station s: offsets (+ left) beyond which the car is
 * off the road. YAML: +-half_width; OpenDRIVE: the outer edges of the
 * outermost drivable lanes on each side, relative to the driven lane's
 * centre. */
void vd_road_edges(const vd_road *r, double s, double *left, double *right);

/* Track system -> inertial: the point at station s, offset off (+ left),
 * the centre line's heading and curvature at s. Before s = 0 and after the
 * end the line continues straight; on a closed course s is taken modulo the
 * lap length (any lap's station: lap k's s + k L is the same point) and the
 * heading is that of the first lap. */
void vd_road_point(const vd_road *r, double s, double off, double *x, double *y, double *heading,
                   double *kappa);

/* Inertial -> track system: station and offset of (x, y) (the nearest
 * centre-line point; hint: segment index of the last answer, updated, so a
 * moving point costs O(1)). On a closed course the station is the lap's,
 * in [0, lap); vd_road_unwrap makes it continuous over the laps. */
void vd_road_project(const vd_road *r, double x, double y, int *hint, double *s, double *off);

/* Closed course: the station s + k lap (k whole) nearest to `near` -- the
 * projection's lap station made continuous along a moving point (near: its
 * last continuous station). The road stores one lap whatever the number of
 * laps driven. Open road: s unchanged. */
double vd_road_unwrap(const vd_road *r, double s, double near);

/* Surface at (x, y): height [m], unit normal (inertial), friction, and the
 * track coordinates found on the way. hint as for vd_road_project. */
void vd_road_query(const vd_road *r, double x, double y, int *hint, double *h, double n[3],
                   double *mu, double *s, double *off);

/* ---- OpenDRIVE (src/road/odr.c, odr_geom.c, odr_ext.c) -------------------- */
/* Road `road` ("": the file's only road), lane `lane` (0: the reference
 * line) of the .xodr `name` (data: its bytes, NULL: read the file), loaded
 * once per process (a second call answers from the cache). VD_OK, or the
 * error in err: at FILE:LINE:COL of the .xodr, or with file NULL when the
 * road is not in the file (the caller reports it at its own key). note: one
 * summary line per kind of thing left unused ("" when none), only on the
 * first load. */
vd_status vd_odr_load(const char *name, const char *data, size_t len, const char *road, int lane,
                      const vd_road_ext **out, vd_error *err, char *note, size_t nnote);
/* free every loaded road and libxml2's globals (at the end of the process) */
void vd_odr_release_all(void);
/* at lane station s: elevation [m], superelevation [rad], the lane's width
 * (lane 0: the drivable width, edge to edge) [m] */
void vd_road_ext_profile(const vd_road_ext *e, double s, double *z, double *superelevation,
                         double *width);
/* the reference line at its station s (clamped to the road), exact (the
 * records evaluated from their stated starts): pose, height, curvature,
 * superelevation, the drivable width edge to edge. 1 when the loaded lane
 * is 0 (the reference line itself), else 0 (the values are still given). */
int vd_road_ext_reference(const vd_road_ext *e, double s, double *x, double *y, double *z,
                          double *h, double *k, double *superelevation, double *width);
/* the reference line's length (the road's stated length) [m] */
double vd_road_ext_length(const vd_road_ext *e);
/* the reference line's station at lane station s */
double vd_road_ext_ref_station(const vd_road_ext *e, double s);
/* the id of the road the lane station s lies on (a route's roads in turn),
 * as a number: the id itself when it is one (OpenDRIVE ids usually are),
 * else the road's place in the file counted from 1 */
double vd_road_ext_road_id(const vd_road_ext *e, double s);
/* the outer border of lane id (0: the centre lane) at lane station s, as
 * an offset from the driven lane's centre (+ left, in the driven
 * direction; on a road of a route driven against its s, id counts in the
 * driven direction too): 1, or 0 when the road has no such lane there */
int vd_road_ext_lane_border(const vd_road_ext *e, double s, int id, double *off);

#endif
