/* vdtest — version and build information (recorded in every summary). */
#ifndef VDTEST_VERSION_H
#define VDTEST_VERSION_H

#define VDTEST_VERSION "0.1.0"

const char *vd_version(void);        /* "0.1.0" */
const char *vd_git_hash(void);       /* short hash of the build's commit, or "unknown" */
const char *vd_build_compiler(void); /* e.g. "gcc 12.2.0" */
const char *vd_build_flags(void);    /* CFLAGS the binary was built with */

#endif
