/* vdtest — the trace writer's fast entry to vd_fmt_fixed (io.h). */
#ifndef VDTEST_IO_FMT_H
#define VDTEST_IO_FMT_H

/* vd_fmt_fixed(buf, v, decimals) for sv = v * 10^decimals (the same
 * double product vd_fmt_fixed forms) when |sv| < 2^53 and 0 <= decimals
 * <= 9: there vd_fmt_fixed's checks all pass (a non-finite v fails the
 * bound) and it writes exactly this. The trace writer keeps 10^decimals
 * per column and makes the one test itself. */
int vd_fmt_fixed_scaled(char *buf, double sv, int decimals);

/* 2^53: below it vd_fmt_fixed keeps all the decimals asked for */
#define VD_FMT_SCALED_MAX 9007199254740992.0

#endif
