/* vdtest — sweeps: which temporaries in a sweep directory are still being
 * written, decided by a lock, and the removal of the others.
 *
 * A worker writes its files through src/io as "PATH.tmp.PID", renamed onto
 * PATH when complete. Before io does, the worker creates that name itself
 * and takes a write lock on it (vd_tmp_hold); io opens the same file,
 * writes, renames it, and only then does the worker drop the lock
 * (vd_tmp_release). A temporary whose lock can be taken therefore has no
 * live writer, wherever and whenever it was written: the kernel drops a
 * process's locks when it dies (SIGKILL included, before it is a zombie),
 * a process that reuses the PID holds none, and on NFS the server's lock
 * manager keeps a lock only for a live client (a dead host's lease
 * expires). The PID in the name, which zombies, PID reuse and other hosts
 * all fooled (kill(pid, 0)), is looked at only where locks do not work.
 *
 * The lock: an open-file-description lock (fcntl F_OFD_SETLK, Linux 3.15+).
 * Like flock it belongs to the open file, not the process, so it survives
 * io opening and closing its own descriptor of the same temporary in the
 * worker (a classic POSIX F_SETLK lock is dropped at the first close of any
 * descriptor of the file by its process: exactly what io does); like POSIX
 * locks, and unlike flock on many systems, it is a byte-range lock that
 * NFS clients send to the server (NLM, NFSv4), so it holds across hosts.
 * flock is the fallback where OFD locks do not exist (Linux's NFS client
 * emulates it with a whole-file byte-range lock; elsewhere flock on NFS may
 * be local to one host — hence not the first choice).
 *
 * The cleaner (vd_sweep_clean_tmp) runs in the master, which holds DIR's
 * lock: no other sweep's master is alive, so a temporary of the master's
 * own files (results.csv, manifest.json) of another PID is dead, and a live
 * worker's temporary can only be one of a killed master's workers, which
 * die with it (PR_SET_PDEATHSIG) or end with their point: the cleaner waits
 * for those a few seconds, then leaves them, saying so. */
#define _GNU_SOURCE /* F_OFD_SETLK */
#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "vdtest/io.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"

#include "tmplock.h"

/* how long the cleaner waits for a live writer's temporary [s] */
#define TMP_WAIT_S 5.0

/* A whole-file lock of type F_RDLCK or F_WRLCK on fd, waiting or not. 0, or
 * -1 with errno: EAGAIN/EACCES/EWOULDBLOCK held by another, else no locks
 * here (ENOLCK, ...). */
static int lock_file(int fd, short type, int wait)
{
#ifdef F_OFD_SETLK
    struct flock fl;
    memset(&fl, 0, sizeof fl); /* l_pid must be 0 for OFD locks */
    fl.l_type = type;
    fl.l_whence = SEEK_SET;
    int r;
    while ((r = fcntl(fd, wait ? F_OFD_SETLKW : F_OFD_SETLK, &fl)) != 0 && errno == EINTR) {
    }
    if (r == 0 || errno != EINVAL)
        return r;
        /* EINVAL: a kernel without OFD locks */
#endif
    int op = (type == F_WRLCK ? LOCK_EX : LOCK_SH) | (wait ? 0 : LOCK_NB);
    int r2;
    while ((r2 = flock(fd, op)) != 0 && errno == EINTR) {
    }
    return r2;
}

static int held_by_another(int e)
{
    return e == EAGAIN || e == EACCES || e == EWOULDBLOCK;
}

/* fd is the file at path (its status into *a) */
static int same_file(int fd, const char *path, struct stat *a)
{
    struct stat b;
    return fstat(fd, a) == 0 && lstat(path, &b) == 0 && a->st_dev == b.st_dev &&
           a->st_ino == b.st_ino;
}

/* ---- the writer ---------------------------------------------------------------- */

void vd_tmp_hold(vd_tmp_lock *h, const char *path)
{
    h->fd = -1;
    int k = snprintf(h->path, sizeof h->path, "%s.tmp.%ld", path, (long)getpid());
    if (k < 0 || (size_t)k >= sizeof h->path)
        return;
    /* the name may have been removed by a cleaner between the open and the
     * lock (it took the lock of a file nobody held yet): make it again */
    for (int tries = 0; tries < 3; tries++) {
        int fd = open(h->path, O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0666);
        if (fd < 0)
            return;
        int locked = lock_file(fd, F_WRLCK, 1) == 0;
        struct stat sb;
        if (locked ? same_file(fd, h->path, &sb) : fstat(fd, &sb) == 0) {
            /* unlocked only where there are no locks: io writes it as before */
            h->fd = fd;
            h->dev = sb.st_dev;
            h->ino = sb.st_ino;
            h->size = locked ? (long long)sb.st_size : -1; /* unlocked: unknown */
            return;
        }
        close(fd);
        if (!locked)
            return; /* unlocked and no status: io's own write */
    }
}

void vd_tmp_release(vd_tmp_lock *h)
{
    if (h->fd < 0)
        return;
    struct stat sb;
    if (lstat(h->path, &sb) == 0 && sb.st_dev == h->dev && sb.st_ino == h->ino)
        unlink(h->path);
    close(h->fd);
    h->fd = -1;
}

vd_status vd_tmp_write_unsynced(const char *path, const void *data, size_t n, vd_error *err)
{
    vd_tmp_lock h;
    vd_tmp_hold(&h, path);
    if (h.fd < 0) /* no temporary of our own: io's atomic write, as before */
        return vd_write_file_atomic(path, data, n, err);
    const char *what = "write";
    int e = 0;
    if ((h.size != 0 && ftruncate(h.fd, 0) != 0) || vd_write_all(h.fd, data, n) != 0)
        e = errno;
    else if ((what = "rename", rename(h.path, path) != 0))
        e = errno;
    vd_tmp_release(&h); /* removes the temporary when it was not renamed */
    if (e)
        return vd_error_set(err, vd_create_status(e), path, 0, 0, "%s of %s failed: %s", what,
                            h.path, strerror(e));
    return VD_OK;
}

vd_status vd_sweep_sync_dir(const char *dir, vd_error *err)
{
    int fd = open(dir, O_RDONLY | O_DIRECTORY | O_CLOEXEC);
    if (fd < 0)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "cannot open: %s", strerror(errno));
#ifdef __linux__
    int r = syncfs(fd);
#else
    sync();
    int r = 0;
#endif
    int e = errno;
    close(fd);
    if (r != 0)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "syncfs failed: %s", strerror(e));
    return VD_OK;
}

/* ---- the cleaner --------------------------------------------------------------- */

/* Where locks do not work: is the PID after ".tmp." in name running? */
static int pid_alive(const char *name)
{
    const char *t = strstr(name, ".tmp.");
    long pid = t ? strtol(t + 5, NULL, 10) : 0;
    if (pid <= 0)
        return 0;
    return kill((pid_t)pid, 0) == 0 || errno == EPERM;
}

/* 1 when the temporary path has a live writer (left alone); 0 when it had
 * none and is removed (or was gone already). */
static int reap_tmp(const char *path, const char *name)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC | O_NOFOLLOW | O_NONBLOCK);
    if (fd < 0) {
        if (errno == ENOENT)
            return 0;
        if (pid_alive(name))
            return 1;
        unlink(path);
        return 0;
    }
    if (lock_file(fd, F_RDLCK, 0) != 0) {
        int e = errno;
        close(fd);
        if (held_by_another(e) || pid_alive(name))
            return 1;
        unlink(path);
        return 0;
    }
    /* locked by us now: nobody writes it; remove it if the name is still it */
    struct stat sb;
    if (same_file(fd, path, &sb))
        unlink(path);
    close(fd);
    return 0;
}

/* The temporaries among DIR's entries: every "*.tmp.*" (points/ and its
 * point directories), or (master) only those of the master's own files
 * that another process wrote. Returns how many have a live writer; with
 * report, says which on stderr. */
static long scan_dir(const char *dir, int master, int report)
{
    DIR *d = opendir(dir);
    if (!d)
        return 0;
    long live = 0;
    char own[32];
    snprintf(own, sizeof own, ".tmp.%ld", (long)getpid());
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        const char *t = strstr(e->d_name, ".tmp.");
        char p[4400];
        int k = snprintf(p, sizeof p, "%s/%s", dir, e->d_name);
        if (k < 0 || (size_t)k >= sizeof p)
            continue;
        if (master) {
            if (t && strcmp(t, own) != 0 &&
                (strncmp(e->d_name, "results.csv.tmp.", 16) == 0 ||
                 strncmp(e->d_name, "manifest.json.tmp.", 18) == 0))
                live += reap_tmp(p, e->d_name);
            continue;
        }
        if (t) {
            if (reap_tmp(p, e->d_name)) {
                live++;
                if (report)
                    fprintf(stderr,
                            "vdtest sweep: %s: still locked by a live writer (a worker of "
                            "another vdtest sweep, on this host or another): left in place\n",
                            p);
            }
        } else if (strlen(e->d_name) == 6 && strspn(e->d_name, "0123456789") == 6) {
            live += scan_dir(p, 0, report); /* a point directory (--traces) */
        }
    }
    closedir(d);
    return live;
}

static long scan(const char *dir, int report)
{
    char pdir[4200];
    int k = snprintf(pdir, sizeof pdir, "%s/points", dir);
    long live = scan_dir(dir, 1, report);
    if (k > 0 && (size_t)k < sizeof pdir)
        live += scan_dir(pdir, 0, report);
    return live;
}

void vd_sweep_clean_tmp(const char *dir)
{
    double t0 = vd_mono_now();
    while (scan(dir, 0) > 0) {
        if (vd_mono_now() - t0 > TMP_WAIT_S) {
            scan(dir, 1);
            return;
        }
        struct timespec ts = {0, 20 * 1000 * 1000};
        nanosleep(&ts, NULL);
    }
}

void vd_sweep_clean_tmp_now(const char *dir)
{
    scan(dir, 0);
}
