/* vdtest — the controller runtime: a chain of chassis controllers in the
 * loop (the interface a controller is written against is controller.h).
 *
 * A run builds its chain from specs (vehicle.h's vd_ctl_spec: the
 * vehicle's `controllers:` list, or the PI ABS of its `abs:` block, then
 * the scenario's), and before every model step calls vd_ctl_chain_step:
 * it counts the step, calls each controller whose period is due (the
 * first call at t = 0, then every period/dt steps) with the sensor bus
 * read from the model (with the scenario's sensor noise, quantisation,
 * offset and delay), each on the requests the ones before it left, and
 * writes the chain's requests into vd_vehicle_inputs.ctl for the brake
 * stage's hydraulic unit and the powertrain. Between its calls a
 * controller's requests hold (zero-order hold): a controller that is not
 * due passes on what it wrote at its last call. docs/control.md. */
#ifndef VDTEST_CONTROL_H
#define VDTEST_CONTROL_H

#include <stdint.h>

#include "vdtest/controller.h"
#include "vdtest/model.h"
#include "vdtest/status.h"
#include "vdtest/vehicle.h"

/* ---- the built-in controllers (src/control/registry.c) ------------------ */
int vd_ctl_builtin_count(void);
const vd_ctl_plugin *vd_ctl_builtin_get(int i);             /* NULL outside 0..count-1 */
const vd_ctl_plugin *vd_ctl_builtin_find(const char *name); /* NULL: no such built-in */

/* Open the plug-in library at path (its entry symbol, ABI version, init
 * and step checked), call fn with its definition, close it. VD_ERR_INPUT
 * with a message without position when it cannot be used. */
vd_status vd_ctl_library_with(const char *path, void (*fn)(const vd_ctl_plugin *def, void *ctx),
                              void *ctx, vd_error *err);

/* Number of a definition's parameters (its vd_ctl_param_def list). */
int vd_ctl_param_count(const vd_ctl_plugin *d);

/* A spec of built-in d with its defaults and the given period (0: every
 * step). A required parameter (default NAN) stays NAN: the loader must
 * set it. */
void vd_ctl_spec_builtin(vd_ctl_spec *s, const vd_ctl_plugin *d, double period, int origin);

/* The vehicle's own chain into out (at most max): its `controllers:` list
 * when the file gave one, else the `abs:` block's PI ABS (abs-pi with its
 * values) when abs_on. Returns the number written. */
int vd_ctl_vehicle_specs(const vd_vehicle_params *p, int abs_on, vd_ctl_spec *out, int max);
/* The abs block's values (vehicle abs.*) into an abs-pi spec, in the order
 * of its params, where the spec's file did not set the parameter itself
 * (vd_ctl_spec.given): an abs-pi in a list is the abs block's controller.
 * Any other spec is left as it is. The loader calls it (so the effective
 * parameters show the values) and the run again (a spec changed after
 * loading, by a program or a sweep, still gets the block's values). */
void vd_ctl_abs_block_values(const vd_vehicle_params *p, vd_ctl_spec *s);

/* ---- sensors ---------------------------------------------------------------- */
/* The sensor bus's signals a scenario may disturb (`sensors:`), named as the
 * fields of vd_ctl_sensors. */
enum {
    VD_SENS_WHEEL_SPEED, /* 4 values */
    VD_SENS_YAW_RATE,
    VD_SENS_AX,
    VD_SENS_AY,
    VD_SENS_STW_ANGLE,
    VD_SENS_STW_RATE,
    VD_SENS_MASTER_PRESSURE,
    VD_SENS_ENGINE_SPEED,
    VD_SENS_ENGINE_TORQUE,
    VD_SENS_WHEEL_PRESSURE, /* 4 values */
    VD_SENS_GROUND_SPEED,
    VD_SENS_SIDESLIP,
    VD_SENS_WHEEL_SLIP, /* 4 values */
    VD_SENS_COUNT
};
const char *vd_ctl_sensor_name(int k);    /* "wheel_speed", ... */
int vd_ctl_sensor_find(const char *name); /* -1: none */

/* One signal's disturbance, applied in this order: true value + offset +
 * Gaussian noise (standard deviation noise), rounded to a multiple of
 * quantum (0: none), seen delay seconds late (a multiple of the step). */
typedef struct vd_ctl_sensor_cfg {
    double offset, noise, quantum, delay;
    int fi, line, col; /* where the delay was written (the loader's messages) */
} vd_ctl_sensor_cfg;

typedef struct vd_ctl_sensor_setup {
    vd_ctl_sensor_cfg s[VD_SENS_COUNT];
    uint64_t seed; /* the noise generator's seed */
} vd_ctl_sensor_setup;

/* The true sensor bus of the model's present state; in: the step's driver
 * inputs; stw_prev: the steering-wheel angle of the step before (its rate
 * is the difference over dt). */
void vd_ctl_read_sensors(const vd_model *m, const vd_vehicle_inputs *in, double stw_prev,
                         double dt, vd_ctl_sensors *s);

/* The car's data a controller gets at init (period: its own). */
void vd_ctl_vehicle_data(const vd_model *m, double dt, double period, vd_ctl_vehicle *car);

/* ---- the chain -------------------------------------------------------------- */
typedef struct vd_ctl_chain vd_ctl_chain;

/* Build the chain of specs[0..n) for the model m (initialised) and step
 * dt; sens: NULL for ideal sensors. Every controller's init runs here. */
vd_status vd_ctl_chain_new(vd_ctl_chain **out, const vd_ctl_spec *specs, int n,
                           const vd_ctl_sensor_setup *sens, const vd_model *m, double dt,
                           vd_error *err);
/* Before vd_model_step: the due controllers, in->ctl written. A
 * controller's error, bad output, crash or overrun: VD_ERR_CONTROLLER (exit
 * 3, no summary) with err naming it and the time. With no controllers in->ctl stays zero. */
vd_status vd_ctl_chain_step(vd_ctl_chain *c, const vd_model *m, vd_vehicle_inputs *in,
                            vd_error *err);
int vd_ctl_chain_size(const vd_ctl_chain *c);
const vd_ctl_spec *vd_ctl_chain_spec(const vd_ctl_chain *c, int i);
long long vd_ctl_chain_calls(const vd_ctl_chain *c, int i); /* calls of controller i so far */
/* At the end of a run that completed, before its results are committed:
 * every controller's fini (a plug-in's inside the crash guard), once. A
 * crash there: VD_ERR_CONTROLLER naming it, so that the run writes nothing
 * that looks complete. vd_ctl_chain_free calls it too (its error dropped:
 * a run that already failed reports its own). */
vd_status vd_ctl_chain_finish(vd_ctl_chain *c, vd_error *err);
void vd_ctl_chain_free(vd_ctl_chain *c); /* NULL is fine */
/* 1 when a plug-in crashed (or was stopped) in this process's last run:
 * its memory is no longer to be trusted, and a sweep's worker process
 * exits after reporting that point (the master starts a fresh one). */
int vd_ctl_process_poisoned(void);

#endif
