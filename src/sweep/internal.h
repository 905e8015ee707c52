/* vdtest — sweeps: what grid.c shares with osc.c (private to src/sweep). */
#ifndef VDTEST_SWEEP_INTERNAL_H
#define VDTEST_SWEEP_INTERNAL_H

#include <stddef.h>

#include "vdtest/sweep.h"

/* A number with an optional unit: "0.55", "45 km/h", "1e-3", "-2.5deg". */
typedef struct sweep_rnum {
    double v;
    int decimals;  /* digits after the point minus the exponent (0..17) */
    char unit[48]; /* the suffix as written, "" without one */
    int space;     /* a blank between the number and the unit */
} sweep_rnum;

/* 0, or -1 when s does not start with a finite number (or the unit is too
 * long). */
int sweep_scan_number(const char *s, sweep_rnum *r);

/* How many values from + i*step (i = 0, 1, ...) are not beyond to
 * (inclusive; 1e-9 of a step absorbs the rounding of (to - from)/step):
 * the one rule of a sweep file's {from, to, step} and of an OpenSCENARIO
 * DistributionRange. k = (to - from)/step must be >= 0 and finite. */
long long sweep_step_count(double k);

/* The text of v rounded to decimals places (vd_sweep_format_number; -1: 15
 * significant digits) followed by the unit (after a blank when space);
 * its length, or -1 when it cannot be printed. */
int sweep_value_text(char *buf, size_t n, double v, int decimals, const char *unit, int space);
/* sweep_value_text of from + i*inc. */
int sweep_step_text(char *buf, size_t n, double from, double inc, long long i, int decimals,
                    const char *unit, int space);
/* Value i of a range axis (range on) or of a list's values, a range's
 * printed into buf (VD_SWEEP_VALUE_MAX bytes; "" when it cannot be). */
const char *sweep_value_at(const vd_sweep_range *r, char *const *values, long long i, char *buf);

#endif
