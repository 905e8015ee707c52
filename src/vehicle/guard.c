/* vdtest — the step's finite checks, the slow part: which variables each
 * stage's check covers (its outputs, those vd_stage_ok sums or limits) and
 * which of its inputs it blames first, so that a value that went bad is
 * reported by the stage that first computed from it, with its name. Runs
 * only when a stage's check failed (and for the test hook). */
#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "internal.h"

enum { B_STATE, B_CTX, B_OUT, B_IN };

/* A checked variable: base struct, offset, and for a per-wheel variable
 * the stride between the wheels' copies (0: a scalar). */
typedef struct svar {
    const char *name;
    unsigned char base, input;
    size_t off, stride;
} svar;

/* clang-format off */
#define WS sizeof(vd_wheel_state)
#define WO sizeof(vd_wheel_out)
#define D sizeof(double)
#define S_(n, f) {n, B_STATE, 0, offsetof(vd_vehicle_state, f), 0}
#define SI(n, f) {n, B_STATE, 1, offsetof(vd_vehicle_state, f), 0}
#define W_(n, f) {n, B_STATE, 0, offsetof(vd_vehicle_state, w[0].f), WS}
#define WI(n, f) {n, B_STATE, 1, offsetof(vd_vehicle_state, w[0].f), WS}
#define C_(n, f) {n, B_CTX, 0, offsetof(vd_step_ctx, f), 0}
#define C4(n, f) {n, B_CTX, 0, offsetof(vd_step_ctx, f[0]), D}
#define O_(n, f) {n, B_OUT, 0, offsetof(vd_vehicle_out, f), 0}
#define OW(n, f) {n, B_OUT, 0, offsetof(vd_vehicle_out, w[0].f), WO}
#define OWI(n, f) {n, B_OUT, 1, offsetof(vd_vehicle_out, w[0].f), WO}
#define II(n, f) {n, B_IN, 1, offsetof(vd_vehicle_inputs, f), 0}
#define IW(n, f) {n, B_IN, 1, offsetof(vd_vehicle_inputs, f[0]), D}
#define CHASSIS_IN                                                                       \
    SI("pos_x", pos[0]), SI("pos_y", pos[1]), SI("pos_z", pos[2]), SI("roll", ang[0]),     \
        SI("pitch", ang[1]), SI("yaw", ang[2]), SI("vel_u", vel[0]), SI("vel_v", vel[1]),  \
        SI("vel_w", vel[2]), SI("rate_p", rate[0]), SI("rate_q", rate[1]),                \
        SI("rate_r", rate[2])
/* clang-format on */

static const svar v_steering[] = {
    II("stw_angle (input)", stw_angle),
    OWI("mz", mz),
    OWI("fy", fy),
    S_("rack_angle", rack_angle),
    C_("steer_tan_FL", steer[VD_FL]),
    C_("steer_tan_FR", steer[VD_FR]),
    O_("stw_torque", stw_torque),
};
static const svar v_contact[] = {
    CHASSIS_IN,   WI("zeta", zeta), WI("zeta_dot", zeta_dot),
    C4("fz", fz), C4("vx", vxc),    C4("vy", vyc),
};
static const svar v_brakes[] = {
    II("brake_pedal (input)", brake_pedal),
    IW("ctl_pressure", ctl.wheel_pressure),
    W_("p_brake", p_brake),
};
static const svar v_powertrain[] = {
    II("throttle (input)", throttle),    WI("omega", omega),
    S_("engine_speed", engine_speed),    C_("turbine_speed", dr.turbine_speed),
    C_("shaft_torque", dr.shaft_torque), C_("kd_common", kd_common),
};
/* the deflections first: an input deflection that was bad also spoils the
 * spin solved with it */
static const svar v_tires[] = {
    W_("xe", xe), W_("ye", ye), W_("omega", omega), C4("fx", fxd), C4("fy", fyd), OW("mz", mz),
};
static const svar v_suspension[] = {
    WI("zeta", zeta),
    WI("zeta_dot", zeta_dot),
    C4("carrier_force", Qz),
};
static const svar v_aero[] = {
    SI("vel_u", vel[0]),        C_("drag", f_drag),          C_("lift_front", f_lift[0]),
    C_("lift_rear", f_lift[1]), C_("pitch_moment", m_pitch),
};
static const svar v_bodies[] = {
    II("f_ext_x (input)", f_ext[0]),
    II("f_ext_y (input)", f_ext[1]),
    II("f_ext_z (input)", f_ext[2]),
    II("m_ext_x (input)", m_ext[0]),
    II("m_ext_y (input)", m_ext[1]),
    II("m_ext_z (input)", m_ext[2]),
    S_("pos_x", pos[0]),
    S_("pos_y", pos[1]),
    S_("pos_z", pos[2]),
    S_("roll", ang[0]),
    S_("pitch", ang[1]),
    S_("yaw", ang[2]),
    S_("vel_u", vel[0]),
    S_("vel_v", vel[1]),
    S_("vel_w", vel[2]),
    S_("rate_p", rate[0]),
    S_("rate_q", rate[1]),
    S_("rate_r", rate[2]),
    W_("zeta", zeta),
    W_("zeta_dot", zeta_dot),
};

typedef struct stage_def {
    const char *name;
    const svar *v;
    int n;
} stage_def;

/* clang-format off */
#define STAGE(N, V) {N, V, (int)(sizeof V / sizeof V[0])}
/* clang-format on */
static const stage_def stages[VD_STAGE_COUNT] = {
    {"step", NULL, 0},
    STAGE("steering", v_steering),
    STAGE("contact", v_contact),
    STAGE("brakes", v_brakes),
    STAGE("powertrain", v_powertrain),
    STAGE("tires", v_tires),
    STAGE("suspension", v_suspension),
    STAGE("aero", v_aero),
    STAGE("bodies", v_bodies),
};

static const char *const wheel_names[VD_NWHEEL] = {"FL", "FR", "RL", "RR"};

const char *vd_model_stage_name(int k)
{
    return k > 0 && k < VD_STAGE_COUNT ? stages[k].name : "step";
}

int vd_model_stage_outputs(int k)
{
    if (k <= 0 || k >= VD_STAGE_COUNT)
        return 0;
    int n = 0;
    for (int j = 0; j < stages[k].n; j++)
        if (!stages[k].v[j].input)
            n += stages[k].v[j].stride ? VD_NWHEEL : 1;
    return n;
}

/* v's value for wheel i (i = 0 for a scalar) in the struct at base */
static double *field_at(const void *base, const svar *v, int i)
{
    return (double *)(void *)((const char *)base + v->off + (size_t)i * v->stride);
}

/* The variable's copy for wheel i (i = 0 for a scalar) in the model's
 * state, the step's context, the outputs or the inputs. */
static double *var_at(const svar *v, int i, const vd_model *m, const vd_vehicle_inputs *in,
                      const vd_step_ctx *c)
{
    const void *base = v->base == B_STATE ? (const void *)&m->s
                       : v->base == B_CTX ? (const void *)c
                       : v->base == B_OUT ? (const void *)&m->out
                                          : (const void *)in;
    return field_at(base, v, i);
}

vd_status vd_diverged(vd_error *err, double t, int stage, const char *what)
{
    return vd_error_set(err, VD_ERR_DIVERGED, NULL, 0, 0, "t=%.4f s: %s: %s", t,
                        vd_model_stage_name(stage), what);
}

/* Stage k's first variable that is not finite (its inputs first, then its
 * outputs), as "NAME not finite" in what; 0 when all are finite. */
static int find_not_finite(const vd_model *m, const vd_vehicle_inputs *in, const vd_step_ctx *c,
                           int k, char *what, size_t n)
{
    const stage_def *sd = &stages[k];
    /* the state's inputs at the step's start first (c->s0): the stages run
     * at the midpoint, whose state is made from all of the start's (a bad
     * velocity spoils the midpoint's pose too), then the inputs, then the
     * outputs */
    for (int pass = 2; pass >= 0; pass--)
        for (int j = 0; j < sd->n; j++) {
            const svar *v = &sd->v[j];
            if (v->input != (pass > 0) || (pass == 2 && (v->base != B_STATE || !c->s0)))
                continue;
            for (int i = 0; i < (v->stride ? VD_NWHEEL : 1); i++) {
                const double *x = pass == 2 ? field_at(c->s0, v, i) : var_at(v, i, m, in, c);
                if (isfinite(*x))
                    continue;
                if (v->stride)
                    snprintf(what, n, "%s_%s not finite", v->name, wheel_names[i]);
                else
                    snprintf(what, n, "%s not finite", v->name);
                return 1;
            }
        }
    return 0;
}

/* The limit stage k's state broke (NULL: none). */
static const char *limit_broken(int k, const vd_vehicle_state *s, const vd_vehicle_out *out)
{
    switch (k) {
    case VD_STAGE_POWERTRAIN:
        return s->engine_speed > 2000.0 ? "engine speed above 2000 rad/s" : NULL;
    case VD_STAGE_TIRES:
        for (int i = 0; i < VD_NWHEEL; i++)
            if (fabs(s->w[i].omega) > 2000.0)
                return "wheel spin above 2000 rad/s";
        for (int i = 0; i < VD_NWHEEL; i++)
            if (fabs(s->w[i].xe) + fabs(s->w[i].ye) > 1.0)
                return "tire deflection beyond 1 m";
        return NULL;
    case VD_STAGE_BODIES:
        for (int i = 0; i < VD_NWHEEL; i++)
            if (fabs(s->w[i].zeta) > 1.0)
                return "carrier travel beyond 1 m";
        return out->speed > 200.0 ? "speed above 200 m/s" : NULL;
    }
    return NULL;
}

/* The test hook: stage k's checked output number var set to NaN; 0 when
 * the stage has no such output. */
static int poison(vd_model *m, vd_step_ctx *c, int k, int var)
{
    const stage_def *sd = &stages[k];
    for (int j = 0; j < sd->n; j++) {
        const svar *v = &sd->v[j];
        if (v->input)
            continue;
        int n = v->stride ? VD_NWHEEL : 1;
        if (var >= 0 && var < n) {
            *var_at(v, var, m, NULL, c) = NAN;
            return 1;
        }
        var -= n;
    }
    return 0;
}

void vd_stage_arm(vd_model *m)
{
    int k = m->sw.inject_nan_stage;
    for (int j = 0; j < VD_STAGE_COUNT; j++)
        m->stage_bias[j] = j == k && k > 0 ? NAN : 0.0;
    m->stage_bias_for = k;
}

vd_status vd_stage_fail(vd_model *m, const vd_vehicle_inputs *in, const vd_step_ctx *cc, int k,
                        vd_error *err)
{
    vd_step_ctx *c = (vd_step_ctx *)cc; /* the hook writes the step's own context */
    double t = c->t1;                   /* the time the step was to reach (s->t + h) */
    char what[96];
    if (m->sw.inject_nan_stage == k) {
        /* the hook: poison, then the stage's own check must fail */
        int var = m->sw.inject_nan_var;
        if (!poison(m, c, k, var))
            snprintf(what, sizeof what, "test hook: no output %d", var);
        else if (vd_stage_ok(k, &m->s, c, &m->out, 0.0))
            snprintf(what, sizeof what, "test hook: output %d escapes the check", var);
        else if (!find_not_finite(m, in, c, k, what, sizeof what))
            snprintf(what, sizeof what, "test hook: output %d not found", var);
        return vd_diverged(err, t, k, what);
    }
    if (find_not_finite(m, in, c, k, what, sizeof what))
        return vd_diverged(err, t, k, what);
    const char *lim = limit_broken(k, &m->s, &m->out);
    return vd_diverged(err, t, k, lim ? lim : "a value not finite");
}
