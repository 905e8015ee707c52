/* Guards around the integrator: a step too large for the stiffest
 * explicit mode is refused before the run, and a state that turns
 * non-finite stops the step with the stage and state named. */
#include <math.h>
#include <string.h>

#include "../test.h"
#include "vdtest/model.h"
#include "vdtest/road.h"

/* the default car on a flat road, starting at speed v0 */
static vd_vehicle_params P;
static vd_road_params RP;
static vd_road ROAD;
static vd_model M;

static vd_status setup(double v0, vd_error *err)
{
    vd_vehicle_defaults(&P);
    memset(&RP, 0, sizeof RP);
    RP.mu = 1.0;
    vd_road_init(&ROAD, &RP);
    return vd_model_init(&M, &P, &ROAD, 0, 0, 0, v0, err);
}

/* wheel hop: omega = sqrt((cz + k_spring + k_bump + 2 c_arb / t^2) / m_u);
 * the midpoint step's explicit part is neutral up to dt * omega ~ 1.8,
 * accuracy (and the damping with it) asks for < 1 */
TEST(model_step_size_check)
{
    vd_error err;
    CHECK(setup(0.0, &err) == VD_OK);
    CHECK(vd_model_check_step(&M, 1e-3, &err) == VD_OK);
    CHECK(vd_model_check_step(&M, 2e-3, &err) == VD_OK);
    P.tire[0].cz = 5e7;
    const vd_suspension_params *s = &P.suspension[0];
    double t = P.track_front;
    double w = sqrt((5e7 + s->spring_rate + s->bump_stop_rate + 2.0 * s->anti_roll_bar / (t * t)) /
                    s->unsprung_mass);
    double dt_ok = 0.99 / w, dt_bad = 1.01 / w;
    CHECK(vd_model_check_step(&M, dt_ok, &err) == VD_OK);
    CHECK(vd_model_check_step(&M, dt_bad, &err) == VD_ERR_DIVERGED);
    CHECK_MSG(strstr(err.msg, "front wheel-hop") != NULL, "message: %s", err.msg);
    CHECK_MSG(strstr(err.msg, "needs dt <=") != NULL, "message: %s", err.msg);
}

/* wheel spin against the tread stiffness: omega = r sqrt(cx / I); the
 * implicit solve stays bounded past dt*omega = 1 but no longer resolves the
 * mode, so the check refuses the step there */
TEST(model_wheel_spin_mode_check)
{
    vd_error err;
    CHECK(setup(0.0, &err) == VD_OK);
    P.suspension[1].wheel_inertia = 0.02;
    double w = P.tire[1].radius * sqrt(P.tire[1].cx / 0.02);
    CHECK(vd_model_check_step(&M, 0.99 / w, &err) == VD_OK);
    CHECK(vd_model_check_step(&M, 1.01 / w, &err) == VD_ERR_DIVERGED);
    CHECK_MSG(strstr(err.msg, "rear wheel's spin mode") != NULL, "message: %s", err.msg);
    CHECK_MSG(strstr(err.msg, "needs dt <=") != NULL, "message: %s", err.msg);
}

TEST(model_nan_guard_names_the_state)
{
    vd_error err;
    vd_vehicle_inputs in;
    memset(&in, 0, sizeof in);
    CHECK(setup(10.0, &err) == VD_OK);
    for (int k = 0; k < 10; k++)
        CHECK(vd_model_step(&M, &in, 1e-3, &err) == VD_OK);
    M.s.w[2].zeta_dot = NAN; /* a carrier rate goes bad: the road contact (the
                              * wheel centre's velocity) is the first to use it */
    vd_status st = vd_model_step(&M, &in, 1e-3, &err);
    CHECK(st == VD_ERR_DIVERGED);
    CHECK_MSG(strcmp(err.msg, "t=0.0110 s: contact: zeta_dot_RL not finite") == 0, "message: %s",
              err.msg);
}

/* The brake is Coulomb friction: it stops a spinning wheel and holds it,
 * it never turns it backwards. With the tires' tangential forces off
 * (sw.no_tire_forces: every wheel takes the unloaded wheel's solve, where
 * no holding torque is reported) and the gearbox in neutral, the brake
 * alone acts on the spins from 20 m/s: each wheel's spin must fall
 * monotonically to exactly 0 within the run and stay there. The midpoint
 * step extrapolates a spin to the step's end, 2 w(mid) - w(start); a wheel
 * held at the midpoint must not come out at -w(start).
 * How fast: wheel i's brake gives at most T_i = max_torque * share / 2,
 * so no step takes more than T_i h / I_w off its spin (a driven wheel
 * also turns the differential in neutral: more inertia, less). An
 * undriven (rear) wheel has I_w alone, and the pedal's pressure follows
 * its first-order lag tau, T(t) = T_i (1 - exp(-t / tau)): it stops where
 * I_w w0 = T_i (t - tau (1 - exp(-t / tau))). */
static double brake_stop_time(double iw, double w0, double tmax, double tau)
{
    double t = iw * w0 / tmax + tau; /* Newton from above: the lag's delay added */
    for (int k = 0; k < 50; k++) {
        double f = tmax * (t - tau * (1.0 - exp(-t / tau))) - iw * w0;
        t -= f / (tmax * (1.0 - exp(-t / tau)));
    }
    return t;
}

TEST(model_brake_never_reverses_a_wheel)
{
    vd_error err;
    vd_vehicle_inputs in;
    memset(&in, 0, sizeof in);
    in.brake_pedal = 1.0;
    in.neutral = 1; /* no drive torque: the brake alone */
    CHECK(setup(20.0, &err) == VD_OK);
    M.sw.no_tire_forces = 1;
    const double h = 1e-3;
    double prev[4], w0[4], tmax[4], t_stop[4] = {0, 0, 0, 0};
    int stopped[4] = {0, 0, 0, 0};
    for (int i = 0; i < 4; i++) {
        prev[i] = w0[i] = M.s.w[i].omega;
        double share = i < 2 ? P.brakes.front_share : 1.0 - P.brakes.front_share;
        tmax[i] = 0.5 * share * P.brakes.max_torque;
    }
    for (int k = 0; k < 2000; k++) {
        if (vd_model_step(&M, &in, h, &err) != VD_OK) {
            CHECK_MSG(0, "step %d: %s", k, err.msg);
            return;
        }
        for (int i = 0; i < 4; i++) {
            double w = M.s.w[i].omega, iw = P.suspension[i / 2].wheel_inertia;
            CHECK_MSG(w >= 0.0 && w <= prev[i], "wheel %d at t=%.3f s: %.6g after %.6g rad/s", i,
                      M.s.t, w, prev[i]);
            /* 1e-9: the rounding of a spin of ~70 rad/s, not of the torque */
            CHECK_MSG(prev[i] - w <= tmax[i] * h / iw * (1.0 + 1e-9),
                      "wheel %d at t=%.3f s: %.6g rad/s off in one step, the brake gives %.6g",
                      i, M.s.t, prev[i] - w, tmax[i] * h / iw);
            CHECK_MSG(!stopped[i] || w == 0.0, "wheel %d released at t=%.3f s", i, M.s.t);
            if (!stopped[i] && w == 0.0)
                t_stop[i] = M.s.t;
            stopped[i] |= w == 0.0;
            prev[i] = w;
        }
    }
    for (int i = 0; i < 4; i++) {
        double iw = P.suspension[i / 2].wheel_inertia;
        CHECK_MSG(stopped[i], "wheel %d still spins at %.3g rad/s after 2 s", i, prev[i]);
        CHECK_MSG(t_stop[i] >= iw * w0[i] / tmax[i], "wheel %d stopped at %.4f s, before %.4f s",
                  i, t_stop[i], iw * w0[i] / tmax[i]);
    }
    for (int i = 2; i < 4; i++) {
        double ts = brake_stop_time(P.suspension[1].wheel_inertia, w0[i], tmax[i],
                                    P.brakes.time_constant);
        printf("    rear wheel %d: stopped at %.4f s, the lag's closed form %.4f s\n", i,
               t_stop[i], ts);
        /* 2 ms: the stop is seen at the end of a 1 ms step, and the lag is
         * the brakes' backward-Euler step (its pressure trails the
         * exponential by up to h/2 of time) */
        CHECK_MSG(fabs(t_stop[i] - ts) <= 2e-3, "wheel %d stopped at %.4f s, expected %.4f s", i,
                  t_stop[i], ts);
    }
}
