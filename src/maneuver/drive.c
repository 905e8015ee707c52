/* vdtest — a course driven through: the VEDYNA driver follows the course's
 * set point (or the open-loop tables drive it), the monitors watch the test
 * section, the cones and the road edge (see man.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "man.h"
#include "vdtest/vmath.h"

static const vd_key cone_keys[] = {
    {.name = "s",
     .kind = VD_KEY_NUM,
     .dim = VD_DIM_LENGTH,
     .off = offsetof(vd_cone, s),
     .required = 1,
     .range = VD_R_CC(-1e6, 1e6),
     .doc = "station"},
    {.name = "r",
     .kind = VD_KEY_NUM,
     .dim = VD_DIM_LENGTH,
     .off = offsetof(vd_cone, r),
     .required = 1,
     .range = VD_R_CC(-100, 100),
     .doc = "offset from the centre line, + left"},
};
const vd_keytab vd_cone_keys = VD_KEYTAB(cone_keys);

void vd_course_params_defaults(vd_course_params *cp)
{
    cp->start_station = 50.0;
    cp->cone_radius = 0.15;
    vd_ol_params_defaults(&cp->ol);
}

/* The vehicle's footprint for the cone checks. */
typedef struct vd_cone_foot {
    const double *cg; /* CG, inertial [m] */
    double ch, sh;    /* cos, sin of the heading */
    double xf, xr;    /* front and rear ends, body x from the CG [m] */
    double hw, rc;    /* half width, cone radius [m] */
} vd_cone_foot;

void vd_course_run_init(const vd_man_ctx *x, vd_course_run *cr)
{
    vd_driver_init(&x->sc->driver, x->dt, &cr->drv);
    cr->min_speed = 1e30;
}

/* The set point at the tracked state, once per state. */
static void setpoint(const vd_man_ctx *x, vd_course_run *cr)
{
    vd_man_where(x);
    const vd_man_track *k = &x->c->trk;
    if (cr->sp_valid && cr->sp_t == k->t)
        return;
    vd_course_offset(&cr->course, k->s, &cr->rd, &cr->drd, &cr->ddrd);
    cr->sp_t = k->t;
    cr->sp_valid = 1;
}

/* Closed loop: the VEDYNA driver follows the course's set point; the
 * pedals follow the driver's throttle mode in the test section. */
static void closed_loop_inputs(const vd_man_ctx *x, vd_course_run *cr, vd_vehicle_inputs *in)
{
    const vd_driver_params *dp = &x->sc->driver;
    const vd_model *m = x->m;
    vd_driver_target tg;
    setpoint(x, cr);
    double s = x->c->trk.s;
    tg.s = s;
    tg.off = x->c->trk.r;
    tg.r = cr->rd;
    tg.dr = cr->drd;
    tg.ddr = cr->ddrd;
    double v = x->sc->maneuver.initial_speed;
    if (dp->online_speed) {
        /* the speed the path's curvature allows one second ahead */
        double look = s + fmax(m->out.speed, 5.0), r2, dr2, ddr2, px, py, h, k;
        vd_course_offset(&cr->course, look, &r2, &dr2, &ddr2);
        vd_road_point(m->road, look, 0.0, &px, &py, &h, &k);
        double kap = fabs(k) + fabs(ddr2), mu = 0.5 * (m->out.w[0].mu + m->out.w[1].mu);
        if (kap > 1e-6) {
            double vmax = sqrt(dp->ay_fraction * mu * VD_G / kap);
            if (vmax < v)
                v = vmax;
        }
    }
    tg.v = v;
    tg.dv = 0.0;
    tg.control_speed = 1;
    if (s >= cr->course.s_begin && dp->throttle_mode != VD_THROTTLE_CONTROL) {
        if (!cr->throttle_frozen) {
            cr->throttle_frozen = 1;
            cr->throttle_hold = dp->throttle_mode == VD_THROTTLE_HOLD ? cr->drv.throttle : 0.0;
        }
        tg.control_speed = 0;
        in->throttle = cr->throttle_hold;
        in->brake_pedal = 0.0;
    }
    vd_driver_step(dp, m->road, m, &tg, x->dt, &cr->drv, in);
}

void vd_course_run_inputs(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr,
                          double t, vd_vehicle_inputs *in)
{
    if (x->sc->driver.mode == VD_DRIVER_VEDYNA)
        closed_loop_inputs(x, cr, in);
    else /* a course driven open loop: the tables, the course's cones and monitors */
        vd_ol_inputs(x, &cp->ol, &cr->ol, t, in);
}

/* Cone i against the footprint (overall length xr..xf and half width hw
 * about the CG, heading cos/sin ch, sh): a hit counts once. */
static void cone_check(const vd_cone_foot *f, const vd_course *c, int i, vd_course_run *cr)
{
    double dx = c->cx[i] - f->cg[0], dy = c->cy[i] - f->cg[1];
    double xl = dx * f->ch + dy * f->sh, yl = -dx * f->sh + dy * f->ch;
    double ex = xl > f->xf ? xl - f->xf : (xl < f->xr ? f->xr - xl : 0.0);
    double ey = fabs(yl) > f->hw ? fabs(yl) - f->hw : 0.0;
    if (ex * ex + ey * ey < f->rc * f->rc) {
        cr->cone_hit[i] = 1;
        cr->n_hits++;
    }
}

/* The footprint against the cones idx[0..n) (idx NULL: 0..n-1) not yet
 * hit. */
static void foot_checks(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr,
                        const double *cg, const int *idx, int n)
{
    const vd_model *m = x->m;
    const vd_vehicle_params *p = m->p;
    vd_cone_foot f;
    f.cg = cg;
    vd_sincos(m->s.ang[2], &f.sh, &f.ch);
    f.xf = p->cg_to_front_axle + p->dimensions.front_overhang;
    f.xr = -(p->wheelbase - p->cg_to_front_axle) - p->dimensions.rear_overhang;
    f.hw = 0.5 * p->dimensions.width;
    f.rc = cp->cone_radius;
    for (int j = 0; j < n; j++) {
        int i = idx ? idx[j] : j;
        if (!cr->cone_hit[i])
            cone_check(&f, &cr->course, i, cr);
    }
}

/* The cones at station s: the last one passed (the highest index whose
 * station is <= s) and a hit check of every cone not yet hit whose station
 * is within 8 m of s (fabs(s_i - s) <= 8). Only the cones in that window
 * are visited, through the by-station index: fl(s_i - s) is monotone in
 * s_i, so the window is one run of the sorted cones, and the same test
 * decides its ends (found from the last step's ends: a hint only, the
 * tests alone decide where they stop). A NaN station (every cone "within" then, as the plain
 * loop had it) takes the plain loop over all cones. */
static void cone_checks(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr,
                        const double *cg, double s)
{
    const vd_course *c = &cr->course;
    int n = c->n_cones;
    if (isnan(s)) {
        foot_checks(x, cp, cr, cg, NULL, n);
        return;
    }
    /* passed: the sorted stations <= s are a prefix (its length from the
     * last step's, moved while the test says so); its highest index */
    int np = cr->n_passed;
    while (np < n && c->s_sorted[np] <= s)
        np++;
    while (np > 0 && !(c->s_sorted[np - 1] <= s))
        np--;
    cr->n_passed = np;
    if (np > 0 && c->last_of[np - 1] > x->c->last_cone)
        x->c->last_cone = c->last_of[np - 1];
    /* the window: from the first cone with s_j - s >= -8 (likewise moved
     * from the last step's) while s_j - s <= 8 */
    int lo = cr->near_first, hi;
    while (lo < n && c->s_sorted[lo] - s < -8.0)
        lo++;
    while (lo > 0 && !(c->s_sorted[lo - 1] - s < -8.0))
        lo--;
    cr->near_first = lo;
    hi = lo;
    while (hi < n && !(c->s_sorted[hi] - s > 8.0))
        hi++;
    if (hi > lo)
        foot_checks(x, cp, cr, cg, c->by_s + lo, hi - lo);
}

int vd_course_run_observe(const vd_man_ctx *x, const vd_course_params *cp, vd_course_run *cr)
{
    const vd_course *c = &cr->course;
    const vd_model *m = x->m;
    setpoint(x, cr);
    const double *cg = vd_man_cg(x);
    double s = x->c->trk.s, r = x->c->trk.r, rd = cr->rd;
    double v = m->out.speed;
    if (s >= c->s_begin && !cr->passed_begin) {
        cr->passed_begin = 1;
        cr->entry_speed = v;
    }
    if (s >= c->s_begin && s <= c->s_end) {
        if (fabs(r - rd) > cr->max_path_err)
            cr->max_path_err = fabs(r - rd);
        if (v < cr->min_speed)
            cr->min_speed = v;
    }
    double el, er;
    vd_road_edges(x->m->road, s, &el, &er);
    if (r > el || r < er) {
        cr->off_road = 1;
        cr->off_time = m->s.t;
        return 1;
    }
    cone_checks(x, cp, cr, cg, s);
    return s > c->s_end + 30.0;
}

void vd_course_run_kpis(const vd_course_run *cr, vd_result *res)
{
    vd_result_kpi(res, "cone_hits", cr->n_hits);
    vd_result_kpi(res, "max_path_error_m", cr->max_path_err);
    vd_result_kpi(res, "entry_speed_kmh", cr->passed_begin ? cr->entry_speed * VD_KMH : NAN);
    vd_result_kpi(res, "min_speed_kmh", cr->min_speed < 1e29 ? cr->min_speed * VD_KMH : NAN);
    res->n_hit_cones = 0;
    for (int i = 0; i < cr->course.n_cones && res->n_hit_cones < VD_MAX_CONES; i++)
        if (cr->cone_hit[i])
            res->hit_cones[res->n_hit_cones++] = i;
}

void vd_course_run_verdict(const vd_man_ctx *x, const vd_course_run *cr, vd_result *res)
{
    (void)x;
    if (cr->off_road)
        vd_result_fail(res, "off the road at t=%.2f s", cr->off_time);
    if (cr->n_hits > 0) {
        char list[160];
        int len = 0;
        list[0] = '\0';
        for (int i = 0; i < res->n_hit_cones && len < (int)sizeof list - 16; i++)
            len += snprintf(list + len, sizeof list - (size_t)len, "%s%d", i ? ", " : "",
                            res->hit_cones[i]);
        vd_result_fail(res, "cone hit: %d cone%s (%s)", cr->n_hits, cr->n_hits > 1 ? "s" : "",
                       list);
    }
}

/* ---- hooks for a course type whose parameters start with a vd_course_params
 * and whose state starts with a vd_course_run ------------------------------------- */
void vd_course_hook_inputs(const vd_man_ctx *x, void *state, double t, vd_vehicle_inputs *in)
{
    vd_course_run_inputs(x, VD_PARAMS(vd_course_params, x), state, t, in);
}

int vd_course_hook_observe(const vd_man_ctx *x, void *state, const vd_vehicle_inputs *in)
{
    (void)in;
    return vd_course_run_observe(x, VD_PARAMS(vd_course_params, x), state);
}

void vd_course_hook_finish(const vd_man_ctx *x, const void *state, vd_result *res)
{
    (void)x;
    vd_course_run_kpis(state, res);
}

void vd_course_hook_verdict(const vd_man_ctx *x, const void *state, vd_result *res)
{
    vd_course_run_verdict(x, state, res);
}

const char *vd_course_hook_check(const void *params, char *msg, size_t n)
{
    return vd_ol_check(&((const vd_course_params *)params)->ol, msg, n);
}

const vd_course *vd_course_hook_course(const void *state, const int **cone_hit)
{
    const vd_course_run *cr = state;
    *cone_hit = cr->cone_hit;
    return &cr->course;
}

void vd_course_hook_start(const vd_man_ctx *x, vd_course_run *cr)
{
    const vd_course_params *cp = VD_PARAMS(vd_course_params, x);
    vd_course_place(&cr->course, cp->n_cones, cp->cones, x->m->road);
    vd_course_run_init(x, cr);
}
