/* vdtest — real time and UDP, private to src/sim (and its unit tests): the
 * packets of docs/udp.md, byte by byte, and the run loop's hooks. */
#ifndef VDTEST_SIM_LIVE_H
#define VDTEST_SIM_LIVE_H

#include <stddef.h>
#include <stdint.h>

#include "vdtest/maneuver.h"
#include "vdtest/model.h"
#include "vdtest/sim.h"

/* ---- packets (udp.c; docs/udp.md) ------------------------------------------- */
#define VD_PKT_VERSION 1
#define VD_PKT_HEADER 24
#define VD_PKT_OUT_FIELDS 36
#define VD_PKT_OUT_SIZE (VD_PKT_HEADER + 8 * VD_PKT_OUT_FIELDS) /* 312 */
#define VD_PKT_IN_FIELDS 32
#define VD_PKT_IN_SIZE (VD_PKT_HEADER + 8 * VD_PKT_IN_FIELDS) /* 280 */

/* the groups of an input packet's flags: which inputs it overrides */
enum {
    VD_IN_DRIVER = 1u, /* steering-wheel angle, throttle, brake pedal, gear, clutch */
    VD_IN_FORCE = 2u,  /* external force and moment at the CG (added) */
    VD_IN_ROAD = 4u,   /* per-wheel surface height and slopes */
    VD_IN_MU = 8u,     /* per-wheel friction */
    VD_IN_BRAKE = 16u, /* per-wheel brake pressure */
    VD_IN_VXMAX = 32u, /* speed limit */
    VD_IN_ALL = 63u
};

/* A simulator -> VDM packet, decoded. */
typedef struct vd_pkt_in {
    uint32_t seq, flags, watchdog, reset;
    double f_ext[3], m_ext[3];
    double stw_angle, gear, clutch, throttle, brake_pedal;
    double z[VD_NWHEEL], dzdx[VD_NWHEEL], dzdy[VD_NWHEEL];
    double mu[VD_NWHEEL], p_brake[VD_NWHEEL];
    double vx_max;
} vd_pkt_in;

/* why an input packet was dropped */
typedef enum vd_pkt_reject {
    VD_REJ_SIZE,      /* datagram length is not VD_PKT_IN_SIZE, or the header's length */
    VD_REJ_MAGIC,     /* not "VDMI" */
    VD_REJ_VERSION,   /* not VD_PKT_VERSION */
    VD_REJ_FLAGS,     /* a flag bit vdtest does not know */
    VD_REJ_NONFINITE, /* a NaN or infinite number */
    VD_REJ_RANGE,     /* a value of a flagged group outside its range */
    VD_REJ_KINDS
} vd_pkt_reject;

extern const char *const vd_pkt_reject_names[VD_REJ_KINDS];

/* The VDM -> simulator fields: name, unit, where the value comes from (a
 * trace signal, or "" for the three the run computes: odometer, road_id,
 * yaw relative to the road). */
typedef struct vd_pkt_field {
    const char *name, *unit, *signal, *doc;
} vd_pkt_field;
extern const vd_pkt_field vd_pkt_out_fields[VD_PKT_OUT_FIELDS];

void vd_put_u16(unsigned char *b, unsigned v);
void vd_put_u32(unsigned char *b, uint32_t v);
void vd_put_f64(unsigned char *b, double v);
unsigned vd_get_u16(const unsigned char *b);
uint32_t vd_get_u32(const unsigned char *b);
double vd_get_f64(const unsigned char *b);

/* The VDM -> simulator packet: header (seq, the last input watchdog seen,
 * time) and the fields in vd_pkt_out_fields' order. */
void vd_pkt_out_encode(unsigned char buf[VD_PKT_OUT_SIZE], uint32_t seq, uint32_t wd_echo,
                       double t, const double fields[VD_PKT_OUT_FIELDS]);
/* Decode and check a datagram: -1 when valid (p filled), else its reject
 * kind (p undefined). */
int vd_pkt_in_decode(const unsigned char *buf, size_t n, vd_pkt_in *p);
/* The inverse (tests, and the docs' reference): p into buf. */
void vd_pkt_in_encode(unsigned char buf[VD_PKT_IN_SIZE], const vd_pkt_in *p);

/* ---- sockets (udp.c) ------------------------------------------------------------ */
/* "HOST:PORT" ("[v6]:PORT") to a connected UDP socket; -1 and why. */
int vd_udp_connect(const char *spec, char *why, size_t n);
/* "[HOST:]PORT" to a bound UDP socket (no HOST: every interface); -1 and why. */
int vd_udp_bind(const char *spec, char *why, size_t n);

/* ---- the run loop's hooks (live.c) ------------------------------------------ */
/* Before the loop (after the equilibrium): the model's snapshot for resets,
 * the jitter buffer, then exchange 0 at t = 0 -- with --udp-in waiting for
 * the simulator's first packet, real time too -- and the clock's start. */
vd_status vd_live_begin(vd_live *l, vd_model *m, long long nsteps, double dt, const double *row,
                        vd_error *err);
/* Does it hold a packet (exchange 0 took one)? */
int vd_live_holding(const vd_live *l);
/* The start a reset goes back to (after the start was made again on the
 * simulator's inputs). */
void vd_live_restart_from(vd_live *l, const vd_model *m);
/* Step k's inputs: the driver and force groups over the maneuver's (before
 * the controllers), the brake and surface groups (after them). */
void vd_live_inputs(const vd_live *l, const vd_model *m, vd_vehicle_inputs *in);
void vd_live_actuators(const vd_live *l, vd_vehicle_inputs *in);
/* Is step k's end an exchange instant? */
int vd_live_due(const vd_live *l, long long k);
/* The exchange at step k's end: send the row, receive (watchdog, reset). */
vd_status vd_live_exchange(vd_live *l, vd_model *m, long long k, const double *row,
                           vd_error *err);
/* After step k: the odometer, then (--realtime) wait for step k's deadline. */
void vd_live_step_done(vd_live *l, const vd_model *m, long long k);
/* After the loop (and again at the run's clean-up: once is enough): the
 * statistics, the normal scheduling back. */
void vd_live_end(vd_live *l);

#endif
