/* vdtest — controller plug-ins (src/control/plugin.c): loading and every
 * fault, against the test plug-ins of tests/plugins/ (built by the Makefile
 * into $(BUILD)/plugins; VDTEST_PLUGINS names the directory, `make unit`
 * sets it). Each fault must give its exact message and status, and the
 * guard must still work after it caught one (the signal unblocked, the
 * handler in place). */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>

#include <dirent.h>

#include "../../src/control/plugin.h"
#include "../test.h"
#include "vdtest/config.h"
#include "vdtest/sim.h"

/* valgrind reports the test plug-ins' deliberate faults as errors (and an
 * invalid write is one whatever the guard does): the tests of a signal run
 * natively, under ASan and clang, not under valgrind */
static int skip_signals(const char *what)
{
    if (!getenv("VDTEST_VALGRIND"))
        return 0;
    vd_test_report("skipped under valgrind: %s", what);
    return 1;
}

static const char *plugin_path(const char *name)
{
    static char buf[4096];
    const char *dir = getenv("VDTEST_PLUGINS");
    if (dir)
        snprintf(buf, sizeof buf, "%s/lib%s.so", dir, name);
    else
        snprintf(buf, sizeof buf, "%s/build/plugins/lib%s.so", vd_test_srcdir(), name);
    return buf;
}

/* a car with plausible numbers (the sedan's class); only max_pressure and
 * mass are read by the checks and plug-ins here */
static vd_ctl_vehicle test_car(void)
{
    vd_ctl_vehicle car;
    memset(&car, 0, sizeof car);
    car.mass = 1500.0;
    car.max_pressure = 1.2e7; /* 120 bar at full pedal */
    car.step = 1e-3;
    car.period = 1e-2;
    return car;
}

/* lib open must fail with VD_ERR_INPUT and exactly msg */
static void expect_open_error(const char *name, const char *tail)
{
    vd_ctl_lib lib;
    vd_error err;
    memset(&err, 0, sizeof err);
    const char *path = plugin_path(name);
    vd_status st = vd_ctl_lib_open(path, &lib, &err);
    char want[8192];
    snprintf(want, sizeof want, "%s: %s", path, tail);
    CHECK_MSG(st == VD_ERR_INPUT, "%s: status %d", name, (int)st);
    CHECK_MSG(strcmp(err.msg, want) == 0, "%s: '%s', want '%s'", name, err.msg, want);
    CHECK(err.line == 0 && err.file[0] == 0); /* the caller adds the YAML position */
    CHECK(lib.handle == NULL && lib.def == NULL);
}

TEST(plugin_open_refuses)
{
    expect_open_error("nosym", "no symbol vd_controller_entry (is it a vdtest controller? see "
                               "include/vdtest/controller.h)");
    expect_open_error("abi2", "built for ABI 2, this vdtest speaks 1 (rebuild it against this "
                              "vdtest's include/vdtest/controller.h)");
    expect_open_error("badparam", "parameter 'gain': default 5 is outside its range 0 .. 2");
    /* a file that does not load: dlerror's text, which names the file */
    vd_ctl_lib lib;
    vd_error err;
    char path[4096];
    snprintf(path, sizeof path, "%s/no-such-lib.so", vd_test_tmpdir());
    CHECK(vd_ctl_lib_open(path, &lib, &err) == VD_ERR_INPUT);
    CHECK_MSG(strstr(err.msg, path) && strstr(err.msg, "No such file"), "'%s'", err.msg);
    /* a name without a slash is the file in the working directory, not a
     * search of the library path */
    char cwd[4096], dir[4096];
    snprintf(dir, sizeof dir, "%s", plugin_path("faults"));
    *strrchr(dir, '/') = 0;
    if (getcwd(cwd, sizeof cwd) && chdir(dir) == 0) {
        CHECK_MSG(vd_ctl_lib_open("libfaults.so", &lib, &err) == VD_OK, "%s", err.msg);
        vd_ctl_lib_close(&lib);
        CHECK(chdir(cwd) == 0);
    }
    /* a file that is not a shared object at all */
    snprintf(path, sizeof path, "%s/not-elf.so", vd_test_tmpdir());
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (f) {
        fputs("controllers: []\n", f);
        fclose(f);
    }
    CHECK(vd_ctl_lib_open(path, &lib, &err) == VD_ERR_INPUT);
    CHECK_MSG(strstr(err.msg, path) != NULL, "'%s'", err.msg);
}

/* the description checks, on hand-made definitions */
static void *dummy_init(const vd_ctl_vehicle *car, const double *param, char *err, size_t n)
{
    (void)car, (void)param, (void)err, (void)n;
    return NULL;
}
static int dummy_step(void *self, const vd_ctl_sensors *in, vd_ctl_actuators *out, char *err,
                      size_t n)
{
    (void)self, (void)in, (void)out, (void)err, (void)n;
    return 0;
}

static vd_status check_one(const vd_ctl_param_def *ps, vd_error *err)
{
    vd_ctl_plugin d = {VD_CTL_ABI_VERSION, "t", "", ps, dummy_init, dummy_step, NULL};
    return vd_ctl_check_def(&d, "built-in t", err);
}

TEST(plugin_check_def)
{
    vd_error err;
    const vd_ctl_param_def ok[] = {{"gain", "", 0, 2, 1, ""},
                                   {"threshold", "rad/s", 0, 1, NAN, "required"},
                                   {"p", "Pa", 0, 2e7, 2e7, "at its max"},
                                   {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(ok, &err) == VD_OK);
    const vd_ctl_param_def dup[] = {{"gain", "", 0, 2, 1, ""},
                                    {"gain", "", 0, 2, 1, ""},
                                    {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(dup, &err) == VD_ERR_INPUT);
    CHECK_MSG(strcmp(err.msg, "built-in t: parameter 'gain' is declared twice (1 and 2)") == 0,
              "'%s'", err.msg);
    const vd_ctl_param_def unit[] = {{"v", "km/h", 0, 2, 1, ""}, {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(unit, &err) == VD_ERR_INPUT && strstr(err.msg, "unknown unit 'km/h'"));
    const vd_ctl_param_def range[] = {{"v", "m/s", 3, 2, 2.5, ""}, {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(range, &err) == VD_ERR_INPUT && strstr(err.msg, "range 3 .. 2"));
    const vd_ctl_param_def inf[] = {{"v", "m/s", 0, INFINITY, 1, ""},
                                    {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(inf, &err) == VD_ERR_INPUT);
    const vd_ctl_param_def empty[] = {{"", "m/s", 0, 1, 1, ""}, {NULL, NULL, 0, 0, 0, NULL}};
    CHECK(check_one(empty, &err) == VD_ERR_INPUT && strstr(err.msg, "empty name"));
    vd_ctl_plugin nostep = {VD_CTL_ABI_VERSION, "t", "", NULL, dummy_init, NULL, NULL};
    CHECK(vd_ctl_check_def(&nostep, "x.so", &err) == VD_ERR_INPUT);
    CHECK_MSG(strcmp(err.msg, "x.so: controller 't' has no step function (init and step are "
                              "required)") == 0,
              "'%s'", err.msg);
    CHECK(vd_ctl_check_def(NULL, "x.so", &err) == VD_ERR_INPUT);
}

/* an instance of libfaults with fault f from t = at */
static void *faults_new(const vd_ctl_lib *lib, double f, double at, vd_error *err, vd_status *st)
{
    vd_ctl_vehicle car = test_car();
    double param[2] = {f, at};
    void *self = NULL;
    *st = vd_ctl_guarded_init(lib->def, &car, param, "faults", &self, err);
    return self;
}

/* one call of lib at time t; its status and message */
static vd_status one_step(const vd_ctl_lib *lib, void *self, double t, double budget,
                          vd_ctl_actuators *out, vd_error *err)
{
    vd_ctl_sensors in;
    memset(&in, 0, sizeof in);
    in.t = t;
    memset(out, 0, sizeof *out);
    vd_status st = vd_ctl_guarded_step(lib->def, self, &in, out, budget, lib->def->name, err);
    if (st == VD_OK)
        st = vd_ctl_check_actuators(out, 1.2e7, lib->def->name, t, err);
    return st;
}

/* fault f at t = 0.25 s: the step at 0.2 s is clean, the one at 0.25 s
 * gives msg (budget: 1 ms of CPU, ample for these calls of a few us) */
static void expect_step_fault_budget(const vd_ctl_lib *lib, int f, const char *msg, double budget)
{
    vd_error err;
    vd_status st;
    vd_ctl_actuators out;
    if (strstr(msg, "crashed") && skip_signals(msg))
        return;
    void *self = faults_new(lib, f, 0.25, &err, &st);
    CHECK_MSG(st == VD_OK && self, "fault %d: init: %s", f, err.msg);
    if (!self)
        return;
    CHECK_MSG(one_step(lib, self, 0.2, budget, &out, &err) == VD_OK, "fault %d: %s", f, err.msg);
    st = one_step(lib, self, 0.25, budget, &out, &err);
    CHECK_MSG(st == VD_ERR_CONTROLLER, "fault %d: status %d", f, (int)st);
    CHECK_MSG(strcmp(err.msg, msg) == 0, "fault %d: '%s', want '%s'", f, err.msg, msg);
    /* after a crash vdtest calls nothing of the plug-in again; this test
     * knows its plug-in's state is sound and frees it by hand */
    if (vd_ctl_poisoned())
        lib->def->fini(self);
    else
        vd_ctl_guarded_fini(lib->def, self, "faults", &err);
}

static void expect_step_fault(const vd_ctl_lib *lib, int f, const char *msg)
{
    expect_step_fault_budget(lib, f, msg, 1e-3);
}

TEST(plugin_step_faults)
{
    vd_ctl_lib lib;
    vd_error err;
    if (vd_ctl_lib_open(plugin_path("faults"), &lib, &err) != VD_OK) {
        CHECK_MSG(0, "%s", err.msg);
        return;
    }
    CHECK(strcmp(lib.def->name, "faults") == 0);
    expect_step_fault(&lib, 3, "controller faults: t=0.2500 s: yaw-rate sensor implausible");
    expect_step_fault(&lib, 4, "controller faults: t=0.2500 s: crashed (SIGABRT)");
    expect_step_fault(&lib, 6,
                      "controller faults: t=0.2500 s: engine_torque_reduction = 1.5 "
                      "(allowed 0 .. 1)");
    expect_step_fault(&lib, 7,
                      "controller faults: t=0.2500 s: wheel_mode[RR] = 9 (allowed 0 "
                      "DRIVER, 1 BUILD, 2 HOLD, 3 DUMP, 4 PRESSURE)");
    expect_step_fault(&lib, 8, "controller faults: t=0.2500 s: crashed (SIGFPE)");
    expect_step_fault(&lib, 10,
                      "controller faults: t=0.2500 s: wheel_pressure[RL] = -1 "
                      "(allowed 0 .. 1.2e+07 Pa)");
    /* a stack overflow: the handler runs on its own stack. No budget: the
     * recursion faults in the whole 8 MB stack page by page (2000 page
     * faults), which on a loaded machine took more than the 10 budgets of
     * CPU after which the timer stops a call (CI, clang build, 2026-12-18) */
    expect_step_fault_budget(&lib, 9, "controller faults: t=0.2500 s: crashed (SIGSEGV)", 0.0);
    /* the same fault twice: the first catch left the guard armed */
    expect_step_fault(&lib, 4, "controller faults: t=0.2500 s: crashed (SIGABRT)");
    vd_ctl_lib_close(&lib);
    CHECK(lib.handle == NULL);
}

TEST(plugin_init_faults)
{
    vd_ctl_lib lib;
    vd_error err;
    vd_status st;
    if (vd_ctl_lib_open(plugin_path("faults"), &lib, &err) != VD_OK) {
        CHECK_MSG(0, "%s", err.msg);
        return;
    }
    void *self = NULL;
    if (!skip_signals("init crash")) {
        self = faults_new(&lib, 1, 0, &err, &st);
        CHECK(st == VD_ERR_CONTROLLER && self == NULL);
        CHECK_MSG(strcmp(err.msg, "controller faults: init crashed (SIGSEGV)") == 0, "'%s'",
                  err.msg);
        CHECK(vd_ctl_poisoned());
    }
    self = faults_new(&lib, 2, 0, &err, &st);
    CHECK(st == VD_ERR_CONTROLLER && self == NULL);
    CHECK_MSG(strcmp(err.msg, "controller faults: init failed: no calibration for a car of 1500 "
                              "kg") == 0,
              "'%s'", err.msg);
    /* a well-behaved instance after the crash: init clears the poison */
    self = faults_new(&lib, 0, 0, &err, &st);
    CHECK(st == VD_OK && self && !vd_ctl_poisoned());
    vd_ctl_actuators out;
    for (int k = 0; k < 100 && self; k++)
        CHECK(one_step(&lib, self, k * 0.01, 1e-3, &out, &err) == VD_OK);
    CHECK(vd_ctl_guarded_fini(lib.def, self, "faults", &err) == VD_OK);
    vd_ctl_lib_close(&lib);
}

TEST(plugin_crash_and_nan)
{
    vd_ctl_lib lib;
    vd_error err;
    vd_status st;
    vd_ctl_actuators out;
    vd_ctl_vehicle car = test_car();
    void *self = NULL;
    CHECK(vd_ctl_lib_open(plugin_path("crash"), &lib, &err) == VD_OK);
    if (lib.def && !skip_signals("NULL write")) {
        CHECK(vd_ctl_guarded_init(lib.def, &car, NULL, "crasher", &self, &err) == VD_OK);
        /* the 10 ms period: t = 0 .. 0.49 s are clean, t = 0.5 s crashes */
        for (int k = 0; k < 50; k++)
            CHECK(one_step(&lib, self, k * 0.01, 0, &out, &err) == VD_OK);
        st = one_step(&lib, self, 0.5, 0, &out, &err);
        CHECK(st == VD_ERR_CONTROLLER);
        CHECK_MSG(strcmp(err.msg, "controller crasher: t=0.5000 s: crashed (SIGSEGV)") == 0,
                  "'%s'", err.msg);
        lib.def->fini(self);
    }
    vd_ctl_lib_close(&lib);
    CHECK(vd_ctl_lib_open(plugin_path("nan"), &lib, &err) == VD_OK);
    if (lib.def) {
        CHECK(vd_ctl_guarded_init(lib.def, &car, NULL, "nan-out", &self, &err) == VD_OK);
        CHECK(one_step(&lib, self, 0.29, 0, &out, &err) == VD_OK);
        CHECK(one_step(&lib, self, 0.30, 0, &out, &err) == VD_ERR_CONTROLLER);
        CHECK_MSG(strcmp(err.msg, "controller nan-out: t=0.3000 s: wheel_pressure[FR] = nan "
                                  "(allowed 0 .. 1.2e+07 Pa)") == 0,
                  "'%s'", err.msg);
        vd_ctl_guarded_fini(lib.def, self, "nan-out", &err);
        vd_ctl_lib_close(&lib);
    }
}

/* the budget: a 50 ms call against 1 ms (overrun certain), a call that
 * never returns (stopped by the CPU timer at VD_CTL_STOP_FACTOR budgets) */
TEST(plugin_budget)
{
    vd_ctl_lib lib;
    vd_error err;
    vd_status st;
    vd_ctl_actuators out;
    vd_ctl_vehicle car = test_car();
    void *self = NULL;
    CHECK(vd_ctl_lib_open(plugin_path("spin"), &lib, &err) == VD_OK);
    if (lib.def) {
        CHECK(vd_ctl_guarded_init(lib.def, &car, NULL, "spinner", &self, &err) == VD_OK);
        st = one_step(&lib, self, 0.0, 1e-3, &out, &err);
        CHECK(st == VD_ERR_CONTROLLER);
        /* the timer at 10 budgets (10 ms) stops the 50 ms loop; on a loaded
         * machine its signal can come after the call's end, and the call is
         * then reported as having used more than the stop time, or (should
         * the kernel's CPU sample lag further) as over its budget by what
         * the timer saw: an overrun, at the first call, in every case */
        double took = 0.0;
        int over = sscanf(err.msg,
                          "controller spinner: t=0.0000 s: call took %lf us, budget 1000 us",
                          &took) == 1 &&
                   took >= 9000.0;
        CHECK_MSG(strcmp(err.msg, "controller spinner: t=0.0000 s: call stopped after 10000 us of "
                                  "CPU time, budget 1000 us") == 0 ||
                      strcmp(err.msg, "controller spinner: t=0.0000 s: call took more than 10000 "
                                      "us of CPU time (its stop), budget 1000 us") == 0 ||
                      over,
                  "'%s'", err.msg);
        lib.def->fini(self);
        /* with 10 ms the call returns (at 50 ms, before the stop at 100 ms)
         * and its CPU time is measured: 50 ms, overshot by one reading of
         * the spinner's clock (a few us); 2 ms allowed for the sampling of
         * the thread's CPU time */
        CHECK(vd_ctl_guarded_init(lib.def, &car, NULL, "spinner", &self, &err) == VD_OK);
        st = one_step(&lib, self, 0.0, 1e-2, &out, &err);
        CHECK(st == VD_ERR_CONTROLLER && !vd_ctl_poisoned());
        double us = -1;
        CHECK_MSG(sscanf(err.msg,
                         "controller spinner: t=0.0000 s: call took %lf us, budget 10000 us",
                         &us) == 1,
                  "'%s'", err.msg);
        CHECK_MSG(us >= 50000 && us < 52000, "took %g us", us);
        vd_ctl_guarded_fini(lib.def, self, "spinner", &err);
        vd_ctl_lib_close(&lib);
    }
    CHECK(vd_ctl_lib_open(plugin_path("faults"), &lib, &err) == VD_OK);
    if (lib.def) {
        void *s = faults_new(&lib, 5, 0, &err, &st);
        double c0 = (double)clock() / CLOCKS_PER_SEC;
        st = one_step(&lib, s, 0.0, 2e-3, &out, &err);
        double used = (double)clock() / CLOCKS_PER_SEC - c0;
        CHECK(st == VD_ERR_CONTROLLER);
        CHECK_MSG(strcmp(err.msg, "controller faults: t=0.0000 s: call stopped after 20000 us of "
                                  "CPU time, budget 2000 us") == 0,
                  "'%s'", err.msg);
        vd_test_report("endless call stopped after %.1f ms of CPU (timer at 20 ms)", used * 1e3);
        lib.def->fini(s);
        /* a clean call (a few us natively) within 200 us: no overrun
         * reported; under valgrind the first call's translation counts as
         * the thread's CPU time (~1 ms), so the budget is 100 ms there */
        s = faults_new(&lib, 0, 0, &err, &st);
        double budget = getenv("VDTEST_VALGRIND") ? 0.1 : 2e-4;
        CHECK_MSG(one_step(&lib, s, 0.0, budget, &out, &err) == VD_OK, "%s", err.msg);
        vd_ctl_guarded_fini(lib.def, s, "faults", &err);
        vd_ctl_lib_close(&lib);
    }
}

/* a fault outside a guarded call is not swallowed: after the guard is
 * installed, a NULL write in vdtest's own code still kills the process
 * (by the signal, or a sanitizer's report and exit code) */
TEST(plugin_guard_passes_own_crash)
{
    vd_ctl_lib lib;
    vd_error err;
    vd_status st;
    vd_ctl_actuators out;
    if (skip_signals("fork and crash"))
        return;
    if (vd_ctl_lib_open(plugin_path("faults"), &lib, &err) != VD_OK) {
        CHECK_MSG(0, "%s", err.msg);
        return;
    }
    void *s = faults_new(&lib, 0, 0, &err, &st);
    CHECK(one_step(&lib, s, 0.0, 1e-3, &out, &err) == VD_OK); /* guard installed */
    fflush(stdout);
    for (int how = 0; how < 2; how++) {
        pid_t pid = fork();
        if (pid == 0) {
            static int *volatile nowhere = NULL;
            if (how == 0)
                *nowhere = 1;
            else
                raise(SIGFPE);
            _exit(0); /* reached only when the signal was swallowed */
        }
        int ws = 0;
        waitpid(pid, &ws, 0);
        CHECK_MSG(!(WIFEXITED(ws) && WEXITSTATUS(ws) == 0), "how %d: the fault was swallowed",
                  how);
        if (WIFSIGNALED(ws))
            CHECK(WTERMSIG(ws) == (how == 0 ? SIGSEGV : SIGFPE));
    }
    vd_ctl_guarded_fini(lib.def, s, "faults", &err);
    vd_ctl_lib_close(&lib);
}

static double wall_now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* the guard's cost per call, reported (not judged): a well-behaved
 * plug-in's step called directly, guarded, and guarded with a budget */
TEST(plugin_guard_cost)
{
    vd_ctl_lib lib;
    vd_error err;
    vd_status st;
    if (vd_ctl_lib_open(plugin_path("faults"), &lib, &err) != VD_OK) {
        CHECK_MSG(0, "%s", err.msg);
        return;
    }
    void *s = faults_new(&lib, 0, 0, &err, &st);
    vd_ctl_sensors in;
    vd_ctl_actuators out;
    memset(&in, 0, sizeof in);
    memset(&out, 0, sizeof out);
    char msg[256];
    int n = getenv("VDTEST_VALGRIND") ? 1000 : 100000;
    double t0 = wall_now();
    for (int k = 0; k < n; k++)
        lib.def->step(s, &in, &out, msg, sizeof msg);
    double t1 = wall_now();
    for (int k = 0; k < n; k++)
        st = vd_ctl_guarded_step(lib.def, s, &in, &out, 0.0, "faults", &err);
    double t2 = wall_now();
    for (int k = 0; k < n && st == VD_OK; k++)
        st = vd_ctl_guarded_step(lib.def, s, &in, &out, 0.1, "faults", &err);
    double t3 = wall_now();
    CHECK(st == VD_OK);
    vd_test_report("plug-in step: direct %.0f ns, guarded %.0f ns, guarded with a budget %.0f ns",
                   (t1 - t0) / n * 1e9, (t2 - t1) / n * 1e9, (t3 - t2) / n * 1e9);
    vd_ctl_guarded_fini(lib.def, s, "faults", &err);
    vd_ctl_lib_close(&lib);
}

/* the number of entries of directory dir besides . and .. */
static int dir_entries(const char *dir)
{
    DIR *d = opendir(dir);
    if (!d)
        return -1;
    int n = 0;
    for (struct dirent *e; (e = readdir(d));)
        n += strcmp(e->d_name, ".") != 0 && strcmp(e->d_name, "..") != 0;
    closedir(d);
    return n;
}

/* a whole run (scenarios/step-steer-80.yaml, the sedan) with plug-in name
 * (params: its values, NULL for none) as the car's one controller, traced
 * into an empty directory: the run must stop with VD_ERR_CONTROLLER and
 * want, and leave the directory empty (the trace's temporary file removed
 * by the run's ordinary error path, after the guard's siglongjmp) */
static void expect_run_fault(const char *name, const double *param, int np, double budget,
                             const char *want, const char *want2)
{
    static vd_scenario sc;
    static vd_vehicle_params p;
    static vd_errlist errs;
    char path[4096], dir[4096], trace[4200];
    snprintf(path, sizeof path, "%s/scenarios/step-steer-80.yaml", vd_test_srcdir());
    if (vd_config_load(path, NULL, 0, &sc, &p, &errs) != VD_OK) {
        CHECK_MSG(0, "%s does not load", path);
        return;
    }
    vd_ctl_spec *c = &p.controllers.c[0];
    memset(c, 0, sizeof *c);
    snprintf(c->name, sizeof c->name, "%s", name);
    snprintf(c->library, sizeof c->library, "%s", plugin_path(name));
    c->period = 0.01;
    c->budget = budget;
    c->n_param = np;
    for (int k = 0; k < np; k++)
        c->param[k] = param[k];
    p.controllers.given = 1;
    p.controllers.n = 1;
    snprintf(dir, sizeof dir, "%s/%s", vd_test_tmpdir(), name);
    mkdir(dir, 0777);
    snprintf(trace, sizeof trace, "%s/trace.csv", dir);
    vd_run_options opt = {.trace_path = trace, .format = VD_FMT_CSV};
    static vd_result res;
    vd_error err;
    memset(&err, 0, sizeof err);
    vd_status st = vd_run(&sc, &p, &opt, &res, &err);
    CHECK_MSG(st == VD_ERR_CONTROLLER, "%s: status %d (%s)", name, (int)st, err.msg);
    CHECK_MSG(strcmp(err.msg, want) == 0 || (want2 && strcmp(err.msg, want2) == 0),
              "%s: '%s', want '%s'", name, err.msg, want);
    CHECK_MSG(dir_entries(dir) == 0, "%s: %d files left in %s", name, dir_entries(dir), dir);
}

TEST(plugin_run_faults)
{
    if (!skip_signals("crash in a run"))
        expect_run_fault("crash", NULL, 0, 0, "controller crash: t=0.5000 s: crashed (SIGSEGV)",
                         NULL);
    expect_run_fault("nan", NULL, 0, 0,
                     "controller nan: t=0.3000 s: wheel_pressure[FR] = nan (allowed 0 .. 1.5e+07 "
                     "Pa)",
                     NULL);
    /* the stop timer fires at 10 budgets of CPU time; on a loaded machine
     * its signal may arrive only as the call returns, and the guard then
     * reports that the call used more than the stop time: either way the
     * overrun stops the run */
    expect_run_fault("spin", NULL, 0, 1e-3,
                     "controller spin: t=0.0000 s: call stopped after 10000 us of CPU time, "
                     "budget 1000 us",
                     "controller spin: t=0.0000 s: call took more than 10000 us of CPU time (its "
                     "stop), budget 1000 us");
    const double f3[2] = {3, 1.0};
    expect_run_fault("faults", f3, 2, 0,
                     "controller faults: t=1.0000 s: yaw-rate sensor implausible", NULL);
}
