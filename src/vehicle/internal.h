/* vdtest — internal interfaces between the vehicle subsystems.
 *
 * vd_model_step (model.c) runs the subsystems as stages in their physical
 * order; each stage reads the run's parameters (read-only), the state and
 * what the stages before it left in the step's context (vd_step_ctx), and
 * writes its own state and context fields:
 *
 *   steering    rack_angle; the front road-wheel angles (tangents), the
 *               steering-wheel torque                         (steering.c)
 *   contact     wheel positions/velocities, road query, contact frame,
 *               vertical tire force with lift-off, radii      (contact.c)
 *   brakes      the hydraulic unit: wheel pressures           (brakes.c)
 *   powertrain  engine, converter, gearbox: shaft torque, engine speed,
 *               gear                                          (powertrain.c)
 *   tires       slips, tire forces through the tire interface, the linearly
 *               implicit wheel spin + deflection solve        (wheels.c)
 *   suspension  strut and anti-roll-bar forces on the carriers (suspension.c)
 *   aero        drag and lift, once                           (aero.c)
 *   bodies      generalised forces, the reduced 6x6 mass matrix and its
 *               solve, carrier and CG accelerations (bodies.c)
 *
 * The stages run at the step's midpoint with the half step c->h; model.c's
 * vd_model_step puts the state there first and carries it to the step's
 * end after (the explicit midpoint rule: docs/model.md#integration).
 *
 * After each stage a finite check (vd_stage_ok) sums the stage's outputs (a
 * NaN or Inf propagates through the sum) and tests its limits; only when
 * that fails, guard.c searches for the variable that went bad, the stage's
 * inputs first. */
#ifndef VDTEST_VEHICLE_INTERNAL_H
#define VDTEST_VEHICLE_INTERNAL_H

#include <math.h>
#include <string.h>

#include "vdtest/model.h"
#include "vdtest/vehicle.h"

/* The two largest stages (contact, bodies) stay functions of their own:
 * with link-time optimisation gcc otherwise inlines every stage into
 * vd_model_step, and the one huge function costs ~4 % more instructions per
 * step (register pressure; callgrind on the slalom: 8749 vs 8480 per step).
 * The results are the same either way. */
#if defined(__GNUC__)
#define VD_OUT_OF_LINE __attribute__((noinline))
#else
#define VD_OUT_OF_LINE
#endif

/* ---- small vector algebra (body axes) and wheel indexing ------------------- */
static inline void vd_cross(const double a[3], const double b[3], double o[3])
{
    o[0] = a[1] * b[2] - a[2] * b[1];
    o[1] = a[2] * b[0] - a[0] * b[2];
    o[2] = a[0] * b[1] - a[1] * b[0];
}

static inline double vd_dot(const double a[3], const double b[3])
{
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* o = R v */
static inline void vd_mulv(double R[3][3], const double v[3], double o[3])
{
    o[0] = R[0][0] * v[0] + R[0][1] * v[1] + R[0][2] * v[2];
    o[1] = R[1][0] * v[0] + R[1][1] * v[1] + R[1][2] * v[2];
    o[2] = R[2][0] * v[0] + R[2][1] * v[1] + R[2][2] * v[2];
}

/* o = R^T v */
static inline void vd_mulvt(double R[3][3], const double v[3], double o[3])
{
    o[0] = R[0][0] * v[0] + R[1][0] * v[1] + R[2][0] * v[2];
    o[1] = R[0][1] * v[0] + R[1][1] * v[1] + R[2][1] * v[2];
    o[2] = R[0][2] * v[0] + R[1][2] * v[1] + R[2][2] * v[2];
}

static inline int vd_axle_of(int i)
{
    return i >= 2;
}

static inline double vd_side_of(int i)
{
    return (i & 1) ? -1.0 : 1.0; /* FL, RL left (+y) */
}

/* ---- powertrain ------------------------------------------------------------ */
typedef struct vd_drive {
    double engine_torque;  /* [N m] */
    double pump_torque;    /* [N m] */
    double dpump_dwe;      /* dTp/d(engine speed) [N m s] */
    double turbine_torque; /* [N m] */
    double dturb_dwt;      /* dTt/d(turbine speed) [N m s] */
    double turbine_speed;  /* [rad/s] */
    double shaft_torque;   /* at the differential input (after gear, final drive) [N m] */
    double ratio;          /* total ratio gear x final drive [-] */
} vd_drive;

/* Torques in gear at the wheel spins omega (they give the turbine speed)
 * and the engine speed we. */
void vd_powertrain_eval(const vd_powertrain_params *p, const vd_model_geom *g, int gear,
                        const double omega[VD_NWHEEL], double we, double throttle, int neutral,
                        vd_drive *d, int hint[4]);
/* Engine speed update (semi-implicit) and gear shifting. */
void vd_powertrain_advance(const vd_powertrain_params *p, const vd_model_geom *g,
                           vd_vehicle_state *s, const vd_drive *d, double throttle, double h);
/* Pump capacity 1/K^2 vs speed ratio from the K-factor points. */
void vd_converter_capacity(const vd_converter_params *c, vd_curve *cap);
/* Gear for a turbine speed when starting a run at speed. */
int vd_powertrain_initial_gear(const vd_powertrain_params *p, double wheel_speed);

/* ---- steering ---------------------------------------------------------------- */
/* Advance the rack; returns the mean road-wheel angle; fills the tangents
 * of the two front road-wheel angles (Ackermann). kingpin_moment: sum over the front wheels
 * of the moments about the steering axes from the last step [N m]. */
double vd_steering_step(const vd_vehicle_params *p, vd_vehicle_state *s, double stw_angle,
                        double kingpin_moment, double h, double *tan_left, double *tan_right);

/* ---- brakes: the hydraulic unit ------------------------------------------------ */
/* One step of the wheel pressures under the controllers' requests ctl (the
 * modes of controller.h; brakes.c has the closed forms). */
void vd_brakes_step(const vd_brake_params *b, vd_vehicle_state *s, double pedal,
                    const vd_ctl_actuators *ctl, double h);

/* ---- the step's context: what one stage hands the next ---------------------- */
typedef struct vd_step_ctx {
    double h;  /* step [s] */
    double t0; /* time at the step's start [s] */
    double t1; /* the time the step reaches (t0 + the model's step; h is half of it) [s] */
    const vd_vehicle_state *s0; /* the state at the step's start (NULL: the equilibrium's) */
    int damping;                /* dampers and tire radial damping on (vd_model_switches) */
    int no_tire_forces;
    double R[3][3];          /* body -> inertial at the step's start */
    double trig[4];          /* sin/cos of roll, pitch */
    const vd_wheel_env *env; /* the simulator's surface (model.h); NULL: the road's */
    /* steering, then the K&C's toe and compliance steer */
    double steer[VD_NWHEEL];  /* tangent of the road-wheel angle [-] */
    double incl[VD_NWHEEL];   /* K&C: wheel inclination against the body, + top left [rad] */
    double camber[VD_NWHEEL]; /* inclination to the road normal, + top left (contact) [rad] */
    /* contact: body axes, per wheel */
    double rho[VD_NWHEEL][3];  /* wheel centre rel. sprung CG [m] */
    double e[VD_NWHEEL][3];    /* carrier partial velocity d rho / d zeta, body [-] */
    double dey[VD_NWHEEL];     /* its change along the path d e_y / d zeta [1/m] */
    double rhoc[VD_NWHEEL][3]; /* contact point rel. sprung CG [m] */
    double nr[VD_NWHEEL][3];   /* road normal [-] */
    double ex[VD_NWHEEL][3], ey[VD_NWHEEL][3]; /* contact frame: heading, lateral [-] */
    double fz[VD_NWHEEL];                      /* vertical tire force [N] */
    double mu[VD_NWHEEL];                      /* road friction [-] */
    double vxc[VD_NWHEEL], vyc[VD_NWHEEL];     /* contact-point velocity, contact frame [m/s] */
    double rs[VD_NWHEEL], rd[VD_NWHEEL]; /* static (loaded) and dynamic rolling radius [m] */
    /* powertrain */
    vd_drive dr;
    double kd_common; /* d(shaft torque)/d(wheel speed) share before the split [N m s] */
    /* the wheel spins and (last) the engine speed the powertrain is
     * evaluated at: predicted for the step's midpoint (model.c), the trial
     * state's in the equilibrium's vanishing step */
    double spin_mid[VD_NWHEEL + 1];
    /* tires */
    double fxd[VD_NWHEEL], fyd[VD_NWHEEL]; /* dynamic tire forces, contact frame [N] */
    double wdot[VD_NWHEEL];                /* spin acceleration over the step [rad/s^2] */
    /* suspension */
    double Qz[VD_NWHEEL]; /* generalised forces on the carrier coordinates [N] */
    /* aero */
    double f_drag;    /* drag along -x at the CG (signed with u) [N] */
    double f_lift[2]; /* lift at the front / rear axle, + up [N] */
    double m_pitch;   /* pitch moment of the lifts about the sprung CG [N m] */
    /* bodies */
    double gb[3];          /* gravity in body axes [m/s^2] */
    double Q[6];           /* generalised forces of the reduced chassis coordinates [N, N m] */
    double acc[6];         /* chassis accelerations u', v', w', p', q', r' */
    double zdd[VD_NWHEEL]; /* carrier accelerations [m/s^2] */
} vd_step_ctx;

/* ---- the stages -------------------------------------------------------------- */
/* steering.c: kingpin moments from the last step's tire forces, the rack
 * (lag, stop) and the Ackermann tangents into c->steer; out->stw_torque. */
void vd_steering_stage(const vd_vehicle_params *p, const vd_model_geom *g, vd_vehicle_state *s,
                       const vd_vehicle_inputs *in, vd_step_ctx *c, vd_vehicle_out *out);
/* kinematics.c: on the axles with K&C, toe (table and roll steer) and the
 * compliance steer from the last step's tire forces added to c->steer (and
 * out's kc_steer), and the wheels' inclination against the body into
 * c->incl (0 elsewhere). */
int vd_kc_axle_has(const vd_suspension_params *sp);
/* The roll-centre table's share of carrier i's path at travel z (nothing
 * without one): adds to pos the integral of the table's lateral direction,
 * to e[1] (if e) its share, and sets *dey = d e_y / d zeta (if dey). pos,
 * e, dey hold the straight path's r + z e_dir, e_dir, 0 (vd_carrier_path).
 * docs/model.md#kinematics-and-compliance. */
void vd_rc_path(const vd_vehicle_params *p, int i, double z, double pos[3], double e[3],
                double *dey);
/* Carrier i's axle has a roll-centre table (vd_rc_path adds something). */
static inline int vd_rc_table(const vd_vehicle_params *p, int i)
{
    return p->suspension[vd_axle_of(i)].roll_center_shift.n != 0;
}
/* Carrier i's position at travel z, rho = r_wheel + z e_dir plus the
 * roll-centre table's share (vd_rc_path, called only with a table: the
 * shipped cars have none, and the contact asks four times a step), its
 * direction e (if e) and *dey (if dey): what the contact, the mass matrix
 * and the energy use. */
static inline void vd_carrier_path(const vd_vehicle_params *p, const vd_model_geom *g, int i,
                                   double z, double pos[3], double e[3], double *dey)
{
    for (int k = 0; k < 3; k++)
        pos[k] = g->r_wheel[i][k] + z * g->e_dir[i][k];
    if (e)
        for (int k = 0; k < 3; k++)
            e[k] = g->e_dir[i][k];
    if (dey)
        *dey = 0.0;
    if (vd_rc_table(p, i))
        vd_rc_path(p, i, z, pos, e, dey);
}
void vd_kc_stage(const vd_vehicle_params *p, const vd_model_geom *g, const vd_vehicle_state *s,
                 int hint[VD_NWHEEL][2], vd_step_ctx *c, vd_vehicle_out *out);
/* Wheel i's rolling radius at loaded radius rs and spin omega: its tire
 * model's (vd_tire_def.rolling_radius) or Rill's dynamic radius. */
static inline double vd_wheel_rolling_radius(const vd_vehicle_params *p, const vd_model_geom *g,
                                             int i, double rs, double omega)
{
    const vd_tire *t = &g->tire[vd_axle_of(i)];
    return t->def->rolling_radius ? t->def->rolling_radius(t, rs, omega)
                                  : vd_tire_dynamic_radius(p->tire[vd_axle_of(i)].radius, rs);
}
/* contact.c: the radial spring of a tilted tire of width b (force, its
 * potential and the pressure centre along the spin axis). */
double vd_tire_radial(double dist, double an, double r0, double b, double cz, double *pot,
                      double *yc);
/* contact.c: per wheel the centre, its velocity, the road under it, the
 * contact frame and the vertical force; the wheel outputs of the contact. */
void vd_contact_stage(const vd_vehicle_params *p, const vd_model_geom *g,
                      const vd_vehicle_state *s, const vd_road *road, int road_hint[VD_NWHEEL],
                      vd_step_ctx *c, vd_vehicle_out *out);
/* brakes.c: the wheel pressures under the controllers' requests (in->ctl). */
void vd_brakes_stage(const vd_vehicle_params *p, vd_vehicle_state *s,
                     const vd_vehicle_inputs *in, vd_step_ctx *c, const vd_vehicle_out *out);
/* powertrain.c: torques at the spins and engine speed of c->spin_mid, then
 * the engine speed and gear advanced (semi-implicit in the pump load). */
void vd_powertrain_stage(const vd_vehicle_params *p, const vd_model_geom *g, vd_vehicle_state *s,
                         const vd_vehicle_inputs *in, int hint[4], vd_step_ctx *c,
                         vd_vehicle_out *out);
/* wheels.c: the tire forces and the wheel spin + deflection solve. */
void vd_wheels_stage(const vd_vehicle_params *p, const vd_model_geom *g, vd_vehicle_state *s,
                     vd_step_ctx *c, vd_vehicle_out *out);
/* x one interval on, on the line through x0 and xm one interval apart:
 * x(t + h) from x(t) and x(t + h/2), the midpoint step's extrapolation of
 * an advanced state to the step's end (model.c, wheels.c); also F(t + h/2)
 * from F(t - h/2) and F(t) (model.c, forces_at_mid) */
static inline double vd_at_end(double x0, double xm)
{
    return 2.0 * xm - x0;
}

/* wheels.c: the spins and tread deflections at the step's end from their
 * start (s0) and the midpoint values vd_wheels_stage left in s (model.c's
 * step); a braked wheel is not turned backwards, a held one stays held. */
void vd_wheels_end(vd_vehicle_state *s, const vd_vehicle_state *s0, const vd_step_ctx *c,
                   const vd_vehicle_out *out);
/* suspension.c: strut (spring, damper, stops) and anti-roll-bar forces. */
void vd_suspension_stage(const vd_vehicle_params *p, const vd_model_geom *g,
                         const vd_vehicle_state *s, vd_step_ctx *c);
/* aero.c: drag and lift from the forward speed. */
void vd_aero_stage(const vd_aero_params *ae, const vd_model_geom *g, const vd_vehicle_state *s,
                   vd_step_ctx *c);
/* bodies.c: the bodies stage without the integration: generalised forces,
 * the mass matrix (refreshed when a carrier has moved) and the solve into
 * c->acc, c->zdd (the W x V rotation of V excepted, see rotate_v), and
 * out->acc_body. The equilibrium solve (equilibrium.c) uses it as its
 * residual. Nonzero when the mass matrix is not positive definite. */
int vd_bodies_accel(const vd_vehicle_params *p, const vd_model_geom *g, vd_mass_cache *mc,
                    const vd_vehicle_state *s, const vd_vehicle_inputs *in, vd_step_ctx *c,
                    vd_vehicle_out *out);

/* bodies.c: the chassis and carriers from the step's start to its
 * midpoint, in place: positions half a step at the start velocities
 * (through the attitude R, trig: sin/cos of roll, pitch), velocities half a
 * step at the accelerations acc (u' .. r') and zdd (carriers) of the step
 * before (zero at the first). */
void vd_bodies_mid_pose(vd_vehicle_state *s, double R[3][3], const double trig[4],
                        const double acc[6], const double zdd[VD_NWHEEL], double h);
/* bodies.c: the step's end from its start s0 and the accelerations at its
 * midpoint (c->acc, c->zdd, at the attitude c->R, c->trig), s holding the
 * midpoint state: the velocities and positions of t + h into s. */
void vd_bodies_end(vd_vehicle_state *s, const vd_vehicle_state *s0, vd_step_ctx *c, double h);

/* bodies.c: the model's cached R = Rz(psi) Ry(theta) Rx(phi) (body ->
 * inertial) and sin/cos of roll, pitch, recomputed for its attitude. */
void vd_model_rotation_refresh(vd_model *m);

/* R and (trig != NULL) sin/cos of roll, pitch for the model's attitude,
 * computed once per attitude (the step and the CG queries of the
 * maneuvers ask for the same attitude). */
static inline void vd_model_rotation(const vd_model *mc, double R[3][3], double trig[4])
{
    vd_model *m = (vd_model *)mc; /* cache only; the state is not touched */
    const double *a = m->s.ang;
    if (!m->rot_valid || a[0] != m->rot_ang[0] || a[1] != m->rot_ang[1] || a[2] != m->rot_ang[2])
        vd_model_rotation_refresh(m);
    memcpy(R, m->rot, sizeof m->rot);
    if (trig)
        memcpy(trig, m->rot_trig, sizeof m->rot_trig);
}

/* ---- guards (guard.c) ----------------------------------------------------------- */
/* Stage k's check, the cheap part: its outputs summed (a NaN or Inf
 * propagates through the sum) and its absurd-value limits, which also fail
 * on a NaN (a comparison with NaN is false), so a state with a limit needs
 * no place in the sum. 1 when all is well. */
static inline int vd_stage_ok(int k, const vd_vehicle_state *s, const vd_step_ctx *c,
                              const vd_vehicle_out *out, double bias)
{
    double sum = bias;
    int ok = 1;
    switch (k) {
    case VD_STAGE_STEERING:
        sum += s->rack_angle + c->steer[VD_FL] + c->steer[VD_FR] + out->stw_torque;
        break;
    case VD_STAGE_CONTACT: /* the radii are finite whenever fz is */
        for (int i = 0; i < VD_NWHEEL; i++)
            sum += c->fz[i] + c->vxc[i] + c->vyc[i];
        break;
    case VD_STAGE_BRAKES: /* the ABS integrator acts only through the pressure */
        for (int i = 0; i < VD_NWHEEL; i++)
            sum += s->w[i].p_brake;
        break;
    case VD_STAGE_POWERTRAIN: /* engine speed <= 2000 rad/s */
        sum += c->dr.turbine_speed + c->dr.shaft_torque + c->kd_common;
        ok = s->engine_speed <= 2000.0;
        break;
    case VD_STAGE_TIRES: /* spin <= 2000 rad/s, deflection <= 1 m */
        for (int i = 0; i < VD_NWHEEL; i++) {
            const vd_wheel_state *w = &s->w[i];
            sum += c->fxd[i] + c->fyd[i] + out->w[i].mz;
            if (!(fabs(w->omega) <= 2000.0) || !(fabs(w->xe) + fabs(w->ye) <= 1.0))
                return 0;
        }
        break;
    case VD_STAGE_SUSPENSION:
        sum += c->Qz[0] + c->Qz[1] + c->Qz[2] + c->Qz[3];
        break;
    case VD_STAGE_AERO:
        sum += c->f_drag + c->f_lift[0] + c->f_lift[1] + c->m_pitch;
        break;
    case VD_STAGE_BODIES: /* travel <= 1 m, speed <= 200 m/s */
        for (int k3 = 0; k3 < 3; k3++)
            sum += s->pos[k3] + s->vel[k3] + s->ang[k3] + s->rate[k3];
        for (int i = 0; i < VD_NWHEEL; i++) {
            sum += s->w[i].zeta_dot;
            if (!(fabs(s->w[i].zeta) <= 1.0))
                return 0;
        }
        ok &= out->speed <= 200.0;
        break;
    }
    return ok & isfinite(sum);
}

/* Stage k failed its check (or the test hook asks to poison one of its
 * outputs): find the variable that is not finite (the stage's inputs
 * first, then its outputs) or the limit it broke, and fill err with
 * "t=... s: STAGE: WHAT". */
__attribute__((cold)) vd_status vd_stage_fail(vd_model *m, const vd_vehicle_inputs *in,
                                              const vd_step_ctx *c, int k, vd_error *err);
/* Arm (or disarm) the test hook for m->sw.inject_nan_stage. */
void vd_stage_arm(vd_model *m);
/* "t=%.4f s: STAGE: WHAT" (the stage by its name). */
vd_status vd_diverged(vd_error *err, double t, int stage, const char *what);

#endif
