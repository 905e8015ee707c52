/* vdtest — OpenDRIVE roads, private to src/road: the parsed file (odr.c),
 * the exact reference-line geometry (odr_geom.c) and the driven lane with
 * its surface (odr_ext.c). See docs/model.md, "OpenDRIVE roads". */
#ifndef VDTEST_ROAD_ODR_H
#define VDTEST_ROAD_ODR_H

#include "vdtest/road.h"

/* a cubic a + b ds + c ds^2 + d ds^3 from station s (elevation,
 * superelevation, laneOffset: s is the road's station; a lane width: the
 * offset from its section's start) */
typedef struct odr_poly {
    double s, a, b, c, d;
} odr_poly;

typedef struct odr_polys {
    int n;
    odr_poly *p; /* sorted by s */
} odr_polys;

enum { ODR_LINE, ODR_ARC, ODR_SPIRAL, ODR_POLY3, ODR_PPOLY3 };

/* one planView geometry record */
typedef struct odr_geo {
    int kind, line;           /* ODR_*, its line in the file */
    double s, x, y, hdg, len; /* as stated */
    double k0, k1;            /* arc: k0; spiral: curvStart, curvEnd [1/m] */
    double c[8];              /* poly3: a b c d; paramPoly3: aU bU cU dU aV bV cV dV */
    int normalized;           /* paramPoly3: pRange normalized (p in [0, 1]) */
    double pmax;              /* poly3 / paramPoly3: the parameter at the record's end */
    double plen;              /* poly3 / paramPoly3: the curve's true arc length to pmax */
} odr_geo;

typedef struct odr_material {
    double s, friction; /* sOffset from the section's start */
} odr_material;

typedef struct odr_lane {
    int id, drivable, line;
    int has_pred, pred, has_succ, succ; /* lane links: the lane before and after */
    odr_polys width;
    /* lane border records (OpenDRIVE 1.4+, 1.8.1 11.6.2): the lane's outer
     * border as a t from the reference line, a cubic in ds from the
     * record's sOffset in its section; read only when the lane has no width
     * records (widths win when both are given, as the standard says) */
    odr_polys border;
    int nmat;
    odr_material *mat;
} odr_lane;

typedef struct odr_section {
    double s;
    int line, nlane;
    odr_lane *lane;
} odr_section;

/* a road's link at one end: to a road (its contact point) or a junction */
typedef struct odr_link {
    int kind;    /* 0 none, 1 road, 2 junction */
    int contact; /* a road: 0 start, 1 end (-1 not given) */
    char id[256];
    int line;
} odr_link;

typedef struct odr_road {
    char id[256];
    char junction[256]; /* "-1" or "": not a junction's connecting road */
    odr_link pred, succ;
    int line;
    double length;
    int ngeo;
    odr_geo *geo;
    odr_polys elev, super, offset;
    int nsec;
    odr_section *sec;
} odr_road;

typedef struct odr_file {
    char name[1024];
    int nroad;
    odr_road *road;
} odr_file;

/* parse (odr.c): VD_OK, or the error at FILE:LINE:COL; notes: one line
 * naming what the file holds that vdtest ignores ("" if nothing) */
vd_status odr_parse(const char *name, const char *data, size_t len, odr_file *f, vd_error *err,
                    char *notes, size_t nnotes);
void odr_file_free(odr_file *f);

/* exact geometry (odr_geom.c): the record at ds in [0, len] from its
 * stated start: position, heading (continuous: hdg + the turning), curvature */
void odr_geo_eval(const odr_geo *g, double ds, double *x, double *y, double *h, double *k);
/* prepare a record after parsing (poly3 / paramPoly3 arc lengths) */
void odr_geo_prepare(odr_geo *g);
/* the cubic set at s: value and derivative (0, 0 when empty) */
double odr_polys_eval(const odr_polys *ps, double s, double *deriv);
/* the road's reference line at station s (clamped to the road) */
void odr_ref_eval(const odr_road *rd, double s, double *x, double *y, double *h, double *k);
int odr_section_at(const odr_road *rd, double s);
const odr_lane *odr_lane_find(const odr_section *sec, int id);
/* the t of lane id's outer border at the road's station s in section sec
 * (id 0: the centre lane, i.e. laneOffset), and its rate dt/ds: from the
 * centre lane outwards, each lane adds its width, or a lane given by its
 * border puts the border there */
double odr_lane_outer(const odr_road *rd, const odr_section *sec, double s, int id, double *dt);

/* the driven lane (odr_ext.c), for road.c */
const vd_road_segment *odr_ext_segments(const vd_road_ext *e, int *n);
void odr_ext_start(const vd_road_ext *e, double *x, double *y, double *h);
void odr_ext_surface(const vd_road_ext *e, double mu0, double s, double r, double k, double c,
                     double sn, double *h, double n[3], double *mu);
void odr_ext_edges(const vd_road_ext *e, double s, double *left, double *right);

#endif
