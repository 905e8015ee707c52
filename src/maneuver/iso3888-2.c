/* vdtest — ISO 3888-2 obstacle avoidance: lanes of 12 m (width 1.1 w +
 * 0.25), a 13.5 m gap, 11 m (w + 1, its right edge 1 m left of lane 1's
 * left edge), a 12.5 m gap and 12 m (1.3 w + 0.25, at least 3 m, its right
 * edge in line with lane 1's), w the vehicle's width, entered coasting (the
 * driver's throttle mode). With a list of speeds the standard's procedure
 * runs: the course at each entry speed (no trace), the highest that hits no
 * cone is max_pass_speed_kmh, and the traced run is at that speed (at the
 * lowest when none passes). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>

#include "man.h"

typedef struct avoid_params {
    vd_course_params course; /* first: the course hooks read it */
    int n_speeds;
    double speeds[VD_MAX_SPEEDS]; /* entry speeds to try [m/s] */
    double line_margin;           /* the planned line's clearance body - cone [m] */
    double line_transition;       /* its curvature reverses over at least this [m] */
} avoid_params;

/* the procedure's runs share one line (the vehicle and the course are
 * the same; only the entry speed changes) */
typedef struct line_cache {
    int have;
    vd_course course;
} line_cache;

static void defaults(void *p)
{
    avoid_params *a = p;
    vd_course_params_defaults(&a->course);
    /* the driver's aim: the verdict is the monitor's, on the real body
     * (its yaw and sideslip), so this is how close the line runs, not an
     * allowance. The steady sideslip at the line's peak moves the body's
     * ends ~0.015 m (docs/model.md, "The ISO 3888-2 line"); the rest is
     * left for the driver's tracking error beside the cones */
    a->line_margin = 0.05;
    /* the sedan's yaw rate peaks 0.445 s after a steering step (ISO 7401
     * at 80 km/h, golden/step-steer-80): a reversal of the curvature
     * quicker than that, at the 65 km/h of the class, i.e. over less than
     * 18 m/s x 0.445 s = 8 m, the car's yaw cannot follow */
    a->line_transition = 8.0;
}

static const vd_key keys[] = {
    VD_COURSE_KEYS(avoid_params, course),
    VD_KEY_NUMLIST_(avoid_params, speeds, n_speeds, VD_DIM_SPEED, VD_R_CC(0, 120), 1,
                    VD_MAX_SPEEDS,
                    "entry speeds to try: the highest without a cone hit is max_pass_speed_kmh "
                    "(without it one run at initial_speed)"),
    VD_KEY_NUM_(avoid_params, line_margin, VD_DIM_LENGTH, VD_R_CC(0, 0.12),
                "clearance the planned line keeps between the body and every cone (at most "
                "0.12 m: lane 1 leaves 0.1 w + 0.25 for both sides)"),
    VD_KEY_NUM_(avoid_params, line_transition, VD_DIM_LENGTH, VD_R_CC(0.5, 30),
                "the planned line's curvature reverses (+k to -k) over at least this length"),
};
static const vd_keytab keytab = VD_KEYTAB(keys);

/* The standard's lanes for a vehicle of width w, the first from station a:
 * 12 m (1.1 w + 0.25) / 13.5 m / 11 m (w + 1; its right edge 1 m left of
 * lane 1's left edge) / 12.5 m / 12 m (1.3 w + 0.25, >= 3 m; its right edge
 * in line with lane 1's); edges between the cones' inner edges. */
void vd_iso3888_2_lanes(double w, double a, vd_lane lanes[3])
{
    double w1 = 1.1 * w + 0.25, w3 = w + 1.0, w5 = fmax(1.3 * w + 0.25, 3.0);
    double b = a + 12.0, c3 = b + 13.5, d3 = c3 + 11.0, e5 = d3 + 12.5, f5 = e5 + 12.0;
    lanes[0] = (vd_lane){a, b, -0.5 * w1, 0.5 * w1};
    lanes[1] = (vd_lane){c3, d3, 0.5 * w1 + 1.0, 0.5 * w1 + 1.0 + w3};
    lanes[2] = (vd_lane){e5, f5, -0.5 * w1, -0.5 * w1 + w5};
}

/* The old line, kept for a line that does not converge: lane 1's right
 * half, the avoidance lane's centre, lane 5's centre, quintic transitions
 * from 3 m before a lane's end to 4.5-5 m into the next. */
static void hold_line(vd_course *c, const vd_lane *L)
{
    double r3 = 0.5 * (L[1].lo + L[1].hi), r5 = 0.5 * (L[2].lo + L[2].hi);
    vd_course_add_hold(c, -1e9, L[0].s1 - 3.0, -0.1);
    vd_course_add_hold(c, L[1].s0 + 4.5, L[1].s1 - 3.5, r3);
    vd_course_add_hold(c, L[2].s0 + 5.0, 1e9, r5);
}

void vd_iso3888_2_course(vd_course *c, const vd_vehicle_params *p, double a, double rad,
                         double margin, double transition)
{
    vd_lane L[3];
    vd_iso3888_2_lanes(p->dimensions.width, a, L);
    for (int i = 0; i < 3; i++)
        vd_course_add_lane(c, L[i].s0, L[i].s1, 0.5 * (L[i].lo + L[i].hi), L[i].hi - L[i].lo,
                           rad);
    /* the line a test driver takes: the body clear of the cones, the
     * least curvature, straight again 15 m after the exit */
    vd_line_body body = {.hw = 0.5 * p->dimensions.width,
                         .xf = p->cg_to_front_axle + p->dimensions.front_overhang,
                         .xr = p->wheelbase - p->cg_to_front_axle + p->dimensions.rear_overhang,
                         .margin = margin,
                         .rad = rad,
                         .transition = transition};
    if (vd_course_plan_line(c, L, 3, &body, 15.0) != 0)
        hold_line(c, L);
    c->s_begin = L[0].s0;
    c->s_end = L[2].s1;
}

static void init(const vd_man_ctx *x, void *state)
{
    const avoid_params *P = VD_PARAMS(avoid_params, x);
    vd_course_run *cr = state;
    line_cache *lc = x->scratch;
    if (lc && lc->have) {
        cr->course = lc->course;
    } else {
        vd_iso3888_2_course(&cr->course, x->m->p, P->course.start_station, P->course.cone_radius,
                            P->line_margin, P->line_transition);
        if (lc) {
            lc->course = cr->course;
            lc->have = 1;
        }
    }
    vd_course_hook_start(x, cr);
}

#define PASS_KPI "max_pass_speed_kmh"

static vd_status procedure(const vd_man_proc *p, vd_result *res, vd_error *err)
{
    const vd_scenario *sc = p->sc;
    const avoid_params *P = (const avoid_params *)(const void *)sc->maneuver.p.bytes;
    if (P->n_speeds == 0)
        return p->run(p, sc, 1, NULL, res, err);
    vd_scenario *s2 = malloc(sizeof *s2);
    line_cache *lc = calloc(1, sizeof *lc);
    if (!s2 || !lc) {
        free(s2);
        free(lc);
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
    }
    *s2 = *sc;
    double best = -1.0, cpu = 0.0;
    int tried = 0;
    vd_status st = VD_OK;
    for (int i = 0; i < P->n_speeds && st == VD_OK; i++) {
        s2->maneuver.initial_speed = P->speeds[i];
        s2->n_criteria = 0;
        st = p->run(p, s2, 0, lc, res, err);
        if (st != VD_OK)
            break;
        cpu += res->cpu_time_s;
        tried++;
        if (res->verdict == VD_PASS && P->speeds[i] > best)
            best = P->speeds[i];
    }
    if (st == VD_OK) {
        /* the traced run is judged by the scenario's criteria except the
         * procedure's own, which is judged after it */
        vd_proc_criteria_without(s2, sc, PASS_KPI);
        s2->maneuver.initial_speed = best > 0 ? best : P->speeds[0];
        st = p->run(p, s2, 1, lc, res, err);
        res->cpu_time_s += cpu;
        if (st == VD_OK && res->n_kpis < VD_MAX_KPIS) {
            char note[64];
            snprintf(note, sizeof note, "%d speeds tried", tried);
            vd_proc_kpi(sc, PASS_KPI, best > 0 ? best * VD_KMH : NAN, note, res);
        }
    }
    free(s2);
    free(lc);
    return st;
}

static const char *const kpis[] = {VD_COURSE_KPIS, PASS_KPI, NULL};

const vd_maneuver_def vd_man_iso3888_2 = {
    .kd = {"iso3888-2",
           "ISO 3888-2 obstacle avoidance, entered coasting; the highest entry speed without a cone hit",
           &keytab, sizeof(avoid_params), defaults},
    .kpis = kpis,
    .state_size = sizeof(vd_course_run),
    .init = init,
    .finish = vd_course_hook_finish,
    VD_COURSE_HOOKS,
    .procedure = procedure,
};
