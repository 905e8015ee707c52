/* vdtest — unit tests of OpenSCENARIO distributions as sweep points
 * (src/sweep/osc.c, rng.c): the generator against published values and
 * libm, the distributions' moments against their closed forms, the
 * deterministic product and the order of points, errors at FILE:LINE:COL.
 *
 * The statistical checks draw from a fixed seed, so they give the same
 * numbers on every run (they cannot flake); each tolerance is 4 standard
 * deviations of the estimator for the number of draws, so a generator or a
 * formula that is wrong by more than that fails. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "../test.h"
#include "vdtest/sweep.h"

#define XOSC_HEAD                                                                               \
    "<?xml version=\"1.0\"?>\n"                                                                 \
    "<OpenSCENARIO>\n"                                                                          \
    "  <FileHeader revMajor=\"1\" revMinor=\"3\" date=\"d\" description=\"t\" author=\"a\"/>\n" \
    "  <ParameterValueDistribution>\n"
#define XOSC_TAIL                       \
    "  </ParameterValueDistribution>\n" \
    "</OpenSCENARIO>\n"

/* Parse text as "/tmp/x/d.xosc"; errors into *e (exported). */
static int osc_parse(const char *text, vd_osc *o, vd_errlist *e)
{
    cfg_errs ce;
    cfg_errs_init(&ce);
    int fi = cfg_errs_file(&ce, "/tmp/x/d.xosc", 0);
    int rc = vd_osc_parse(text, strlen(text), "/tmp/x/d.xosc", o, &ce, fi);
    memset(e, 0, sizeof *e);
    cfg_errs_export(&ce, e);
    cfg_errs_free(&ce);
    return rc;
}

static int has_error(const vd_errlist *e, int line, int col, const char *frag)
{
    for (int i = 0; i < e->n; i++)
        if (e->e[i].line == line && e->e[i].col == col && strstr(e->e[i].msg, frag) &&
            strcmp(e->e[i].file, "/tmp/x/d.xosc") == 0)
            return 1;
    return 0;
}

#define EXPECT_OSC_ERROR(body, ln_, cl_, frag)                                               \
    do {                                                                                     \
        vd_osc o_;                                                                           \
        vd_errlist *e_ = calloc(1, sizeof *e_);                                              \
        CHECK(osc_parse(XOSC_HEAD body XOSC_TAIL, &o_, e_) == -1);                           \
        if (!has_error(e_, ln_, cl_, frag)) {                                                \
            vd_test_fail(__FILE__, __LINE__, "no error %d:%d '%s'", ln_, cl_, frag);         \
            for (int i_ = 0; i_ < e_->n; i_++)                                               \
                printf("    got %d:%d: %s\n", e_->e[i_].line, e_->e[i_].col, e_->e[i_].msg); \
        }                                                                                    \
        CHECK(o_.n_params == 0 && o_.path == NULL);                                          \
        free(e_);                                                                            \
    } while (0)

TEST(sweep_osc_generator_known_values)
{
    /* splitmix64 from state 0: the first outputs as published with the
     * algorithm (Vigna's reference splitmix64.c) */
    uint64_t st = 0;
    CHECK(vd_sweep_splitmix64(&st) == 0xe220a8397b1dcdafULL);
    CHECK(vd_sweep_splitmix64(&st) == 0x6e789e6aa1b965f4ULL);
    CHECK(vd_sweep_splitmix64(&st) == 0x06c45d188009454fULL);
    /* xoshiro256** seeded with splitmix64(0..3): its first output worked out
     * by hand from the definition, rotl(s1 * 5, 7) * 9 */
    vd_sweep_rng g;
    vd_sweep_rng_seed(&g, 0);
    uint64_t s1 = 0x6e789e6aa1b965f4ULL * 5;
    uint64_t want = ((s1 << 7) | (s1 >> 57)) * 9;
    CHECK(vd_sweep_rng_next(&g) == want);
    /* uniforms are k / 2^53: in [0, 1), exact in a double */
    vd_sweep_rng_seed(&g, 42);
    for (int i = 0; i < 1000; i++) {
        double u = vd_sweep_rng_uniform(&g);
        CHECK(u >= 0 && u < 1 && u * 9007199254740992.0 == floor(u * 9007199254740992.0));
    }
    /* the same seed, the same stream; another seed, another */
    vd_sweep_rng a, b, c;
    vd_sweep_rng_seed(&a, 42);
    vd_sweep_rng_seed(&b, 42);
    vd_sweep_rng_seed(&c, 43);
    int same = 1, differ = 0;
    for (int i = 0; i < 100; i++) {
        uint64_t x = vd_sweep_rng_next(&a);
        same &= x == vd_sweep_rng_next(&b);
        differ |= x != vd_sweep_rng_next(&c);
    }
    CHECK(same && differ);
}

TEST(sweep_osc_log_matches_libm)
{
    /* the logarithm without libm: within 2 ulp (4.5e-16 relative, or 1e-300
     * absolute near x = 1 where ln x -> 0) of glibc's, which is correctly
     * rounded to within 1 ulp */
    CHECK(vd_sweep_log(1.0) == 0.0);
    double worst = 0;
    vd_sweep_rng g;
    vd_sweep_rng_seed(&g, 7);
    for (int i = 0; i < 200000; i++) {
        /* x spread over 2^-60 .. 2^60 and densely near 1 (the polar method's range) */
        double u = vd_sweep_rng_uniform(&g);
        double x = i % 2 ? ldexp(0.5 + u, (int)(i % 121) - 60) : 1e-12 + u;
        double l = log(x), m = vd_sweep_log(x);
        double err = fabs(m - l) / (fabs(l) > 1e-300 ? fabs(l) : 1e-300);
        if (err > worst)
            worst = err;
    }
    printf("    vd_sweep_log vs libm: worst relative difference %.3g over 200000 x\n", worst);
    CHECK(worst <= 4.5e-16);
}

TEST(sweep_osc_normal_and_uniform_moments)
{
    /* n = 200000 standard normals: mean 0 (sd of the estimate 1/sqrt n =
     * 0.00224), variance 1 (sd sqrt(2/n) = 0.00316), P(|z| < 1) = 0.682689
     * (sd sqrt(p(1-p)/n) = 0.00104): tolerances 4 sd */
    enum { N = 200000 };
    vd_sweep_rng g;
    vd_sweep_rng_seed(&g, 42);
    double s = 0, s2 = 0, in1 = 0, us = 0;
    for (int i = 0; i < N; i++) {
        double z = vd_sweep_rng_normal(&g);
        s += z;
        s2 += z * z;
        in1 += fabs(z) < 1;
        us += vd_sweep_rng_uniform(&g);
    }
    double mean = s / N, var = s2 / N - mean * mean;
    printf("    normal: mean %.5f, variance %.5f, P(|z|<1) %.5f; uniform mean %.5f\n", mean, var,
           in1 / N, us / N);
    CHECK(fabs(mean) < 4 * 0.00224);
    CHECK(fabs(var - 1) < 4 * 0.00316);
    CHECK(fabs(in1 / N - 0.682689) < 4 * 0.00104);
    /* uniform on [0, 1): mean 1/2, sd of the estimate sqrt(1/12/n) = 0.000645 */
    CHECK(fabs(us / N - 0.5) < 4 * 0.000645);
}

/* A stochastic file of one parameter with distribution `dist`, n runs. */
static int stoch(const char *dist, int n, vd_osc *o, vd_errlist *e)
{
    char text[4096];
    snprintf(text, sizeof text,
             XOSC_HEAD "    <Stochastic numberOfTestRuns=\"%d\" randomSeed=\"42\">\n"
                       "      <StochasticDistribution parameterName=\"P\">\n"
                       "        %s\n"
                       "      </StochasticDistribution>\n"
                       "    </Stochastic>\n" XOSC_TAIL,
             n, dist);
    return osc_parse(text, o, e);
}

TEST(sweep_osc_stochastic_distributions)
{
    vd_errlist *e = calloc(1, sizeof *e);
    vd_osc o;
    enum { N = 100000 };
    /* a normal truncated to mu +- sigma (rejection): every value inside;
     * mean mu (symmetric); variance sigma^2 (1 - 2 phi(1) / (2 Phi(1) - 1))
     * = 0.291126 sigma^2 (phi(1) = 0.2419707, 2 Phi(1) - 1 = 0.6826895). The
     * values lie within +- sigma, so the sd of the variance estimate is below
     * sigma^2 / sqrt N = 0.0032 sigma^2 and that of the mean below
     * sigma / sqrt N: tolerances 4 of them. mu = 10, sigma = 2 (variance 4). */
    CHECK(stoch("<NormalDistribution expectedValue=\"10\" variance=\"4\">"
                "<Range lowerLimit=\"8\" upperLimit=\"12\"/></NormalDistribution>",
                N, &o, e) == 0);
    CHECK(o.n_points == N && o.n_params == 1 && o.params[0].n == N && o.stochastic);
    double s = 0, s2 = 0;
    int inside = 1;
    for (int i = 0; i < o.params[0].n; i++) {
        double v = strtod(o.params[0].values[i], NULL);
        inside &= v >= 8 && v <= 12;
        s += v;
        s2 += v * v;
    }
    double mean = s / N, var = s2 / N - mean * mean;
    printf("    truncated normal: mean %.4f (10), variance %.4f (%.4f)\n", mean, var,
           4 * 0.291126);
    CHECK(inside);
    CHECK(fabs(mean - 10) < 4 * 2 / sqrt(N));
    CHECK(fabs(var - 4 * 0.291126) < 4 * 4 * 0.0032);
    vd_osc_free(&o);

    /* a histogram: weight 1 on [0, 1), 3 on [10, 11]: P(second) = 3/4
     * (sd sqrt(3/16/N) = 0.00137), uniform within each bin (mean 10.5) */
    CHECK(stoch("<Histogram><HistogramBin weight=\"1\"><Range lowerLimit=\"0\" upperLimit=\"1\"/>"
                "</HistogramBin><HistogramBin weight=\"3\"><Range lowerLimit=\"10\" "
                "upperLimit=\"11\"/></HistogramBin></Histogram>",
                N, &o, e) == 0);
    int hi = 0, ok = 1;
    double shi = 0;
    for (int i = 0; i < N && o.params[0].n == N; i++) {
        double v = strtod(o.params[0].values[i], NULL);
        ok &= (v >= 0 && v < 1) || (v >= 10 && v <= 11);
        if (v >= 10)
            hi++, shi += v;
    }
    CHECK(ok);
    CHECK(fabs((double)hi / N - 0.75) < 4 * 0.00137);
    CHECK(fabs(shi / hi - 10.5) < 4 * sqrt(1.0 / 12 / hi));
    vd_osc_free(&o);

    /* a probability set: values as written, frequencies by weight (0.2, 0.8;
     * sd sqrt(0.16/N) = 0.00126); a weight of 0 is never drawn */
    CHECK(stoch("<ProbabilityDistributionSet><Element value=\"dry\" weight=\"1\"/>"
                "<Element value=\"icy\" weight=\"0\"/>"
                "<Element value=\"0.7\" weight=\"4\"/></ProbabilityDistributionSet>",
                N, &o, e) == 0);
    int dry = 0, icy = 0, wet = 0;
    for (int i = 0; i < N && o.params[0].n == N; i++) {
        dry += strcmp(o.params[0].values[i], "dry") == 0;
        icy += strcmp(o.params[0].values[i], "icy") == 0;
        wet += strcmp(o.params[0].values[i], "0.7") == 0;
    }
    CHECK(dry + wet == N && icy == 0);
    CHECK(fabs((double)dry / N - 0.2) < 4 * 0.00126);
    vd_osc_free(&o);

    /* a uniform: every value in its range, the text reads back to the drawn double */
    CHECK(stoch("<UniformDistribution><Range lowerLimit=\"0.6\" upperLimit=\"0.85\"/>"
                "</UniformDistribution>",
                1000, &o, e) == 0);
    vd_sweep_rng g;
    vd_sweep_rng_seed(&g, 42);
    int exact = 1;
    for (int i = 0; i < 1000 && o.params[0].n == 1000; i++) {
        double want = 0.6 + vd_sweep_rng_uniform(&g) * (0.85 - 0.6);
        exact &= strtod(o.params[0].values[i], NULL) == want;
    }
    CHECK(exact);
    vd_osc_free(&o);
    free(e);
}

/* Two single-parameter distributions and a value set: their product, first slowest. */
TEST(sweep_osc_deterministic_product)
{
    const char *text = XOSC_HEAD
        "    <ScenarioFile filepath=\"s.xosc\"/>\n"
        "    <Deterministic>\n"
        "      <DeterministicSingleParameterDistribution parameterName=\"H\">\n"
        "        <DistributionRange stepWidth=\"0.01\">\n"
        "          <Range lowerLimit=\"0.55\" upperLimit=\"0.95\"/>\n"
        "        </DistributionRange>\n"
        "      </DeterministicSingleParameterDistribution>\n"
        "      <DeterministicMultiParameterDistribution>\n"
        "        <ValueSetDistribution>\n"
        "          <ParameterValueSet>\n"
        "            <ParameterAssignment parameterRef=\"M\" value=\"1500\"/>\n"
        "            <ParameterAssignment parameterRef=\"I\" value=\"2400\"/>\n"
        "          </ParameterValueSet>\n"
        "          <ParameterValueSet>\n"
        "            <ParameterAssignment parameterRef=\"I\" value=\"2600\"/>\n"
        "            <ParameterAssignment parameterRef=\"M\" value=\"1600\"/>\n"
        "          </ParameterValueSet>\n"
        "        </ValueSetDistribution>\n"
        "      </DeterministicMultiParameterDistribution>\n"
        "      <DeterministicSingleParameterDistribution parameterName=\"V\">\n"
        "        <DistributionSet><Element value=\"45 km/h\"/><Element value=\"55 km/h\"/>"
        "<Element value=\"dry\"/></DistributionSet>\n"
        "      </DeterministicSingleParameterDistribution>\n"
        "    </Deterministic>\n" XOSC_TAIL;
    vd_osc o;
    vd_errlist *e = calloc(1, sizeof *e);
    CHECK(osc_parse(text, &o, e) == 0);
    CHECK(o.n_dims == 3 && o.n_params == 4 && o.n_points == 41 * 2 * 3 && !o.stochastic);
    CHECK(o.dim_len[0] == 41 && o.dim_len[1] == 2 && o.dim_len[2] == 3);
    CHECK(strcmp(o.params[0].name, "H") == 0 && o.params[0].dim == 0);
    CHECK(strcmp(o.params[1].name, "M") == 0 && o.params[1].dim == 1);
    CHECK(strcmp(o.params[2].name, "I") == 0 && o.params[2].dim == 1);
    CHECK(strcmp(o.params[3].name, "V") == 0 && o.params[3].dim == 2);
    /* the range as a sweep file prints {from: 0.55, to: 0.95, step: 0.01}:
     * k/100 for k = 55..95, from integers */
    for (int k = 55; k <= 95 && o.params[0].n == 41; k++) {
        char want[16];
        snprintf(want, sizeof want, "0.%02d", k);
        if (want[3] == '0')
            want[3] = '\0';
        CHECK_MSG(strcmp(o.params[0].values[k - 55], want) == 0, "'%s' != '%s'",
                  o.params[0].values[k - 55], want);
    }
    /* a set's parameters take their values in the first set's order */
    CHECK(o.params[1].n == 2 && strcmp(o.params[1].values[1], "1600") == 0);
    CHECK(o.params[2].n == 2 && strcmp(o.params[2].values[1], "2600") == 0);
    CHECK(o.params[3].n == 3 && strcmp(o.params[3].values[0], "45 km/h") == 0 &&
          strcmp(o.params[3].values[2], "dry") == 0);
    /* positions: the element that names each parameter; the first and last
     * value (lowerLimit, upperLimit; the Elements' value attributes) */
    CHECK(o.params[0].line == 7 && o.params[0].col == 49);
    CHECK(o.params[0].first_line == 9 && o.params[0].first_col == 18);
    CHECK(o.params[0].last_line == 9 && o.params[0].last_col == 36);
    CHECK(o.params[3].first_line == 25 && o.params[3].first_col == 35);
    CHECK(o.scenario_file && strcmp(o.scenario_file, "s.xosc") == 0 && o.scenario_line == 5);
    CHECK(o.rev_minor == 3 && o.header_line == 3);
    vd_osc_free(&o);
    free(e);
}

TEST(sweep_osc_errors_at_their_position)
{
    /* no distribution at all */
    EXPECT_OSC_ERROR("    <ScenarioFile filepath=\"s.xosc\"/>\n", 4, 3, "holds no distribution");
    EXPECT_OSC_ERROR("    <Deterministic/>\n", 5, 5, "holds no distribution");
    EXPECT_OSC_ERROR("    <Stochastic numberOfTestRuns=\"3\"/>\n", 5, 5,
                     "holds no <StochasticDistribution>");
    /* an unknown element where a distribution is expected */
    EXPECT_OSC_ERROR("    <Deterministic>\n      <DistributionSet/>\n    </Deterministic>\n", 6,
                     7, "unknown element <DistributionSet> in <Deterministic>");
    EXPECT_OSC_ERROR("    <Stochastic numberOfTestRuns=\"3\">\n"
                     "      <StochasticDistribution parameterName=\"P\">\n"
                     "        <GammaDistribution/>\n"
                     "      </StochasticDistribution>\n    </Stochastic>\n",
                     7, 9, "unknown element <GammaDistribution>");
    /* a non-numeric value, a stepWidth <= 0, a variance < 0 */
    EXPECT_OSC_ERROR("    <Deterministic>\n"
                     "      <DeterministicSingleParameterDistribution parameterName=\"P\">\n"
                     "        <DistributionRange stepWidth=\"0.1\"><Range lowerLimit=\"abc\" "
                     "upperLimit=\"1\"/></DistributionRange>\n"
                     "      </DeterministicSingleParameterDistribution>\n    </Deterministic>\n",
                     7, 51, "lowerLimit=\"abc\": expected a number");
    EXPECT_OSC_ERROR("    <Deterministic>\n"
                     "      <DeterministicSingleParameterDistribution parameterName=\"P\">\n"
                     "        <DistributionRange stepWidth=\"-0.1\"><Range lowerLimit=\"0\" "
                     "upperLimit=\"1\"/></DistributionRange>\n"
                     "      </DeterministicSingleParameterDistribution>\n    </Deterministic>\n",
                     7, 28, "stepWidth=-0.1: must be > 0");
    EXPECT_OSC_ERROR("    <Stochastic numberOfTestRuns=\"3\">\n"
                     "      <StochasticDistribution parameterName=\"P\">\n"
                     "        <NormalDistribution expectedValue=\"1\" variance=\"-0.5\"/>\n"
                     "      </StochasticDistribution>\n    </Stochastic>\n",
                     7, 47, "variance=-0.5: must be >= 0");
    /* numberOfTestRuns missing, or not a whole number */
    EXPECT_OSC_ERROR("    <Stochastic randomSeed=\"1\">\n"
                     "      <StochasticDistribution parameterName=\"P\">\n"
                     "        <UniformDistribution><Range lowerLimit=\"0\" upperLimit=\"1\"/>"
                     "</UniformDistribution>\n"
                     "      </StochasticDistribution>\n    </Stochastic>\n",
                     5, 5, "missing attribute 'numberOfTestRuns'");
    EXPECT_OSC_ERROR("    <Stochastic numberOfTestRuns=\"2.5\">\n"
                     "      <StochasticDistribution parameterName=\"P\">\n"
                     "        <UniformDistribution><Range lowerLimit=\"0\" upperLimit=\"1\"/>"
                     "</UniformDistribution>\n"
                     "      </StochasticDistribution>\n    </Stochastic>\n",
                     5, 17, "expected a whole number");
    /* a parameter distributed twice; a value set missing a parameter */
    EXPECT_OSC_ERROR("    <Deterministic>\n"
                     "      <DeterministicSingleParameterDistribution parameterName=\"P\">"
                     "<DistributionSet><Element value=\"1\"/></DistributionSet>"
                     "</DeterministicSingleParameterDistribution>\n"
                     "      <DeterministicSingleParameterDistribution parameterName=\"P\">"
                     "<DistributionSet><Element value=\"2\"/></DistributionSet>"
                     "</DeterministicSingleParameterDistribution>\n"
                     "    </Deterministic>\n",
                     7, 49, "distributed twice (first at line 6)");
    EXPECT_OSC_ERROR(
        "    <Deterministic><DeterministicMultiParameterDistribution>"
        "<ValueSetDistribution>\n"
        "      <ParameterValueSet><ParameterAssignment parameterRef=\"A\" value=\"1\"/>"
        "<ParameterAssignment parameterRef=\"B\" value=\"1\"/></ParameterValueSet>\n"
        "      <ParameterValueSet><ParameterAssignment parameterRef=\"A\" value=\"2\"/>"
        "</ParameterValueSet>\n"
        "    </ValueSetDistribution></DeterministicMultiParameterDistribution>"
        "</Deterministic>\n",
        7, 7, "assigns no value to 'B'");
    /* an unknown attribute, a version without distributions, a scenario file */
    EXPECT_OSC_ERROR("    <Stochastic numberOfTestRuns=\"3\" randomseed=\"1\">\n"
                     "      <StochasticDistribution parameterName=\"P\">\n"
                     "        <UniformDistribution><Range lowerLimit=\"0\" upperLimit=\"1\"/>"
                     "</UniformDistribution>\n"
                     "      </StochasticDistribution>\n    </Stochastic>\n",
                     5, 38, "unknown attribute 'randomseed' (did you mean 'randomSeed'?)");
    vd_osc o;
    vd_errlist *e = calloc(1, sizeof *e);
    CHECK(osc_parse("<OpenSCENARIO>\n  <FileHeader revMajor=\"1\" revMinor=\"0\"/>\n"
                    "  <ParameterValueDistribution><Deterministic/></ParameterValueDistribution>\n"
                    "</OpenSCENARIO>\n",
                    &o, e) == -1);
    CHECK(has_error(e, 2, 28, "OpenSCENARIO 1.0"));
    CHECK(osc_parse("<OpenSCENARIO>\n  <FileHeader revMajor=\"1\" revMinor=\"2\"/>\n"
                    "  <Storyboard/>\n</OpenSCENARIO>\n",
                    &o, e) == -1);
    CHECK(has_error(e, 3, 3, "this is a scenario or a catalog"));
    CHECK(has_error(e, 1, 1, "holds no <ParameterValueDistribution>"));
    /* not well-formed: libxml2's message at its line and column */
    CHECK(osc_parse("<OpenSCENARIO>\n  <FileHeader revMajor=\"1\" revMinor=\"2\">\n", &o, e) ==
          -1);
    CHECK(e->n == 1 && e->e[0].line == 3 && strstr(e->e[0].msg, "not well-formed XML"));
    free(e);
}
