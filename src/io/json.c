/* vdtest — a small JSON emitter (summary.json): two-space indentation,
 * strings escaped per RFC 8259 and forced to valid UTF-8 (invalid bytes
 * become U+FFFD), numbers in the shortest form that reads back exactly,
 * non-finite numbers as null. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/io.h"

#define JSON_MAX_DEPTH ((int)(sizeof(((vd_json *)0)->need_comma) / sizeof(int)))

void vd_json_init(vd_json *j)
{
    memset(j, 0, sizeof *j);
}

void vd_json_free(vd_json *j)
{
    vd_buf_free(&j->out);
    memset(j, 0, sizeof *j);
}

static void put(vd_json *j, const char *s, size_t n)
{
    vd_buf_put(&j->out, s, n);
}

static void puts_(vd_json *j, const char *s)
{
    put(j, s, strlen(s));
}


static void put_string(vd_json *j, const char *str)
{
    static const char hex[] = "0123456789abcdef";
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    put(j, "\"", 1);
    while (*s) {
        const unsigned char *run = s;
        /* copy plain runs in one go */
        while (*s >= 0x20 && *s < 0x80 && *s != '"' && *s != '\\')
            s++;
        if (s > run)
            put(j, (const char *)run, (size_t)(s - run));
        if (!*s)
            break;
        unsigned c = *s;
        char esc[8];
        if (c == '"' || c == '\\') {
            esc[0] = '\\';
            esc[1] = (char)c;
            put(j, esc, 2);
            s++;
        } else if (c < 0x20) {
            const char *named = c == '\n'   ? "\\n"
                                : c == '\t' ? "\\t"
                                : c == '\r' ? "\\r"
                                : c == '\b' ? "\\b"
                                : c == '\f' ? "\\f"
                                            : NULL;
            if (named) {
                put(j, named, 2);
            } else {
                memcpy(esc, "\\u00", 4);
                esc[4] = hex[c >> 4];
                esc[5] = hex[c & 15];
                put(j, esc, 6);
            }
            s++;
        } else {
            unsigned cp;
            int n = vd_utf8_decode(s, 4, &cp); /* NUL-terminated: a NUL ends any sequence */
            if (n > 0) {
                put(j, (const char *)s, (size_t)n);
                s += n;
            } else {
                put(j, "\\ufffd", 6);
                s++;
            }
        }
    }
    put(j, "\"", 1);
}

/* comma, newline and indentation before a value; then "key": */
static void begin_value(vd_json *j, const char *key)
{
    int flat = j->inline_at && j->depth >= j->inline_at;
    if (j->depth > 0) {
        if (j->need_comma[j->depth - 1])
            put(j, flat ? ", " : ",", flat ? 2 : 1);
        j->need_comma[j->depth - 1] = 1;
        if (!flat) {
            put(j, "\n", 1);
            for (int i = 0; i < j->depth; i++)
                put(j, "  ", 2);
        }
    }
    if (key) {
        put_string(j, key);
        put(j, ": ", 2);
    }
}

static void open_container(vd_json *j, const char *key, const char *bracket)
{
    if (j->depth >= JSON_MAX_DEPTH) {
        j->out.failed = 1;
        return;
    }
    begin_value(j, key);
    puts_(j, bracket);
    j->need_comma[j->depth] = 0;
    j->depth++;
}

static void close_container(vd_json *j, const char *bracket)
{
    if (j->depth <= 0) {
        j->out.failed = 1;
        return;
    }
    j->depth--;
    int flat = j->inline_at && j->depth + 1 >= j->inline_at;
    if (j->need_comma[j->depth] && !flat) { /* had members: closing bracket on its own line */
        put(j, "\n", 1);
        for (int i = 0; i < j->depth; i++)
            put(j, "  ", 2);
    }
    puts_(j, bracket);
    if (j->inline_at == j->depth + 1)
        j->inline_at = 0;
    if (j->depth == 0)
        put(j, "\n", 1);
}

void vd_json_begin_object(vd_json *j, const char *key)
{
    open_container(j, key, "{");
}

void vd_json_begin_object_inline(vd_json *j, const char *key)
{
    open_container(j, key, "{");
    if (!j->inline_at)
        j->inline_at = j->depth;
}

void vd_json_end_object(vd_json *j)
{
    close_container(j, "}");
}

void vd_json_begin_array(vd_json *j, const char *key)
{
    open_container(j, key, "[");
}

void vd_json_end_array(vd_json *j)
{
    close_container(j, "]");
}

void vd_json_string(vd_json *j, const char *key, const char *value)
{
    begin_value(j, key);
    put_string(j, value);
}

void vd_json_number(vd_json *j, const char *key, double value)
{
    begin_value(j, key);
    if (!isfinite(value)) {
        puts_(j, "null");
        return;
    }
    char b[VD_FMT_SHORTEST_MAX]; /* shortest of %.15g..%.17g that reads back */
    vd_fmt_shortest(b, value);
    puts_(j, b);
}

void vd_json_int(vd_json *j, const char *key, long long value)
{
    char b[32];
    snprintf(b, sizeof b, "%lld", value);
    begin_value(j, key);
    puts_(j, b);
}

void vd_json_bool(vd_json *j, const char *key, int value)
{
    begin_value(j, key);
    puts_(j, value ? "true" : "false");
}

void vd_json_null(vd_json *j, const char *key)
{
    begin_value(j, key);
    puts_(j, "null");
}

int vd_utf8_decode(const unsigned char *s, size_t avail, unsigned *cp_out)
{
    if (avail == 0)
        return 0;
    unsigned c = s[0];
    *cp_out = c;
    if (c < 0x80)
        return 1;
    int n;
    unsigned min;
    if (c >= 0xc2 && c <= 0xdf) {
        n = 2;
        min = 0x80;
    } else if (c >= 0xe0 && c <= 0xef) {
        n = 3;
        min = 0x800;
    } else if (c >= 0xf0 && c <= 0xf4) {
        n = 4;
        min = 0x10000;
    } else {
        return 0;
    }
    if (avail < (size_t)n)
        return 0;
    unsigned cp = c & (0x7fu >> n);
    for (int i = 1; i < n; i++) {
        if ((s[i] & 0xc0) != 0x80)
            return 0;
        cp = cp << 6 | (s[i] & 0x3fu);
    }
    if (cp < min || cp > 0x10ffff || (cp >= 0xd800 && cp <= 0xdfff))
        return 0;
    *cp_out = cp;
    return n;
}

vd_status vd_json_write_file(vd_json *j, const char *path, vd_error *err)
{
    vd_status st;
    if (j->out.failed)
        st = vd_error_set(err, VD_ERR_INTERNAL, path, 0, 0, "out of memory");
    else
        st = vd_write_file_atomic(path, j->out.p, j->out.len, err);
    vd_json_free(j);
    return st;
}

/* May code point cp stand in XML/HTML text as itself? */
static int xml_char_ok(unsigned cp)
{
    if (cp < 0x20)
        return cp == '\t' || cp == '\n' || cp == '\r';
    return !(cp >= 0x7f && cp < 0xa0) && cp != 0xfffe && cp != 0xffff;
}

void vd_xml_escape(vd_buf *b, const char *str, int attr)
{
    const unsigned char *s = (const unsigned char *)(str ? str : "");
    while (*s) {
        const unsigned char *run = s;
        while (*s >= 0x20 && *s < 0x7f && !strchr("&<>\"'", *s))
            s++;
        vd_buf_put(b, (const char *)run, (size_t)(s - run));
        if (!*s)
            break;
        const char *ent = *s == '&'    ? "&amp;"
                          : *s == '<'  ? "&lt;"
                          : *s == '>'  ? "&gt;"
                          : *s == '"'  ? "&quot;"
                          : *s == '\'' ? "&apos;"
                                       : NULL;
        unsigned cp = 0;
        int n = ent ? 1 : vd_utf8_decode(s, 4, &cp);
        if (ent)
            vd_buf_puts(b, ent);
        else if (n == 0 || !xml_char_ok(cp))
            vd_buf_puts(b, "\xef\xbf\xbd");
        else if (cp < 0x20 && attr)
            vd_buf_printf(b, "&#%u;", cp);
        else
            vd_buf_put(b, (const char *)s, (size_t)n);
        s += n > 0 ? n : 1;
    }
}
