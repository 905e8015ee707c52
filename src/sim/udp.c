/* vdtest — the UDP packets of docs/udp.md, little endian byte by byte (no
 * struct is copied: the layout is the documented one on every host), and
 * the sockets. */
#include <errno.h>
#include <math.h>
#include <netdb.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <unistd.h>

#include "live.h"

/* clang-format off */
#define W4(n, u, d) \
    {n "_FL", u, n "_FL", d " (front left)"}, {n "_FR", u, n "_FR", d " (front right)"}, \
    {n "_RL", u, n "_RL", d " (rear left)"}, {n "_RR", u, n "_RR", d " (rear right)"}
/* clang-format on */
/* Table D.1's logged signals 1-27 (timer is the header's time; what the
 * model has no counterpart of -- brake pedal pressure and force,
 * indicators, events -- is left out), then the pose and the wheels. */
const vd_pkt_field vd_pkt_out_fields[VD_PKT_OUT_FIELDS] = {
    {"odometer", "m", "", "distance driven by the CG, horizontal"},
    {"road_id", "1", "", "OpenDRIVE road id at the car's station (0: vdtest's own road)"},
    {"s", "m", "s", "station of the CG along the road"},
    {"r", "m", "r", "lateral offset of the CG, + left"},
    {"yaw", "rad", "", "yaw angle relative to the road tangent at s"},
    {"vx", "m/s", "vx", "longitudinal velocity, body axes"},
    {"vy", "m/s", "vy", "lateral velocity, body axes"},
    {"ax", "m/s^2", "ax", "longitudinal acceleration, body axes"},
    {"ay", "m/s^2", "ay", "lateral acceleration, body axes"},
    {"yaw_vel", "rad/s", "yaw_vel", "yaw rate"},
    {"eng_torq", "N*m", "eng_torq", "engine torque"},
    {"engine_rps", "rad/s", "engine_rps", "engine speed"},
    {"throttle", "1", "throttle", "accelerator pedal [0, 1]"},
    {"brake_pedal", "1", "brake_pedal", "brake pedal [0, 1]"},
    {"stw_angle", "rad", "stw_angle", "steering-wheel angle, + left"},
    {"stw_torq", "N*m", "stw_torq", "steering-wheel torque"},
    {"gear", "1", "gear", "gear engaged (0: neutral)"},
    {"X", "m", "X", "CG position, inertial X (east)"},
    {"Y", "m", "Y", "CG position, inertial Y (north)"},
    {"Z", "m", "Z", "CG height"},
    {"heading", "rad", "yaw", "yaw angle, inertial, + counter-clockwise from X"},
    {"roll", "rad", "roll", "roll angle, + right side down"},
    {"pitch", "rad", "pitch", "pitch angle, + nose down"},
    {"speed", "m/s", "speed", "horizontal speed"},
    W4("omega", "rad/s", "wheel spin"),
    W4("Fz", "N", "tire vertical load"),
    W4("p_brake", "Pa", "wheel brake pressure"),
};

const char *const vd_pkt_reject_names[VD_REJ_KINDS] = {"size",  "magic",      "version",
                                                       "flags", "not_finite", "range"};

void vd_put_u16(unsigned char *b, unsigned v)
{
    b[0] = (unsigned char)(v & 0xffu);
    b[1] = (unsigned char)((v >> 8) & 0xffu);
}

void vd_put_u32(unsigned char *b, uint32_t v)
{
    for (int i = 0; i < 4; i++)
        b[i] = (unsigned char)((v >> (8 * i)) & 0xffu);
}

/* IEEE 754 binary64: the bits through memcpy into an integer (the value's
 * representation, not a struct's), then the bytes least significant first */
void vd_put_f64(unsigned char *b, double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    for (int i = 0; i < 8; i++)
        b[i] = (unsigned char)((u >> (8 * i)) & 0xffu);
}

unsigned vd_get_u16(const unsigned char *b)
{
    return (unsigned)b[0] | ((unsigned)b[1] << 8);
}

uint32_t vd_get_u32(const unsigned char *b)
{
    uint32_t v = 0;
    for (int i = 3; i >= 0; i--)
        v = (v << 8) | b[i];
    return v;
}

double vd_get_f64(const unsigned char *b)
{
    uint64_t u = 0;
    for (int i = 7; i >= 0; i--)
        u = (u << 8) | b[i];
    double v;
    memcpy(&v, &u, sizeof v);
    return v;
}

static void put_header(unsigned char *b, const char magic[4], unsigned size, uint32_t seq)
{
    memcpy(b, magic, 4);
    vd_put_u16(b + 4, VD_PKT_VERSION);
    vd_put_u16(b + 6, size);
    vd_put_u32(b + 8, seq);
}

void vd_pkt_out_encode(unsigned char buf[VD_PKT_OUT_SIZE], uint32_t seq, uint32_t wd_echo,
                       double t, const double fields[VD_PKT_OUT_FIELDS])
{
    put_header(buf, "VDMO", VD_PKT_OUT_SIZE, seq);
    vd_put_u32(buf + 12, wd_echo);
    vd_put_f64(buf + 16, t);
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++)
        vd_put_f64(buf + VD_PKT_HEADER + 8 * i, fields[i]);
}

/* The input packet's numbers in their byte order: one list for the
 * decoder and the encoder. */
static int in_numbers(vd_pkt_in *p, double **v)
{
    int n = 0;
    for (int k = 0; k < 3; k++)
        v[n++] = &p->f_ext[k];
    for (int k = 0; k < 3; k++)
        v[n++] = &p->m_ext[k];
    v[n++] = &p->stw_angle;
    v[n++] = &p->gear;
    v[n++] = &p->clutch;
    v[n++] = &p->throttle;
    v[n++] = &p->brake_pedal;
    for (int i = 0; i < VD_NWHEEL; i++) {
        v[n++] = &p->z[i];
        v[n++] = &p->dzdx[i];
        v[n++] = &p->dzdy[i];
    }
    for (int i = 0; i < VD_NWHEEL; i++)
        v[n++] = &p->mu[i];
    for (int i = 0; i < VD_NWHEEL; i++)
        v[n++] = &p->p_brake[i];
    v[n++] = &p->vx_max;
    return n;
}

void vd_pkt_in_encode(unsigned char buf[VD_PKT_IN_SIZE], const vd_pkt_in *p)
{
    vd_pkt_in c = *p;
    double *v[VD_PKT_IN_FIELDS];
    int n = in_numbers(&c, v);
    put_header(buf, "VDMI", VD_PKT_IN_SIZE, p->seq);
    vd_put_u32(buf + 12, p->flags);
    vd_put_u32(buf + 16, p->watchdog);
    vd_put_u32(buf + 20, p->reset);
    for (int i = 0; i < n; i++)
        vd_put_f64(buf + VD_PKT_HEADER + 8 * i, *v[i]);
}

static int in01(double x)
{
    return x >= 0.0 && x <= 1.0;
}

/* the ranges of the groups the flags name */
static int in_ranges_ok(const vd_pkt_in *p)
{
    unsigned f = p->flags;
    if ((f & VD_IN_DRIVER) &&
        (!in01(p->throttle) || !in01(p->brake_pedal) || !in01(p->clutch) || p->gear < 0.0 ||
         p->gear > 12.0 || p->gear != floor(p->gear) || fabs(p->stw_angle) > 20.0))
        return 0;
    for (int i = 0; i < VD_NWHEEL; i++) {
        if ((f & VD_IN_ROAD) &&
            (fabs(p->z[i]) > 1e4 || fabs(p->dzdx[i]) > 10.0 || fabs(p->dzdy[i]) > 10.0))
            return 0;
        if ((f & VD_IN_MU) && !(p->mu[i] >= 0.0 && p->mu[i] <= 3.0))
            return 0;
        if ((f & VD_IN_BRAKE) && !(p->p_brake[i] >= 0.0 && p->p_brake[i] <= 1e8))
            return 0;
    }
    return !(f & VD_IN_VXMAX) || p->vx_max > 0.0;
}

int vd_pkt_in_decode(const unsigned char *buf, size_t n, vd_pkt_in *p)
{
    if (n != VD_PKT_IN_SIZE || vd_get_u16(buf + 6) != VD_PKT_IN_SIZE)
        return VD_REJ_SIZE;
    if (memcmp(buf, "VDMI", 4) != 0)
        return VD_REJ_MAGIC;
    if (vd_get_u16(buf + 4) != VD_PKT_VERSION)
        return VD_REJ_VERSION;
    memset(p, 0, sizeof *p);
    p->seq = vd_get_u32(buf + 8);
    p->flags = vd_get_u32(buf + 12);
    p->watchdog = vd_get_u32(buf + 16);
    p->reset = vd_get_u32(buf + 20);
    if (p->flags & ~(uint32_t)VD_IN_ALL)
        return VD_REJ_FLAGS;
    double *v[VD_PKT_IN_FIELDS];
    int nv = in_numbers(p, v);
    for (int i = 0; i < nv; i++) {
        *v[i] = vd_get_f64(buf + VD_PKT_HEADER + 8 * i);
        if (!isfinite(*v[i]))
            return VD_REJ_NONFINITE;
    }
    return in_ranges_ok(p) ? -1 : VD_REJ_RANGE;
}

/* ---- sockets ------------------------------------------------------------------ */
/* "HOST:PORT", "[V6]:PORT" or (host_optional) "PORT" into host and port */
static int split_spec(const char *spec, int host_optional, char *host, size_t hn, char *port,
                      size_t pn, char *why, size_t n)
{
    const char *colon = strrchr(spec, ':');
    const char *p = colon ? colon + 1 : spec;
    size_t hl = colon ? (size_t)(colon - spec) : 0;
    if (!colon && !host_optional) {
        snprintf(why, n, "expected HOST:PORT");
        return -1;
    }
    char *end;
    long v = strtol(p, &end, 10);
    if (!*p || *end || v < 1 || v > 65535) {
        snprintf(why, n, "port '%s': expected a number from 1 to 65535", p);
        return -1;
    }
    if (hl >= 2 && spec[0] == '[' && spec[hl - 1] == ']') { /* [::1]:5154 */
        spec++;
        hl -= 2;
    }
    if (hl >= hn || (colon && hl == 0)) {
        snprintf(why, n, "bad host");
        return -1;
    }
    memcpy(host, spec, hl);
    host[hl] = '\0';
    snprintf(port, pn, "%ld", v);
    return 0;
}

static int udp_socket(const char *spec, int bind_it, char *why, size_t n)
{
    char host[256], port[16];
    if (split_spec(spec, bind_it, host, sizeof host, port, sizeof port, why, n) != 0)
        return -1;
    struct addrinfo hints, *res = NULL;
    memset(&hints, 0, sizeof hints);
    hints.ai_family = bind_it && !host[0] ? AF_INET : AF_UNSPEC;
    hints.ai_socktype = SOCK_DGRAM;
    hints.ai_flags = bind_it ? AI_PASSIVE : 0;
    int rc = getaddrinfo(host[0] ? host : NULL, port, &hints, &res);
    if (rc != 0) {
        snprintf(why, n, "%s: %s", host, gai_strerror(rc));
        return -1;
    }
    int fd = socket(res->ai_family, res->ai_socktype, res->ai_protocol);
    if (fd >= 0 && (bind_it ? bind(fd, res->ai_addr, res->ai_addrlen)
                            : connect(fd, res->ai_addr, res->ai_addrlen)) != 0) {
        snprintf(why, n, "cannot %s: %s", bind_it ? "bind" : "connect", strerror(errno));
        close(fd);
        fd = -1;
    } else if (fd < 0) {
        snprintf(why, n, "no socket: %s", strerror(errno));
    }
    freeaddrinfo(res);
    return fd;
}

int vd_udp_connect(const char *spec, char *why, size_t n)
{
    return udp_socket(spec, 0, why, n);
}

int vd_udp_bind(const char *spec, char *why, size_t n)
{
    return udp_socket(spec, 1, why, n);
}
