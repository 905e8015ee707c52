/* vdtest — summary.json: what one run of a scenario gave (verdict, reason,
 * KPIs, cones hit, the vehicle's footprint, times), how it ran (step,
 * trace rate and format, overrides) and from what (the input files with
 * their SHA-256, the vdtest build). One writer for `vdtest run`'s
 * DIR/summary.json and the sweep's per-point files, so both say the same
 * in the same bytes. */
#ifndef VDTEST_SUMMARY_H
#define VDTEST_SUMMARY_H

#include "vdtest/io.h"
#include "vdtest/scenario.h"
#include "vdtest/sim.h"
#include "vdtest/status.h"
#include "vdtest/vehicle.h"

/* The version of summary.json's layout, its first key. 2: failures (every
 * failure, the first cause first) and criteria (each criterion's limits,
 * value, unit and pass) after the reason; the effective parameters. */
#define VD_SUMMARY_SCHEMA 2

/* One effective parameter of a run: what the loader bound after the files,
 * their base: files and the --set overrides (vd_config_load_params). */
typedef struct vd_param {
    char *path;       /* as --set addresses it: "vehicle.mass", "road.centerline[2].length" */
    char *value;      /* in SI: "1450", "[0.1, 0.2, 0]", "tmeasy", "true" */
    char *unit;       /* the SI unit ("kg"; a table's "s -> rad"; "" for none) */
    char *source;     /* "vehicles/sedan.yaml:12:7", "--set vehicle.mass=1500" or "default" */
    char *as_written; /* the scalar as the file or --set wrote it ("55 km/h"), or NULL */
    int number;       /* value is one number (summary.json writes it as a number) */
} vd_param;

typedef struct vd_param_list {
    vd_param *v;
    int n, cap;
    int oom; /* an allocation failed: the list is incomplete */
    /* n_only > 0: list only the paths these --set path patterns name ('*'
     * one component; a sweep's axes): the loads that fill it skip the rest */
    const char *const *only;
    int n_only;
} vd_param_list;

/* Append a copy of the strings (as_written may be NULL); sets l->oom on
 * failure. */
void vd_param_add(vd_param_list *l, const char *path, const char *value, const char *unit,
                  const char *source, const char *as_written, int number);
void vd_param_list_free(vd_param_list *l);
/* Replace the value and source of path (as a command-line option changed
 * it); nothing when l has no such path. */
void vd_param_set(vd_param_list *l, const char *path, const char *value, const char *source);

typedef struct vd_summary {
    /* The run. sc, veh and res are all NULL when the inputs did not load (a
     * sweep point whose values make no valid scenario): then the names are
     * empty, there are no KPIs, footprint, step, rate or format, and the
     * times are 0. */
    const vd_scenario *sc;
    const vd_vehicle_params *veh;
    const vd_result *res;
    const char *verdict; /* "pass", "fail" or "error" */
    const char *reason;
    /* the effective integration step [s], trace rate [Hz] and format */
    double dt, output_rate;
    vd_format format;
    const char *trace;            /* the trace's name relative to the summary; NULL: none */
    const char *const *overrides; /* "PATH=VALUE", as given */
    int n_overrides;
    /* provenance: the input files (the build's is vdtest/version.h's) */
    const char *scenario_path, *scenario_sha256;
    const char *vehicle_path, *vehicle_sha256;
    /* the effective parameters ("parameters": {PATH: {value, unit, source}});
     * NULL: not written (a sweep's point files: the sweep's results carry
     * the axes) */
    const vd_param_list *params;
    /* real time and UDP (sim.h): "realtime", "udp_out", "udp_in"; NULL: none */
    const vd_live *live;
} vd_summary;

/* The summary's keys into j's open object (a sweep's point file adds its
 * own keys around them). */
void vd_summary_keys(vd_json *j, const vd_summary *s);

/* "parameters": {PATH: {"value", "unit", "source"}} into j's open object
 * (a value that is one number as a JSON number). */
void vd_summary_params(vd_json *j, const vd_param_list *pl);

/* The summary as a JSON object written atomically to path. */
vd_status vd_summary_write(const char *path, const vd_summary *s, vd_error *err);

#endif
