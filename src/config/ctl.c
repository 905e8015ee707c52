/* vdtest — the loader's controller keys (docs/control.md): a vehicle's or
 * scenario's `controllers:` list, the scenario's `control:` switches and
 * `sensors:` disturbances, and the checks that need both files (a period
 * a multiple of the step, a switch naming a controller of the chain). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>
#include <string.h>

#include "cfg.h"
#include "vdtest/control.h"
#include "vdtest/scenario.h"
#include "vdtest/util.h"

/* One entry as written, before its parameters. */
typedef struct ctl_in {
    char builtin[64];
    char library[1024];
    char before[64];
    double period, budget;
} ctl_in;

static void bind_nothing(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                         const char *path)
{
    (void)b, (void)k, (void)n, (void)base, (void)path; /* params: bound by bind_params */
}

/* clang-format off */
static const cfg_key ctl_keys[] = {
    {.name = "builtin", .kind = K_STR, .off = offsetof(ctl_in, builtin),
     .size = sizeof(((ctl_in *)0)->builtin),
     .doc = "a built-in controller by name (vdtest help controllers)"},
    {.name = "library", .kind = K_STR, .off = offsetof(ctl_in, library),
     .size = sizeof(((ctl_in *)0)->library),
     .doc = "a plug-in: the shared library's path, relative to this file"},
    {.name = "period", .kind = K_NUM, .dim = VD_DIM_TIME, .off = offsetof(ctl_in, period),
     .range = VD_R_OC(0, 10), .doc = "call period, a multiple of the step (default: every step)"},
    {.name = "budget", .kind = K_NUM, .dim = VD_DIM_TIME, .off = offsetof(ctl_in, budget),
     .range = VD_R_OC(0, 1), .doc = "CPU time allowed per call (default: none)"},
    {.name = "before", .kind = K_STR, .off = offsetof(ctl_in, before),
     .size = sizeof(((ctl_in *)0)->before),
     .doc = "a scenario's entry only: run just before the vehicle's controller of this name "
            "(e.g. a user's ESC before the car's ABS); default: after the vehicle's chain"},
    {.name = "params", .kind = K_CUSTOM, .fn = bind_nothing,
     .doc = "the controller's parameters (its declared names, units and ranges)"},
};
/* clang-format on */
static const cfg_table t_ctl = {ctl_keys, (int)(sizeof ctl_keys / sizeof ctl_keys[0])};

/* The dimension of a vd_ctl_param_def unit ("" dimensionless, "m", ...). */
static int unit_dim(const char *u, vd_dim *d)
{
    static const struct {
        const char *u;
        vd_dim d;
    } t[] = {
        {"", VD_DIM_NONE},       {"m", VD_DIM_LENGTH},      {"s", VD_DIM_TIME},
        {"rad", VD_DIM_ANGLE},   {"rad/s", VD_DIM_ANGVEL},  {"m/s", VD_DIM_SPEED},
        {"m/s^2", VD_DIM_ACCEL}, {"Pa", VD_DIM_PRESSURE},   {"N", VD_DIM_FORCE},
        {"N m", VD_DIM_TORQUE},  {"1/s", VD_DIM_FREQ},      {"Pa/s", VD_DIM_PRESSURE_RATE},
        {"kg", VD_DIM_MASS},     {"N/m", VD_DIM_STIFFNESS},
    };
    for (size_t i = 0; i < sizeof t / sizeof t[0]; i++)
        if (strcmp(u ? u : "", t[i].u) == 0) {
            *d = t[i].d;
            return 0;
        }
    return -1;
}

/* One parameter value of def at n into *out. */
static void bind_param(cfg_binder *b, const vd_ctl_param_def *pd, cfg_node *n, const char *path,
                       double *out)
{
    vd_dim d;
    if (unit_dim(pd->unit, &d) != 0) {
        cfg_bind_error(b, n, "%s: the controller declares the unknown unit '%s'", path, pd->unit);
        return;
    }
    cfg_range r = VD_R_CC(pd->min, pd->max);
    double v;
    n->bound = 1;
    if (cfg_get_number(b, n, d, &r, path, pd->name, 0, &v) == 0)
        *out = v;
}

/* item.params against def's declarations into s (defaults first); a
 * required one left out is an error at the entry. */
static void bind_params(cfg_binder *b, const vd_ctl_plugin *def, cfg_node *item,
                        const char *ipath, vd_ctl_spec *s)
{
    const vd_ctl_param_def *pd = def->params;
    s->n_param = vd_ctl_param_count(def);
    if (s->n_param > VD_CTL_MAX_PARAMS) {
        cfg_bind_error(b, item, "%s: %s declares %d parameters (at most %d)", ipath, def->name,
                       s->n_param, VD_CTL_MAX_PARAMS);
        return;
    }
    for (int k = 0; k < s->n_param; k++)
        s->param[k] = pd[k].value;
    const cfg_entry *ep = cfg_map_find(item, "params");
    cfg_node *pm = ep ? ep->val : NULL;
    char pp[400], kp[520];
    snprintf(pp, sizeof pp, "%s.params", ipath);
    if (pm && !cfg_scalar_is_null(pm) && pm->kind != CFG_MAP) {
        cfg_bind_error(b, pm, "%s: expected a mapping of %s's parameters", pp, def->name);
        return;
    }
    const char *names[VD_CTL_MAX_PARAMS];
    for (int k = 0; k < s->n_param; k++)
        names[k] = pd[k].name;
    for (int i = 0; pm && pm->kind == CFG_MAP && i < pm->n; i++) {
        cfg_entry *e = &pm->e[i];
        e->val->bound = 1;
        int k = 0;
        while (k < s->n_param && !cfg_scalar_is(e->key, pd[k].name))
            k++;
        snprintf(kp, sizeof kp, "%s.%.*s", pp, (int)(e->key->len < 64 ? e->key->len : 64),
                 e->key->text);
        if (k == s->n_param) {
            char msg[1200], where[520];
            snprintf(where, sizeof where, "%s (controller %s)", pp, def->name);
            cfg_unknown_key_msg(e->key->text, where, names, s->n_param, msg, sizeof msg);
            cfg_bind_error(b, e->key, "%s", msg);
        } else if (!e->dup) {
            bind_param(b, &pd[k], e->val, kp, &s->param[k]);
            s->given |= 1ul << k;
        }
    }
    for (int k = 0; k < s->n_param; k++)
        if (isnan(s->param[k]))
            cfg_bind_error(b, ep ? ep->key : item,
                           "%s: controller %s requires parameter '%s' (%s)", pp, def->name,
                           pd[k].name, pd[k].doc ? pd[k].doc : "");
}

/* A built-in by name, with a did-you-mean among the registered ones. */
static const vd_ctl_plugin *find_builtin(cfg_binder *b, cfg_node *at, const char *name,
                                         const char *ipath)
{
    const vd_ctl_plugin *d = vd_ctl_builtin_find(name);
    if (d)
        return d;
    const char *names[64];
    int n = 0;
    for (int i = 0; i < vd_ctl_builtin_count() && n < 64; i++)
        names[n++] = vd_ctl_builtin_get(i)->name;
    const char *s = cfg_suggest(name, names, n);
    char list[600];
    cfg_list_names(names, n, list, sizeof list);
    if (s)
        cfg_bind_error(b, at, "%s.builtin: no built-in controller '%s' (did you mean '%s'?)",
                       ipath, name, s);
    else
        cfg_bind_error(b, at, "%s.builtin: no built-in controller '%s' (the built-ins: %s)",
                       ipath, name, list);
    return NULL;
}

typedef struct lib_ctx {
    cfg_binder *b;
    cfg_node *item;
    const char *ipath;
    vd_ctl_spec *s;
} lib_ctx;

static void lib_params(const vd_ctl_plugin *def, void *ctx)
{
    lib_ctx *c = ctx;
    snprintf(c->s->name, sizeof c->s->name, "%s", def->name);
    bind_params(c->b, def, c->item, c->ipath, c->s);
}

/* The plug-in at the path written at n, resolved against the file that
 * wrote it, opened to check its parameters against its declarations (and
 * closed: the run opens it again). */
static int bind_library(cfg_binder *b, cfg_node *n, cfg_node *item, const char *rel,
                        const char *ipath, vd_ctl_spec *s)
{
    const char *from = n->fi >= 0 && n->fi < b->errs->nfiles ? b->errs->files[n->fi].name
                       : b->scenario_path                    ? b->scenario_path
                                                             : "";
    if (cfg_path_resolve(from, rel, n->ov >= 0, s->library, sizeof s->library) != 0) {
        cfg_bind_error(b, n, "%s.library: path too long", ipath);
        return -1;
    }
    vd_error e;
    memset(&e, 0, sizeof e);
    lib_ctx c = {b, item, ipath, s};
    if (vd_ctl_library_with(s->library, lib_params, &c, &e) != VD_OK) {
        cfg_bind_error(b, n, "%s.library: %s", ipath, e.msg);
        return -1;
    }
    return 0;
}

static void where_of(const cfg_node *n, vd_ctl_spec *s)
{
    s->fi = n->fi;
    s->line = n->line;
    s->col = n->col;
}

/* Entry i of list n into s; 0, or -1 (reported). */
static int bind_entry(cfg_binder *b, cfg_node *n, int i, const char *path, int origin,
                      vd_ctl_spec *s)
{
    ctl_in in;
    memset(&in, 0, sizeof in);
    char ip[300];
    if (cfg_bind_item(b, &t_ctl, n, i, &in, path, ip, sizeof ip) != 0)
        return -1;
    cfg_node *item = n->e[i].val;
    const cfg_entry *eb = cfg_map_find(item, "builtin"), *el = cfg_map_find(item, "library");
    if (!eb == !el) {
        cfg_bind_error(b, eb ? eb->key : item, "%s: give one of builtin: NAME or library: PATH%s",
                       ip, eb ? ", not both" : "");
        return -1;
    }
    memset(s, 0, sizeof *s);
    s->origin = origin;
    s->period = in.period;
    s->budget = in.budget;
    const cfg_entry *eper = cfg_map_find(item, "period"), *ebef = cfg_map_find(item, "before");
    where_of(eper ? eper->val : item, s);
    if (ebef && origin != VD_CTL_FROM_SCENARIO) {
        cfg_bind_error(b, ebef->key,
                       "%s: before: places a scenario's controller in the vehicle's chain; a "
                       "vehicle's list runs in its own order",
                       ip);
        return -1;
    }
    if (ebef) {
        snprintf(s->before, sizeof s->before, "%s", in.before);
        s->bline = ebef->val->line;
        s->bcol = ebef->val->col;
    }
    int before = b->errors;
    if (el) {
        if (bind_library(b, el->val, item, in.library, ip, s) != 0)
            return -1;
        return b->errors != before ? -1 : 0;
    }
    const vd_ctl_plugin *def = find_builtin(b, eb->val, in.builtin, ip);
    if (!def)
        return -1;
    snprintf(s->name, sizeof s->name, "%s", def->name);
    bind_params(b, def, item, ip, s);
    return b->errors != before ? -1 : 0;
}

static void bind_list(cfg_binder *b, cfg_node *n, vd_ctl_list *out, const char *path, int origin)
{
    out->given = 1;
    out->n = 0;
    if (cfg_scalar_is_null(n))
        return; /* `controllers:` with nothing: none */
    if (cfg_expect_seq(b, n, path, "of controllers {builtin: NAME | library: PATH, ...}") != 0)
        return;
    if (n->n > VD_CTL_MAX_CHAIN) {
        cfg_bind_error(b, n, "%s: %d controllers (at most %d)", path, n->n, VD_CTL_MAX_CHAIN);
        return;
    }
    for (int i = 0; i < n->n; i++)
        if (bind_entry(b, n, i, path, origin, &out->c[out->n]) == 0)
            out->n++;
}

void cfg_bind_vehicle_ctls(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                           const char *path)
{
    bind_list(b, n, (vd_ctl_list *)(void *)((char *)base + k->off), path, VD_CTL_FROM_VEHICLE);
}

void cfg_bind_scenario_ctls(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base,
                            const char *path)
{
    bind_list(b, n, (vd_ctl_list *)(void *)((char *)base + k->off), path, VD_CTL_FROM_SCENARIO);
}

/* control: {NAME: on|off, ...}; `abs` is maneuver.abs. */
void cfg_bind_control(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    (void)k;
    vd_scenario *sc = base;
    if (n->kind != CFG_MAP) {
        cfg_bind_error(b, n, "%s: expected a mapping NAME: on|off (e.g. {esc: off})", path);
        return;
    }
    for (int i = 0; i < n->n; i++) {
        cfg_entry *e = &n->e[i];
        char kp[200];
        snprintf(kp, sizeof kp, "%s.%.60s", path, e->key->text);
        int on = -1;
        e->val->bound = 1;
        if (e->dup || cfg_get_bool(b, e->val, kp, &on) != 0)
            continue;
        if (sc->n_switch >= VD_CTL_MAX_CHAIN || e->key->len >= sizeof sc->control[0].name) {
            cfg_bind_error(b, e->key, "%s: too many switches or too long a name", kp);
            continue;
        }
        vd_ctl_switch *w = &sc->control[sc->n_switch++];
        snprintf(w->name, sizeof w->name, "%s", e->key->text);
        w->on = on;
        w->fi = e->key->fi;
        w->line = e->key->line;
        w->col = e->key->col;
    }
}

/* ---- sensors: ------------------------------------------------------------------ */
static const vd_dim sensor_dim[VD_SENS_COUNT] = {
    [VD_SENS_WHEEL_SPEED] = VD_DIM_ANGVEL,
    [VD_SENS_YAW_RATE] = VD_DIM_ANGVEL,
    [VD_SENS_AX] = VD_DIM_ACCEL,
    [VD_SENS_AY] = VD_DIM_ACCEL,
    [VD_SENS_STW_ANGLE] = VD_DIM_ANGLE,
    [VD_SENS_STW_RATE] = VD_DIM_ANGVEL,
    [VD_SENS_MASTER_PRESSURE] = VD_DIM_PRESSURE,
    [VD_SENS_ENGINE_SPEED] = VD_DIM_ANGVEL,
    [VD_SENS_ENGINE_TORQUE] = VD_DIM_TORQUE,
    [VD_SENS_WHEEL_PRESSURE] = VD_DIM_PRESSURE,
    [VD_SENS_GROUND_SPEED] = VD_DIM_SPEED,
    [VD_SENS_SIDESLIP] = VD_DIM_ANGLE,
    [VD_SENS_WHEEL_SLIP] = VD_DIM_NONE,
};

/* sensors.NAME: {offset, noise, quantum, delay} into c. */
static void bind_sensor(cfg_binder *b, cfg_node *n, int k, const char *path, vd_ctl_sensor_cfg *c)
{
    static const char *const keys[] = {"offset", "noise", "quantum", "delay"};
    if (n->kind != CFG_MAP) {
        cfg_bind_error(b, n, "%s: expected a mapping of offset, noise, quantum, delay", path);
        return;
    }
    double *field[] = {&c->offset, &c->noise, &c->quantum, &c->delay};
    const cfg_range any = VD_R_CC(-1e12, 1e12), pos = VD_R_CC(0, 1e12), del = VD_R_CC(0, 10);
    for (int i = 0; i < n->n; i++) {
        cfg_entry *e = &n->e[i];
        e->val->bound = 1;
        int j = 0;
        while (j < 4 && !cfg_scalar_is(e->key, keys[j]))
            j++;
        char kp[300];
        snprintf(kp, sizeof kp, "%s.%.60s", path, e->key->text);
        if (j == 4) {
            char msg[600];
            cfg_unknown_key_msg(e->key->text, path, keys, 4, msg, sizeof msg);
            cfg_bind_error(b, e->key, "%s", msg);
            continue;
        }
        if (e->dup)
            continue;
        if (j == 3) {
            c->fi = e->val->fi;
            c->line = e->val->line;
            c->col = e->val->col;
        }
        vd_dim d = j == 3 ? VD_DIM_TIME : sensor_dim[k];
        const cfg_range *r = j == 0 ? &any : j == 3 ? &del : &pos;
        cfg_get_number(b, e->val, d, r, kp, keys[j], 0, field[j]);
    }
}

/* sensors: {seed: N, NAME: {...}, ...} */
void cfg_bind_sensors(cfg_binder *b, const cfg_key *k, cfg_node *n, void *base, const char *path)
{
    (void)k;
    vd_ctl_sensor_setup *s = &((vd_scenario *)base)->sensors;
    if (n->kind != CFG_MAP) {
        cfg_bind_error(b, n, "%s: expected a mapping of sensor names (and seed)", path);
        return;
    }
    const char *names[VD_SENS_COUNT + 1];
    for (int j = 0; j < VD_SENS_COUNT; j++)
        names[j] = vd_ctl_sensor_name(j);
    names[VD_SENS_COUNT] = "seed";
    for (int i = 0; i < n->n; i++) {
        cfg_entry *e = &n->e[i];
        e->val->bound = 1;
        char kp[200];
        snprintf(kp, sizeof kp, "%s.%.60s", path, e->key->text);
        if (e->dup)
            continue;
        if (cfg_scalar_is(e->key, "seed")) {
            const cfg_range r = VD_R_CC(0, 9007199254740992.0);
            double v;
            if (cfg_get_number(b, e->val, VD_DIM_NONE, &r, kp, "seed", 1, &v) != 0)
                continue;
            if (v != floor(v))
                cfg_bind_error(b, e->val, "%s: must be a whole number (got %g)", kp, v);
            else
                s->seed = (uint64_t)v;
            continue;
        }
        int j = vd_ctl_sensor_find(e->key->text);
        if (j < 0) {
            char msg[600];
            cfg_unknown_key_msg(e->key->text, path, names, VD_SENS_COUNT + 1, msg, sizeof msg);
            cfg_bind_error(b, e->key, "%s", msg);
            continue;
        }
        bind_sensor(b, e->val, j, kp, &s->s[j]);
    }
}

/* ---- checks that need the vehicle and the scenario ----------------------------- */
static void check_periods(cfg_errs *errs, const vd_ctl_list *l, double dt, const char *where)
{
    for (int i = 0; i < l->n; i++) {
        const vd_ctl_spec *s = &l->c[i];
        if (s->period > 0.0 && !vd_whole_steps(s->period, dt))
            cfg_errs_add(errs, s->fi, s->line, s->col,
                         "%s[%d] (%s): period %g s is not a multiple of the step %g s", where, i,
                         s->name, s->period, dt);
    }
}

/* Is a controller called name in the vehicle's chain (its list, or the
 * abs block's abs-pi)? */
static int in_vehicle_chain(const vd_vehicle_params *veh, const char *name)
{
    if (!veh->controllers.given)
        return strcmp(name, "abs-pi") == 0;
    for (int i = 0; i < veh->controllers.n; i++)
        if (strcmp(veh->controllers.c[i].name, name) == 0)
            return 1;
    return 0;
}

/* Is a controller called name in the run's chain (before the switches)? */
static int in_chain(const vd_scenario *sc, const vd_vehicle_params *veh, const char *name)
{
    for (int i = 0; i < sc->controllers.n; i++)
        if (strcmp(sc->controllers.c[i].name, name) == 0)
            return 1;
    return in_vehicle_chain(veh, name);
}

/* The vehicle's chain as a list of names, for messages. */
static void vehicle_chain_names(const vd_vehicle_params *veh, char *list, size_t size)
{
    size_t k = 0;
    list[0] = '\0';
    const vd_ctl_list *vl = &veh->controllers;
    for (int j = 0; vl->given && j < vl->n && k + 80 < size; j++)
        k += (size_t)snprintf(list + k, size - k, "%s%s", k ? ", " : "", vl->c[j].name);
    if (!vl->given)
        snprintf(list, size, "abs-pi of the abs block");
    else if (k == 0)
        snprintf(list, size, "none");
}

/* A scenario's `before: NAME` must name a controller of the vehicle's chain. */
static void check_before(cfg_errs *errs, const vd_scenario *sc, const vd_vehicle_params *veh)
{
    for (int i = 0; i < sc->controllers.n; i++) {
        const vd_ctl_spec *s = &sc->controllers.c[i];
        if (!s->before[0] || in_vehicle_chain(veh, s->before))
            continue;
        char list[600];
        vehicle_chain_names(veh, list, sizeof list);
        cfg_errs_add(errs, s->fi, s->bline, s->bcol,
                     "controllers[%d] (%s): before: '%s' is not a controller of the vehicle "
                     "(its controllers: %s)",
                     i, s->name, s->before, list);
    }
}

static void check_switches(cfg_errs *errs, vd_scenario *sc, const vd_vehicle_params *veh)
{
    for (int i = 0; i < sc->n_switch; i++) {
        const vd_ctl_switch *w = &sc->control[i];
        if (strcmp(w->name, "abs") == 0) {
            if (sc->maneuver.abs >= 0 && sc->maneuver.abs != w->on)
                cfg_errs_add(errs, w->fi, w->line, w->col,
                             "control.abs: %s contradicts maneuver.abs: %s (the same switch)",
                             w->on ? "on" : "off", sc->maneuver.abs ? "on" : "off");
            sc->maneuver.abs = w->on;
            continue;
        }
        if (in_chain(sc, veh, w->name))
            continue;
        char list[600] = "";
        size_t k = 0;
        const vd_ctl_list *vl = &veh->controllers;
        for (int j = 0; vl->given && j < vl->n && k < sizeof list - 80; j++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", k ? ", " : "",
                                  vl->c[j].name);
        for (int j = 0; j < sc->controllers.n && k < sizeof list - 80; j++)
            k += (size_t)snprintf(list + k, sizeof list - k, "%s%s", k ? ", " : "",
                                  sc->controllers.c[j].name);
        cfg_errs_add(errs, w->fi, w->line, w->col,
                     "control.%s: no controller '%s' in this run (its controllers: %s)", w->name,
                     w->name,
                     k           ? list
                     : vl->given ? "none"
                                 : "abs-pi of the abs block");
    }
}

void cfg_check_ctl(cfg_errs *errs, vd_scenario *sc, const vd_vehicle_params *veh)
{
    double dt = sc->simulation.dt;
    check_periods(errs, &veh->controllers, dt, "vehicle.controllers");
    check_periods(errs, &sc->controllers, dt, "controllers");
    check_switches(errs, sc, veh);
    check_before(errs, sc, veh);
    for (int k = 0; k < VD_SENS_COUNT; k++) {
        const vd_ctl_sensor_cfg *c = &sc->sensors.s[k];
        if (c->delay > 0.0 && !vd_whole_steps(c->delay, dt))
            cfg_errs_add(errs, c->fi, c->line, c->col,
                         "sensors.%s.delay: %g s is not a multiple of the step %g s",
                         vd_ctl_sensor_name(k), c->delay, dt);
    }
    int n = (veh->controllers.given ? veh->controllers.n : 1) + sc->controllers.n;
    if (n > VD_CTL_MAX_CHAIN && sc->controllers.n > 0) {
        const vd_ctl_spec *s = &sc->controllers.c[0];
        cfg_errs_add(errs, s->fi, s->line, s->col,
                     "controllers: the vehicle's and the scenario's are %d (at most %d)", n,
                     VD_CTL_MAX_CHAIN);
    }
}
