/* vdtest — flat road with friction zones (left/right separately). */
#include "vdtest/road.h"

void vd_road_init(vd_road *r, const vd_road_params *p)
{
    r->p = p;
}

void vd_road_query(const vd_road *r, double x, double y, double *h, double n[3], double *mu)
{
    *h = 0.0;
    n[0] = 0.0;
    n[1] = 0.0;
    n[2] = 1.0;
    double m = r && r->p ? r->p->mu : 1.0;
    if (r && r->p) {
        for (int i = 0; i < r->p->n_zones; i++) {
            const vd_friction_zone *z = &r->p->zones[i];
            if (x >= z->from && x < z->to) {
                m = y >= 0.0 ? z->mu_left : z->mu_right;
                break;
            }
        }
    }
    *mu = m;
}
