/* vdtest — helpers shared by the subcommands. */
#include <errno.h>
#include <math.h>
#include <stdlib.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "vdtest/io.h"

void vd_print_error(const vd_error *err)
{
    char line[2048];
    vd_error_format(err, line, sizeof line);
    fprintf(stderr, "%s\n", line);
}

void vd_print_errors(const vd_errlist *errs)
{
    for (int i = 0; i < errs->n; i++)
        vd_print_error(&errs->e[i]);
    if (errs->dropped > 0)
        fprintf(stderr, "... and %d more error%s\n", errs->dropped,
                errs->dropped == 1 ? "" : "s");
}

#define EMBEDDED_PREFIX "embedded:"

vd_status vd_hash_input(const char *path, char out[65], vd_error *err)
{
    size_t plen = strlen(EMBEDDED_PREFIX);
    if (strncmp(path, EMBEDDED_PREFIX, plen) == 0) {
        const char *data;
        size_t len;
        if (vd_embedded_find(path + plen, &data, &len) != 0 &&
            vd_embedded_find(path, &data, &len) != 0)
            return vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0,
                                "no such file embedded in this binary");
        vd_sha256_hex(data, len, out);
        return VD_OK;
    }
    return vd_sha256_file(path, out, err);
}

void vd_fmt_short(char *buf, size_t n, double v)
{
    if (!isfinite(v)) {
        snprintf(buf, n, "%s", isnan(v) ? "n/a" : v > 0 ? "inf" : "-inf");
        return;
    }
    double a = fabs(v);
    /* round-off of a quantity that is zero by symmetry (e.g. the yaw of a
     * symmetric car braking straight, ~1e-15 deg): 0 on the human line;
     * summary.json keeps the exact value */
    if (a < 1e-9) {
        snprintf(buf, n, "0");
        return;
    }
    if (a < 1e-3) {
        snprintf(buf, n, "%.3g", v);
        return;
    }
    int decimals = 0;
    if (a > 0 && a < 100)
        decimals = 2 - (int)floor(log10(a));
    if (decimals > 6)
        decimals = 6;
    snprintf(buf, n, "%.*f", decimals, v);
    if (strcmp(buf, "-0") == 0 || strspn(buf, "-0.") == strlen(buf))
        snprintf(buf, n, "0"); /* "-0.000" and friends */
}

int vd_exit_code(vd_status st)
{
    switch (st) {
    case VD_OK:
        return VD_EXIT_PASS;
    case VD_ERR_INPUT:
    case VD_ERR_USAGE:
    case VD_ERR_OUTPUT:
        return VD_EXIT_USAGE;
    default:
        return VD_EXIT_INTERNAL;
    }
}

int vd_file_exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0 && S_ISREG(sb.st_mode);
}

int vd_sets_add(vd_sets *s, const char *cmd, const char *arg)
{
    if (s->n >= VD_MAX_SETS)
        return vd_usage_error(cmd, "more than %d --set options", VD_MAX_SETS);
    const char *eq = strchr(arg, '=');
    if (!eq || eq == arg)
        return vd_usage_error(cmd, "--set '%s': expected PATH=VALUE", arg);
    char *path = vd_strndup(arg, (size_t)(eq - arg));
    if (!path) {
        fprintf(stderr, "vdtest %s: out of memory\n", cmd);
        return VD_EXIT_INTERNAL;
    }
    s->buf[s->n] = path;
    s->ov[s->n].path = path;
    s->ov[s->n].value = eq + 1;
    s->text[s->n] = arg;
    s->n++;
    return 0;
}

void vd_sets_free(vd_sets *s)
{
    for (int i = 0; i < s->n; i++)
        free(s->buf[i]);
    s->n = 0;
}

void vd_safe_component(char *out, size_t n, const char *name, const char *fallback)
{
    size_t k = 0;
    for (const char *s = name; *s && k + 1 < n; s++) {
        unsigned char c = (unsigned char)*s;
        int ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                 c == '-' || c == '_' || c == '.';
        out[k++] = ok ? (char)c : '_';
    }
    out[k] = '\0';
    if (k == 0 || strcmp(out, ".") == 0 || strcmp(out, "..") == 0)
        snprintf(out, n, "%s", fallback);
}

void vd_output_dir_name(char *dir, size_t n, const char *given, const char *parent,
                        const char *name, const char *fallback)
{
    if (given) {
        snprintf(dir, n, "%s", given);
    } else {
        char comp[256];
        vd_safe_component(comp, sizeof comp, name, fallback);
        snprintf(dir, n, "%s/%s", parent, comp);
    }
    size_t dl = strlen(dir);
    while (dl > 1 && dir[dl - 1] == '/')
        dir[--dl] = '\0';
}

/* ---- report files (--junit, --json) ------------------------------------------ */

/* The directory part of path ("." for a bare name). -1 when it does not fit. */
static int parent_dir(char *out, size_t n, const char *path)
{
    const char *slash = strrchr(path, '/');
    size_t len = !slash ? 1 : slash == path ? 1 : (size_t)(slash - path);
    if (len >= n)
        return -1;
    memcpy(out, !slash ? "." : path, len);
    out[len] = '\0';
    return 0;
}

int vd_report_path_check(const char *path)
{
    if (strcmp(path, "-") == 0)
        return 0;
    char dir[4096], top[4096] = "", p[4096];
    if (parent_dir(dir, sizeof dir, path) != 0) {
        fprintf(stderr, "%s: path too long\n", path);
        return VD_EXIT_USAGE;
    }
    /* the shallowest of the directories that do not exist yet: made for the
     * probe and removed again, so that a check leaves nothing behind */
    struct stat sb;
    snprintf(p, sizeof p, "%s", dir);
    while (stat(p, &sb) != 0 && errno == ENOENT) {
        snprintf(top, sizeof top, "%s", p);
        char up[4096];
        if (parent_dir(up, sizeof up, p) != 0 || strcmp(up, p) == 0)
            break;
        snprintf(p, sizeof p, "%s", up);
    }
    vd_error err;
    vd_status st = top[0] ? vd_mkdir_p(dir, &err) : VD_OK;
    if (st == VD_OK)
        st = vd_output_file_check(path, &err);
    for (snprintf(p, sizeof p, "%s", dir); top[0];) {
        rmdir(p);
        char up[4096];
        if (strcmp(p, top) == 0 || parent_dir(up, sizeof up, p) != 0)
            break;
        snprintf(p, sizeof p, "%s", up);
    }
    if (st != VD_OK) {
        snprintf(err.file, sizeof err.file, "%s", path); /* the argument, not a part of it */
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    return 0;
}

int vd_report_write(const char *path, const char *text)
{
    if (strcmp(path, "-") == 0) {
        fputs(text, stdout);
        return VD_EXIT_PASS;
    }
    char dir[4096];
    struct stat sb;
    vd_error err;
    vd_status st = parent_dir(dir, sizeof dir, path) != 0
                       ? vd_error_set(&err, VD_ERR_OUTPUT, path, 0, 0, "path too long")
                   : stat(dir, &sb) != 0 ? vd_mkdir_p(dir, &err)
                                         : VD_OK;
    if (st == VD_OK)
        st = vd_write_file_atomic(path, text, strlen(text), &err);
    if (st != VD_OK) {
        snprintf(err.file, sizeof err.file, "%s", path);
        vd_print_error(&err);
        return vd_exit_code(st); /* 2 a place that takes no files, 3 a failed write */
    }
    return VD_EXIT_PASS;
}

int vd_write_table(const char *out, const vd_buf *b)
{
    if (!out) {
        fwrite(b->p, 1, b->len, stdout);
        return fflush(stdout) == 0 ? 0 : VD_EXIT_INTERNAL;
    }
    vd_error err;
    vd_status st = vd_write_file_atomic(out, b->p, b->len, &err);
    if (st != VD_OK) {
        vd_print_error(&err);
        return vd_exit_code(st);
    }
    return 0;
}
