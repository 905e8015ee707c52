/* vdtest — real time and UDP in the run loop (docs/udp.md): pacing to
 * CLOCK_MONOTONIC with absolute deadlines, the VDM -> simulator stream at
 * the exchange instants, the simulator -> VDM packets with their watchdog,
 * and what summary.json says about them. */
#include <errno.h>
#include <math.h>
#include <poll.h>
#include <sched.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/mman.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "live.h"
#include "vdtest/road.h"

struct vd_live {
    vd_live_options o;
    char to[256], in[256];
    int out_fd, in_fd;
    int sig[VD_PKT_OUT_FIELDS]; /* the trace signal of each field, -1: computed */
    int sig_s, sig_yaw;         /* the station's and the yaw's, for the computed fields */
    vd_model *snap;             /* the start, for a reset */
    double dt;
    double *late; /* each paced step's wake-up after its deadline [s] */
    long long nlate, cap_late, nsteps;
    struct timespec t0; /* the wall clock at t = 0 */
    long long next_j;   /* the next exchange */
    double odometer;
    uint32_t seq;
    /* the input held: the last packet accepted */
    int have_in, last_reset;
    vd_pkt_in cur;
    vd_wheel_env env;
    double fed; /* wall time of the last fresh packet, since t0 [s] */
    /* figures */
    long long sent, send_errors, datagrams, accepted, repeated, resets, exchanges;
    long long rejected[VD_REJ_KINDS];
    long long overruns;
    double wall, jit_med, jit_p99, jit_worst;
    int gear_note, clutch_note, begun;
    char stopped[256];
    /* --realtime: the scheduling the loop got, and the one to go back to */
    char sched[160];
    int old_policy, raised;
    struct sched_param old_param;
};

static void restore_priority(vd_live *l);
static void send_row(vd_live *l, const vd_model *m, const double *row);
static vd_status receive_wait(vd_live *l, vd_model *m, vd_error *err);

static double since(const struct timespec *t0)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)(t.tv_sec - t0->tv_sec) + 1e-9 * (double)(t.tv_nsec - t0->tv_nsec);
}

static int find_signal(const char *name)
{
    for (int i = 0; name[0] && i < vd_signal_count(); i++)
        if (strcmp(vd_signal_get(i)->name, name) == 0)
            return i;
    return -1;
}

static vd_status open_sockets(vd_live *l, vd_error *err)
{
    char why[300];
    if (l->o.udp_to && (l->out_fd = vd_udp_connect(l->o.udp_to, why, sizeof why)) < 0)
        return vd_error_set(err, VD_ERR_USAGE, NULL, 0, 0, "--udp '%s': %s", l->o.udp_to, why);
    if (l->o.udp_in && (l->in_fd = vd_udp_bind(l->o.udp_in, why, sizeof why)) < 0)
        return vd_error_set(err, VD_ERR_USAGE, NULL, 0, 0, "--udp-in '%s': %s", l->o.udp_in, why);
    return VD_OK;
}

vd_status vd_live_open(vd_live **out, const vd_live_options *o, vd_error *err)
{
    vd_live *l = calloc(1, sizeof *l);
    *out = l;
    if (!l || !(l->snap = malloc(sizeof *l->snap)))
        return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
    l->o = *o;
    l->out_fd = l->in_fd = -1;
    snprintf(l->to, sizeof l->to, "%s", o->udp_to ? o->udp_to : "");
    snprintf(l->in, sizeof l->in, "%s", o->udp_in ? o->udp_in : "");
    l->o.udp_to = o->udp_to ? l->to : NULL;
    l->o.udp_in = o->udp_in ? l->in : NULL;
    if (!(l->o.speed > 0))
        l->o.speed = 1.0;
    if (!(l->o.rate > 0))
        l->o.rate = 60.0;
    if (!(l->o.watchdog > 0))
        l->o.watchdog = 0.5;
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++)
        l->sig[i] = find_signal(vd_pkt_out_fields[i].signal);
    l->sig_s = find_signal("s");
    l->sig_yaw = find_signal("yaw");
    return open_sockets(l, err);
}

void vd_live_free(vd_live *l)
{
    if (!l)
        return;
    restore_priority(l);
    if (l->out_fd >= 0)
        close(l->out_fd);
    if (l->in_fd >= 0)
        close(l->in_fd);
    free(l->snap);
    free(l->late);
    free(l);
}

/* the step at whose end exchange j happens: the first at or after j / rate */
static long long step_of(const vd_live *l, long long j)
{
    return (long long)ceil((double)j / (l->o.rate * l->dt) - 1e-9);
}

/* The paced loop at a real-time priority when the system grants it
 * (SCHED_FIFO: a loaded machine's other processes no longer delay the
 * wake-ups; the loop sleeps most of each step, so it does not starve them),
 * its memory locked; else the normal scheduling, said in the summary. */
static void raise_priority(vd_live *l)
{
    l->old_policy = sched_getscheduler(0);
    sched_getparam(0, &l->old_param);
    struct sched_param sp;
    memset(&sp, 0, sizeof sp);
    sp.sched_priority = sched_get_priority_min(SCHED_FIFO) + 9;
    if (sched_setscheduler(0, SCHED_FIFO, &sp) == 0) {
        l->raised = 1;
        int locked = mlockall(MCL_CURRENT) == 0;
        snprintf(l->sched, sizeof l->sched, "SCHED_FIFO priority %d%s", sp.sched_priority,
                 locked ? ", memory locked" : "");
    } else {
        snprintf(l->sched, sizeof l->sched, "normal (SCHED_FIFO refused: %s)", strerror(errno));
    }
}

static void restore_priority(vd_live *l)
{
    if (!l->raised)
        return;
    munlockall();
    sched_setscheduler(0, l->old_policy, &l->old_param);
    l->raised = 0;
}

vd_status vd_live_begin(vd_live *l, vd_model *m, long long nsteps, double dt, const double *row,
                        vd_error *err)
{
    l->dt = dt;
    l->nsteps = nsteps;
    *l->snap = *m;
    if (l->o.realtime) {
        free(l->late);
        l->cap_late = nsteps > 0 ? nsteps : 1;
        if (!(l->late = malloc((size_t)l->cap_late * sizeof *l->late)))
            return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "out of memory");
    }
    if (l->o.realtime)
        raise_priority(l);
    l->begun = 1;
    clock_gettime(CLOCK_MONOTONIC, &l->t0);
    l->next_j = 1;
    l->exchanges = 1;
    if (l->out_fd >= 0)
        send_row(l, m, row);
    /* exchange 0 waits for the simulator in real time too: the clock
     * starts when it is there, and the start can stand on its surface */
    vd_status st = l->in_fd >= 0 ? receive_wait(l, m, err) : VD_OK;
    clock_gettime(CLOCK_MONOTONIC, &l->t0);
    l->fed = 0.0;
    return st;
}

int vd_live_holding(const vd_live *l)
{
    return l->have_in;
}

void vd_live_restart_from(vd_live *l, const vd_model *m)
{
    *l->snap = *m;
}

/* ---- inputs ----------------------------------------------------------------- */
void vd_live_inputs(const vd_live *l, const vd_model *m, vd_vehicle_inputs *in)
{
    if (!l->have_in)
        return;
    const vd_pkt_in *p = &l->cur;
    if (p->flags & VD_IN_DRIVER) {
        in->stw_angle = p->stw_angle;
        in->throttle = p->throttle;
        in->brake_pedal = p->brake_pedal;
        in->neutral = p->gear == 0.0 || p->clutch > 0.5;
    }
    if (p->flags & VD_IN_FORCE)
        for (int k = 0; k < 3; k++) {
            in->f_ext[k] += p->f_ext[k];
            in->m_ext[k] += p->m_ext[k];
        }
    if ((p->flags & VD_IN_VXMAX) && m->s.vel[0] >= p->vx_max)
        in->throttle = 0.0;
}

void vd_live_actuators(const vd_live *l, vd_vehicle_inputs *in)
{
    if (!l->have_in)
        return;
    const vd_pkt_in *p = &l->cur;
    if (p->flags & VD_IN_BRAKE)
        for (int i = 0; i < VD_NWHEEL; i++) {
            in->ctl.wheel_mode[i] = VD_CTL_PRESSURE;
            in->ctl.wheel_pressure[i] = p->p_brake[i];
        }
    if (p->flags & (VD_IN_ROAD | VD_IN_MU))
        in->env = &l->env;
}

/* p becomes the input held: the surface, a reset's rising edge */
static void hold_packet(vd_live *l, vd_model *m, const vd_pkt_in *p)
{
    l->cur = *p;
    l->have_in = 1;
    l->accepted++;
    l->fed = since(&l->t0);
    l->env.road = (p->flags & VD_IN_ROAD) ? 0xfu : 0u;
    l->env.mu = (p->flags & VD_IN_MU) ? 0xfu : 0u;
    for (int i = 0; i < VD_NWHEEL; i++) {
        l->env.z[i] = p->z[i];
        l->env.dzdx[i] = p->dzdx[i];
        l->env.dzdy[i] = p->dzdy[i];
        l->env.mu_v[i] = p->mu[i];
    }
    if ((p->flags & VD_IN_DRIVER) && p->gear >= 1.0)
        l->gear_note = 1;
    if ((p->flags & VD_IN_DRIVER) && p->clutch > 0.0 && p->clutch <= 0.5)
        l->clutch_note = 1;
    if (p->reset && !l->last_reset) {
        double t = m->s.t; /* the car back at its start; the clock goes on */
        *m = *l->snap;
        vd_model_forget(m);
        m->s.t = t;
        l->resets++;
    }
    l->last_reset = p->reset != 0;
}

/* One datagram: 1 when it was accepted (valid, a new watchdog count). */
static int take(vd_live *l, vd_model *m, const unsigned char *buf, ssize_t n)
{
    vd_pkt_in p;
    l->datagrams++;
    int why = vd_pkt_in_decode(buf, n < 0 ? 0 : (size_t)n, &p);
    if (why >= 0) {
        l->rejected[why]++;
        return 0;
    }
    if (l->have_in && p.watchdog == l->cur.watchdog) {
        l->repeated++; /* a sender that repeats itself is not alive */
        return 0;
    }
    hold_packet(l, m, &p);
    return 1;
}

static vd_status watchdog_stop(vd_live *l, const vd_model *m, double quiet, vd_error *err)
{
    snprintf(l->stopped, sizeof l->stopped,
             "watchdog: no fresh packet on --udp-in for %.3f s (limit %g s) at t=%.4f s", quiet,
             l->o.watchdog, m->s.t);
    return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "udp-in: %s: the run stopped",
                        l->stopped);
}

/* real time: whatever has arrived, the newest fresh packet held */
static vd_status receive_drain(vd_live *l, vd_model *m, vd_error *err)
{
    unsigned char buf[VD_PKT_IN_SIZE + 64];
    ssize_t n;
    while ((n = recv(l->in_fd, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC)) >= 0)
        take(l, m, buf, n > (ssize_t)sizeof buf ? (ssize_t)sizeof buf + 1 : n);
    double quiet = since(&l->t0) - l->fed;
    return quiet > l->o.watchdog ? watchdog_stop(l, m, quiet, err) : VD_OK;
}

/* batch: wait for the next fresh packet, at most the watchdog's time */
static vd_status receive_wait(vd_live *l, vd_model *m, vd_error *err)
{
    double start = since(&l->t0);
    unsigned char buf[VD_PKT_IN_SIZE + 64];
    for (;;) {
        double left = l->o.watchdog - (since(&l->t0) - start);
        if (left <= 0)
            return watchdog_stop(l, m, since(&l->t0) - start, err);
        struct pollfd pf = {l->in_fd, POLLIN, 0};
        int rc = poll(&pf, 1, (int)ceil(left * 1e3));
        if (rc < 0 && errno != EINTR)
            return vd_error_set(err, VD_ERR_INTERNAL, NULL, 0, 0, "udp-in: poll: %s",
                                strerror(errno));
        if (rc <= 0)
            continue;
        ssize_t n = recv(l->in_fd, buf, sizeof buf, MSG_DONTWAIT | MSG_TRUNC);
        if (n >= 0 && take(l, m, buf, n > (ssize_t)sizeof buf ? (ssize_t)sizeof buf + 1 : n))
            return VD_OK;
    }
}

/* ---- the stream out ----------------------------------------------------------- */
static double yaw_to_road(const vd_model *m, double s, double yaw)
{
    double x, y, hdg, kappa;
    vd_road_point(m->road, s, 0.0, &x, &y, &hdg, &kappa);
    return atan2(sin(yaw - hdg), cos(yaw - hdg));
}

static void send_row(vd_live *l, const vd_model *m, const double *row)
{
    double f[VD_PKT_OUT_FIELDS];
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++)
        f[i] = l->sig[i] >= 0 ? row[l->sig[i]] : 0.0;
    f[0] = l->odometer;
    /* road_id: an OpenDRIVE road's id at the car's station; vdtest's own
     * roads have none (0) */
    const vd_road_ext *ext = m->road->p ? m->road->p->ext : NULL;
    f[1] = ext ? vd_road_ext_road_id(ext, row[l->sig_s]) : 0.0;
    f[4] = yaw_to_road(m, row[l->sig_s], row[l->sig_yaw]);
    unsigned char buf[VD_PKT_OUT_SIZE];
    vd_pkt_out_encode(buf, l->seq++, l->have_in ? l->cur.watchdog : 0u, m->s.t, f);
    if (send(l->out_fd, buf, sizeof buf, MSG_DONTWAIT) == (ssize_t)sizeof buf)
        l->sent++;
    else
        l->send_errors++; /* no receiver yet (ICMP refused), a full buffer: counted */
}

int vd_live_due(const vd_live *l, long long k)
{
    return step_of(l, l->next_j) == k;
}

vd_status vd_live_exchange(vd_live *l, vd_model *m, long long k, const double *row, vd_error *err)
{
    (void)k;
    l->next_j++;
    l->exchanges++;
    if (l->out_fd >= 0)
        send_row(l, m, row);
    if (l->in_fd < 0)
        return VD_OK;
    return l->o.realtime ? receive_drain(l, m, err) : receive_wait(l, m, err);
}

/* ---- pacing ---------------------------------------------------------------------- */
void vd_live_step_done(vd_live *l, const vd_model *m, long long k)
{
    l->odometer += m->out.speed * l->dt;
    if (!l->o.realtime)
        return;
    double d = (double)k * l->dt / l->o.speed; /* the deadline since t0 [s] */
    struct timespec ts = l->t0;
    double whole = floor(d);
    ts.tv_sec += (time_t)whole;
    ts.tv_nsec += (long)llround((d - whole) * 1e9);
    if (ts.tv_nsec >= 1000000000L) {
        ts.tv_sec++;
        ts.tv_nsec -= 1000000000L;
    }
    if (since(&l->t0) > d)
        l->overruns++; /* the step's work ended after its deadline */
    else
        while (clock_nanosleep(CLOCK_MONOTONIC, TIMER_ABSTIME, &ts, NULL) == EINTR)
            ;
    if (l->nlate < l->cap_late)
        l->late[l->nlate++] = since(&l->t0) - d;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

void vd_live_end(vd_live *l)
{
    if (!l->begun)
        return;
    l->wall = since(&l->t0); /* right after the last step: the loop's time */
    l->begun = 0;
    restore_priority(l);
    if (l->nlate > 0) {
        qsort(l->late, (size_t)l->nlate, sizeof *l->late, cmp_double);
        l->jit_med = l->late[(l->nlate - 1) / 2];
        long long r = (long long)ceil(0.99 * (double)l->nlate); /* nearest rank */
        l->jit_p99 = l->late[r - 1];
        l->jit_worst = l->late[l->nlate - 1];
    }
}

/* ---- summary.json ------------------------------------------------------------------- */
static void summary_in(vd_json *j, const vd_live *l)
{
    vd_json_begin_object(j, "udp_in");
    vd_json_string(j, "listen", l->o.udp_in);
    vd_json_number(j, "rate_hz", l->o.rate);
    vd_json_number(j, "watchdog_s", l->o.watchdog);
    vd_json_string(j, "applied", l->o.realtime ? "newest at each exchange" : "one per exchange");
    vd_json_int(j, "datagrams", l->datagrams);
    vd_json_int(j, "accepted", l->accepted);
    vd_json_int(j, "repeated", l->repeated);
    vd_json_begin_object(j, "rejected");
    for (int k = 0; k < VD_REJ_KINDS; k++)
        vd_json_int(j, vd_pkt_reject_names[k], l->rejected[k]);
    vd_json_end_object(j);
    vd_json_int(j, "resets", l->resets);
    vd_json_begin_array(j, "notes");
    if (l->gear_note)
        vd_json_string(j, NULL,
                       "gear_manual 1-12 engages drive: the vehicle's gearbox is automatic "
                       "and chooses the gear (0 is neutral)");
    if (l->clutch_note)
        vd_json_string(j, NULL,
                       "clutch below 0.5 leaves the driveline closed (the model has a "
                       "converter, no clutch: above 0.5 is neutral)");
    vd_json_end_array(j);
    if (l->stopped[0])
        vd_json_string(j, "stopped", l->stopped);
    else
        vd_json_null(j, "stopped");
    vd_json_end_object(j);
}

void vd_live_summary(vd_json *j, const vd_live *l)
{
    if (!l)
        return;
    if (l->o.realtime) {
        vd_json_begin_object(j, "realtime");
        vd_json_number(j, "speed", l->o.speed);
        vd_json_string(j, "scheduling", l->sched);
        vd_json_number(j, "wall_time_s", l->wall);
        vd_json_int(j, "steps_paced", l->nlate);
        vd_json_int(j, "overruns", l->overruns);
        vd_json_number(j, "jitter_median_s", l->jit_med);
        vd_json_number(j, "jitter_p99_s", l->jit_p99);
        vd_json_number(j, "jitter_worst_s", l->jit_worst);
        vd_json_end_object(j);
    }
    if (l->o.udp_to) {
        vd_json_begin_object(j, "udp_out");
        vd_json_string(j, "to", l->o.udp_to);
        vd_json_number(j, "rate_hz", l->o.rate);
        vd_json_int(j, "packets_sent", l->sent);
        vd_json_int(j, "send_errors", l->send_errors);
        vd_json_end_object(j);
    }
    if (l->o.udp_in)
        summary_in(j, l);
}
