/* vdtest — unit tests of the UDP packets (src/sim/udp.c, docs/udp.md) and
 * the simulator's surface hook (model.h's last block).
 *
 * The expected bytes are written out by hand from IEEE 754 binary64 (1.0 is
 * 0x3FF0000000000000, -2.5 is 0xC004000000000000) and the documented
 * offsets, not produced by the encoder under test. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "../../src/sim/live.h"

TEST(udp_bytes_little_endian)
{
    unsigned char b[8];
    vd_put_f64(b, 1.0);
    static const unsigned char one[8] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f};
    CHECK(memcmp(b, one, 8) == 0);
    vd_put_f64(b, -2.5);
    static const unsigned char m25[8] = {0, 0, 0, 0, 0, 0, 0x04, 0xc0};
    CHECK(memcmp(b, m25, 8) == 0);
    vd_put_u32(b, 0x01020304u);
    CHECK(b[0] == 4 && b[1] == 3 && b[2] == 2 && b[3] == 1);
    vd_put_u16(b, 0x0138u);
    CHECK(b[0] == 0x38 && b[1] == 0x01);
    CHECK(vd_get_u32((const unsigned char[]){4, 3, 2, 1}) == 0x01020304u);
    CHECK(vd_get_f64(m25) == -2.5);
}

/* The VDM -> simulator header at its documented offsets: "VDMO", version
 * 1 at 4, size 312 at 6, sequence at 8, watchdog echo at 12, time at 16,
 * field i at 24 + 8 i. */
TEST(udp_out_layout)
{
    double f[VD_PKT_OUT_FIELDS];
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++)
        f[i] = 0.5 * i - 3.0;
    unsigned char b[VD_PKT_OUT_SIZE];
    vd_pkt_out_encode(b, 0x0a0b0c0du, 7u, 1.0, f);
    CHECK(VD_PKT_OUT_SIZE == 312);
    CHECK(memcmp(b, "VDMO", 4) == 0);
    CHECK(b[4] == 1 && b[5] == 0);
    CHECK(b[6] == (312 & 0xff) && b[7] == (312 >> 8));
    CHECK(b[8] == 0x0d && b[9] == 0x0c && b[10] == 0x0b && b[11] == 0x0a);
    CHECK(b[12] == 7 && b[13] == 0 && b[14] == 0 && b[15] == 0);
    static const unsigned char one[8] = {0, 0, 0, 0, 0, 0, 0xf0, 0x3f};
    CHECK(memcmp(b + 16, one, 8) == 0);
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++)
        CHECK_MSG(vd_get_f64(b + 24 + 8 * i) == 0.5 * i - 3.0, "field %d", i);
    /* the first fields are Table D.1's order: odometer, road_id, s, r, yaw */
    CHECK(strcmp(vd_pkt_out_fields[0].name, "odometer") == 0);
    CHECK(strcmp(vd_pkt_out_fields[4].name, "yaw") == 0);
    CHECK(strcmp(vd_pkt_out_fields[VD_PKT_OUT_FIELDS - 1].name, "p_brake_RR") == 0);
}

static vd_pkt_in good_packet(void)
{
    vd_pkt_in p;
    memset(&p, 0, sizeof p);
    p.seq = 3;
    p.flags = VD_IN_ALL;
    p.watchdog = 9;
    p.stw_angle = 0.25;
    p.gear = 2;
    p.throttle = 0.5;
    for (int i = 0; i < VD_NWHEEL; i++) {
        p.mu[i] = 0.3 + 0.1 * i;
        p.p_brake[i] = 1e6;
        p.dzdx[i] = 0.05;
    }
    p.vx_max = 30;
    return p;
}

/* A packet built byte by byte at the documented offsets decodes to its
 * values: steering-wheel angle at 24 + 8*6 = 72, mu_FL at 24 + 8*23 =
 * 208, Vx_max at 24 + 8*31 = 272. */
TEST(udp_in_offsets)
{
    unsigned char b[VD_PKT_IN_SIZE];
    memset(b, 0, sizeof b);
    memcpy(b, "VDMI", 4);
    b[4] = 1;
    b[6] = 280 & 0xff;
    b[7] = 280 >> 8;
    b[12] = VD_IN_DRIVER | VD_IN_MU | VD_IN_VXMAX;
    b[16] = 1; /* watchdog */
    vd_put_f64(b + 72, 0.25);
    vd_put_f64(b + 208, 0.4);
    vd_put_f64(b + 272, 20.0);
    vd_pkt_in p;
    CHECK(VD_PKT_IN_SIZE == 280);
    CHECK(vd_pkt_in_decode(b, sizeof b, &p) == -1);
    CHECK(p.stw_angle == 0.25 && p.mu[0] == 0.4 && p.vx_max == 20.0 && p.watchdog == 1);
    vd_pkt_in q = good_packet();
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, sizeof b, &p) == -1);
    CHECK(memcmp(&p, &q, sizeof p) == 0);
}

/* every way a datagram is refused, each named */
TEST(udp_in_rejects)
{
    unsigned char b[VD_PKT_IN_SIZE + 1];
    vd_pkt_in p, q = good_packet();
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE - 1, &p) == VD_REJ_SIZE);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE + 1, &p) == VD_REJ_SIZE);
    b[0] = 'X';
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_MAGIC);
    vd_pkt_in_encode(b, &q);
    b[4] = 2;
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_VERSION);
    q.flags = 64;
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_FLAGS);
    q = good_packet();
    q.p_brake[2] = NAN;
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_NONFINITE);
    q = good_packet();
    q.clutch = INFINITY;
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_NONFINITE);
    const double bad[][2] = {{0, 1.5}, {1, -0.1}, {2, 2.5}, {3, 13}, {4, -1}};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++) {
        q = good_packet();
        double *f[] = {&q.throttle, &q.brake_pedal, &q.gear, &q.gear, &q.mu[1]};
        *f[(int)bad[k][0]] = bad[k][1];
        vd_pkt_in_encode(b, &q);
        CHECK_MSG(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == VD_REJ_RANGE, "case %zu", k);
    }
    /* a range belongs to its group: an unflagged group's value is not checked */
    q = good_packet();
    q.flags = VD_IN_FORCE;
    q.throttle = 7;
    vd_pkt_in_encode(b, &q);
    CHECK(vd_pkt_in_decode(b, VD_PKT_IN_SIZE, &p) == -1);
}

/* The surface from height and slopes: z = z0 + gx X + gy Y has the normal
 * (-gx, -gy, 1) / sqrt(1 + gx^2 + gy^2), perpendicular to both tangents
 * (1, 0, gx) and (0, 1, gy); wheels without the bit keep the road's. */
TEST(udp_wheel_env)
{
    vd_wheel_env e;
    memset(&e, 0, sizeof e);
    e.road = 1u << 2;
    e.mu = 1u << 3;
    e.z[2] = 0.3;
    e.dzdx[2] = 0.1;
    e.dzdy[2] = -0.2;
    e.mu_v[3] = 0.35;
    double h = 0, n[3] = {0, 0, 1}, mu = 1;
    vd_wheel_env_apply(&e, 0, &h, n, &mu);
    CHECK(h == 0 && n[2] == 1 && mu == 1);
    vd_wheel_env_apply(&e, 2, &h, n, &mu);
    CHECK(h == 0.3 && mu == 1);
    /* 1e-15: a few roundings of numbers near 1 (eps = 2.2e-16) */
    CHECK_NEAR(n[0] * n[0] + n[1] * n[1] + n[2] * n[2], 1.0, 1e-15);
    CHECK_NEAR(n[0] * 1 + n[2] * 0.1, 0.0, 1e-15);  /* along X */
    CHECK_NEAR(n[1] * 1 + n[2] * -0.2, 0.0, 1e-15); /* along Y */
    vd_wheel_env_apply(&e, 3, &h, n, &mu);
    CHECK(mu == 0.35);
}

/* docs/udp.md lists every VDM -> simulator field at its offset, in the
 * encoder's order: "| 24 + 8 i | 8 | f64 | `name` | unit |". */
TEST(udp_docs_match_fields)
{
    char path[4096];
    const char *src = getenv("VDTEST_SRCDIR");
    snprintf(path, sizeof path, "%s/docs/udp.md", src ? src : ".");
    FILE *f = fopen(path, "r");
    CHECK_MSG(f != NULL, "%s", path);
    if (!f)
        return;
    static char doc[65536];
    size_t n = fread(doc, 1, sizeof doc - 1, f);
    doc[n] = '\0';
    fclose(f);
    const char *at = doc;
    for (int i = 0; i < VD_PKT_OUT_FIELDS; i++) {
        char row[160];
        snprintf(row, sizeof row, "| %d | 8 | f64 | `%s` | %s |", VD_PKT_HEADER + 8 * i,
                 vd_pkt_out_fields[i].name, vd_pkt_out_fields[i].unit);
        const char *hit = strstr(at, row);
        CHECK_MSG(hit != NULL, "docs/udp.md has no row '%s' after the previous field", row);
        if (hit)
            at = hit;
    }
}
