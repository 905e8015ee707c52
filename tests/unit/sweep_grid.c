/* vdtest — unit tests of the sweep grid (src/sweep/grid.c, inputs.c,
 * manifest.c): axis values, row-major point ids, zip groups, shards, the
 * sweep file's errors at FILE:LINE:COL, the manifest round trip.
 *
 * Expected values are worked out here independently: range values from
 * integer arithmetic printed with printf, ids from nested loops. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "vdtest/sweep.h"

/* Parse YAML text as the sweep file "/tmp/x/sweep.yaml". */
/* Value i of axis a (a range's printed: a few live at once in a CHECK). */
static const char *val(const vd_sweep_axis *a, int i)
{
    static char buf[8][VD_SWEEP_VALUE_MAX];
    static int k;
    k = (k + 1) % 8;
    return vd_sweep_axis_value(a, i, buf[k]);
}

static vd_status parse(const char *text, vd_sweep *sw, vd_errlist *errs)
{
    return vd_sweep_parse(text, strlen(text), "/tmp/x/sweep.yaml", sw, errs);
}

/* Is there an error at line:col whose message contains frag? */
static int has_error(const vd_errlist *e, int line, int col, const char *frag)
{
    for (int i = 0; i < e->n; i++)
        if (e->e[i].line == line && e->e[i].col == col && strstr(e->e[i].msg, frag) &&
            strcmp(e->e[i].file, "/tmp/x/sweep.yaml") == 0)
            return 1;
    return 0;
}

static void dump(const vd_errlist *e)
{
    for (int i = 0; i < e->n; i++)
        printf("    got %s:%d:%d: %s\n", e->e[i].file, e->e[i].line, e->e[i].col, e->e[i].msg);
}

#define EXPECT_ERROR(text, line, col, frag)                                           \
    do {                                                                              \
        vd_sweep sw_;                                                                 \
        vd_errlist *e_ = calloc(1, sizeof *e_);                                       \
        CHECK(parse(text, &sw_, e_) == VD_ERR_INPUT);                                 \
        if (!has_error(e_, line, col, frag)) {                                        \
            vd_test_fail(__FILE__, __LINE__, "no error %d:%d '%s'", line, col, frag); \
            dump(e_);                                                                 \
        }                                                                             \
        CHECK(sw_.n_axes == 0 && sw_.path == NULL);                                   \
        free(e_);                                                                     \
    } while (0)

/* The expected text of k/100 the way a person writes it: "0.55", "0.6", "1". */
static void hundredths(char *buf, size_t n, int k)
{
    snprintf(buf, n, "%d.%02d", k / 100, k % 100);
    size_t l = strlen(buf);
    while (buf[l - 1] == '0')
        buf[--l] = '\0';
    if (buf[l - 1] == '.')
        buf[--l] = '\0';
}

TEST(sweep_range_step_values_without_float_noise)
{
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    const char *text = "name: cg\n"
                       "scenario: ../iso-slalom-55.yaml\n"
                       "grid:\n"
                       "  vehicle.cg_height: {from: 0.55, to: 0.95, step: 0.01}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.n_axes == 1 && sw.n_dims == 1);
    CHECK(sw.n_points == 41);
    CHECK(strcmp(sw.axes[0].path, "vehicle.cg_height") == 0);
    /* 0.55 + 40 * 0.01 is 0.9500000000000001 in binary floating point */
    CHECK(0.55 + 40 * 0.01 != 0.95);
    for (int i = 0; i < sw.axes[0].n && i < 41; i++) {
        char want[32];
        hundredths(want, sizeof want, 55 + i);
        CHECK_MSG(strcmp(val(&sw.axes[0], i), want) == 0, "value %d: '%s', expected '%s'", i,
                  val(&sw.axes[0], i), want);
    }
    CHECK(strcmp(val(&sw.axes[0], 40), "0.95") == 0);
    CHECK(strcmp(val(&sw.axes[0], 5), "0.6") == 0);
    /* the scenario resolves against the sweep file's directory */
    CHECK(strcmp(sw.scenario, "/tmp/iso-slalom-55.yaml") == 0);
    CHECK(strcmp(sw.name, "cg") == 0);
    /* where the values are written: line 4, from's value at col 29, to's at 39 */
    CHECK(sw.axes[0].line == 4 && sw.axes[0].col == 3);
    CHECK(sw.axes[0].first_line == 4 && sw.axes[0].first_col == 29);
    CHECK(sw.axes[0].last_line == 4 && sw.axes[0].last_col == 39);
    vd_sweep_free(&sw);

    /* a finer step: 401 values; the to is reached despite rounding */
    text = "name: cg\nscenario: s.yaml\ngrid:\n"
           "  vehicle.cg_height: {from: 0.55, to: 0.95, step: 0.001}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.n_points == 401);
    CHECK(strcmp(val(&sw.axes[0], 400), "0.95") == 0);
    CHECK(strcmp(val(&sw.axes[0], 123), "0.673") == 0);
    vd_sweep_free(&sw);

    /* an exponent counts as decimals; a step that does not reach to stops before it */
    text = "name: x\nscenario: s.yaml\ngrid:\n"
           "  a.b: {from: 1e-3, to: 3e-3, step: 1e-3}\n"
           "  c.d: {from: 0, to: 1, step: 0.3}\n"
           "  e.f: {from: 1, to: 0, step: -0.25}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.axes[0].n == 3 && strcmp(val(&sw.axes[0], 0), "0.001") == 0 &&
          strcmp(val(&sw.axes[0], 2), "0.003") == 0);
    CHECK(sw.axes[1].n == 4 && strcmp(val(&sw.axes[1], 3), "0.9") == 0);
    const char *desc[] = {"1", "0.75", "0.5", "0.25", "0"};
    CHECK(sw.axes[2].n == 5);
    for (int i = 0; i < 5 && i < sw.axes[2].n; i++)
        CHECK(strcmp(val(&sw.axes[2], i), desc[i]) == 0);
    CHECK(sw.n_points == 3 * 4 * 5);
    vd_sweep_free(&sw);
    free(e);
}

TEST(sweep_range_units_and_count)
{
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    const char *text = "name: x\nscenario: s.yaml\ngrid:\n"
                       "  maneuver.initial_speed: {from: 40 km/h, to: 70 km/h, step: 5 km/h}\n"
                       "  vehicle.inertia.roll: {from: 400, to: 800, count: 5}\n"
                       "  road.mu: {from: 0, to: 1, count: 4}\n"
                       "  vehicle.mass: {from: 1500kg, to: 1500kg, count: 1}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.axes[0].n == 7);
    for (int i = 0; i < 7 && i < sw.axes[0].n; i++) {
        char want[32];
        snprintf(want, sizeof want, "%d km/h", 40 + 5 * i);
        CHECK_MSG(strcmp(val(&sw.axes[0], i), want) == 0, "'%s' != '%s'", val(&sw.axes[0], i),
                  want);
    }
    const char *roll[] = {"400", "500", "600", "700", "800"};
    CHECK(sw.axes[1].n == 5);
    for (int i = 0; i < 5 && i < sw.axes[1].n; i++)
        CHECK(strcmp(val(&sw.axes[1], i), roll[i]) == 0);
    /* thirds have no short decimal form: rounded where the spacing is
     * represented to 3e-14 (14 decimals), the ends exact */
    CHECK(sw.axes[2].n == 4);
    CHECK(strcmp(val(&sw.axes[2], 0), "0") == 0);
    CHECK(strcmp(val(&sw.axes[2], 1), "0.33333333333333") == 0);
    CHECK(strcmp(val(&sw.axes[2], 2), "0.66666666666667") == 0);
    CHECK(strcmp(val(&sw.axes[2], 3), "1") == 0);
    /* no blank between number and unit stays so */
    CHECK(sw.axes[3].n == 1 && strcmp(val(&sw.axes[3], 0), "1500kg") == 0);
    CHECK(sw.n_points == 7 * 5 * 4);
    vd_sweep_free(&sw);
    free(e);
}

TEST(sweep_lists_as_written)
{
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    const char *text = "name: x\nscenario: s.yaml\ngrid:\n"
                       "  maneuver.initial_speed: [45 km/h, 50 km/h, \"55 km/h\"]\n"
                       "  road.mu:\n"
                       "    - dry\n"
                       "    - 0.7\n"
                       "    - 1e-1\n"
                       "    - '[1, 2]'\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.axes[0].n == 3 && strcmp(val(&sw.axes[0], 2), "55 km/h") == 0);
    const char *mu[] = {"dry", "0.7", "1e-1", "[1, 2]"};
    CHECK(sw.axes[1].n == 4);
    for (int i = 0; i < 4 && i < sw.axes[1].n; i++)
        CHECK(strcmp(val(&sw.axes[1], i), mu[i]) == 0);
    CHECK(sw.axes[1].first_line == 6 && sw.axes[1].first_col == 7);
    CHECK(sw.axes[1].last_line == 9 && sw.axes[1].last_col == 7);
    vd_sweep_free(&sw);
    free(e);
}

TEST(sweep_row_major_ids_and_zip)
{
    static vd_sweep_vals pvs; /* 16 KiB */
    vd_sweep_vals *pv = &pvs;
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    const char *text = "name: x\nscenario: s.yaml\n"
                       "grid:\n"
                       "  a: [a0, a1]\n"
                       "  b: {from: 0, to: 2, step: 1}\n"
                       "zip:\n"
                       "  - {m: [m0, m1, m2, m3], n: [n0, n1, n2, n3]}\n"
                       "  - {z: [z0, z1]}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.n_axes == 5 && sw.n_dims == 4);
    CHECK(sw.n_points == 2 * 3 * 4 * 2);
    CHECK(sw.axes[2].dim == 2 && sw.axes[3].dim == 2 && sw.axes[4].dim == 3);
    /* nested loops, first axis slowest: id counts up in the innermost */
    long long id = 0;
    int bad = 0;
    for (int ia = 0; ia < 2; ia++)
        for (int ib = 0; ib < 3; ib++)
            for (int im = 0; im < 4; im++)
                for (int iz = 0; iz < 2; iz++, id++) {
                    vd_sweep_point_values(&sw, id, pv);
                    const char *const *v = pv->v;
                    char wa[16], wb[16], wm[16], wn[16], wz[16];
                    snprintf(wa, sizeof wa, "a%d", ia);
                    snprintf(wb, sizeof wb, "%d", ib);
                    snprintf(wm, sizeof wm, "m%d", im);
                    snprintf(wn, sizeof wn, "n%d", im);
                    snprintf(wz, sizeof wz, "z%d", iz);
                    if (strcmp(v[0], wa) || strcmp(v[1], wb) || strcmp(v[2], wm) ||
                        strcmp(v[3], wn) || strcmp(v[4], wz)) {
                        if (!bad)
                            vd_test_fail(__FILE__, __LINE__, "id %lld: %s %s %s %s %s", id, v[0],
                                         v[1], v[2], v[3], v[4]);
                        bad = 1;
                    }
                }
    CHECK(id == sw.n_points);
    vd_sweep_free(&sw);

    /* zip alone: one dimension */
    text = "name: x\nscenario: s.yaml\n"
           "zip:\n  - {vehicle.mass: [1500, 1600], vehicle.inertia.yaw: [2400, 2600]}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    CHECK(sw.n_points == 2 && sw.n_dims == 1);
    vd_sweep_point_values(&sw, 1, pv);
    CHECK(strcmp(pv->v[0], "1600") == 0 && strcmp(pv->v[1], "2600") == 0);
    vd_sweep_free(&sw);
    free(e);
}

TEST(sweep_file_errors_at_their_position)
{
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngird:\n  a: [1]\n", 3, 1,
                 "unknown key 'gird' in the sweep file (did you mean 'grid'?)");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 1, stp: 0.1}\n", 4, 23,
                 "unknown key 'stp' in the range of a (did you mean 'step'?)");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 1, step: 0}\n", 4, 29,
                 "must not be 0");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 1, step: -0.1}\n", 4, 29,
                 "goes away from to");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 1, step: 1, count: 2}\n",
                 4, 6, "step or count, not both");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, step: 1}\n", 4, 6,
                 "to is missing");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0 m, to: 1 mm, step: 1}\n", 4,
                 22, "different units");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: '0', to: 1, step: 1}\n", 4, 13,
                 "without quotes");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: zero, to: 1, step: 1}\n", 4, 13,
                 "expected a number");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 1, count: 0}\n", 4, 30,
                 "a whole number >= 1");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: []\n", 4, 6, "an empty list");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: [1, [2]]\n", 4, 10,
                 "a[1]: expected a value");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: [1, ~]\n", 4, 10, "a[1]: expected text");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: 5\n", 4, 6,
                 "expected a list of values or a range");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: [1]\nzip:\n  - {a: [1]}\n", 6, 6,
                 "a is swept twice (first at line 4)");
    EXPECT_ERROR("name: x\nscenario: s.yaml\nzip:\n  - {m: [1, 2], n: [1, 2, 3]}\n", 4, 5,
                 "m has 2 values, n 3");
    EXPECT_ERROR("name: x\nscenario: s.yaml\nzip:\n  - [1, 2]\n", 4, 5,
                 "zip[0]: expected a mapping");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a=1: [1]\n", 4, 3, "not a parameter path");
    EXPECT_ERROR("scenario: s.yaml\ngrid:\n  a: [1]\n", 1, 1, "missing key 'name'");
    EXPECT_ERROR("name: x\ngrid:\n  a: [1]\n", 1, 1, "missing key 'scenario'");
    EXPECT_ERROR("name: x\nscenario: s.yaml\n", 1, 1, "missing key 'grid'");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid: {}\n", 1, 1, "no axes");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: [1]\n  a: [2]\n", 5, 3, "");
    EXPECT_ERROR("- 1\n", 1, 1, "a sweep file is a mapping");
    /* more than 10^6 points, by one axis and by the product */
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 0, to: 2000000, step: 1}\n", 4,
                 35, "more than 1000000 values");
    EXPECT_ERROR("name: x\nscenario: s.yaml\ngrid:\n  a: {from: 1, to: 1000, step: 1}\n"
                 "  b: {from: 1, to: 1001, step: 1}\n",
                 5, 3, "more than 1000000 points");
}

TEST(sweep_format_number)
{
    char b[64];
    CHECK(vd_sweep_format_number(b, sizeof b, 0.55 + 40 * 0.01, 2) == 4 && strcmp(b, "0.95") == 0);
    CHECK(vd_sweep_format_number(b, sizeof b, 0.6000000000000001, 2) > 0 && strcmp(b, "0.6") == 0);
    CHECK(vd_sweep_format_number(b, sizeof b, -0.0001, 2) > 0 && strcmp(b, "0") == 0);
    CHECK(vd_sweep_format_number(b, sizeof b, 45, 0) > 0 && strcmp(b, "45") == 0);
    CHECK(vd_sweep_format_number(b, sizeof b, -1.5, 3) > 0 && strcmp(b, "-1.5") == 0);
    CHECK(vd_sweep_format_number(b, sizeof b, 1200, 2) > 0 && strcmp(b, "1200") == 0);
    CHECK(vd_sweep_format_number(b, 3, 1234, 0) == -1);
    CHECK(vd_sweep_format_number(b, sizeof b, NAN, 2) == -1);
}

TEST(sweep_shards_contiguous_and_complete)
{
    long long counts[] = {1, 2, 7, 41, 401, 1000};
    int ns[] = {1, 2, 3, 4, 7, 16, 50};
    for (size_t c = 0; c < sizeof counts / sizeof counts[0]; c++)
        for (size_t k = 0; k < sizeof ns / sizeof ns[0]; k++) {
            long long P = counts[c], at = 0, mn = P, mx = 0;
            int N = ns[k];
            for (int i = 1; i <= N; i++) {
                long long f, e;
                vd_sweep_shard_range(P, i, N, &f, &e);
                CHECK_MSG(f == at && e >= f, "P %lld N %d shard %d: [%lld, %lld) after %lld", P,
                          N, i, f, e, at);
                at = e;
                if (e - f < mn)
                    mn = e - f;
                if (e - f > mx)
                    mx = e - f;
            }
            CHECK_MSG(at == P, "P %lld N %d: covered %lld", P, N, at);
            CHECK(mx - mn <= 1);
        }
    long long f, e;
    vd_sweep_shard_range(41, 4, 4, &f, &e);
    CHECK(f == 30 && e == 41);
    int i, n;
    CHECK(vd_sweep_parse_shard("3/4", &i, &n) == 0 && i == 3 && n == 4);
    CHECK(vd_sweep_parse_shard("1/1", &i, &n) == 0 && i == 1 && n == 1);
    const char *bad[] = {"0/4", "5/4", "1/", "/4", "a/b", "1/4x", "-1/4", "1/0", "14", ""};
    for (size_t k = 0; k < sizeof bad / sizeof bad[0]; k++)
        CHECK_MSG(vd_sweep_parse_shard(bad[k], &i, &n) == -1, "'%s' accepted", bad[k]);
}

TEST(sweep_manifest_round_trip)
{
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    const char *text = "name: rt\nscenario: s.yaml\n"
                       "grid:\n  a: [\"x,1\", y]\n  b: {from: 0, to: 0.2, step: 0.1}\n"
                       "zip:\n  - {c: [c0, c1], d: [d0, d1]}\n";
    CHECK(parse(text, &sw, e) == VD_OK);
    const char *sets[] = {"road.mu=0.9"};
    vd_sweep_ident id = {&sw, "11", "v.yaml", "22", sets, 1, NULL, NULL};
    vd_sweep_shard shard = {2, 3, 4, 8};
    vd_error err;
    char dir[1100];
    snprintf(dir, sizeof dir, "%s", vd_test_tmpdir());
    CHECK(vd_sweep_write_manifest(dir, &id, &shard, NULL, 0, &err) == VD_OK);
    vd_sweep_manifest m;
    CHECK(vd_sweep_read_manifest(dir, &m, &err) == VD_OK);
    char hash[65];
    CHECK(vd_sweep_identity(&id, NULL, NULL, hash) == VD_OK);
    CHECK(strcmp(m.hash, hash) == 0);
    CHECK(m.n_points == 12 && m.n_axes == 4 && m.n_dims == 3);
    CHECK(m.shard.index == 2 && m.shard.count == 3 && m.shard.first == 4 && m.shard.end == 8);
    CHECK(m.n_sets == 1 && strcmp(m.sets[0], "road.mu=0.9") == 0);
    static vd_sweep_vals pv;
    for (long long p = 0; p < sw.n_points; p++) {
        char mb[VD_SWEEP_VALUE_MAX];
        vd_sweep_point_values(&sw, p, &pv);
        for (int a = 0; a < sw.n_axes; a++)
            CHECK(strcmp(vd_sweep_manifest_value(&m, a, p, mb), pv.v[a]) == 0);
    }
    /* rebuilt from the manifest, the identity hashes the same */
    vd_sweep sw2;
    CHECK(vd_sweep_from_manifest(&m, &sw2) == VD_OK);
    vd_sweep_ident id2 = {&sw2,
                          m.scenario_sha256,
                          m.vehicle_path,
                          m.vehicle_sha256,
                          (const char *const *)m.sets,
                          m.n_sets,
                          m.version,
                          m.git_hash};
    char hash2[65];
    CHECK(vd_sweep_identity(&id2, NULL, NULL, hash2) == VD_OK && strcmp(hash2, hash) == 0);
    /* anything else in the identity changes the hash */
    id.n_sets = 0;
    CHECK(vd_sweep_identity(&id, NULL, NULL, hash2) == VD_OK && strcmp(hash2, hash) != 0);
    vd_sweep_free(&sw2);
    vd_sweep_manifest_free(&m);
    vd_sweep_free(&sw);
    free(e);
}

/* The up-front check against a real scenario: errors at the sweep file's lines. */
TEST(sweep_inputs_checked_against_the_scenario)
{
    char path[1200];
    snprintf(path, sizeof path, "%s/scenarios/sweeps/unit-test.yaml", vd_test_srcdir());
    const char *text = "name: t\n"
                       "scenario: ../step-steer-80.yaml\n"
                       "grid:\n"
                       "  vehicle.cg_heigth: [0.5]\n"
                       "  vehicle.mass: [-3, 1500, 1600]\n"
                       "  maneuver.initial_speed: [50 km/h, 60 kmh]\n";
    vd_sweep sw;
    vd_errlist *e = calloc(1, sizeof *e);
    CHECK(vd_sweep_parse(text, strlen(text), path, &sw, e) == VD_OK);
    CHECK(vd_sweep_check_inputs(&sw, NULL, 0, e) == VD_ERR_INPUT);
    int path_err = 0, first_err = 0, last_err = 0;
    for (int i = 0; i < e->n; i++) {
        const vd_error *x = &e->e[i];
        if (strcmp(x->file, path) != 0)
            continue;
        if (x->line == 4 && x->col == 3 && strstr(x->msg, "did you mean 'cg_height'"))
            path_err = 1;
        if (x->line == 5 && x->col == 18 && strstr(x->msg, "vehicle.mass=-3 (the first value"))
            first_err = 1;
        if (x->line == 6 && x->col == 37 && strstr(x->msg, "unknown unit 'kmh'"))
            last_err = 1;
    }
    if (!path_err || !first_err || !last_err)
        dump(e);
    CHECK(path_err && first_err && last_err);
    /* an extra --set on a swept path */
    vd_override ov = {"vehicle.mass", "1500"};
    CHECK(vd_sweep_check_inputs(&sw, &ov, 1, e) == VD_ERR_INPUT);
    CHECK(e->n >= 1 && e->e[0].line == 5 && strstr(e->e[0].msg, "also set by --set"));
    vd_sweep_free(&sw);

    /* good values load */
    text = "name: t\nscenario: ../step-steer-80.yaml\ngrid:\n"
           "  vehicle.mass: [1500, 1600]\n  maneuver.initial_speed: [50 km/h, 60 km/h]\n";
    CHECK(vd_sweep_parse(text, strlen(text), path, &sw, e) == VD_OK);
    CHECK(vd_sweep_check_inputs(&sw, NULL, 0, e) == VD_OK);
    if (e->n)
        dump(e);
    vd_sweep_free(&sw);
    free(e);
}
