/* Test plug-in: one fault chosen by its parameter `fault`, from the
 * simulated time `at` on (the unit test of src/control/plugin.c walks
 * through them; 0 is a well-behaved controller that leaves every wheel to
 * the driver):
 *   1 init crashes (NULL write)          2 init fails with a message
 *   3 step returns an error message      4 abort() (SIGABRT)
 *   5 a call that never returns          6 engine_torque_reduction = 1.5
 *   7 wheel_mode = 9                     8 integer division by zero (SIGFPE)
 *   9 unbounded recursion (stack overflow, SIGSEGV on no stack left)
 *  10 wheel_pressure[RL] = -1 Pa        11 fini crashes (NULL write) */
#include <signal.h>
#include <stdio.h>

#include "common.h"

static int *volatile nowhere = NULL;
static volatile int zero = 0;
static volatile int deep = 1 << 30; /* deeper than any stack */

enum { P_FAULT, P_AT };

static void *init(const vd_ctl_vehicle *car, const double *param, char *err, size_t errlen)
{
    if (param[P_FAULT] == 1)
        *nowhere = 1;
    if (param[P_FAULT] == 2) {
        snprintf(err, errlen, "no calibration for a car of %.0f kg", car->mass);
        return NULL;
    }
    return tp_new(car, param, 2);
}

static int recurse(volatile int depth)
{
    volatile char pad[4096];
    pad[0] = (char)depth;
    if (depth < deep)
        return recurse(depth + 1) + pad[0];
    return pad[0];
}

static int fault(int f, vd_ctl_actuators *out, char *err, size_t errlen)
{
    switch (f) {
    case 3:
        snprintf(err, errlen, "yaw-rate sensor implausible");
        return 1;
    case 4:
        abort();
    case 5:
        for (volatile unsigned long i = 0;; i++) {
        }
    case 6:
        out->engine_torque_reduction = 1.5;
        return 0;
    case 7:
        out->wheel_mode[VD_CTL_RR] = 9;
        return 0;
    case 8:
        return deep / zero; /* both volatile: a real idiv */
    case 9:
        return recurse(0);
    case 10:
        out->wheel_mode[VD_CTL_RL] = VD_CTL_PRESSURE;
        out->wheel_pressure[VD_CTL_RL] = -1.0;
        return 0;
    }
    return 0;
}

static int step(void *self, const vd_ctl_sensors *in, vd_ctl_actuators *out, char *err,
                size_t errlen)
{
    const tp_state *s = self;
    tp_driver(out);
    if (in->t >= s->param[P_AT] - 1e-9)
        return fault((int)s->param[P_FAULT], out, err, errlen);
    return 0;
}

static const vd_ctl_param_def params[] = {
    {"fault", "", 0.0, 11.0, 0.0, "which fault (see the source); 0 none"},
    {"at", "s", 0.0, 1000.0, 0.0, "from this simulated time on"},
    {NULL, NULL, 0, 0, 0, NULL},
};

static void fini(void *self)
{
    const tp_state *s = self;
    if (s && s->param[P_FAULT] == 11)
        *nowhere = 1;
    tp_fini(self);
}

static const vd_ctl_plugin def = {
    VD_CTL_ABI_VERSION, "faults", "a chosen fault", params, init, step, fini};

const vd_ctl_plugin *vd_controller_entry(void);
const vd_ctl_plugin *vd_controller_entry(void)
{
    return &def;
}
