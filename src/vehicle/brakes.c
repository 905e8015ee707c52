/* vdtest — brakes (pedal -> master cylinder -> wheel pressure with a
 * first-order lag, front/rear distribution) and ABS: a per-wheel PI
 * controller on the braking slip (Chalmers thesis, Table 4.1: target 0.15,
 * Kp 10, Ki 2), off below a speed threshold. The PI output is the fraction
 * of the driver's pressure the modulator takes away. Rear wheels are
 * controlled select-low (both get the lower of the two commands), as
 * production ABS does to keep the rear axle's side force on split mu. */
#include <math.h>

#include "internal.h"

void vd_brakes_step(const vd_vehicle_params *p, vd_vehicle_state *s, double pedal, int abs_on,
                    const double slip[VD_NWHEEL], double vref, double h)
{
    const vd_abs_params *ab = &p->abs;
    double p_driver = pedal * p->brakes.max_pressure;
    double frac[VD_NWHEEL];
    int active = abs_on && pedal > 0.0 && vref > ab->min_speed;
    for (int i = 0; i < VD_NWHEEL; i++) {
        vd_wheel_state *w = &s->w[i];
        frac[i] = 1.0;
        if (!active) {
            w->abs_int = 0.0;
            w->abs_active = 0;
            continue;
        }
        double e = slip[i] - ab->target_slip;
        w->abs_int += e * h;
        /* anti-windup: the integral only ever holds back pressure */
        if (w->abs_int < 0.0)
            w->abs_int = 0.0;
        if (ab->ki > 0.0 && w->abs_int > 1.0 / ab->ki)
            w->abs_int = 1.0 / ab->ki;
        double u = ab->kp * e + ab->ki * w->abs_int;
        if (u < 0.0)
            u = 0.0;
        if (u > 1.0)
            u = 1.0;
        frac[i] = 1.0 - u;
        w->abs_active = u > 0.0;
    }
    if (active) {
        double lo = frac[VD_RL] < frac[VD_RR] ? frac[VD_RL] : frac[VD_RR];
        frac[VD_RL] = frac[VD_RR] = lo;
    }
    double a = h / (p->brakes.time_constant + h);
    for (int i = 0; i < VD_NWHEEL; i++)
        s->w[i].p_brake += a * (frac[i] * p_driver - s->w[i].p_brake);
}
