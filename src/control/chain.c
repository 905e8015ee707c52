/* vdtest — the controller chain: instances built from specs, their
 * scheduling at their periods, the sensor bus, the requests into the
 * model's inputs (control.h). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ctl.h"
#include "noise.h"

typedef struct ctl_inst {
    vd_ctl_spec spec;
    const vd_ctl_plugin *def;
    vd_ctl_lib lib; /* a plug-in's library (handle NULL for a built-in) */
    void *self;
    long long every; /* period in steps */
    long long next;  /* the next step (of the chain's count) it is due at */
    long long calls;
    vd_ctl_actuators held; /* what it wrote at its last call */
} ctl_inst;

struct vd_ctl_chain {
    int n;
    ctl_inst c[VD_CTL_MAX_CHAIN];
    long long k; /* steps so far */
    double dt, max_pressure, stw_prev;
    vd_ctl_noise noise; /* the scenario's sensor disturbances */
};

/* The period in steps; 0 when period is not a positive multiple of dt. */
static long long period_steps(double period, double dt)
{
    if (period <= 0.0)
        return 1;
    long long n = llround(period / dt);
    /* a multiple within the round-off of the division (1e-9 relative) */
    return n >= 1 && fabs((double)n * dt - period) <= 1e-9 * period ? n : 0;
}

static vd_status open_def(ctl_inst *ci, vd_error *err)
{
    if (ci->spec.def) {
        ci->def = ci->spec.def;
        return VD_OK;
    }
    if (ci->spec.library[0] == '\0') {
        ci->def = vd_ctl_builtin_find(ci->spec.name);
        if (!ci->def)
            return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "no built-in controller '%s'",
                                ci->spec.name);
        return VD_OK;
    }
    vd_status st = vd_ctl_lib_open(ci->spec.library, &ci->lib, err);
    if (st == VD_OK)
        ci->def = ci->lib.def;
    return st;
}

static vd_status init_one(vd_ctl_chain *c, ctl_inst *ci, const vd_model *m, vd_error *err)
{
    vd_status st = open_def(ci, err);
    if (st != VD_OK)
        return st;
    const char *nm = ci->spec.name;
    if (ci->spec.n_param != vd_ctl_param_count(ci->def))
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0,
                            "controller %s: %d parameter values for %d parameters", nm,
                            ci->spec.n_param, vd_ctl_param_count(ci->def));
    if (!(ci->every = period_steps(ci->spec.period, c->dt)))
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "controller %s: period %g s is not a multiple of the step %g s", nm,
                            ci->spec.period, c->dt);
    vd_ctl_vehicle car;
    vd_ctl_vehicle_data(m, c->dt, (double)ci->every * c->dt, &car);
    if (ci->lib.handle) /* a plug-in's init runs inside the crash guard */
        return vd_ctl_guarded_init(ci->def, &car, ci->spec.param, nm, &ci->self, err);
    char msg[512] = "";
    ci->self = ci->def->init(&car, ci->spec.param, msg, sizeof msg);
    /* refused as a plug-in's refusal is (vd_ctl_guarded_init): exit 3 and
     * nothing written, not exit 2 with a summary of a run that never ran */
    if (!ci->self)
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0, "controller %s: init failed: %s",
                            nm, msg[0] ? msg : "(no message)");
    return VD_OK;
}

vd_status vd_ctl_chain_new(vd_ctl_chain **out, const vd_ctl_spec *specs, int n,
                           const vd_ctl_sensor_setup *sens, const vd_model *m, double dt,
                           vd_error *err)
{
    *out = NULL;
    if (n > VD_CTL_MAX_CHAIN)
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "%d controllers (at most %d)", n,
                            VD_CTL_MAX_CHAIN);
    vd_ctl_chain *c = calloc(1, sizeof *c);
    if (!c)
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
    c->dt = dt;
    c->max_pressure = m->p->brakes.max_pressure;
    vd_status st = vd_ctl_noise_init(&c->noise, sens, dt, err);
    for (int i = 0; i < n && st == VD_OK; i++) {
        c->c[i].spec = specs[i];
        c->n = i + 1;
        st = init_one(c, &c->c[i], m, err);
    }
    if (st != VD_OK) {
        vd_ctl_chain_free(c);
        return st;
    }
    *out = c;
    return VD_OK;
}

/* One call of controller ci on the requests out, then the output check. */
static vd_status call_one(const vd_ctl_chain *c, ctl_inst *ci, const vd_ctl_sensors *bus,
                          vd_ctl_actuators *out, vd_error *err)
{
    const char *nm = ci->spec.name;
    vd_status st;
    if (ci->lib.handle || ci->spec.budget > 0.0) { /* a plug-in, or a budget to keep */
        st = vd_ctl_guarded_step(ci->def, ci->self, bus, out, ci->spec.budget, nm, err);
    } else {
        /* a C string from the controller, or none: only its ends are set
         * (zeroing all 512 bytes was most of a call's cost at every step) */
        char msg[512];
        msg[0] = msg[sizeof msg - 1] = '\0';
        int rc = ci->def->step(ci->self, bus, out, msg, sizeof msg);
        msg[sizeof msg - 1] = '\0';
        st = rc == 0 ? VD_OK
                     : vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                                    "controller %s: t=%.4f s: %s", nm, bus->t,
                                    msg[0] ? msg : "step failed");
    }
    if (st == VD_OK)
        st = vd_ctl_check_actuators(out, c->max_pressure, nm, bus->t, err);
    return st;
}

vd_status vd_ctl_chain_step(vd_ctl_chain *c, const vd_model *m, vd_vehicle_inputs *in,
                            vd_error *err)
{
    if (!c || c->n == 0)
        return VD_OK;
    long long k = c->k++;
    if (k == 0)
        c->stw_prev = in->stw_angle;
    /* controller i is due at the steps k with k % every == 0: counted down
     * (next) instead of divided; a disturbed bus is measured every step
     * (its delays) */
    int due = c->noise.on;
    for (int i = 0; i < c->n && !due; i++)
        due = k == c->c[i].next;
    vd_ctl_sensors truth, bus;
    if (due && c->noise.on) {
        vd_ctl_read_sensors(m, in, c->stw_prev, c->dt, &truth);
        vd_ctl_noise_apply(&c->noise, &truth, &bus);
    } else if (due) { /* an undisturbed bus is the truth: read straight into it */
        vd_ctl_read_sensors(m, in, c->stw_prev, c->dt, &bus);
    }
    c->stw_prev = in->stw_angle;
    static const vd_ctl_actuators none; /* before the first controller: all zero */
    const vd_ctl_actuators *a = &none;
    for (int i = 0; i < c->n; i++) {
        ctl_inst *ci = &c->c[i];
        if (k == ci->next) {
            vd_ctl_actuators w = *a;
            vd_status st = call_one(c, ci, &bus, &w, err);
            if (st != VD_OK)
                return st;
            ci->held = w;
            ci->calls++;
            ci->next += ci->every;
        }
        a = &ci->held;
    }
    in->ctl = *a;
    return VD_OK;
}

int vd_ctl_chain_size(const vd_ctl_chain *c)
{
    return c ? c->n : 0;
}

const vd_ctl_spec *vd_ctl_chain_spec(const vd_ctl_chain *c, int i)
{
    return c && i >= 0 && i < c->n ? &c->c[i].spec : NULL;
}

long long vd_ctl_chain_calls(const vd_ctl_chain *c, int i)
{
    return c && i >= 0 && i < c->n ? c->c[i].calls : 0;
}

vd_status vd_ctl_chain_finish(vd_ctl_chain *c, vd_error *err)
{
    vd_status st = VD_OK;
    for (int i = 0; c && i < c->n; i++) {
        ctl_inst *ci = &c->c[i];
        vd_error ferr;
        memset(&ferr, 0, sizeof ferr);
        vd_status s = VD_OK;
        if (ci->lib.handle) /* guarded; nothing after a crash (vd_ctl_poisoned) */
            s = vd_ctl_guarded_fini(ci->def, ci->self, ci->spec.name, &ferr);
        else if (ci->self && ci->def && ci->def->fini)
            ci->def->fini(ci->self);
        ci->self = NULL;
        if (s != VD_OK && st == VD_OK) {
            st = s;
            *err = ferr;
        }
    }
    return st;
}

int vd_ctl_process_poisoned(void)
{
    return vd_ctl_poisoned();
}

void vd_ctl_chain_free(vd_ctl_chain *c)
{
    if (!c)
        return;
    vd_error ferr;
    vd_ctl_chain_finish(c, &ferr); /* the run's error comes first: a fini's is dropped here */
    for (int i = 0; i < c->n; i++) {
        ctl_inst *ci = &c->c[i];
        if (ci->lib.handle)
            vd_ctl_lib_close(&ci->lib);
    }
    vd_ctl_noise_free(&c->noise);
    free(c);
}
