/* vdtest — road: TEMPORARY straight-line version while the centre-line
 * module is written (see road.h for the contract). */
#include <math.h>

#include "vdtest/road.h"

void vd_road_init(vd_road *r, const vd_road_params *p)
{
    r->p = p;
    r->n = 0;
    r->s0[0] = 0.0;
    r->x0[0] = p ? p->x0 : 0.0;
    r->y0[0] = p ? p->y0 : 0.0;
    r->h0[0] = p ? p->heading : 0.0;
}

void vd_road_point(const vd_road *r, double s, double off, double *x, double *y, double *heading,
                   double *kappa)
{
    double c = cos(r->h0[0]), sn = sin(r->h0[0]);
    *x = r->x0[0] + s * c - off * sn;
    *y = r->y0[0] + s * sn + off * c;
    *heading = r->h0[0];
    *kappa = 0.0;
}

void vd_road_project(const vd_road *r, double x, double y, int *hint, double *s, double *off)
{
    (void)hint;
    double c = cos(r->h0[0]), sn = sin(r->h0[0]);
    double dx = x - r->x0[0], dy = y - r->y0[0];
    *s = dx * c + dy * sn;
    *off = -dx * sn + dy * c;
}

void vd_road_query(const vd_road *r, double x, double y, int *hint, double *h, double n[3],
                   double *mu, double *s, double *off)
{
    vd_road_project(r, x, y, hint, s, off);
    *h = 0.0;
    n[0] = 0.0;
    n[1] = 0.0;
    n[2] = 1.0;
    double m = r && r->p ? r->p->mu : 1.0;
    if (r && r->p) {
        for (int i = 0; i < r->p->n_zones; i++) {
            const vd_friction_zone *z = &r->p->zones[i];
            if (*s >= z->from && *s < z->to) {
                m = *off >= 0.0 ? z->mu_left : z->mu_right;
                break;
            }
        }
    }
    *mu = m;
}
