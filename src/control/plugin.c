/* vdtest — controller plug-ins: dlopen, the checks of the description, and
 * the guard around every call into the plug-in's code.
 *
 * The guard. A plug-in is somebody else's code running inside vdtest's
 * process. Its crash (SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT) is caught by
 * a handler on an alternate stack (a stack overflow inside the plug-in
 * leaves no stack to run a handler on) that siglongjmps back into the
 * guarded call, which returns VD_ERR_CONTROLLER: the run then unwinds
 * through its normal error path, which aborts the trace (its temporary name
 * is removed) and writes no summary. A call that never returns is stopped
 * the same way by a CPU-time timer (SIGVTALRM) armed at VD_CTL_STOP_FACTOR
 * budgets, when the controller has a budget.
 *
 * The handlers are installed once, at the first guarded call, and stay: a
 * signal that arrives outside a guarded call is not the plug-in's, and the
 * handler puts the previous disposition back and returns, so that the
 * faulting instruction faults again under it (a crash of vdtest itself is
 * reported as before, by the default action or a sanitizer's handler); a
 * signal sent by kill or raise is raised again.
 *
 * What the guard cannot undo: a plug-in stopped inside a libc call that
 * holds a lock (malloc) may leave it held. The run ends at once, and the
 * plug-in is not called again (vd_ctl_poisoned), not even its fini. */
#include <dlfcn.h>
#include <math.h>
#include <setjmp.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <time.h>

#include "plugin.h"

/* ---- loading -------------------------------------------------------------- */

static const char *const known_units[] = {"",      "m",  "s", "rad", "rad/s", "m/s",
                                          "m/s^2", "Pa", "N", "N m", "1/s"};

int vd_ctl_unit_known(const char *unit)
{
    if (!unit)
        return 0;
    for (size_t i = 0; i < sizeof known_units / sizeof known_units[0]; i++)
        if (strcmp(unit, known_units[i]) == 0)
            return 1;
    return 0;
}

/* parameter k of who's list: name, unit, range, default */
static vd_status check_param(const vd_ctl_param_def *p, int k, const char *who, vd_error *err)
{
    if (!p->name[0])
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "%s: parameter %d has an empty name",
                            who, k + 1);
    if (!vd_ctl_unit_known(p->unit))
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: parameter '%s': unknown unit '%s' (controller.h lists the "
                            "units: \"\", m, s, rad, rad/s, m/s, m/s^2, Pa, N, N m, 1/s)",
                            who, p->name, p->unit ? p->unit : "(null)");
    if (!isfinite(p->min) || !isfinite(p->max) || p->min > p->max)
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: parameter '%s': range %g .. %g is not a finite range with "
                            "min <= max",
                            who, p->name, p->min, p->max);
    if (!isnan(p->value) && !(p->value >= p->min && p->value <= p->max))
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: parameter '%s': default %g is outside its range %g .. %g", who,
                            p->name, p->value, p->min, p->max);
    return VD_OK;
}

static vd_status check_params(const vd_ctl_param_def *ps, const char *who, vd_error *err)
{
    for (int k = 0; ps && ps[k].name; k++) {
        vd_status st = check_param(&ps[k], k, who, err);
        if (st != VD_OK)
            return st;
        for (int j = 0; j < k; j++)
            if (strcmp(ps[j].name, ps[k].name) == 0)
                return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                                    "%s: parameter '%s' is declared twice (%d and %d)", who,
                                    ps[k].name, j + 1, k + 1);
    }
    return VD_OK;
}

vd_status vd_ctl_check_def(const vd_ctl_plugin *d, const char *who, vd_error *err)
{
    if (!d)
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: %s() returned NULL (no controller description)", who,
                            VD_CTL_ENTRY_SYMBOL);
    if (d->abi_version != VD_CTL_ABI_VERSION)
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: built for ABI %u, this vdtest speaks %u (rebuild it against "
                            "this vdtest's include/vdtest/controller.h)",
                            who, (unsigned)d->abi_version, (unsigned)VD_CTL_ABI_VERSION);
    if (!d->name || !d->name[0])
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: the controller description has no name", who);
    if (!d->init || !d->step)
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: controller '%s' has no %s function (init and step are "
                            "required)",
                            who, d->name, !d->init ? "init" : "step");
    return check_params(d->params, who, err);
}

vd_status vd_ctl_lib_open(const char *path, vd_ctl_lib *lib, vd_error *err)
{
    memset(lib, 0, sizeof *lib);
    snprintf(lib->path, sizeof lib->path, "%s", path);
    /* a plug-in is a file: dlopen searches the library path for a name
     * without a slash ("libx.so", a resolved "./libx.so"), so give it one */
    char file[1100];
    snprintf(file, sizeof file, "%s%s", strchr(path, '/') ? "" : "./", path);
    dlerror();
    lib->handle = dlopen(file, RTLD_NOW | RTLD_LOCAL);
    if (!lib->handle) {
        const char *why = dlerror();
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0, "%s", why ? why : path);
    }
    /* dlsym's result is a data pointer; POSIX guarantees the conversion
     * to a function pointer, which memcpy makes without a warning */
    void *sym = dlsym(lib->handle, VD_CTL_ENTRY_SYMBOL);
    if (!sym) {
        vd_ctl_lib_close(lib);
        return vd_error_set(err, VD_ERR_INPUT, NULL, 0, 0,
                            "%s: no symbol %s (is it a vdtest controller? see "
                            "include/vdtest/controller.h)",
                            path, VD_CTL_ENTRY_SYMBOL);
    }
    vd_ctl_entry_fn entry;
    memcpy(&entry, &sym, sizeof entry);
    const vd_ctl_plugin *d = entry();
    vd_status st = vd_ctl_check_def(d, path, err);
    if (st != VD_OK) {
        vd_ctl_lib_close(lib);
        return st;
    }
    lib->def = d;
    return VD_OK;
}

void vd_ctl_lib_close(vd_ctl_lib *lib)
{
    /* after a crash not even the library's destructors run: it stays
     * mapped until the process ends */
    if (lib->handle && !vd_ctl_poisoned())
        dlclose(lib->handle);
    lib->handle = NULL;
    lib->def = NULL;
}

/* ---- the guard ------------------------------------------------------------ */

static const int guarded_signals[] = {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGVTALRM};
#define NGUARDED (int)(sizeof guarded_signals / sizeof guarded_signals[0])

static _Thread_local sigjmp_buf g_jump;
static _Thread_local volatile sig_atomic_t g_active; /* inside a guarded call */
static _Thread_local volatile sig_atomic_t g_signo;  /* what ended it */
static _Thread_local int g_poisoned;
static int g_installed;
static struct sigaction g_old[NGUARDED];
static char g_altstack[1 << 16];
static timer_t g_timer;
static int g_timer_ok;

static void on_signal(int sig, siginfo_t *info, void *uctx)
{
    (void)uctx;
    if (g_active) {
        g_active = 0;
        g_signo = sig;
        siglongjmp(g_jump, 1);
    }
    if (sig == SIGVTALRM) /* the timer of a call that returned just in time */
        return;
    for (int i = 0; i < NGUARDED; i++)
        if (guarded_signals[i] == sig)
            sigaction(sig, &g_old[i], NULL);
    /* a fault returns to its instruction and faults again under the old
     * disposition; a signal sent (kill, raise, abort) is sent again */
    if (info->si_code <= 0)
        raise(sig);
}

static int install_guard(void)
{
    if (g_installed)
        return 0;
    stack_t ss = {.ss_sp = g_altstack, .ss_size = sizeof g_altstack, .ss_flags = 0};
    if (sigaltstack(&ss, NULL) != 0)
        return -1;
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_sigaction = on_signal;
    /* SA_RESTART: a stale stop timer's signal between calls does not
     * interrupt vdtest's own system calls (a trace write) */
    sa.sa_flags = SA_ONSTACK | SA_SIGINFO | SA_RESTART;
    sigemptyset(&sa.sa_mask);
    for (int i = 0; i < NGUARDED; i++)
        if (sigaction(guarded_signals[i], &sa, &g_old[i]) != 0)
            return -1;
    struct sigevent sev;
    memset(&sev, 0, sizeof sev);
    sev.sigev_notify = SIGEV_SIGNAL;
    sev.sigev_signo = SIGVTALRM;
    g_timer_ok = timer_create(CLOCK_THREAD_CPUTIME_ID, &sev, &g_timer) == 0;
    g_installed = 1;
    return 0;
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the stop timer: to expire after s seconds of this thread's CPU time from
 * now, or disarmed (s = 0) */
static void arm_timer(double s)
{
    if (!g_timer_ok)
        return;
    struct itimerspec it;
    memset(&it, 0, sizeof it);
    if (s > 0) {
        it.it_value.tv_sec = (time_t)s;
        it.it_value.tv_nsec = (long)((s - (double)it.it_value.tv_sec) * 1e9);
        if (it.it_value.tv_sec == 0 && it.it_value.tv_nsec == 0)
            it.it_value.tv_nsec = 1;
    }
    timer_settime(g_timer, 0, &it, NULL);
}

/* CPU time the thread used since the timer was armed for s seconds */
static double timer_used(double s)
{
    struct itimerspec it;
    if (!g_timer_ok || timer_gettime(g_timer, &it) != 0)
        return 0.0;
    double left = (double)it.it_value.tv_sec + 1e-9 * (double)it.it_value.tv_nsec;
    return left > 0 ? s - left : s;
}

static const char *signal_name(int sig)
{
    switch (sig) {
    case SIGSEGV:
        return "SIGSEGV";
    case SIGBUS:
        return "SIGBUS";
    case SIGFPE:
        return "SIGFPE";
    case SIGILL:
        return "SIGILL";
    case SIGABRT:
        return "SIGABRT";
    default:
        return "signal";
    }
}

/* After siglongjmp out of the handler (sigsetjmp did not save the mask, to
 * keep the call free of a system call) the signal is still blocked. */
static void unblock(int sig)
{
    sigset_t set;
    sigemptyset(&set);
    sigaddset(&set, sig);
    sigprocmask(SIG_UNBLOCK, &set, NULL);
}

/* What one guarded call does: the plug-in's function and its arguments. */
typedef struct gcall {
    int kind; /* 0 init, 1 step, 2 fini */
    const vd_ctl_plugin *d;
    const vd_ctl_vehicle *car;
    const double *param;
    void *self;
    const vd_ctl_sensors *in;
    vd_ctl_actuators *out;
    char msg[512];
    int rc;
} gcall;

static void call_plugin(gcall *c)
{
    if (c->kind == 0)
        c->self = c->d->init(c->car, c->param, c->msg, sizeof c->msg);
    else if (c->kind == 1)
        c->rc = c->d->step(c->self, c->in, c->out, c->msg, sizeof c->msg);
    else
        c->d->fini(c->self);
}

/* c's call inside the guard with the stop timer at stop_s (0: none): 0
 * when it returned, else the signal that ended it */
static int run_guarded(gcall *c, double stop_s)
{
    if (install_guard() != 0)
        return -1;
    g_signo = 0;
    if (sigsetjmp(g_jump, 0) != 0) {
        int sig = g_signo;
        arm_timer(0);
        unblock(sig);
        g_poisoned = 1;
        return sig;
    }
    /* armed, not disarmed after the call: the next call re-arms it long
     * before it expires (the model's steps between two calls take far less
     * CPU than 10 budgets), and an expiry outside a call is ignored; one
     * system call per call instead of two */
    if (stop_s > 0)
        arm_timer(stop_s);
    g_active = 1;
    call_plugin(c);
    g_active = 0;
    return 0;
}

int vd_ctl_poisoned(void)
{
    return g_poisoned;
}

vd_status vd_ctl_guarded_init(const vd_ctl_plugin *d, const vd_ctl_vehicle *car,
                              const double *param, const char *name, void **self, vd_error *err)
{
    gcall c = {.kind = 0, .d = d, .car = car, .param = param};
    g_poisoned = 0;
    *self = NULL;
    int sig = run_guarded(&c, 0);
    if (sig < 0)
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0,
                            "controller %s: cannot install the crash guard", name);
    if (sig > 0)
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                            "controller %s: init crashed (%s)", name, signal_name(sig));
    if (!c.self) {
        c.msg[sizeof c.msg - 1] = 0;
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0, "controller %s: init failed: %s",
                            name, c.msg[0] ? c.msg : "(no message)");
    }
    *self = c.self;
    return VD_OK;
}

/* a call ended by signal sig, or one that returned after `used` seconds */
static vd_status step_fault(int sig, double used, double budget_s, const char *name, double t,
                            vd_error *err)
{
    if (sig == SIGVTALRM)
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                            "controller %s: t=%.4f s: call stopped after %.0f us of CPU time, "
                            "budget %.0f us",
                            name, t, used * 1e6, budget_s * 1e6);
    if (sig > 0)
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                            "controller %s: t=%.4f s: crashed (%s)", name, t, signal_name(sig));
    return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                        "controller %s: t=%.4f s: call took %.0f us, budget %.0f us", name, t,
                        used * 1e6, budget_s * 1e6);
}

vd_status vd_ctl_guarded_step(const vd_ctl_plugin *d, void *self, const vd_ctl_sensors *in,
                              vd_ctl_actuators *out, double budget_s, const char *name,
                              vd_error *err)
{
    gcall c = {.kind = 1, .d = d, .self = self, .in = in, .out = out};
    int timed = budget_s > 0;
    double stop = VD_CTL_STOP_FACTOR * budget_s;
    double w0 = timed ? wall_now() : 0.0;
    int sig = run_guarded(&c, timed ? stop : 0.0);
    /* a thread's CPU time grows no faster than the wall clock: a call
     * within its budget of wall time is within its budget of CPU time, and
     * only a longer one asks the kernel (the timer's remaining time) how
     * much CPU it used */
    double used = timed ? wall_now() - w0 : 0.0;
    if (timed && sig == 0 && used > budget_s)
        used = timer_used(stop);
    else if (sig == SIGVTALRM)
        used = stop;
    if (sig < 0)
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0,
                            "controller %s: cannot install the crash guard", name);
    /* the stop timer expired, yet the call returned: its signal came late
     * (a CPU timer is checked at the scheduler's ticks, and a loaded
     * machine can deliver it after the call's end; the kernel's sample of
     * the thread's CPU time may then still leave the timer a few us: CI's
     * ASan tier saw 9999.6 of 10000 us after a 50 ms call); the call used
     * at least the stop time, the timer cannot say how much more */
    if (timed && sig == 0 && used >= stop * (1.0 - 1e-3))
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                            "controller %s: t=%.4f s: call took more than %.0f us of CPU time "
                            "(its stop), budget %.0f us",
                            name, in->t, stop * 1e6, budget_s * 1e6);
    if (sig > 0 || (timed && used > budget_s))
        return step_fault(sig, used, budget_s, name, in->t, err);
    if (c.rc != 0) {
        c.msg[sizeof c.msg - 1] = 0;
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0, "controller %s: t=%.4f s: %s",
                            name, in->t, c.msg[0] ? c.msg : "step failed (no message)");
    }
    return VD_OK;
}

/* Instances of crashed plug-ins: not freed (their state is undefined, and
 * only their own fini knows how), kept reachable so that a leak checker
 * does not report the memory vdtest deliberately left alone. */
#define VD_CTL_ABANDONED 16
static void *volatile g_abandoned[VD_CTL_ABANDONED]; /* volatile: never read, kept */
static int g_nabandoned;

vd_status vd_ctl_guarded_fini(const vd_ctl_plugin *d, void *self, const char *name, vd_error *err)
{
    arm_timer(0); /* the run is over: no stale expiry later */
    if (self && g_poisoned) {
        g_abandoned[g_nabandoned++ % VD_CTL_ABANDONED] = self;
        return VD_OK;
    }
    if (!d->fini || !self)
        return VD_OK;
    gcall c = {.kind = 2, .d = d, .self = self};
    int sig = run_guarded(&c, 0);
    if (sig != 0)
        return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                            "controller %s: fini crashed (%s)", name, signal_name(sig));
    return VD_OK;
}

/* ---- the outputs ---------------------------------------------------------- */

static const char *const wheel_names[VD_CTL_NWHEEL] = {"FL", "FR", "RL", "RR"};

static vd_status bad_output(const char *name, double t, const char *what, double v,
                            const char *allowed, vd_error *err)
{
    return vd_error_set(err, VD_ERR_CONTROLLER, NULL, 0, 0,
                        "controller %s: t=%.4f s: %s = %g (allowed %s)", name, t, what, v,
                        allowed);
}

vd_status vd_ctl_check_actuators(const vd_ctl_actuators *a, double max_pressure,
                                 const char *name, double t, vd_error *err)
{
    double pmax = max_pressure * VD_CTL_PUMP_FACTOR;
    char what[64], allowed[96];
    for (int i = 0; i < VD_CTL_NWHEEL; i++) {
        int m = a->wheel_mode[i];
        if (m < 0 || m >= VD_CTL_NMODES) {
            snprintf(what, sizeof what, "wheel_mode[%s]", wheel_names[i]);
            return bad_output(name, t, what, (double)m,
                              "0 DRIVER, 1 BUILD, 2 HOLD, 3 DUMP, 4 PRESSURE", err);
        }
        double p = a->wheel_pressure[i];
        if (!(p >= 0.0 && p <= pmax)) {
            snprintf(what, sizeof what, "wheel_pressure[%s]", wheel_names[i]);
            snprintf(allowed, sizeof allowed, "0 .. %g Pa", pmax);
            return bad_output(name, t, what, p, allowed, err);
        }
    }
    double r = a->engine_torque_reduction;
    if (!(r >= 0.0 && r <= 1.0))
        return bad_output(name, t, "engine_torque_reduction", r, "0 .. 1", err);
    return VD_OK;
}
