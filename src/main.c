/* vdtest — entry point: one table of subcommands, dispatch, global help and
 * --version. Each subcommand lives in src/cli/ and parses its own options. */
#include <errno.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include "cli/cli.h"
#include "vdtest/road.h"
#include "vdtest/version.h"

static const struct command {
    const char *name;
    int (*fn)(int argc, char **argv);
    const char *summary;
} commands[] = {
    {"run", vd_cmd_run, "run a scenario: trace + summary.json + verdict"},
    {"validate", vd_cmd_validate, "check vehicle and scenario files without running"},
    {"show", vd_cmd_show, "print the effective parameters of a file, with units and sources"},
    {"signals", vd_cmd_signals, "list the signals a trace carries, with units"},
    {"bench", vd_cmd_bench, "measure the real-time factor of the full model"},
    {"compare", vd_cmd_compare, "compare a result with a golden reference within tolerances"},
    {"check", vd_cmd_check, "run scenarios and compare them with their goldens (CI)"},
    {"golden", vd_cmd_golden, "run scenarios and store their results as the goldens"},
    {"sweep", vd_cmd_sweep, "run a scenario over a grid of parameter values (results.csv)"},
    {"merge", vd_cmd_merge, "join the shards of a sweep into one results.csv"},
    {"plot", vd_cmd_plot, "draw a run or a sweep with gnuplot (PNG, SVG)"},
    {"tire", vd_cmd_tire,
     "print a tire's steady-state characteristic (.tir or vehicle file) as CSV"},
    {"road", vd_cmd_road,
     "sample a road (.xodr or a scenario's) as CSV: stations, pose, height, width"},
    {"report", vd_cmd_report, "one HTML page of check runs, sweeps and runs (verdicts, plots)"},
};
#define N_COMMANDS (sizeof commands / sizeof commands[0])

static void usage(FILE *f)
{
    fputs("usage: vdtest COMMAND [OPTIONS] [ARGS]\n"
          "       vdtest --help | --version | help COMMAND\n"
          "       vdtest help maneuvers [TYPE] | help controllers | help keys\n"
          "\n"
          "Virtual test drives of a full-car vehicle-dynamics model: reads a vehicle\n"
          "and a scenario (YAML), writes a trace and a summary with a verdict.\n"
          "\n"
          "Commands:\n",
          f);
    for (size_t i = 0; i < N_COMMANDS; i++)
        fprintf(f, "  %-10s %s\n", commands[i].name, commands[i].summary);
    fputs("\n"
          "Exit codes: 0 pass, 1 verdict fail, 2 bad input or usage or an unusable\n"
          "            output directory, 3 internal error, a failed write (disk full)\n"
          "            or the simulation diverged.\n"
          "Run 'vdtest COMMAND --help' for a command's options, 'vdtest help maneuvers'\n"
          "for the maneuver types and their keys, 'vdtest help keys' for every key.\n",
          f);
}

static const struct command *find(const char *name)
{
    for (size_t i = 0; i < N_COMMANDS; i++)
        if (strcmp(commands[i].name, name) == 0)
            return &commands[i];
    return NULL;
}

int main(int argc, char **argv)
{
    /* Over a file size limit (RLIMIT_FSIZE, `ulimit -f`) the kernel sends
     * SIGXFSZ, whose default action kills the process with a core dump and
     * leaves its temporary files behind. Ignored, the write fails with EFBIG
     * and the error path runs: the temporary is removed, the path reported,
     * exit 3. Inherited by the sweep's workers and by the runs of check and
     * golden. */
    signal(SIGXFSZ, SIG_IGN);
    if (argc < 2) {
        usage(stderr);
        return VD_EXIT_USAGE;
    }
    const char *a = argv[1];
    if (strcmp(a, "--help") == 0 || strcmp(a, "-h") == 0 ||
        (strcmp(a, "help") == 0 && argc == 2)) {
        usage(stdout);
        return VD_EXIT_PASS;
    }
    if (strcmp(a, "--version") == 0) {
        printf("vdtest %s (git %s, %s)\n", vd_version(), vd_git_hash(), vd_build_compiler());
        return VD_EXIT_PASS;
    }
    if (strcmp(a, "help") == 0) {
        int rc = vd_help_topic(argc - 2, argv + 2);
        if (rc >= 0)
            return rc;
        const struct command *c = find(argv[2]);
        if (!c || argc > 3) {
            if (c)
                fprintf(stderr, "vdtest help: one command at a time\n");
            else
                fprintf(stderr, "vdtest help: unknown command '%s'\n", argv[2]);
            usage(stderr);
            return VD_EXIT_USAGE;
        }
        char help[] = "--help";
        char *hv[] = {argv[2], help, NULL};
        return c->fn(2, hv);
    }
    const struct command *c = find(a);
    if (!c) {
        fprintf(stderr, "vdtest: unknown %s '%s'\n", a[0] == '-' ? "option" : "command", a);
        usage(stderr);
        return VD_EXIT_USAGE;
    }
    int rc = c->fn(argc - 1, argv + 1);
    vd_odr_release_all(); /* the OpenDRIVE roads the scenarios loaded */
    /* what went to stdout (reports, lists of files) must have arrived */
    int bad = ferror(stdout), e = 0;
    if (fflush(stdout) != 0) {
        bad = 1;
        e = errno;
    }
    if (bad) {
        fprintf(stderr, "vdtest %s: cannot write the standard output%s%s\n", a, e ? ": " : "",
                e ? strerror(e) : "");
        if (rc == VD_EXIT_PASS || rc == VD_EXIT_FAIL)
            rc = VD_EXIT_INTERNAL;
    }
    return rc;
}
