/* vdtest — the road: surface height, normal and friction at a point.
 * This road is a flat plane (Z = 0) along X with friction zones;
 * the centre line with clothoids comes with the road issue behind the same
 * query. */
#ifndef VDTEST_ROAD_H
#define VDTEST_ROAD_H

#include "vdtest/scenario.h"

typedef struct vd_road {
    const vd_road_params *p;
} vd_road;

void vd_road_init(vd_road *r, const vd_road_params *p);

/* Height of the surface [m], unit normal (inertial) and friction at (x, y). */
void vd_road_query(const vd_road *r, double x, double y, double *h, double n[3], double *mu);

#endif
