/* vdtest — sweeps: worker processes.
 *
 * The master forks N workers once; each runs points in-process (no exec per
 * point: the per-point cost is loading the YAML and writing one JSON file).
 * The master hands out ids one at a time, lowest first, over a pipe per
 * worker, and reads a fixed-size reply (smaller than PIPE_BUF, so written
 * atomically) from another pipe per worker. Which worker runs which point
 * does not change any result: each point computes alone.
 *
 * A worker that dies (a crash in a point) loses that point only: the master
 * notes it, starts another worker and goes on. SIGINT/SIGTERM: the master
 * stops handing out ids, kills the workers, removes their unfinished
 * temporary files and returns with stats->signal set. Workers die with the
 * master (PR_SET_PDEATHSIG on Linux; elsewhere at the next id they read). */
#include <errno.h>
#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <time.h>
#include <unistd.h>
#ifdef __linux__
#include <sys/prctl.h>
#endif

#include "vdtest/control.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"

#include "tmplock.h"

#define MAX_RESPAWNS 16
/* A worker's exit status after a point in which a plug-in crashed: its
 * memory is not to be trusted, so it stops after replying; the master
 * replaces it without counting that against MAX_RESPAWNS. */
#define W_RETIRED 4

/* R_WRITE_FAILED: no result because a file could not be written (disk
 * full, file size limit, the directory gone): every later point would fail
 * the same way, so the master starts no more */
enum { R_RESULT = 0, R_SKIPPED = 1, R_FAILED = 2, R_WRITE_FAILED = 3 };

typedef struct reply {
    long long id;
    int code;     /* R_* */
    int verdict;  /* 0 pass, 1 fail, 2 error */
    double cpu_s; /* the point's simulation CPU time */
    int retiring; /* the worker exits after this reply (W_RETIRED): hand it nothing */
    char msg[228];
} reply;

typedef struct worker {
    pid_t pid;
    int to_fd, from_fd; /* master's ends; -1 when closed */
    long long cur;      /* id being run, -1 idle */
    size_t got;         /* bytes of the reply read so far */
    reply r;
} worker;

static volatile sig_atomic_t got_signal;
static int sig_pipe[2] = {-1, -1};

static void on_signal(int s)
{
    int e = errno;
    if (!got_signal)
        got_signal = s;
    if (sig_pipe[1] >= 0) {
        char c = 'x';
        if (write(sig_pipe[1], &c, 1) < 0) {
            /* the pipe is full: a wake-up is pending anyway */
        }
    }
    errno = e;
}

/* 1 read all, 0 end of file, -1 error */
static int read_full(int fd, void *buf, size_t n)
{
    char *p = buf;
    size_t got = 0;
    while (got < n) {
        ssize_t r = read(fd, p + got, n - got);
        if (r < 0) {
            if (errno == EINTR)
                continue;
            return -1;
        }
        if (r == 0)
            return got == 0 ? 0 : -1;
        got += (size_t)r;
    }
    return 1;
}

/* ---- the worker ------------------------------------------------------------------ */

__attribute__((noreturn)) static void worker_main(const vd_sweep_exec *x, int in_fd, int out_fd,
                                                  pid_t master)
{
    signal(SIGINT, SIG_DFL);
    signal(SIGTERM, SIG_DFL);
    signal(SIGPIPE, SIG_DFL);
#ifdef __linux__
    prctl(PR_SET_PDEATHSIG, SIGKILL);
#endif
    if (getppid() != master)
        _exit(0);
    vd_sweep_runner r = *x->runner;
    if (vd_sweep_runner_init(&r) != VD_OK)
        _exit(3);
    long long id;
    while (read_full(in_fd, &id, sizeof id) == 1) {
        reply rep;
        memset(&rep, 0, sizeof rep);
        rep.id = id;
        if (x->resume && vd_sweep_point_done(x->m, r.dir, id, r.traces)) {
            rep.code = R_SKIPPED;
        } else {
            vd_error err;
            memset(&err, 0, sizeof err);
            int verdict = 2;
            vd_status st = vd_sweep_run_point(&r, id, &verdict, &err);
            if (st == VD_OK) {
                rep.code = R_RESULT;
                rep.verdict = verdict;
                rep.cpu_s = r.res->cpu_time_s;
            } else {
                char line[2048];
                vd_error_format(&err, line, sizeof line);
                rep.code = st == VD_ERR_IO || st == VD_ERR_OUTPUT ? R_WRITE_FAILED : R_FAILED;
                snprintf(rep.msg, sizeof rep.msg, "%.200s", line);
            }
        }
        rep.retiring = vd_ctl_process_poisoned(); /* a plug-in crashed in this point */
        if (vd_write_all(out_fd, &rep, sizeof rep) != 0)
            break;
        if (rep.retiring) {
            vd_sweep_runner_free(&r);
            _exit(W_RETIRED); /* a fresh worker for the next one */
        }
    }
    vd_sweep_runner_free(&r);
    _exit(0);
}

/* ---- the master ---------------------------------------------------------------------- */

static int start_worker(const vd_sweep_exec *x, worker *w, const worker *all, int n_all)
{
    int to[2], from[2];
    if (pipe(to) != 0)
        return -1;
    if (pipe(from) != 0) {
        close(to[0]);
        close(to[1]);
        return -1;
    }
    fflush(stdout);
    fflush(stderr);
    pid_t master = getpid();
    pid_t pid = fork();
    if (pid < 0) {
        close(to[0]);
        close(to[1]);
        close(from[0]);
        close(from[1]);
        return -1;
    }
    if (pid == 0) {
        /* only this worker's ends stay open: the others' pipes must see
         * their end of file when the master closes them */
        for (int i = 0; i < n_all; i++) {
            if (all[i].to_fd >= 0)
                close(all[i].to_fd);
            if (all[i].from_fd >= 0)
                close(all[i].from_fd);
        }
        close(to[1]);
        close(from[0]);
        close(sig_pipe[0]);
        close(sig_pipe[1]);
        sig_pipe[0] = sig_pipe[1] = -1;
        if (x->lock_fd >= 0)
            close(x->lock_fd); /* a worker outliving the master must not hold DIR */
        worker_main(x, to[0], from[1], master);
    }
    close(to[0]);
    close(from[1]);
    fcntl(to[1], F_SETFD, FD_CLOEXEC);
    fcntl(from[0], F_SETFD, FD_CLOEXEC);
    w->pid = pid;
    w->to_fd = to[1];
    w->from_fd = from[0];
    w->cur = -1;
    w->got = 0;
    return 0;
}

static void close_fd(int *fd)
{
    if (*fd >= 0)
        close(*fd);
    *fd = -1;
}

/* The temporary files a killed worker may have left for point id. */
static void remove_tmp(const char *dir, long long id, pid_t pid)
{
    static const char *const names[] = {"summary.json", "trace.csv.gz", "trace.csv",
                                        "course.csv"};
    char p[4200];
    int k = snprintf(p, sizeof p, "%s/points/%06lld.json.tmp.%ld", dir, id, (long)pid);
    if (k > 0 && (size_t)k < sizeof p)
        unlink(p);
    for (size_t i = 0; i < sizeof names / sizeof names[0]; i++) {
        k = snprintf(p, sizeof p, "%s/points/%06lld/%s.tmp.%ld", dir, id, names[i], (long)pid);
        if (k > 0 && (size_t)k < sizeof p)
            unlink(p);
    }
}

static void describe_exit(int status, char *buf, size_t n)
{
    if (WIFSIGNALED(status))
        snprintf(buf, n, "the worker was killed by signal %d (%s)", WTERMSIG(status),
                 strsignal(WTERMSIG(status)));
    else
        snprintf(buf, n, "the worker exited with status %d",
                 WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

static void progress(const vd_sweep_exec *x, const vd_sweep_stats *s, double t0, int final)
{
    long long total = x->end - x->first;
    long long done = s->ran + s->skipped + s->lost;
    if (final) {
        fputs("\r\033[K", stderr);
        return;
    }
    char eta[32] = "--:--";
    double el = vd_mono_now() - t0;
    if (s->ran > 0 && done < total) {
        double rem = el / (double)s->ran * (double)(total - done);
        long r = (long)(rem + 0.5);
        if (r >= 3600)
            snprintf(eta, sizeof eta, "%ld:%02ld:%02ld", r / 3600, r / 60 % 60, r % 60);
        else
            snprintf(eta, sizeof eta, "%ld:%02ld", r / 60, r % 60);
    }
    enum { W = 30 };
    char bar[W + 1];
    int fill = total > 0 ? (int)((double)W * (double)done / (double)total) : W;
    for (int i = 0; i < W; i++)
        bar[i] = i < fill ? '#' : '-';
    bar[W] = '\0';
    fprintf(stderr, "\r[%s] %lld/%lld %3d%%  ETA %s  (%lld fail, %lld error)\033[K", bar, done,
            total, total > 0 ? (int)(100.0 * (double)done / (double)total) : 100, eta, s->fail,
            s->error);
    fflush(stderr);
}

/* waitpid that also keeps the largest peak RSS of the workers (wait4's
 * ru_maxrss, KiB on Linux): memory must stay flat in the grid size. */
static pid_t reap(pid_t pid, int *status, vd_sweep_stats *s)
{
    struct rusage ru;
    memset(&ru, 0, sizeof ru);
    pid_t p = wait4(pid, status, 0, &ru);
    if (p > 0 && ru.ru_maxrss > s->worker_maxrss_kib)
        s->worker_maxrss_kib = ru.ru_maxrss;
    return p;
}

/* The master's state while the points run. */
typedef struct pool {
    const vd_sweep_exec *x;
    vd_sweep_stats *s;
    worker *w;
    struct pollfd *pfd;
    int nw, alive, respawns;
    long long next; /* the next id to hand out */
    double t0;
    struct sigaction old_int, old_term, old_pipe;
} pool;

/* The workers' table, the signal pipe and the handlers (SIGINT and SIGTERM
 * stop the sweep, SIGPIPE is ignored). */
static vd_status pool_open(pool *pl, vd_error *err)
{
    const vd_sweep_exec *x = pl->x;
    pl->w = calloc((size_t)pl->nw, sizeof *pl->w);
    for (int i = 0; pl->w && i < pl->nw; i++)
        pl->w[i].to_fd = pl->w[i].from_fd = -1, pl->w[i].pid = -1, pl->w[i].cur = -1;
    pl->pfd = calloc((size_t)pl->nw + 1, sizeof *pl->pfd);
    if (!pl->w || !pl->pfd)
        return vd_error_set(err, VD_ERR_INTERNAL, x->runner->dir, 0, 0, "out of memory");
    got_signal = 0;
    if (pipe(sig_pipe) != 0)
        return vd_error_set(err, VD_ERR_INTERNAL, x->runner->dir, 0, 0, "pipe: %s",
                            strerror(errno));
    for (int i = 0; i < 2; i++) {
        fcntl(sig_pipe[i], F_SETFL, O_NONBLOCK);
        fcntl(sig_pipe[i], F_SETFD, FD_CLOEXEC);
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    sigaction(SIGINT, &sa, &pl->old_int);
    sigaction(SIGTERM, &sa, &pl->old_term);
    sa.sa_handler = SIG_IGN;
    sigaction(SIGPIPE, &sa, &pl->old_pipe);
    return VD_OK;
}

/* Every worker started and given its first id. */
static vd_status pool_start(pool *pl, vd_error *err)
{
    const vd_sweep_exec *x = pl->x;
    for (int i = 0; i < pl->nw; i++) {
        if (start_worker(x, &pl->w[i], pl->w, pl->nw) != 0)
            return vd_error_set(err, VD_ERR_INTERNAL, x->runner->dir, 0, 0,
                                "cannot start a worker: %s", strerror(errno));
        pl->alive++;
    }
    for (int i = 0; i < pl->nw; i++) {
        if (pl->next < x->end && vd_write_all(pl->w[i].to_fd, &pl->next, sizeof pl->next) == 0)
            pl->w[i].cur = pl->next++;
        else
            close_fd(&pl->w[i].to_fd);
    }
    return VD_OK;
}

/* A worker's reply into the counts. */
static void count_reply(vd_sweep_stats *s, const reply *rep)
{
    if (rep->code == R_SKIPPED) {
        s->skipped++;
    } else if (rep->code == R_RESULT) {
        s->ran++;
        s->cpu_s += rep->cpu_s;
        if (rep->verdict == 0)
            s->pass++;
        else if (rep->verdict == 1)
            s->fail++;
        else
            s->error++;
    } else {
        s->lost++;
        if (rep->code == R_WRITE_FAILED)
            s->write_failed = 1;
        if (s->first_lost < 0 || rep->id < s->first_lost) {
            s->first_lost = rep->id;
            snprintf(s->lost_reason, sizeof s->lost_reason, "%s", rep->msg);
        }
    }
}

/* The next id for worker k while there is one and the sweep goes on;
 * else its input is closed (it sees the end and exits). */
static void hand_next(pool *pl, worker *k)
{
    k->cur = -1;
    if (pl->next < pl->x->end && !got_signal && !pl->s->write_failed &&
        vd_write_all(k->to_fd, &pl->next, sizeof pl->next) == 0)
        k->cur = pl->next++;
    else
        close_fd(&k->to_fd);
}

/* Worker k is gone (end of file): its point, if any, is lost; another
 * takes its place while points remain (at most MAX_RESPAWNS). */
static void worker_gone(pool *pl, worker *k)
{
    const vd_sweep_exec *x = pl->x;
    vd_sweep_stats *s = pl->s;
    int status = 0;
    reap(k->pid, &status, s);
    close_fd(&k->from_fd);
    close_fd(&k->to_fd);
    pl->alive--;
    if (k->cur >= 0) {
        s->lost++;
        remove_tmp(x->runner->dir, k->cur, k->pid);
        if (s->first_lost < 0 || k->cur < s->first_lost) {
            s->first_lost = k->cur;
            describe_exit(status, s->lost_reason, sizeof s->lost_reason);
        }
        k->cur = -1;
    }
    k->pid = -1;
    int retired = k->cur < 0 && WIFEXITED(status) && WEXITSTATUS(status) == W_RETIRED;
    if (pl->next < x->end && !got_signal && !s->write_failed &&
        (retired || pl->respawns < MAX_RESPAWNS)) {
        pl->respawns += !retired;
        if (start_worker(x, k, pl->w, pl->nw) == 0) {
            pl->alive++;
            if (vd_write_all(k->to_fd, &pl->next, sizeof pl->next) == 0)
                k->cur = pl->next++;
            else
                close_fd(&k->to_fd);
        }
    }
}

/* Read what worker k has for us (its pipe polled readable). */
static void read_worker(pool *pl, worker *k)
{
    ssize_t r = read(k->from_fd, (char *)&k->r + k->got, sizeof k->r - k->got);
    if (r < 0 && errno == EINTR)
        return;
    if (r > 0) {
        k->got += (size_t)r;
        if (k->got < sizeof k->r)
            return;
        k->got = 0;
        count_reply(pl->s, &k->r);
        if (k->r.retiring)
            k->cur = -1; /* it exits: worker_gone replaces it */
        else
            hand_next(pl, k);
        return;
    }
    worker_gone(pl, k);
}

/* Points that no worker will run: after a failed write, or when every
 * worker died and no more may start. */
static void account_unrun(pool *pl)
{
    vd_sweep_stats *s = pl->s;
    long long end = pl->x->end;
    if (pl->alive == 0 && pl->next < end && s->write_failed) {
        s->lost += end - pl->next; /* never started */
        pl->next = end;
    }
    if (pl->alive == 0 && pl->next < end) {
        if (s->first_lost < 0 || pl->next < s->first_lost) {
            s->first_lost = pl->next;
            snprintf(s->lost_reason, sizeof s->lost_reason, "workers kept dying (%d restarted)",
                     pl->respawns);
        }
        s->lost += end - pl->next;
        pl->next = end;
    }
}

/* Wait for the workers' replies (and a signal) once; VD_OK or a poll error. */
static vd_status poll_workers(pool *pl, vd_error *err)
{
    int np = 0;
    for (int i = 0; i < pl->nw; i++)
        if (pl->w[i].from_fd >= 0) {
            pl->pfd[np].fd = pl->w[i].from_fd;
            pl->pfd[np].events = POLLIN;
            pl->pfd[np].revents = 0;
            np++;
        }
    pl->pfd[np].fd = sig_pipe[0];
    pl->pfd[np].events = POLLIN;
    pl->pfd[np].revents = 0;
    int pr = poll(pl->pfd, (nfds_t)np + 1, pl->x->progress ? 250 : -1);
    if (pr < 0 && errno != EINTR)
        return vd_error_set(err, VD_ERR_INTERNAL, pl->x->runner->dir, 0, 0, "poll: %s",
                            strerror(errno));
    if (got_signal)
        return VD_OK;
    for (int i = 0; i < pl->nw; i++) {
        worker *k = &pl->w[i];
        if (k->from_fd < 0)
            continue;
        int ready = 0;
        for (int q = 0; q < np; q++)
            if (pl->pfd[q].fd == k->from_fd && pl->pfd[q].revents)
                ready = 1;
        if (ready)
            read_worker(pl, k);
    }
    return VD_OK;
}

/* Stop (killed on a signal or an error), reap, restore the handlers. */
static void pool_close(pool *pl, vd_status st)
{
    vd_sweep_stats *s = pl->s;
    worker *w = pl->w;
    if (w && (got_signal || st != VD_OK)) {
        for (int i = 0; i < pl->nw; i++)
            if (w[i].pid > 0)
                kill(w[i].pid, SIGKILL);
    }
    for (int i = 0; w && i < pl->nw; i++) {
        close_fd(&w[i].to_fd);
        if (w[i].pid > 0) {
            int status;
            while (reap(w[i].pid, &status, s) < 0 && errno == EINTR) {
            }
            if (w[i].cur >= 0)
                remove_tmp(pl->x->runner->dir, w[i].cur, w[i].pid);
        }
        close_fd(&w[i].from_fd);
    }
    if (sig_pipe[0] >= 0) {
        if (pl->x->progress)
            progress(pl->x, s, pl->t0, 1);
        s->signal = got_signal;
        sigaction(SIGINT, &pl->old_int, NULL);
        sigaction(SIGTERM, &pl->old_term, NULL);
        sigaction(SIGPIPE, &pl->old_pipe, NULL);
        close_fd(&sig_pipe[0]);
        close_fd(&sig_pipe[1]);
        s->wall_s = vd_mono_now() - pl->t0;
    }
    free(w);
    free(pl->pfd);
}

vd_status vd_sweep_execute(const vd_sweep_exec *x, vd_sweep_stats *s, vd_error *err)
{
    memset(s, 0, sizeof *s);
    s->first_lost = -1;
    pool pl;
    memset(&pl, 0, sizeof pl);
    pl.x = x;
    pl.s = s;
    pl.t0 = vd_mono_now();
    pl.next = x->first;
    long long total = x->end - x->first;
    if (total <= 0)
        return VD_OK;
    pl.nw = x->jobs < 1 ? 1 : x->jobs;
    if ((long long)pl.nw > total)
        pl.nw = (int)total;
    vd_status st = pool_open(&pl, err);
    if (st == VD_OK)
        st = pool_start(&pl, err);
    double last_draw = 0;
    while (st == VD_OK && pl.alive > 0 && !got_signal) {
        if ((st = poll_workers(&pl, err)) != VD_OK || got_signal)
            break;
        if (x->progress) {
            double now = vd_mono_now();
            if (now - last_draw >= 0.1) {
                progress(x, s, pl.t0, 0);
                last_draw = now;
            }
        }
        account_unrun(&pl);
    }
    pool_close(&pl, st);
    /* a temporary left by a worker of an earlier, killed sweep that was
     * still dying when this one started (tmplock.c) */
    vd_sweep_clean_tmp_now(x->runner->dir);
    return st;
}
