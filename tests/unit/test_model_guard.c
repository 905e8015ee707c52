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
