/* vdtest — summary.json (vdtest/summary.h): one writer for `vdtest run` and
 * the sweep's points. The keys come in one fixed order; tests/cli and the
 * golden summaries depend on it. */
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/summary.h"
#include "vdtest/util.h"
#include "vdtest/version.h"

/* every failure (the first cause first) and every criterion as judged */
static void emit_verdict(vd_json *j, const vd_summary *s)
{
    const vd_result *r = s->res;
    vd_json_begin_array(j, "failures");
    for (int i = 0; r && i < r->n_failures; i++)
        vd_json_string(j, NULL, r->failures[i]);
    vd_json_end_array(j);
    vd_json_begin_array(j, "criteria");
    for (int i = 0; r && i < r->n_criteria; i++) {
        const vd_criterion_result *c = &r->criteria[i];
        vd_json_begin_object(j, NULL);
        vd_json_string(j, "kpi", c->kpi);
        vd_json_string(j, "unit", c->unit);
        if (c->has_min)
            vd_json_number(j, "min", c->min);
        else
            vd_json_null(j, "min");
        if (c->has_max)
            vd_json_number(j, "max", c->max);
        else
            vd_json_null(j, "max");
        vd_json_number(j, "value", c->value); /* null: not reached */
        vd_json_bool(j, "pass", c->pass);
        vd_json_end_object(j);
    }
    vd_json_end_array(j);
}

/* Steps each wheel's tire was outside the ranges of its data (an MF
 * tire's .tir; docs/tires.md), per wheel and kind. */
static void emit_tire_ranges(vd_json *j, const vd_result *r)
{
    static const char *const wheel[VD_NWHEEL] = {"FL", "FR", "RL", "RR"};
    static const char *const kind[VD_TIRE_RANGE_KINDS] = {"fz_below_min",   "fz_above_max",
                                                          "kappa_outside",  "alpha_outside",
                                                          "camber_outside", "pressure_outside"};
    vd_json_begin_object(j, "tire_ranges");
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_json_begin_object(j, wheel[i]);
        for (int k = 0; k < VD_TIRE_RANGE_KINDS; k++)
            vd_json_int(j, kind[k], r->tire_range[i][k]);
        vd_json_end_object(j);
    }
    vd_json_end_object(j);
}

/* the controller chain: name, period, where it came from, calls */
static void emit_controllers(vd_json *j, const vd_result *r)
{
    static const char *const from[] = {"vehicle abs block", "vehicle", "scenario"};
    vd_json_begin_array(j, "controllers");
    for (int i = 0; i < r->n_ctl; i++) {
        vd_json_begin_object(j, NULL);
        vd_json_string(j, "name", r->ctl[i].name);
        vd_json_number(j, "period_s", r->ctl[i].period);
        int o = r->ctl[i].origin;
        vd_json_string(j, "from", o >= 0 && o <= 2 ? from[o] : "?");
        vd_json_int(j, "calls", r->ctl[i].calls);
        vd_json_end_object(j);
    }
    vd_json_end_array(j);
}

/* the result's part: names, verdict, KPIs, footprint, cones, times */
static void emit_result(vd_json *j, const vd_summary *s)
{
    const vd_result *r = s->res;
    vd_json_int(j, "schema_version", VD_SUMMARY_SCHEMA);
    vd_json_string(j, "scenario", r ? s->sc->name : "");
    vd_json_string(j, "vehicle", r ? s->veh->name : "");
    vd_json_string(j, "verdict", s->verdict);
    vd_json_string(j, "reason", s->reason);
    emit_verdict(j, s);
    vd_json_begin_object(j, "kpis");
    for (int i = 0; r && i < r->n_kpis; i++)
        vd_json_number(j, r->kpis[i].name, r->kpis[i].value);
    vd_json_end_object(j);
    if (r) {
        /* the vehicle's outline about its CG (for plots of the course) */
        const vd_vehicle_params *v = s->veh;
        vd_json_begin_object(j, "footprint");
        vd_json_number(j, "front_m", v->cg_to_front_axle + v->dimensions.front_overhang);
        vd_json_number(j, "rear_m",
                       v->wheelbase - v->cg_to_front_axle + v->dimensions.rear_overhang);
        vd_json_number(j, "width_m", v->dimensions.width);
        vd_json_end_object(j);
    }
    /* closed-loop courses: the cones hit, by index (course order) */
    vd_json_begin_array(j, "hit_cones");
    for (int i = 0; r && i < r->n_hit_cones; i++)
        vd_json_int(j, NULL, r->hit_cones[i]);
    vd_json_end_array(j);
    vd_json_number(j, "sim_time_s", r ? r->sim_time_s : 0);
    vd_json_number(j, "cpu_time_s", r ? r->cpu_time_s : 0);
    vd_json_number(j, "realtime_factor",
                   r && r->cpu_time_s > 0 ? r->sim_time_s / r->cpu_time_s : NAN);
    vd_json_int(j, "steps", r ? r->steps : 0);
    if (r && r->tire_ranges)
        emit_tire_ranges(j, r);
    if (r)
        emit_controllers(j, r);
}

/* how and from what it ran: the build, step, rate, format, trace,
 * overrides, input files; a divergence */
static void emit_provenance(vd_json *j, const vd_summary *s)
{
    vd_json_string(j, "vdtest_version", vd_version());
    vd_json_string(j, "git_hash", vd_git_hash());
    vd_json_string(j, "compiler", vd_build_compiler());
    vd_json_string(j, "cflags", vd_build_flags());
    if (s->res) {
        vd_json_number(j, "dt_s", s->dt);
        vd_json_number(j, "output_rate_hz", s->output_rate);
        vd_json_string(j, "format", s->format == VD_FMT_CSV ? "csv" : "csv.gz");
    }
    if (s->trace)
        vd_json_string(j, "trace", s->trace);
    else
        vd_json_null(j, "trace");
    vd_json_begin_array(j, "overrides");
    for (int i = 0; i < s->n_overrides; i++)
        vd_json_string(j, NULL, s->overrides[i]);
    vd_json_end_array(j);
    vd_json_begin_object(j, "inputs");
    vd_json_begin_object(j, "scenario");
    vd_json_string(j, "path", s->scenario_path);
    vd_json_string(j, "sha256", s->scenario_sha256);
    vd_json_end_object(j);
    vd_json_begin_object(j, "vehicle");
    vd_json_string(j, "path", s->vehicle_path);
    vd_json_string(j, "sha256", s->vehicle_sha256);
    vd_json_end_object(j);
    vd_json_end_object(j);
    if (s->params)
        vd_summary_params(j, s->params);
    const vd_result *r = s->res;
    if (r && (r->fail_state[0] || r->fail_time_s > 0)) {
        vd_json_begin_object(j, "divergence");
        vd_json_number(j, "time_s", r->fail_time_s);
        vd_json_string(j, "state", r->fail_state);
        vd_json_end_object(j);
    }
    vd_live_summary(j, s->live);
}

/* ---- the effective parameters ------------------------------------------------ */
void vd_summary_params(vd_json *j, const vd_param_list *pl)
{
    vd_json_begin_object(j, "parameters");
    for (int i = 0; i < pl->n; i++) {
        const vd_param *p = &pl->v[i];
        vd_json_begin_object_inline(j, p->path);
        if (p->number)
            vd_json_number(j, "value", strtod(p->value, NULL));
        else
            vd_json_string(j, "value", p->value);
        vd_json_string(j, "unit", p->unit);
        vd_json_string(j, "source", p->source);
        vd_json_end_object(j);
    }
    vd_json_end_object(j);
}

void vd_param_add(vd_param_list *l, const char *path, const char *value, const char *unit,
                  const char *source, const char *as_written, int number)
{
    if (l->oom)
        return;
    if (l->n == l->cap) {
        int cap = l->cap ? 2 * l->cap : 256;
        vd_param *v = realloc(l->v, (size_t)cap * sizeof *v);
        if (!v) {
            l->oom = 1;
            return;
        }
        l->v = v;
        l->cap = cap;
    }
    vd_param *p = &l->v[l->n];
    p->path = vd_strdup(path);
    p->value = vd_strdup(value);
    p->unit = vd_strdup(unit ? unit : "");
    p->source = vd_strdup(source);
    p->as_written = as_written ? vd_strdup(as_written) : NULL;
    p->number = number;
    l->n++;
    if (!p->path || !p->value || !p->unit || !p->source || (as_written && !p->as_written))
        l->oom = 1;
}

void vd_param_set(vd_param_list *l, const char *path, const char *value, const char *source)
{
    for (int i = 0; i < l->n; i++) {
        vd_param *p = &l->v[i];
        if (strcmp(p->path, path) != 0)
            continue;
        char *v = vd_strdup(value), *s = vd_strdup(source);
        if (!v || !s) {
            free(v);
            free(s);
            l->oom = 1;
            return;
        }
        free(p->value);
        free(p->source);
        free(p->as_written);
        p->value = v;
        p->source = s;
        p->as_written = NULL;
        return;
    }
}

void vd_param_list_free(vd_param_list *l)
{
    for (int i = 0; i < l->n; i++) {
        free(l->v[i].path);
        free(l->v[i].value);
        free(l->v[i].unit);
        free(l->v[i].source);
        free(l->v[i].as_written);
    }
    free(l->v);
    memset(l, 0, sizeof *l);
}

void vd_summary_keys(vd_json *j, const vd_summary *s)
{
    emit_result(j, s);
    emit_provenance(j, s);
}

vd_status vd_summary_write(const char *path, const vd_summary *s, vd_error *err)
{
    vd_json j;
    vd_json_init(&j);
    vd_json_begin_object(&j, NULL);
    vd_summary_keys(&j, s);
    vd_json_end_object(&j);
    return vd_json_write_file(&j, path, err);
}
