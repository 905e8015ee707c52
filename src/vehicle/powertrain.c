/* vdtest — powertrain: engine full-load curve x throttle with idle governor
 * and rev limiter, torque converter (K-factor / torque-ratio curves),
 * automatic gearbox with a speed/throttle shift schedule, open
 * differentials (and a fixed-split centre differential for AWD). */
#include <math.h>

#include "internal.h"

/* Idle governor gain [N m per rad/s below idle]. */
#define IDLE_GAIN 5.0

static double turbine_speed(const vd_model_geom *g, const double omega[VD_NWHEEL], double ratio)
{
    double w = 0.0;
    for (int i = 0; i < VD_NWHEEL; i++)
        w += g->drive_share[i] * omega[i];
    return w * ratio;
}

/* Converter pump/turbine torques for pump speed wp, turbine speed wt, and
 * their partial derivatives dTp/dwp and dTt/dwt (analytic, from the slopes
 * of the piecewise-linear curves). The pump capacity c = 1/K^2 is what is
 * interpolated (cap, made from the K-factor points at set-up): it falls
 * smoothly to ~0 at speed ratio 1, where interpolating K itself towards its
 * huge last value would make the capacity drop off a cliff just past the
 * coupling point (a kink 80x steeper than the rest, which the 1 ms step
 * cannot resolve). */
static void converter(const vd_curve *cap, const vd_converter_params *c, double wp, double wt,
                      double *tp, double *tt, double *dtp_dwp, double *dtt_dwt, int *hint)
{
    double dc, dtr;
    if (wp >= wt && wp > 1e-6) {
        double sr = wt > 0.0 ? wt / wp : 0.0;
        double k2 = vd_curve_eval_h(cap, sr, &dc, &hint[0]);
        double tr = vd_curve_eval_h(&c->torque_ratio, sr, &dtr, &hint[1]);
        if (wt <= 0.0)
            dc = dtr = 0.0;
        *tp = k2 * wp * wp;
        *tt = tr * *tp;
        /* Tp = c(SR) wp^2, SR = wt/wp */
        double dsr_dwp = -sr / wp, dsr_dwt = 1.0 / wp;
        double dtp_dsr = dc * wp * wp;
        *dtp_dwp = 2.0 * k2 * wp + dtp_dsr * dsr_dwp;
        *dtt_dwt = (dtr * *tp + tr * dtp_dsr) * dsr_dwt;
    } else if (wt > 1e-6) {
        /* overrun: the turbine drives the pump, no multiplication */
        double sr = wp > 0.0 ? wp / wt : 0.0;
        double k2 = vd_curve_eval_h(cap, sr, &dc, &hint[0]);
        if (wp <= 0.0)
            dc = 0.0;
        *tp = -k2 * wt * wt;
        *tt = *tp;
        double dtp_dsr = -dc * wt * wt;
        *dtp_dwp = dtp_dsr / wt;
        *dtt_dwt = -2.0 * k2 * wt + dtp_dsr * (-sr / wt);
    } else {
        *tp = *tt = 0.0;
        *dtp_dwp = *dtt_dwt = 0.0;
    }
}

void vd_converter_capacity(const vd_converter_params *c, vd_curve *cap)
{
    cap->n = c->k_factor.n;
    for (int i = 0; i < cap->n; i++) {
        cap->x[i] = c->k_factor.x[i];
        cap->y[i] = 1.0 / (c->k_factor.y[i] * c->k_factor.y[i]);
    }
}

static double engine_torque(const vd_engine_params *e, double we, double throttle, int *hint)
{
    double d;
    double full = vd_curve_eval_h(&e->full_load, we, &d, &hint[2]);
    double drag = vd_curve_eval_h(&e->drag, we, &d, &hint[3]);
    double t = throttle * full + (1.0 - throttle) * drag;
    if (we < e->idle_speed) {
        double gov = IDLE_GAIN * (e->idle_speed - we);
        if (t + gov > full)
            gov = full - t;
        if (gov > 0.0)
            t += gov;
    }
    if (we > e->max_speed && t > drag)
        t = drag; /* fuel cut */
    return t;
}

void vd_powertrain_eval(const vd_powertrain_params *p, const vd_model_geom *g, int gear,
                        const double omega[VD_NWHEEL], double we, double throttle, int neutral,
                        vd_drive *d, int hint[4])
{
    const vd_gearbox_params *gb = &p->gearbox;
    double ratio = gear > 0 && !neutral ? gb->ratios[gear - 1] * gb->final_drive : 0.0;
    double wt = turbine_speed(g, omega, ratio);
    double tp, tt;
    d->ratio = ratio;
    d->turbine_speed = wt;
    d->engine_torque = engine_torque(&p->engine, we, throttle, hint);
    if (ratio == 0.0) {
        /* neutral: the converter spins the free turbine; no load */
        d->pump_torque = 0.0;
        d->dpump_dwe = 0.0;
        d->turbine_torque = 0.0;
        d->dturb_dwt = 0.0;
        d->shaft_torque = 0.0;
        return;
    }
    converter(&g->conv_cap, &p->converter, we, wt, &tp, &tt, &d->dpump_dwe, &d->dturb_dwt, hint);
    d->pump_torque = tp;
    d->turbine_torque = tt;
    d->shaft_torque = tt * ratio * gb->efficiency;
}

void vd_powertrain_advance(const vd_powertrain_params *p, const vd_model_geom *g,
                           vd_vehicle_state *s, const vd_drive *d, double throttle, double h)
{
    (void)g;
    const vd_engine_params *e = &p->engine;
    /* semi-implicit in the converter's pump load (the torques are the
     * midpoint's, model.c; taking the pump's slope about the predicted
     * midpoint speed instead, as the wheel solve takes the shaft's, was
     * measured worse: the launch's t_0_60_kmh_s 6.7 against 0.7 ms off at
     * 2.5 ms, the prediction across a shift being off) */
    double jeff = e->inertia + h * (d->dpump_dwe > 0.0 ? d->dpump_dwe : 0.0);
    s->engine_speed += h * (d->engine_torque - d->pump_torque) / jeff;
    if (s->engine_speed < 0.0)
        s->engine_speed = 0.0;

    const vd_gearbox_params *gb = &p->gearbox;
    s->shift_timer += h;
    /* in neutral (ratio 0) the gearbox keeps its gear: the free turbine's
     * speed says nothing about the road speed a shift should follow */
    if (s->gear <= 0 || d->ratio == 0.0 || s->shift_timer < gb->shift_time)
        return;
    double wt = d->turbine_speed;
    double up = gb->upshift_speed_light +
                (gb->upshift_speed_full - gb->upshift_speed_light) * throttle;
    /* kickdown: at more throttle, downshift earlier (higher turbine speed) */
    double down = gb->downshift_speed * (1.0 + 0.8 * throttle);
    if (s->gear < gb->n_gears && wt > up) {
        /* only if the next gear does not land below its downshift point */
        double next = wt * gb->ratios[s->gear] / gb->ratios[s->gear - 1];
        if (next > down) {
            s->gear++;
            s->shift_timer = 0.0;
        }
    } else if (s->gear > 1 && wt < down) {
        double next = wt * gb->ratios[s->gear - 2] / gb->ratios[s->gear - 1];
        if (next < up) {
            s->gear--;
            s->shift_timer = 0.0;
        }
    }
}

int vd_powertrain_initial_gear(const vd_powertrain_params *p, double wheel_speed)
{
    const vd_gearbox_params *gb = &p->gearbox;
    /* highest gear whose turbine speed stays above the part-load band's
     * middle, so a cruise starts where the shift schedule would be */
    double target = 0.5 * (gb->downshift_speed + gb->upshift_speed_light);
    for (int i = gb->n_gears; i >= 1; i--)
        if (wheel_speed * gb->ratios[i - 1] * gb->final_drive >= target)
            return i;
    return 1;
}

void vd_powertrain_stage(const vd_vehicle_params *p, const vd_model_geom *g, vd_vehicle_state *s,
                         const vd_vehicle_inputs *in, int hint[4], vd_step_ctx *c,
                         vd_vehicle_out *out)
{
    vd_drive *dr = &c->dr;
    /* at the spins and the engine speed of the step's midpoint (model.c;
     * the equilibrium's vanishing step: the trial state's) */
    vd_powertrain_eval(&p->powertrain, g, s->gear, c->spin_mid, c->spin_mid[VD_NWHEEL],
                       in->throttle, in->neutral, dr, hint);
    /* a controller's engine torque reduction (TCS, ESC: controller.h) takes
     * that share of the engine's driving torque away, as the engine control
     * unit does by ignition retard and fuel cut; the drag torque (negative)
     * stays, since a closed throttle cannot brake harder than it does */
    double red = in->ctl.engine_torque_reduction;
    if (red > 0.0 && dr->engine_torque > 0.0)
        dr->engine_torque *= 1.0 - red;
    out->engine_torque = dr->engine_torque;
    out->turbine_speed = dr->turbine_speed;
    /* the shaft torque's slope in the driven wheels' speed (the converter
     * turbine's, reflected): the wheel solve takes it implicitly, but only
     * where it damps */
    double kd_common = dr->ratio * dr->ratio * p->powertrain.gearbox.efficiency * dr->dturb_dwt;
    if (kd_common > 0.0)
        kd_common = 0.0;
    c->kd_common = kd_common;
    /* the engine and gearbox states need nothing the later stages compute */
    vd_powertrain_advance(&p->powertrain, g, s, dr, in->throttle, c->h);
}
