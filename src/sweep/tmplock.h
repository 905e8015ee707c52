/* vdtest — sweeps: temporaries held by a lock while they are written
 * (tmplock.c; private to src/sweep). */
#ifndef VD_SWEEP_TMPLOCK_H
#define VD_SWEEP_TMPLOCK_H

#include <stddef.h>
#include <sys/types.h>

#include "vdtest/status.h"

/* A worker's hold on the temporary "PATH.tmp.PID" that src/io writes for
 * PATH (the atomic writes, the trace writer). */
typedef struct vd_tmp_lock {
    int fd; /* -1: nothing held */
    dev_t dev;
    ino_t ino;
    long long size; /* its size when locked (0: nothing to truncate); -1 unknown */
    char path[4400];
} vd_tmp_lock;

/* Create PATH.tmp.PID and lock it before src/io writes it (io opens the same
 * name with O_TRUNC: the same file, under this lock until release). Best
 * effort: when it cannot be made or locked, io's own open reports the
 * problem as before. */
void vd_tmp_hold(vd_tmp_lock *h, const char *path);

/* After io's write: remove the temporary if it is still there (io renamed it
 * onto PATH on success and removed it on failure; a write that never came
 * leaves it empty), then drop the lock. */
void vd_tmp_release(vd_tmp_lock *h);

/* PATH written whole through its locked temporary (vd_tmp_hold) and
 * renamed onto PATH, without fsync: a point file. A process that dies
 * leaves PATH whole or absent; the data reach the disk by the sweep's
 * vd_sweep_sync_dir before its table is written (a machine that crashes
 * first may leave a file cut or empty, which --resume runs again). */
vd_status vd_tmp_write_unsynced(const char *path, const void *data, size_t n, vd_error *err);

/* vd_sweep_clean_tmp without waiting: the dead writers' temporaries only
 * (the end of a sweep, after its own workers are reaped). */
void vd_sweep_clean_tmp_now(const char *dir);

#endif
