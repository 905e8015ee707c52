/* vdtest — golden comparison: reports. One line per comparison for people
 * (details on failure), JUnit XML, JSON Lines and GitHub annotations plus a
 * Markdown step summary for machines. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "internal.h"
#include "vdtest/io.h"

/* Detail lines for people: the worst this many signals and KPIs (machines
 * get all of them). */
#define HUMAN_MAX_SIGNALS 5

/* ---- people ------------------------------------------------------------------ */
static void put_headline(vd_buf *b, const vd_compare *c)
{
    for (int i = 0; i < c->n_reasons; i++)
        vd_buf_printf(b, "%s%s", i ? "; " : "", c->reasons[i]);
    if (c->stale_why[0] && !c->params_named)
        vd_buf_printf(b, " (%s)", c->stale_why);
}

char *vd_report_headline(const vd_compare *c)
{
    vd_buf b = {0};
    if (c->status == VD_CMP_ERROR) {
        char line[2048];
        if (c->errors.n > 0)
            vd_error_format(&c->errors.e[0], line, sizeof line);
        else
            snprintf(line, sizeof line, "bad input");
        vd_buf_puts(&b, line);
        if (c->errors.n + c->errors.dropped > 1)
            vd_buf_printf(&b, " (and %d more)", c->errors.n + c->errors.dropped - 1);
    } else {
        put_headline(&b, c);
    }
    return vd_buf_take(&b);
}

/* A number for people: 7 significant digits, no exponent for ordinary
 * magnitudes ("4321.5", "0.04105", "-1.2e-07"). */
static void put_val(vd_buf *b, double v)
{
    if (isnan(v))
        vd_buf_puts(b, "null");
    else
        vd_buf_printf(b, "%.7g", v);
}

/* " N" after a value, nothing for a plain number (unit "1" or ""). */
static void put_unit(vd_buf *b, const char *unit)
{
    if (unit[0] && strcmp(unit, "1") != 0)
        vd_buf_printf(b, " %s", unit);
}

/* A time in seconds as people read it: two decimals at most ("3.41", "6"). */
static void put_time(vd_buf *b, double t)
{
    char s[64];
    snprintf(s, sizeof s, "%.2f", t);
    char *dot = strchr(s, '.');
    if (dot) {
        char *e = s + strlen(s);
        while (e > dot + 1 && e[-1] == '0')
            *--e = '\0';
        if (e == dot + 1)
            *dot = '\0';
    }
    vd_buf_printf(b, "t = %s s", s);
}

/* How far outside, relative to the tolerance: "5.2×", "22×", "1300×". */
static void put_ratio(vd_buf *b, double r)
{
    if (r < 10)
        vd_buf_printf(b, "%.1f\u00d7", r);
    else
        vd_buf_printf(b, "%.0f\u00d7", r);
}

/* One failing signal in words, worst point first:
 * "Fz_FL: 5.2× its tolerance beyond the band at t = 3.41 s (result 4321.5 N,
 * golden 4100.2 N, tolerance ±4.1 N); 496 of 842 samples outside (59%)". */
static void put_signal(vd_buf *b, const vd_sigcmp *s)
{
    size_t checked = s->n_res + s->n_gold, out = s->out_res + s->out_gold;
    vd_buf_printf(b, "%s: ", s->name);
    if (isfinite(s->max_ratio)) {
        put_ratio(b, s->max_ratio);
        vd_buf_puts(b, " its tolerance beyond the band at ");
    } else {
        vd_buf_puts(b, "differs (tolerance 0) at ");
    }
    put_time(b, s->max_t);
    vd_buf_puts(b, " (result ");
    put_val(b, s->max_res);
    put_unit(b, s->unit);
    vd_buf_puts(b, ", golden ");
    put_val(b, s->max_gold);
    put_unit(b, s->unit);
    if (isfinite(s->max_ratio) && isfinite(s->max_gold)) {
        vd_buf_printf(b, ", tolerance \u00b1%.3g", vd_tol_halfheight(&s->tol, s->max_gold));
        put_unit(b, s->unit);
    }
    vd_buf_printf(b, "); %zu of %zu samples outside (%.3g%%)", out, checked, 100.0 * s->fraction);
    if (s->out_gold && !s->out_res)
        vd_buf_puts(b, ", all of them the golden's outside the result's band");
}

/* The signal's severity: its largest excess over its tolerance (Inf where
 * the tolerance is 0), then the fraction of samples outside. */
static int worse_signal(const vd_sigcmp *a, const vd_sigcmp *b)
{
    if (a->max_ratio != b->max_ratio)
        return a->max_ratio > b->max_ratio;
    return a->fraction > b->fraction;
}

/* How far a KPI is outside its tolerance, as a multiple of it. */
static double kpi_ratio(const vd_kpicmp *k)
{
    if (!k->in_result || isnan(k->result) || isnan(k->golden))
        return INFINITY;
    double d = fabs(k->result - k->golden);
    return k->allowed > 0 ? d / k->allowed : INFINITY;
}

/* The indices of the failing signals (kind 0) or KPIs (kind 1), worst
 * first (insertion sort: a few dozen at most). malloc'd; *n their count;
 * NULL when none or out of memory. */
static int *worst_first(const vd_compare *c, int kind, int *n)
{
    int total = kind == 0 ? c->n_signals : c->n_kpis;
    int *ix = malloc((size_t)(total > 0 ? total : 1) * sizeof *ix);
    *n = 0;
    if (!ix)
        return NULL;
    for (int i = 0; i < total; i++) {
        if (kind == 0 ? c->signals[i].pass : c->kpis[i].pass)
            continue;
        int k = (*n)++;
        while (k > 0 && (kind == 0 ? worse_signal(&c->signals[i], &c->signals[ix[k - 1]])
                                   : kpi_ratio(&c->kpis[i]) > kpi_ratio(&c->kpis[ix[k - 1]]))) {
            ix[k] = ix[k - 1];
            k--;
        }
        ix[k] = i;
    }
    return ix;
}

static void put_cones(vd_buf *b, const int *v, int n)
{
    vd_buf_puts(b, "[");
    for (int i = 0; i < n; i++)
        vd_buf_printf(b, "%s%d", i ? ", " : "", v[i]);
    vd_buf_puts(b, "]");
}

/* One failing KPI: "KPI max_roll_deg: 23× its tolerance (result 2.352918,
 * golden 2.299507, allowed ±0.0023)". */
static void put_kpi(vd_buf *b, const vd_kpicmp *k)
{
    if (!k->in_result) {
        vd_buf_printf(b, "KPI %s: missing from the result (golden ", k->name);
        put_val(b, k->golden);
        vd_buf_puts(b, ")");
        return;
    }
    vd_buf_printf(b, "KPI %s: ", k->name);
    double r = kpi_ratio(k);
    if (isfinite(r)) {
        put_ratio(b, r);
        vd_buf_puts(b, " its tolerance (result ");
    } else {
        vd_buf_puts(b, "differs (result ");
    }
    put_val(b, k->result);
    vd_buf_puts(b, ", golden ");
    put_val(b, k->golden);
    if (isfinite(r))
        vd_buf_printf(b, ", allowed \u00b1%.3g", k->allowed);
    vd_buf_puts(b, ")");
}

/* The failing signals (kind 0) or KPIs (kind 1), worst first, at most max
 * (0: all), then "and N more ... (see --json)". */
static void put_worst(vd_buf *b, const vd_compare *c, const char *indent, int kind, int max)
{
    int n;
    int *ix = worst_first(c, kind, &n);
    if (!ix) {
        b->failed = 1;
        return;
    }
    for (int i = 0; i < n; i++) {
        if (max > 0 && i == max) {
            vd_buf_printf(b, "%sand %d more %s (see --json)\n", indent, n - i,
                          kind == 0 ? (n - i == 1 ? "signal" : "signals")
                                    : (n - i == 1 ? "KPI" : "KPIs"));
            break;
        }
        vd_buf_puts(b, indent);
        if (kind == 0)
            put_signal(b, &c->signals[ix[i]]);
        else
            put_kpi(b, &c->kpis[ix[i]]);
        vd_buf_puts(b, "\n");
    }
    free(ix);
}

static void put_errors(vd_buf *b, const vd_compare *c, const char *indent)
{
    for (int i = 0; i < c->errors.n; i++) {
        char line[2048];
        vd_error_format(&c->errors.e[i], line, sizeof line);
        vd_buf_printf(b, "%s%s\n", indent, line);
    }
    if (c->errors.dropped)
        vd_buf_printf(b, "%s... and %d more\n", indent, c->errors.dropped);
}

/* The edited inputs: the files whose hash moved, then what changed in them
 * (the parameter lines follow). */
static void put_edit_note(vd_buf *b, const vd_compare *c, const char *indent)
{
    int s = c->stale & VD_STALE_SCENARIO, v = c->stale & VD_STALE_VEHICLE;
    if (!(s || v) && (!c->stale_why[0] || c->n_param_changes > 0))
        return; /* nothing, or --set changes: the parameter lines say it */
    vd_buf_printf(b, "%snote: ", indent);
    if (c->n_param_changes == 0 && c->stale_why[0])
        vd_buf_printf(b, "%s", c->stale_why);
    else
        vd_buf_printf(b, "%s%s%s edited since the golden", s ? "scenario" : "",
                      s && v ? " and " : "", v ? "vehicle" : "");
    if (s)
        vd_buf_printf(b, " (scenario sha256 %.12s -> %.12s)", c->meta_golden.scenario_sha256,
                      c->meta_result.scenario_sha256);
    if (v)
        vd_buf_printf(b, " (vehicle sha256 %.12s -> %.12s)", c->meta_golden.vehicle_sha256,
                      c->meta_result.vehicle_sha256);
    vd_buf_puts(b, "\n");
}

/* The detail lines (each INDENT...\n): a changed verdict and cone list
 * first, then the signals and the KPIs, each worst first (at most max of
 * each; 0: all), then the notes. */
static void put_details(vd_buf *b, const vd_compare *c, const char *indent, int max)
{
    if (c->status == VD_CMP_ERROR) {
        put_errors(b, c, indent);
        return;
    }
    if (c->verdict_changed || c->reason_changed)
        vd_buf_printf(b, "%sverdict: golden %s%s%s%s, result %s%s%s%s\n", indent,
                      c->verdict_golden, c->reason_golden[0] ? " (\"" : "", c->reason_golden,
                      c->reason_golden[0] ? "\")" : "", c->verdict_result,
                      c->reason_result[0] ? " (\"" : "", c->reason_result,
                      c->reason_result[0] ? "\")" : "");
    if (c->cones_changed) {
        vd_buf_printf(b, "%scones hit: golden ", indent);
        put_cones(b, c->cones_golden, c->n_cones_golden);
        vd_buf_puts(b, ", result ");
        put_cones(b, c->cones_result, c->n_cones_result);
        vd_buf_puts(b, "\n");
    }
    put_worst(b, c, indent, 0, max);
    put_worst(b, c, indent, 1, max);
    put_edit_note(b, c, indent);
    for (int i = 0; i < c->n_param_changes; i++)
        vd_buf_printf(b, "%sparameter %s%s%s%s\n", indent, c->param_changes[i],
                      c->param_sources[i][0] ? " (" : "", c->param_sources[i],
                      c->param_sources[i][0] ? ")" : "");
    if (c->stale & VD_STALE_OVERRIDES)
        vd_buf_printf(b, "%snote: result run with \"%s\", golden with \"%s\"\n", indent,
                      c->meta_result.overrides, c->meta_golden.overrides);
}

static void render_human(vd_buf *b, const vd_compare *c, int details)
{
    if (c->status == VD_CMP_PASS) {
        vd_buf_printf(b, "PASS %s", c->name);
        if (c->traces_compared || c->summaries_compared) {
            vd_buf_puts(b, " (");
            if (c->traces_compared)
                vd_buf_printf(b, "%d signal%s", c->n_signals, c->n_signals == 1 ? "" : "s");
            if (c->summaries_compared)
                vd_buf_printf(b, "%s%d KPI%s", c->traces_compared ? ", " : "", c->n_kpis,
                              c->n_kpis == 1 ? "" : "s");
            vd_buf_puts(b, ")");
        }
        if (c->stale_why[0])
            vd_buf_printf(b, " (%s)", c->stale_why);
        vd_buf_puts(b, "\n");
        return;
    }
    char *h = vd_report_headline(c);
    vd_buf_printf(b, "%s %s: %s\n", c->status == VD_CMP_FAIL ? "FAIL" : "ERROR", c->name,
                  h ? h : "");
    free(h);
    if (details)
        put_details(b, c, "  ", HUMAN_MAX_SIGNALS);
}

void vd_report_human(FILE *f, const vd_compare *c, int details)
{
    vd_buf b = {0};
    render_human(&b, c, details);
    if (b.p)
        fputs(b.p, f);
    vd_buf_free(&b);
}

/* ---- JUnit XML ----------------------------------------------------------------- */

/* When the result's verdict is fail or changed: its failures, the first
 * cause first (its summary.json "failures", else its "reason"), into msg
 * as "; result fail: A; B", and one line per failed criterion into body.
 * Older summaries without "failures" and "criteria" give what they have. */
static void put_result_failures(vd_buf *msg, vd_buf *body, const vd_compare *c)
{
    if (!c->summaries_compared || (strcmp(c->verdict_result, "fail") != 0 && !c->verdict_changed))
        return;
    for (int i = 0; i < c->n_result_failures; i++) {
        vd_buf_printf(msg, "%s%s", i ? "; " : "; result fail: ", c->result_failures[i]);
        vd_buf_printf(body, "result failure: %s\n", c->result_failures[i]);
    }
    if (!c->n_result_failures && c->reason_result[0]) {
        vd_buf_printf(msg, "; result %s: %s", c->verdict_result, c->reason_result);
        vd_buf_printf(body, "result failure: %s\n", c->reason_result);
    }
    for (int i = 0; i < c->n_failed_criteria; i++)
        vd_buf_printf(body, "failed criterion: %s\n", c->failed_criteria[i]);
}

/* One <failure> or <error> of a testcase that did not pass. */
static void junit_failure(vd_buf *b, const vd_compare *c)
{
    char *h = vd_report_headline(c);
    int fail = c->status == VD_CMP_FAIL;
    vd_buf msg = {0}, body = {0};
    vd_buf_puts(&msg, h ? h : "");
    free(h);
    if (fail)
        put_result_failures(&msg, &body, c);
    put_details(&body, c, "", 0);
    vd_buf_printf(b, "      <%s message=\"", fail ? "failure" : "error");
    vd_xml_escape(b, msg.p ? msg.p : "", 1);
    vd_buf_printf(b, "\" type=\"%s\">", fail ? "golden-mismatch" : "bad-input");
    vd_xml_escape(b, body.p ? body.p : "", 0);
    vd_buf_printf(b, "</%s>\n", fail ? "failure" : "error");
    if (msg.failed || body.failed)
        b->failed = 1;
    vd_buf_free(&msg);
    vd_buf_free(&body);
}

char *vd_report_junit(const vd_compare *const *list, int n, const char *suite)
{
    vd_buf b = {0};
    int fails = 0, errors = 0;
    double total = 0;
    for (int i = 0; i < n; i++) {
        fails += list[i]->status == VD_CMP_FAIL;
        errors += list[i]->status == VD_CMP_ERROR;
        total += list[i]->time_s;
    }
    const char *sname = suite && *suite ? suite : "vdtest";
    vd_buf_puts(&b, "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"");
    vd_xml_escape(&b, sname, 1);
    vd_buf_printf(&b, "\" tests=\"%d\" failures=\"%d\" errors=\"%d\" time=\"%.6f\">\n", n, fails,
                  errors, total);
    vd_buf_puts(&b, "  <testsuite name=\"");
    vd_xml_escape(&b, sname, 1);
    vd_buf_printf(&b,
                  "\" tests=\"%d\" failures=\"%d\" errors=\"%d\" skipped=\"0\" time=\"%.6f\">\n",
                  n, fails, errors, total);
    for (int i = 0; i < n; i++) {
        const vd_compare *c = list[i];
        vd_buf_puts(&b, "    <testcase name=\"");
        vd_xml_escape(&b, c->name, 1);
        vd_buf_puts(&b, "\" classname=\"");
        vd_xml_escape(&b, sname, 1);
        vd_buf_printf(&b, "\" time=\"%.6f\"", c->time_s);
        if (c->status == VD_CMP_PASS && c->n_warnings == 0) {
            vd_buf_puts(&b, "/>\n");
            continue;
        }
        vd_buf_puts(&b, ">\n");
        if (c->status != VD_CMP_PASS)
            junit_failure(&b, c);
        if (c->n_warnings) {
            vd_buf_puts(&b, "      <system-out>");
            for (int w = 0; w < c->n_warnings; w++) {
                vd_xml_escape(&b, c->warnings[w], 0);
                vd_buf_puts(&b, "\n");
            }
            vd_buf_puts(&b, "</system-out>\n");
        }
        vd_buf_puts(&b, "    </testcase>\n");
    }
    vd_buf_puts(&b, "  </testsuite>\n</testsuites>\n");
    return vd_buf_take(&b);
}

/* ---- JSON Lines ----------------------------------------------------------------- */
static void js_str(vd_buf *b, const char *str)
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    vd_buf_put(b, "\"", 1);
    while (*s) {
        const unsigned char *run = s;
        while (*s >= 0x20 && *s < 0x80 && *s != '"' && *s != '\\')
            s++;
        vd_buf_put(b, (const char *)run, (size_t)(s - run));
        if (!*s)
            break;
        if (*s == '"' || *s == '\\') {
            char e[2] = {'\\', (char)*s};
            vd_buf_put(b, e, 2);
            s++;
        } else if (*s < 0x20) {
            char e[7] = {'\\', 'u', '0', '0', hex[*s >> 4], hex[*s & 15], 0};
            vd_buf_put(b, e, 6);
            s++;
        } else {
            unsigned cp;
            int n = vd_utf8_decode(s, 4, &cp);
            if (n > 0) {
                vd_buf_put(b, (const char *)s, (size_t)n);
                s += n;
            } else {
                vd_buf_puts(b, "\\ufffd");
                s++;
            }
        }
    }
    vd_buf_put(b, "\"", 1);
}

/* The shortest of %.15g .. %.17g that reads back exactly; null if not finite. */
static void js_num(vd_buf *b, double v)
{
    if (!isfinite(v)) {
        vd_buf_puts(b, "null");
        return;
    }
    char t[VD_FMT_SHORTEST_MAX];
    vd_fmt_shortest(t, v);
    vd_buf_puts(b, t);
}

static void js_key(vd_buf *b, int *first, const char *k)
{
    if (!*first)
        vd_buf_puts(b, ",");
    *first = 0;
    js_str(b, k);
    vd_buf_puts(b, ":");
}

static void js_strlist(vd_buf *b, char *const *v, int n)
{
    vd_buf_puts(b, "[");
    for (int i = 0; i < n; i++) {
        if (i)
            vd_buf_puts(b, ",");
        js_str(b, v[i]);
    }
    vd_buf_puts(b, "]");
}

static void js_ints(vd_buf *b, const int *v, int n)
{
    vd_buf_puts(b, "[");
    for (int i = 0; i < n; i++)
        vd_buf_printf(b, "%s%d", i ? "," : "", v[i]);
    vd_buf_puts(b, "]");
}

static const char *status_name(vd_cmp_status s)
{
    return s == VD_CMP_PASS ? "pass" : s == VD_CMP_FAIL ? "fail" : "error";
}

/* "span": the time spans compared, or null */
static void js_span(vd_buf *b, const vd_compare *c)
{
    if (c->traces_compared) {
        vd_buf_puts(b, "{\"result\":[");
        js_num(b, c->t0_res);
        vd_buf_puts(b, ",");
        js_num(b, c->tn_res);
        vd_buf_puts(b, "],\"golden\":[");
        js_num(b, c->t0_gold);
        vd_buf_puts(b, ",");
        js_num(b, c->tn_gold);
        vd_buf_puts(b, "],\"slack\":");
        js_num(b, c->span_slack);
        vd_buf_printf(b, ",\"ok\":%s}", c->span ? "false" : "true");
    } else {
        vd_buf_puts(b, "null");
    }
}

/* one signal's comparison */
static void js_signal(vd_buf *b, const vd_sigcmp *s)
{
    int g = 1;
    vd_buf_puts(b, "{");
    js_key(b, &g, "name");
    js_str(b, s->name);
    js_key(b, &g, "unit");
    js_str(b, s->unit);
    js_key(b, &g, "pass");
    vd_buf_puts(b, s->pass ? "true" : "false");
    js_key(b, &g, "checked");
    vd_buf_printf(b, "%zu", s->n_res + s->n_gold);
    js_key(b, &g, "outside");
    vd_buf_printf(b, "%zu", s->out_res + s->out_gold);
    js_key(b, &g, "outside_result");
    vd_buf_printf(b, "%zu", s->out_res);
    js_key(b, &g, "outside_golden");
    vd_buf_printf(b, "%zu", s->out_gold);
    js_key(b, &g, "fraction");
    js_num(b, s->fraction);
    js_key(b, &g, "max_excess_ratio");
    js_num(b, s->max_ratio);
    js_key(b, &g, "max_excess_t");
    js_num(b, s->max_t);
    js_key(b, &g, "first");
    if (s->has_first) {
        vd_buf_printf(b, "{\"side\":\"%s\",\"t\":", s->first_side == 0 ? "result" : "golden");
        js_num(b, s->first_t);
        vd_buf_puts(b, ",\"result\":");
        js_num(b, s->first_res);
        vd_buf_puts(b, ",\"golden\":");
        js_num(b, s->first_gold);
        vd_buf_puts(b, ",\"lo\":");
        js_num(b, s->first_lo);
        vd_buf_puts(b, ",\"hi\":");
        js_num(b, s->first_hi);
        vd_buf_puts(b, "}");
    } else {
        vd_buf_puts(b, "null");
    }
    js_key(b, &g, "rms");
    js_num(b, s->rms);
    js_key(b, &g, "atol");
    js_num(b, s->tol.atol);
    js_key(b, &g, "rtol");
    js_num(b, s->tol.rtol);
    js_key(b, &g, "nominal");
    js_num(b, s->tol.nominal);
    js_key(b, &g, "dt");
    js_num(b, s->tol.dt);
    vd_buf_puts(b, "}");
}

/* "verdict", "reason", "kpis", "cones": the summaries compared */
static void js_summaries(vd_buf *b, int *f, const vd_compare *c)
{
    js_key(b, f, "verdict");
    if (c->summaries_compared) {
        vd_buf_puts(b, "{\"result\":");
        js_str(b, c->verdict_result);
        vd_buf_puts(b, ",\"golden\":");
        js_str(b, c->verdict_golden);
        vd_buf_printf(b, ",\"changed\":%s}", c->verdict_changed ? "true" : "false");
    } else {
        vd_buf_puts(b, "null");
    }
    js_key(b, f, "reason");
    if (c->summaries_compared) {
        vd_buf_puts(b, "{\"result\":");
        js_str(b, c->reason_result);
        vd_buf_puts(b, ",\"golden\":");
        js_str(b, c->reason_golden);
        vd_buf_printf(b, ",\"changed\":%s}", c->reason_changed ? "true" : "false");
    } else {
        vd_buf_puts(b, "null");
    }
    js_key(b, f, "kpis");
    vd_buf_puts(b, "[");
    for (int i = 0; i < c->n_kpis; i++) {
        const vd_kpicmp *k = &c->kpis[i];
        vd_buf_puts(b, i ? ",{\"name\":" : "{\"name\":");
        js_str(b, k->name);
        vd_buf_puts(b, ",\"result\":");
        js_num(b, k->result);
        vd_buf_puts(b, ",\"golden\":");
        js_num(b, k->golden);
        vd_buf_puts(b, ",\"allowed\":");
        js_num(b, k->allowed);
        vd_buf_printf(b, ",\"in_result\":%s,\"pass\":%s}", k->in_result ? "true" : "false",
                      k->pass ? "true" : "false");
    }
    vd_buf_puts(b, "]");
    js_key(b, f, "cones");
    if (c->summaries_compared) {
        vd_buf_puts(b, "{\"result\":");
        js_ints(b, c->cones_result, c->n_cones_result);
        vd_buf_puts(b, ",\"golden\":");
        js_ints(b, c->cones_golden, c->n_cones_golden);
        vd_buf_printf(b, ",\"changed\":%s}", c->cones_changed ? "true" : "false");
    } else {
        vd_buf_puts(b, "null");
    }
}

/* "golden_meta": where the golden came from, or null */
static void js_meta(vd_buf *b, const vd_compare *c)
{
    if (c->meta_golden.present) {
        const vd_run_meta *m = &c->meta_golden;
        vd_buf_puts(b, "{\"scenario\":");
        js_str(b, m->scenario);
        vd_buf_puts(b, ",\"vdtest_version\":");
        js_str(b, m->vdtest_version);
        vd_buf_puts(b, ",\"git_hash\":");
        js_str(b, m->git_hash);
        vd_buf_puts(b, ",\"compiler\":");
        js_str(b, m->compiler);
        vd_buf_puts(b, ",\"cflags\":");
        js_str(b, m->cflags);
        vd_buf_puts(b, ",\"scenario_sha256\":");
        js_str(b, m->scenario_sha256);
        vd_buf_puts(b, ",\"vehicle_sha256\":");
        js_str(b, m->vehicle_sha256);
        vd_buf_puts(b, "}");
    } else {
        vd_buf_puts(b, "null");
    }
}

char *vd_report_jsonl(const vd_compare *c)
{
    vd_buf b = {0};
    int f = 1;
    vd_buf_puts(&b, "{");
    js_key(&b, &f, "name");
    js_str(&b, c->name);
    js_key(&b, &f, "status");
    js_str(&b, status_name(c->status));
    js_key(&b, &f, "result");
    js_str(&b, c->result_path);
    js_key(&b, &f, "golden");
    js_str(&b, c->golden_path);
    js_key(&b, &f, "result_trace");
    js_str(&b, c->result_trace);
    js_key(&b, &f, "golden_trace");
    js_str(&b, c->golden_trace);
    js_key(&b, &f, "reasons");
    js_strlist(&b, c->reasons, c->n_reasons);
    js_key(&b, &f, "errors");
    vd_buf_puts(&b, "[");
    for (int i = 0; i < c->errors.n; i++) {
        char line[2048];
        vd_error_format(&c->errors.e[i], line, sizeof line);
        if (i)
            vd_buf_puts(&b, ",");
        js_str(&b, line);
    }
    vd_buf_puts(&b, "]");
    js_key(&b, &f, "warnings");
    js_strlist(&b, c->warnings, c->n_warnings);
    js_key(&b, &f, "stale");
    js_str(&b, c->stale_why);
    js_key(&b, &f, "time_s");
    js_num(&b, c->time_s);
    js_key(&b, &f, "span");
    js_span(&b, c);
    js_key(&b, &f, "signals_compared");
    vd_buf_printf(&b, "%d", c->n_signals);
    js_key(&b, &f, "signals_failed");
    vd_buf_printf(&b, "%d", c->n_signals_failed);
    js_key(&b, &f, "signals");
    vd_buf_puts(&b, "[");
    for (int i = 0; i < c->n_signals; i++) {
        if (i)
            vd_buf_puts(&b, ",");
        js_signal(&b, &c->signals[i]);
    }
    vd_buf_puts(&b, "]");
    js_summaries(&b, &f, c);
    js_key(&b, &f, "golden_meta");
    js_meta(&b, c);
    vd_buf_puts(&b, "}\n");
    return vd_buf_take(&b);
}

/* ---- GitHub --------------------------------------------------------------------- */
/* Workflow-command escaping: data %, CR, LF; properties also ':' and ','. */
static void gh_escape(vd_buf *b, const char *s, int property)
{
    for (; *s; s++) {
        switch (*s) {
        case '%':
            vd_buf_puts(b, "%25");
            break;
        case '\r':
            vd_buf_puts(b, "%0D");
            break;
        case '\n':
            vd_buf_puts(b, "%0A");
            break;
        case ':':
            vd_buf_puts(b, property ? "%3A" : ":");
            break;
        case ',':
            vd_buf_puts(b, property ? "%2C" : ",");
            break;
        default:
            vd_buf_put(b, s, 1);
        }
    }
}

/* A Markdown table cell: '|' escaped, newlines as spaces. */
static void md_cell(vd_buf *b, const char *s)
{
    for (; *s; s++) {
        if (*s == '|')
            vd_buf_puts(b, "\\|");
        else if (*s == '\n' || *s == '\r')
            vd_buf_puts(b, " ");
        else
            vd_buf_put(b, s, 1);
    }
}

vd_status vd_report_github(const vd_compare *const *list, int n, const char *summary_path,
                           FILE *annotations, vd_error *err)
{
    if (annotations)
        for (int i = 0; i < n; i++) {
            const vd_compare *c = list[i];
            if (c->status == VD_CMP_PASS)
                continue;
            vd_buf b = {0};
            char *h = vd_report_headline(c);
            vd_buf_puts(&b, "::error title=");
            char title[400];
            snprintf(title, sizeof title, "vdtest golden: %s %s", c->name,
                     c->status == VD_CMP_FAIL ? "differs" : "bad input");
            gh_escape(&b, title, 1);
            vd_buf_puts(&b, "::");
            gh_escape(&b, h ? h : "", 0);
            free(h);
            vd_buf_puts(&b, "\n");
            if (b.p)
                fputs(b.p, annotations);
            vd_buf_free(&b);
        }
    if (!summary_path || !*summary_path)
        return VD_OK;
    int pass = 0, fail = 0, error = 0;
    for (int i = 0; i < n; i++) {
        pass += list[i]->status == VD_CMP_PASS;
        fail += list[i]->status == VD_CMP_FAIL;
        error += list[i]->status == VD_CMP_ERROR;
    }
    vd_buf b = {0};
    vd_buf_printf(&b, "### vdtest golden comparison\n\n%d passed, %d failed, %d bad input\n\n",
                  pass, fail, error);
    vd_buf_puts(&b, "| | scenario | signals outside | KPIs outside | verdict | details |\n"
                    "|---|---|---|---|---|---|\n");
    for (int i = 0; i < n; i++) {
        const vd_compare *c = list[i];
        const char *mark = c->status == VD_CMP_PASS   ? "\u2705"
                           : c->status == VD_CMP_FAIL ? "\u274c"
                                                      : "\u26a0\ufe0f";
        vd_buf_printf(&b, "| %s | ", mark);
        md_cell(&b, c->name);
        vd_buf_puts(&b, " | ");
        if (c->traces_compared)
            vd_buf_printf(&b, "%d / %d", c->n_signals_failed, c->n_signals);
        vd_buf_puts(&b, " | ");
        if (c->summaries_compared)
            vd_buf_printf(&b, "%d / %d", c->n_kpis_failed + c->n_kpis_missing, c->n_kpis);
        vd_buf_puts(&b, " | ");
        if (c->summaries_compared) {
            if (c->verdict_changed) {
                md_cell(&b, c->verdict_golden);
                vd_buf_puts(&b, " \u2192 ");
            }
            md_cell(&b, c->verdict_result);
        }
        vd_buf_puts(&b, " | ");
        if (c->status != VD_CMP_PASS) {
            char *h = vd_report_headline(c);
            md_cell(&b, h ? h : "");
            free(h);
        }
        vd_buf_puts(&b, " |\n");
    }
    vd_buf_puts(&b, "\n");
    if (b.failed) {
        vd_buf_free(&b);
        return vd_error_set(err, VD_ERR_INTERNAL, summary_path, 0, 0, "out of memory");
    }
    /* an append cannot go to a temporary name: on a failure the file is cut
     * back to its length before, so no half table is left in it */
    struct stat sb;
    off_t before = stat(summary_path, &sb) == 0 && S_ISREG(sb.st_mode) ? sb.st_size : -1;
    FILE *f = fopen(summary_path, "a");
    if (!f) {
        int e = errno;
        vd_buf_free(&b);
        return vd_error_set(err, VD_ERR_IO, summary_path, 0, 0, "cannot append: %s", strerror(e));
    }
    size_t w = fwrite(b.p, 1, b.len, f);
    int bad = w != b.len || ferror(f);
    int e = errno;
    if (fclose(f) != 0 && !bad) {
        bad = 1;
        e = errno;
    }
    vd_buf_free(&b);
    if (bad) {
        if (before >= 0 && truncate(summary_path, before) != 0) {
            /* nothing more to do: the error below is reported */
        }
        return vd_error_set(err, VD_ERR_IO, summary_path, 0, 0, "cannot append: %s", strerror(e));
    }
    return VD_OK;
}
