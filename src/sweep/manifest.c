/* vdtest — sweeps: the sweep's identity, its hash, manifest.json.
 *
 * The identity is everything the results depend on and that every shard of
 * one sweep shares: the sweep file's, the base scenario's and the vehicle's
 * SHA-256, the vdtest version and commit, the extra --set options, every axis
 * with its values, the point count. Paths are not part of it (shards may run
 * on machines with other directory layouts); the shard is not either. The
 * SHA-256 of the identity's JSON text is the manifest hash: every point file
 * carries it, --resume and merge compare it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/golden.h"
#include "vdtest/io.h"
#include "vdtest/sweep.h"
#include "vdtest/util.h"

#include "internal.h"
#include "vdtest/version.h"

#define IDENT_FORMAT "vdtest-sweep-1"

/* A range axis by its generator (vd_sweep_range), not its values: the
 * manifest of a 10^6-point axis is as small as a 2-point one's. */
static void emit_range(vd_json *j, const vd_sweep_range *r)
{
    vd_json_begin_object(j, "range");
    vd_json_int(j, "count", r->count);
    vd_json_number(j, "from", r->from);
    vd_json_number(j, "inc", r->inc);
    vd_json_number(j, "to", r->to);
    vd_json_int(j, "counted", r->counted);
    vd_json_int(j, "decimals", r->decimals);
    vd_json_string(j, "unit", r->unit);
    vd_json_int(j, "space", r->space);
    vd_json_end_object(j);
}

static void emit_identity(vd_json *j, const char *key, const vd_sweep_ident *id)
{
    const vd_sweep *sw = id->sw;
    vd_json_begin_object(j, key);
    vd_json_string(j, "format", IDENT_FORMAT);
    vd_json_string(j, "name", sw->name);
    vd_json_string(j, "sweep_sha256", sw->sha256);
    vd_json_string(j, "scenario_sha256", id->scenario_sha256);
    vd_json_string(j, "vehicle_sha256", id->vehicle_sha256);
    vd_json_string(j, "vdtest_version", id->version ? id->version : vd_version());
    vd_json_string(j, "git_hash", id->git_hash ? id->git_hash : vd_git_hash());
    vd_json_begin_array(j, "overrides");
    for (int i = 0; i < id->n_sets; i++)
        vd_json_string(j, NULL, id->sets[i]);
    vd_json_end_array(j);
    vd_json_int(j, "points", sw->n_points);
    vd_json_begin_array(j, "axes");
    for (int a = 0; a < sw->n_axes; a++) {
        const vd_sweep_axis *ax = &sw->axes[a];
        vd_json_begin_object(j, NULL);
        vd_json_string(j, "path", ax->path);
        vd_json_int(j, "dim", ax->dim);
        if (ax->range.on) {
            emit_range(j, &ax->range);
        } else {
            vd_json_begin_array(j, "values");
            for (int k = 0; k < ax->n; k++)
                vd_json_string(j, NULL, ax->values[k]);
            vd_json_end_array(j);
        }
        vd_json_end_object(j);
    }
    vd_json_end_array(j);
    vd_json_end_object(j);
}

vd_status vd_sweep_identity(const vd_sweep_ident *id, char **json, size_t *len, char hash[65])
{
    vd_json j;
    vd_json_init(&j);
    emit_identity(&j, NULL, id);
    if (j.out.failed) {
        vd_json_free(&j);
        return VD_ERR_INTERNAL;
    }
    vd_sha256_hex(j.out.p, j.out.len, hash);
    if (json) {
        *json = j.out.p;
        if (len)
            *len = j.out.len;
    } else {
        vd_json_free(&j);
    }
    return VD_OK;
}

vd_status vd_sweep_write_manifest(const char *dir, const vd_sweep_ident *id,
                                  const vd_sweep_shard *shard, const char *const *merged_from,
                                  int n_merged, vd_error *err)
{
    char hash[65];
    if (vd_sweep_identity(id, NULL, NULL, hash) != VD_OK)
        return vd_error_set(err, VD_ERR_INTERNAL, dir, 0, 0, "out of memory");
    char path[4096];
    int k = snprintf(path, sizeof path, "%s/manifest.json", dir);
    if (k < 0 || (size_t)k >= sizeof path)
        return vd_error_set(err, VD_ERR_IO, dir, 0, 0, "path too long");
    vd_json j;
    vd_json_init(&j);
    vd_json_begin_object(&j, NULL);
    vd_json_string(&j, "manifest_hash", hash);
    vd_json_begin_object(&j, "sweep");
    vd_json_string(&j, "path", id->sw->path);
    vd_json_string(&j, "sha256", id->sw->sha256);
    vd_json_end_object(&j);
    vd_json_begin_object(&j, "scenario");
    vd_json_string(&j, "path", id->sw->scenario);
    vd_json_string(&j, "sha256", id->scenario_sha256);
    vd_json_end_object(&j);
    vd_json_begin_object(&j, "vehicle");
    vd_json_string(&j, "path", id->vehicle_path);
    vd_json_string(&j, "sha256", id->vehicle_sha256);
    vd_json_end_object(&j);
    vd_json_string(&j, "vdtest_version", vd_version());
    vd_json_string(&j, "git_hash", vd_git_hash());
    vd_json_string(&j, "compiler", vd_build_compiler());
    vd_json_begin_object(&j, "shard");
    vd_json_int(&j, "index", shard->index);
    vd_json_int(&j, "count", shard->count);
    vd_json_int(&j, "first", shard->first);
    vd_json_int(&j, "end", shard->end);
    vd_json_end_object(&j);
    if (merged_from) {
        vd_json_begin_array(&j, "merged_from");
        for (int i = 0; i < n_merged; i++)
            vd_json_string(&j, NULL, merged_from[i]);
        vd_json_end_array(&j);
    }
    emit_identity(&j, "identity", id);
    vd_json_end_object(&j);
    return vd_json_write_file(&j, path, err);
}

/* ---- reading ---------------------------------------------------------------- */

void vd_sweep_manifest_free(vd_sweep_manifest *m)
{
    if (!m)
        return;
    for (int a = 0; a < m->n_axes; a++) {
        if (m->axis_values && m->axis_values[a]) {
            for (int k = 0; k < m->axis_n[a]; k++)
                free(m->axis_values[a][k]);
            free(m->axis_values[a]);
        }
        if (m->axis_paths)
            free(m->axis_paths[a]);
    }
    free(m->axis_paths);
    free(m->axis_n);
    free(m->axis_values);
    free(m->axis_dim);
    free(m->axis_range);
    for (int i = 0; i < m->n_sets; i++)
        free(m->sets[i]);
    free(m->sets);
    free(m->sweep_path);
    free(m->scenario_path);
    free(m->vehicle_path);
    memset(m, 0, sizeof *m);
}

/* A string member copied into buf; -1 when absent, not a string or too long. */
static int get_str(const vd_jvalue *o, const char *key, char *buf, size_t n)
{
    const vd_jvalue *v = vd_jget(o, key);
    if (!v || v->kind != VD_JSTRING || v->len >= n || strlen(v->string) != v->len)
        return -1;
    memcpy(buf, v->string, v->len + 1);
    return 0;
}

static int get_int(const vd_jvalue *o, const char *key, long long *out)
{
    const vd_jvalue *v = vd_jget(o, key);
    if (!v || v->kind != VD_JNUMBER || v->number != (double)(long long)v->number)
        return -1;
    *out = (long long)v->number;
    return 0;
}

/* The identity's and the shard's scalars into m: the first missing or
 * invalid one, or NULL. */
static const char *read_scalars(const vd_jvalue *root, vd_sweep_manifest *m)
{
    const vd_jvalue *id = vd_jget(root, "identity");
    const vd_jvalue *sh = vd_jget(root, "shard");
    long long v;
    if (get_str(root, "manifest_hash", m->hash, sizeof m->hash) != 0)
        return "manifest_hash";
    if (!id || id->kind != VD_JOBJECT)
        return "identity";
    if (get_str(id, "sweep_sha256", m->sweep_sha256, sizeof m->sweep_sha256) != 0)
        return "identity.sweep_sha256";
    if (get_str(id, "scenario_sha256", m->scenario_sha256, sizeof m->scenario_sha256))
        return "identity.scenario_sha256";
    if (get_str(id, "vehicle_sha256", m->vehicle_sha256, sizeof m->vehicle_sha256))
        return "identity.vehicle_sha256";
    if (get_str(id, "vdtest_version", m->version, sizeof m->version) != 0)
        return "identity.vdtest_version";
    if (get_str(id, "git_hash", m->git_hash, sizeof m->git_hash) != 0)
        return "identity.git_hash";
    if (get_str(id, "name", m->name, sizeof m->name) != 0)
        return "identity.name";
    if (get_int(id, "points", &m->n_points) != 0 || m->n_points < 1 ||
        m->n_points > VD_SWEEP_MAX_POINTS)
        return "identity.points";
    if (!sh || sh->kind != VD_JOBJECT)
        return "shard";
    if (get_int(sh, "index", &v) != 0 || v < 1 || v > VD_SWEEP_MAX_POINTS)
        return "shard.index";
    m->shard.index = (int)v;
    if (get_int(sh, "count", &v) != 0 || v < m->shard.index || v > VD_SWEEP_MAX_POINTS)
        return "shard.count";
    m->shard.count = (int)v;
    if (get_int(sh, "first", &m->shard.first) != 0 || m->shard.first < 0 ||
        m->shard.first > m->n_points)
        return "shard.first";
    if (get_int(sh, "end", &m->shard.end) != 0 || m->shard.end < m->shard.first ||
        m->shard.end > m->n_points)
        return "shard.end";
    return NULL;
}

static int get_num(const vd_jvalue *o, const char *key, double *out)
{
    const vd_jvalue *v = vd_jget(o, key);
    if (!v || v->kind != VD_JNUMBER)
        return -1;
    *out = v->number;
    return 0;
}

/* A range axis's generator (identity.axes[a].range); its count, or -1. */
static long long read_range(const vd_jvalue *rg, vd_sweep_range *r)
{
    long long count, counted, decimals, space;
    if (get_int(rg, "count", &count) != 0 || count < 1 || count > VD_SWEEP_MAX_POINTS ||
        get_num(rg, "from", &r->from) != 0 || get_num(rg, "inc", &r->inc) != 0 ||
        get_num(rg, "to", &r->to) != 0 || get_int(rg, "counted", &counted) != 0 ||
        get_int(rg, "decimals", &decimals) != 0 || decimals < -1 || decimals > 17 ||
        get_int(rg, "space", &space) != 0 || get_str(rg, "unit", r->unit, sizeof r->unit) != 0)
        return -1;
    r->count = count;
    r->counted = counted != 0;
    r->decimals = (int)decimals;
    r->space = space != 0;
    r->on = 1;
    return count;
}

/* Axis a (ax) into m: its path, dimension (a new one, or the previous
 * axis's in a zip group) and values (a list, or a range's generator). */
static const char *read_one_axis(const vd_jvalue *ax, int a, vd_sweep_manifest *m, int *dims,
                                 long long *product)
{
    const vd_jvalue *p = vd_jget(ax, "path"), *vals = vd_jget(ax, "values");
    const vd_jvalue *rg = vd_jget(ax, "range");
    long long dim, n = -1;
    if (vals && vals->kind == VD_JARRAY && vals->n >= 1)
        n = vals->n;
    else if (!vals && rg && rg->kind == VD_JOBJECT)
        n = read_range(rg, &m->axis_range[a]);
    if (!p || p->kind != VD_JSTRING || n < 1 || get_int(ax, "dim", &dim) != 0 || dim < 0 ||
        dim > *dims)
        return "identity.axes";
    if (dim == *dims) { /* a new dimension */
        (*dims)++;
        *product *= n;
        if (*product > VD_SWEEP_MAX_POINTS)
            return "identity.axes (more points than a sweep holds)";
    } else if (m->axis_n[a - 1] != n || m->axis_dim[a - 1] != dim) {
        return "identity.axes (zip group)";
    }
    m->axis_dim[a] = (int)dim;
    m->axis_n[a] = (int)n;
    if (!(m->axis_paths[a] = vd_strdup(p->string)))
        return "out of memory";
    if (!vals)
        return NULL;
    if (!(m->axis_values[a] = calloc((size_t)vals->n, sizeof(char *))))
        return "out of memory";
    for (int i = 0; i < vals->n; i++) {
        if (vals->items[i].kind != VD_JSTRING)
            return "identity.axes values";
        if (!(m->axis_values[a][i] = vd_strdup(vals->items[i].string)))
            return "out of memory";
    }
    return NULL;
}

/* identity.axes into m; their product must be the point count. */
static const char *read_axes(const vd_jvalue *id, vd_sweep_manifest *m)
{
    const vd_jvalue *axes = vd_jget(id, "axes");
    if (!axes || axes->kind != VD_JARRAY || axes->n < 1 || axes->n > VD_SWEEP_MAX_AXES)
        return "identity.axes";
    m->n_axes = axes->n;
    m->axis_paths = calloc((size_t)axes->n, sizeof *m->axis_paths);
    m->axis_n = calloc((size_t)axes->n, sizeof *m->axis_n);
    m->axis_values = calloc((size_t)axes->n, sizeof *m->axis_values);
    m->axis_dim = calloc((size_t)axes->n, sizeof *m->axis_dim);
    m->axis_range = calloc((size_t)axes->n, sizeof *m->axis_range);
    if (!m->axis_paths || !m->axis_n || !m->axis_values || !m->axis_dim || !m->axis_range)
        return "out of memory";
    long long product = 1;
    int dims = 0;
    for (int a = 0; a < axes->n; a++) {
        const char *bad = read_one_axis(&axes->items[a], a, m, &dims, &product);
        if (bad)
            return bad;
    }
    m->n_dims = dims;
    return product != m->n_points ? "identity.points (not the product of the axes)" : NULL;
}

/* The --set options and the input files' paths into m. */
static const char *read_paths(const vd_jvalue *root, vd_sweep_manifest *m)
{
    const vd_jvalue *sets = vd_jget(vd_jget(root, "identity"), "overrides");
    const vd_jvalue *sp = vd_jget(vd_jget(root, "sweep"), "path");
    const vd_jvalue *cp = vd_jget(vd_jget(root, "scenario"), "path");
    const vd_jvalue *hp = vd_jget(vd_jget(root, "vehicle"), "path");
    if (!sets || sets->kind != VD_JARRAY)
        return "identity.overrides";
    if (!sp || sp->kind != VD_JSTRING || !cp || cp->kind != VD_JSTRING || !hp ||
        hp->kind != VD_JSTRING)
        return "sweep/scenario/vehicle paths";
    if (!(m->sweep_path = vd_strdup(sp->string)) || !(m->scenario_path = vd_strdup(cp->string)) ||
        !(m->vehicle_path = vd_strdup(hp->string)) ||
        !(m->sets = calloc((size_t)sets->n + 1, sizeof *m->sets)))
        return "out of memory";
    for (int i = 0; i < sets->n; i++) {
        if (sets->items[i].kind != VD_JSTRING)
            return "identity.overrides";
        if (!(m->sets[i] = vd_strdup(sets->items[i].string)))
            return "out of memory";
        m->n_sets = i + 1;
    }
    return NULL;
}

vd_status vd_sweep_read_manifest(const char *dir, vd_sweep_manifest *m, vd_error *err)
{
    memset(m, 0, sizeof *m);
    char path[4096];
    int k = snprintf(path, sizeof path, "%s/manifest.json", dir);
    if (k < 0 || (size_t)k >= sizeof path)
        return vd_error_set(err, VD_ERR_INPUT, dir, 0, 0, "path too long");
    vd_jvalue root;
    vd_status st = vd_jparse_file(path, &root, err);
    if (st != VD_OK)
        return st == VD_ERR_INTERNAL ? st : VD_ERR_INPUT;
    const char *bad = read_scalars(&root, m);
    if (!bad)
        bad = read_axes(vd_jget(&root, "identity"), m);
    if (!bad)
        bad = read_paths(&root, m);
    vd_jfree(&root);
    if (bad) {
        vd_sweep_manifest_free(m);
        if (strcmp(bad, "out of memory") == 0)
            return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0,
                            "not a sweep manifest: %s missing or invalid", bad);
    }
    return VD_OK;
}

const char *vd_sweep_manifest_value(const vd_sweep_manifest *m, int a, long long id, char *buf)
{
    /* row-major: the stride of a dimension is the product of the later ones */
    long long stride = 1;
    int d = m->axis_dim[a];
    int seen_dim = -1;
    for (int k = m->n_axes - 1; k >= 0; k--) {
        if (m->axis_dim[k] <= d)
            break;
        if (m->axis_dim[k] != seen_dim) {
            stride *= m->axis_n[k];
            seen_dim = m->axis_dim[k];
        }
    }
    return sweep_value_at(&m->axis_range[a], m->axis_values[a], (id / stride) % m->axis_n[a],
                          buf);
}

vd_status vd_sweep_from_manifest(const vd_sweep_manifest *m, vd_sweep *sw)
{
    memset(sw, 0, sizeof *sw);
    if (m->n_axes > VD_SWEEP_MAX_AXES)
        return VD_ERR_INPUT;
    int ok = (sw->path = vd_strdup(m->sweep_path)) && (sw->name = vd_strdup(m->name)) &&
             (sw->scenario = vd_strdup(m->scenario_path));
    snprintf(sw->sha256, sizeof sw->sha256, "%s", m->sweep_sha256);
    for (int a = 0; ok && a < m->n_axes; a++) {
        vd_sweep_axis *ax = &sw->axes[a];
        sw->n_axes = a + 1;
        ax->dim = m->axis_dim[a];
        sw->dim_len[ax->dim] = m->axis_n[a];
        if (!(ax->path = vd_strdup(m->axis_paths[a]))) {
            ok = 0;
            break;
        }
        if (m->axis_range[a].on) {
            ax->range = m->axis_range[a];
            ax->n = m->axis_n[a];
            continue;
        }
        if (!(ax->values = calloc((size_t)m->axis_n[a], sizeof *ax->values))) {
            ok = 0;
            break;
        }
        for (int k = 0; k < m->axis_n[a]; k++) {
            if (!(ax->values[k] = vd_strdup(m->axis_values[a][k]))) {
                ok = 0;
                break;
            }
            ax->n = k + 1;
        }
    }
    sw->n_dims = m->n_dims;
    sw->n_points = m->n_points;
    if (!ok) {
        vd_sweep_free(sw);
        return VD_ERR_INTERNAL;
    }
    return VD_OK;
}
