/* vdtest — the sensor bus read from the model, and the car's data a
 * controller gets at init (controller.h's vd_ctl_sensors, vd_ctl_vehicle). */
#include <math.h>
#include <string.h>

#include "ctl.h"
#include "vdtest/tire.h"
#include "vdtest/util.h"
#include "vdtest/vmath.h"

static const char *const sensor_names[VD_SENS_COUNT] = {
    "wheel_speed",
    "yaw_rate",
    "ax",
    "ay",
    "stw_angle",
    "stw_rate",
    "master_pressure",
    "engine_speed",
    "engine_torque",
    "wheel_pressure",
    "ground_speed",
    "sideslip",
    "wheel_slip",
};

const char *vd_ctl_sensor_name(int k)
{
    return k >= 0 && k < VD_SENS_COUNT ? sensor_names[k] : NULL;
}

int vd_ctl_sensor_find(const char *name)
{
    for (int k = 0; k < VD_SENS_COUNT; k++)
        if (strcmp(sensor_names[k], name) == 0)
            return k;
    return -1;
}

/* The accelerometer: the CG's acceleration less gravity, in body axes
 * (specific force; ZYX angles: gravity's body components are
 * g (-sin theta, cos theta sin phi, cos theta cos phi) upward). */
static void accelerometer(const vd_model *m, double *ax, double *ay)
{
    double trig[4]; /* the model's cached sin/cos of roll and pitch */
    vd_model_attitude_trig(m, trig);
    double sp = trig[0], st = trig[2], ct = trig[3];
    *ax = m->out.acc_body[0] - VD_G * st;
    *ay = m->out.acc_body[1] + VD_G * ct * sp;
}

void vd_ctl_read_sensors(const vd_model *m, const vd_vehicle_inputs *in, double stw_prev,
                         double dt, vd_ctl_sensors *s)
{
    const vd_vehicle_state *st = &m->s;
    const vd_vehicle_out *o = &m->out;
    memset(s, 0, sizeof *s);
    s->t = st->t;
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        s->wheel_speed[i] = st->w[i].omega;
        s->wheel_pressure[i] = st->w[i].p_brake;
        s->wheel_slip[i] = o->w[i].slip;
    }
    s->yaw_rate = st->rate[2];
    accelerometer(m, &s->ax, &s->ay);
    s->stw_angle = in->stw_angle;
    s->stw_rate = (in->stw_angle - stw_prev) / dt;
    s->master_pressure = in->brake_pedal * m->p->brakes.max_pressure;
    s->brake_pedal = in->brake_pedal;
    s->throttle = in->throttle;
    s->gear = in->neutral ? 0 : st->gear;
    s->engine_speed = st->engine_speed;
    s->engine_torque = o->engine_torque;
    /* the horizontal speed from the body velocity's u and v (what the
     * model's ABS reference was: abs-pi gives the same numbers) */
    s->ground_speed = sqrt(st->vel[0] * st->vel[0] + st->vel[1] * st->vel[1]);
    s->sideslip = o->sideslip;
}

/* Total-vehicle yaw inertia: the sprung mass's own, moved to the total
 * CG, and the carriers' as point masses at the wheel centres. */
static double yaw_inertia(const vd_model *m)
{
    const vd_model_geom *g = &m->g;
    double dx = g->cg_offset[0], dy = g->cg_offset[1];
    double iz = m->p->inertia.yaw + g->ms * (dx * dx + dy * dy);
    for (int i = 0; i < VD_NWHEEL; i++) {
        double x = g->r_wheel[i][0] - dx, y = g->r_wheel[i][1] - dy;
        iz += g->mu_[i] * (x * x + y * y);
    }
    return iz;
}

/* dFy/d(slip angle) at 0 of one tire at load fz: the secant over +-1 urad.
 * A characteristic like TMeasy's bends away from its initial slope in
 * first order of slip / peak slip (F = dF0 s / (1 + (s/sM)(dF0 sM/FM - 2)
 * + ...)), so the secant's error is ~ 0.7 * 1e-6 / 0.18 = 4e-6 relative:
 * at 1 mrad it would be 0.4 %. */
static double cornering_stiffness(const vd_tire *t, double fz)
{
    const double da = 1e-6, v = 20.0;
    double fy[2];
    for (int k = 0; k < 2; k++) {
        double a = k ? da : -da, vy = -v * tan(a);
        vd_tire_in ti = {0};
        ti.fz = fz;
        ti.vx = v;
        ti.vy = vy;
        ti.vr = v;
        ti.vstar = v;
        ti.sy = -vy / v;
        ti.mu = 1.0;
        ti.side = 1;
        vd_tire_out to;
        vd_tire_eval(t, &ti, &to);
        fy[k] = to.fy;
    }
    return (fy[1] - fy[0]) / (2.0 * da);
}

/* Wheel i's rolling radius at its static load and present spin, as the
 * model rolls it (the tire model's own, else Rill's dynamic radius). */
static double rolling_radius(const vd_model *m, int i)
{
    const vd_tire *t = &m->g.tire[i >= 2];
    double rs = m->g.r_static[i];
    return t->def->rolling_radius ? t->def->rolling_radius(t, rs, m->s.w[i].omega)
                                  : vd_tire_dynamic_radius(m->p->tire[i >= 2].radius, rs);
}

static double max_of(const vd_curve *c)
{
    double y = c->n > 0 ? c->y[0] : 0.0;
    for (int i = 1; i < c->n; i++)
        if (c->y[i] > y)
            y = c->y[i];
    return y;
}

void vd_ctl_vehicle_data(const vd_model *m, double dt, double period, vd_ctl_vehicle *car)
{
    const vd_vehicle_params *p = m->p;
    const vd_model_geom *g = &m->g;
    memset(car, 0, sizeof *car);
    car->mass = p->mass;
    car->yaw_inertia = yaw_inertia(m);
    car->wheelbase = p->wheelbase;
    car->cg_to_front = p->cg_to_front_axle;
    car->cg_height = p->cg_height;
    car->track[0] = p->track_front;
    car->track[1] = p->track_rear;
    car->steering_ratio = p->steering.ratio;
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        car->rolling_radius[i] = rolling_radius(m, i);
        car->brake_gain[i] = g->brake_gain[i];
        car->wheel_inertia[i] = g->iw[i];
        car->driven[i] = g->drive_share[i] > 0.0;
    }
    for (int a = 0; a < 2; a++)
        car->cornering_stiffness[a] = cornering_stiffness(&g->tire[a], g->fz_static[2 * a]) +
                                      cornering_stiffness(&g->tire[a], g->fz_static[2 * a + 1]);
    car->max_pressure = p->brakes.max_pressure;
    car->max_engine_torque = max_of(&p->powertrain.engine.full_load);
    car->step = dt;
    car->period = period > 0.0 ? period : dt;
}
