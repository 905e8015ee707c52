/* vdtest — a small strict JSON reader (RFC 8259) for summary.json.
 *
 * Recursive descent over the text with a position (line, column) for every
 * message; values into a tree of vd_jvalue. Depth-limited; duplicate keys,
 * invalid UTF-8, lone surrogates and trailing text are errors. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include "internal.h"
#include "vdtest/io.h"

#define JSON_MAX_DEPTH 64
#define JSON_MAX_FILE ((size_t)16 << 20)

typedef struct jp {
    const char *s, *end, *p;
    const char *file;
    int line;
    const char *line_start;
    vd_error *err;
    vd_status st;
} jp;

static int col_of(const jp *j, const char *at)
{
    /* columns count bytes (1-based) */
    return (int)(at - j->line_start) + 1;
}

static void jerr(jp *j, const char *at, const char *fmt, const char *a)
{
    if (j->st != VD_OK)
        return;
    j->st = vd_error_set(j->err, VD_ERR_INPUT, j->file, j->line, col_of(j, at), fmt, a);
}

static void skip_ws(jp *j)
{
    while (j->p < j->end) {
        char c = *j->p;
        if (c == '\n') {
            j->line++;
            j->line_start = j->p + 1;
        } else if (c != ' ' && c != '\t' && c != '\r') {
            return;
        }
        j->p++;
    }
}

const char *vd_jkind_name(vd_jkind k)
{
    switch (k) {
    case VD_JNULL:
        return "null";
    case VD_JBOOL:
        return "a boolean";
    case VD_JNUMBER:
        return "a number";
    case VD_JSTRING:
        return "a string";
    case VD_JARRAY:
        return "an array";
    case VD_JOBJECT:
        return "an object";
    }
    return "a value";
}

void vd_jfree(vd_jvalue *v)
{
    if (!v)
        return;
    for (int i = 0; i < v->n; i++) {
        vd_jfree(&v->items[i]);
        if (v->keys)
            free(v->keys[i]);
    }
    free(v->items);
    free(v->keys);
    free(v->string);
    memset(v, 0, sizeof *v);
}

const vd_jvalue *vd_jget(const vd_jvalue *v, const char *key)
{
    if (!v || v->kind != VD_JOBJECT)
        return NULL;
    for (int i = 0; i < v->n; i++)
        if (strcmp(v->keys[i], key) == 0)
            return &v->items[i];
    return NULL;
}

static int hexval(char c)
{
    if (c >= '0' && c <= '9')
        return c - '0';
    if (c >= 'a' && c <= 'f')
        return c - 'a' + 10;
    if (c >= 'A' && c <= 'F')
        return c - 'A' + 10;
    return -1;
}

static int read_hex4(jp *j, const char *at, unsigned *out)
{
    if (j->end - at < 4) {
        jerr(j, at, "%s", "\\u needs four hex digits");
        return -1;
    }
    unsigned v = 0;
    for (int i = 0; i < 4; i++) {
        int h = hexval(at[i]);
        if (h < 0) {
            jerr(j, at, "%s", "\\u needs four hex digits");
            return -1;
        }
        v = v << 4 | (unsigned)h;
    }
    *out = v;
    return 0;
}

static void put_utf8(vd_buf *b, unsigned cp)
{
    char u[4];
    size_t n;
    if (cp < 0x80) {
        u[0] = (char)cp;
        n = 1;
    } else if (cp < 0x800) {
        u[0] = (char)(0xc0 | cp >> 6);
        u[1] = (char)(0x80 | (cp & 0x3f));
        n = 2;
    } else if (cp < 0x10000) {
        u[0] = (char)(0xe0 | cp >> 12);
        u[1] = (char)(0x80 | (cp >> 6 & 0x3f));
        u[2] = (char)(0x80 | (cp & 0x3f));
        n = 3;
    } else {
        u[0] = (char)(0xf0 | cp >> 18);
        u[1] = (char)(0x80 | (cp >> 12 & 0x3f));
        u[2] = (char)(0x80 | (cp >> 6 & 0x3f));
        u[3] = (char)(0x80 | (cp & 0x3f));
        n = 4;
    }
    vd_buf_put(b, u, n);
}


/* \uXXXX at j->p (after the "\u" at esc), a surrogate pair whole, into b. */
static int parse_u_escape(jp *j, const char *esc, vd_buf *b)
{
    unsigned cp;
    if (read_hex4(j, j->p, &cp) != 0)
        return -1;
    j->p += 4;
    if (cp >= 0xdc00 && cp <= 0xdfff) {
        jerr(j, esc, "%s", "lone low surrogate \\u escape");
        return -1;
    }
    if (cp >= 0xd800 && cp <= 0xdbff) {
        unsigned lo;
        if (j->end - j->p < 6 || j->p[0] != '\\' || j->p[1] != 'u' ||
            read_hex4(j, j->p + 2, &lo) != 0 || lo < 0xdc00 || lo > 0xdfff) {
            if (j->st == VD_OK)
                jerr(j, esc, "%s", "high surrogate \\u escape without its low half");
            return -1;
        }
        j->p += 6;
        cp = 0x10000 + ((cp - 0xd800) << 10) + (lo - 0xdc00);
    }
    put_utf8(b, cp);
    return 0;
}

/* The escape at j->p (a backslash) of the string opened at open, into b. */
static int parse_escape(jp *j, const char *open, vd_buf *b)
{
    static const char from[] = "\"\\/bfnrt", to[] = "\"\\/\b\f\n\r\t";
    const char *esc = j->p;
    if (j->end - j->p < 2) {
        jerr(j, open, "%s", "unterminated string");
        return -1;
    }
    char e = j->p[1];
    j->p += 2;
    if (e == 'u')
        return parse_u_escape(j, esc, b);
    const char *k = e ? strchr(from, e) : NULL;
    if (!k) {
        char what[2] = {e, 0};
        jerr(j, esc, "invalid escape '\\%s' in a string",
             (unsigned char)e >= 0x20 && (unsigned char)e < 0x7f ? what : "?");
        return -1;
    }
    vd_buf_put(b, to + (k - from), 1);
    return 0;
}

/* The characters of the string opened at open up to its closing quote
 * (consumed), decoded into b: plain runs, UTF-8, escapes. */
/* The end of the run from p of bytes a string holds as they are (printable
 * ASCII but the quote and the backslash). */
static const char *plain_run(const char *p, const char *end)
{
    while (p < end && *p != '"' && *p != '\\' && (unsigned char)*p >= 0x20 &&
           (unsigned char)*p < 0x80)
        p++;
    return p;
}

static int string_body(jp *j, const char *open, vd_buf *b)
{
    for (;;) {
        if (j->p >= j->end) {
            jerr(j, open, "%s", "unterminated string");
            return -1;
        }
        const char *run = j->p;
        j->p = plain_run(run, j->end);
        vd_buf_put(b, run, (size_t)(j->p - run));
        if (j->p >= j->end)
            continue;
        unsigned char c = (unsigned char)*j->p;
        if (c == '"') {
            j->p++;
            return 0;
        }
        if (c < 0x20) {
            jerr(j, j->p, "%s",
                 c == '\n' ? "newline in a string (write \\n)"
                           : "control character in a string (escape it as \\u00XX)");
            return -1;
        }
        if (c >= 0x80) {
            unsigned cp;
            int n = vd_utf8_decode((const unsigned char *)j->p, (size_t)(j->end - j->p), &cp);
            if (n == 0) {
                jerr(j, j->p, "%s", "invalid UTF-8 in a string");
                return -1;
            }
            vd_buf_put(b, j->p, (size_t)n);
            j->p += n;
            continue;
        }
        if (parse_escape(j, open, b) != 0)
            return -1;
    }
}

/* A string at j->p (the opening quote); the decoded text into out. */
static int parse_string(jp *j, char **out, size_t *outlen)
{
    const char *open = j->p;
    j->p++;
    /* plain ASCII without escapes up to the closing quote (the keys and
     * most values): copied at its length; anything else string_body's way */
    const char *q = plain_run(j->p, j->end);
    if (q < j->end && *q == '"') {
        size_t n = (size_t)(q - j->p);
        char *s = malloc(n + 1);
        if (!s) {
            j->st = vd_error_set(j->err, VD_ERR_INTERNAL, j->file, 0, 0, "out of memory");
            return -1;
        }
        memcpy(s, j->p, n);
        s[n] = '\0';
        j->p = q + 1;
        *out = s;
        *outlen = n;
        return 0;
    }
    vd_buf b = {0};
    if (string_body(j, open, &b) != 0) {
        vd_buf_free(&b);
        return -1;
    }
    size_t n = b.len;
    char *s = vd_buf_take(&b);
    if (!s) {
        j->st = vd_error_set(j->err, VD_ERR_INTERNAL, j->file, 0, 0, "out of memory");
        return -1;
    }
    /* keep the string's length, not the (at least 1 KiB) buffer it was
     * read into: a sweep's manifest holds every value of every axis, and
     * 10^4 short values would otherwise cost 10 MiB in the master and in
     * every worker */
    char *fit = realloc(s, n + 1);
    if (fit)
        s = fit;
    *out = s;
    *outlen = n;
    return 0;
}

static int parse_value(jp *j, vd_jvalue *v, int depth);

static int add_member(jp *j, vd_jvalue *c, vd_jvalue *m, char *key, int *cap)
{
    if (c->n == *cap) {
        int nc = *cap ? 2 * *cap : 8;
        vd_jvalue *ni = realloc(c->items, (size_t)nc * sizeof *ni);
        if (!ni)
            goto oom;
        c->items = ni;
        if (c->kind == VD_JOBJECT) {
            char **nk = realloc(c->keys, (size_t)nc * sizeof *nk);
            if (!nk)
                goto oom;
            c->keys = nk;
        }
        *cap = nc;
    }
    c->items[c->n] = *m;
    if (c->kind == VD_JOBJECT)
        c->keys[c->n] = key;
    c->n++;
    return 0;
oom:
    j->st = vd_error_set(j->err, VD_ERR_INTERNAL, j->file, 0, 0, "out of memory");
    vd_jfree(m);
    free(key);
    return -1;
}

typedef struct keyref {
    const char *key;
    int idx;
} keyref;

static int cmp_keyref(const void *a, const void *b)
{
    const keyref *x = a, *y = b;
    int c = strcmp(x->key, y->key);
    return c ? c : (x->idx > y->idx) - (x->idx < y->idx);
}

/* Duplicate keys, reported at the second one: O(n log n). */
static int check_duplicates(jp *j, const vd_jvalue *o)
{
    if (o->n < 2)
        return 0;
    keyref *k = malloc((size_t)o->n * sizeof *k);
    if (!k) {
        j->st = vd_error_set(j->err, VD_ERR_INTERNAL, j->file, 0, 0, "out of memory");
        return -1;
    }
    for (int i = 0; i < o->n; i++) {
        k[i].key = o->keys[i];
        k[i].idx = i;
    }
    qsort(k, (size_t)o->n, sizeof *k, cmp_keyref);
    int bad = -1, first = -1;
    for (int i = 1; i < o->n; i++)
        if (strcmp(k[i].key, k[i - 1].key) == 0 && (bad < 0 || k[i].idx < bad)) {
            bad = k[i].idx;
            first = k[i - 1].idx;
        }
    free(k);
    if (bad < 0)
        return 0;
    if (j->st == VD_OK) {
        char msg[96];
        snprintf(msg, sizeof msg, "(first at %d:%d)", o->items[first].kline,
                 o->items[first].kcol);
        j->st = vd_error_set(j->err, VD_ERR_INPUT, j->file, o->items[bad].kline,
                             o->items[bad].kcol, "duplicate key \"%.80s\" %s", o->keys[bad], msg);
    }
    return -1;
}

static int parse_container(jp *j, vd_jvalue *v, int depth)
{
    int obj = *j->p == '{';
    const char *open = j->p;
    char close = obj ? '}' : ']';
    v->kind = obj ? VD_JOBJECT : VD_JARRAY;
    if (depth >= JSON_MAX_DEPTH) {
        jerr(j, open, "%s", "nesting deeper than 64 levels");
        return -1;
    }
    j->p++;
    int cap = 0;
    skip_ws(j);
    if (j->p < j->end && *j->p == close) {
        j->p++;
        return 0;
    }
    for (;;) {
        skip_ws(j);
        char *key = NULL;
        int kline = 0, kcol = 0;
        if (obj) {
            if (j->p >= j->end || *j->p != '"') {
                jerr(j, j->p, "%s",
                     j->p < j->end && *j->p == close ? "trailing comma before '}'"
                                                     : "expected a string key");
                return -1;
            }
            kline = j->line;
            kcol = col_of(j, j->p);
            size_t klen;
            if (parse_string(j, &key, &klen) != 0)
                return -1;
            if (strlen(key) != klen) {
                j->st = vd_error_set(j->err, VD_ERR_INPUT, j->file, kline, kcol,
                                     "a key holds a NUL character (\\u0000)");
                free(key);
                return -1;
            }
            skip_ws(j);
            if (j->p >= j->end || *j->p != ':') {
                jerr(j, j->p, "%s", "expected ':' after the key");
                free(key);
                return -1;
            }
            j->p++;
        }
        vd_jvalue m;
        memset(&m, 0, sizeof m);
        skip_ws(j);
        if (!obj && j->p < j->end && *j->p == ']') {
            jerr(j, j->p, "%s", "trailing comma before ']'");
            return -1;
        }
        if (parse_value(j, &m, depth + 1) != 0) {
            vd_jfree(&m);
            free(key);
            return -1;
        }
        m.kline = kline;
        m.kcol = kcol;
        if (add_member(j, v, &m, key, &cap) != 0)
            return -1;
        skip_ws(j);
        if (j->p >= j->end) {
            jerr(j, open, "%s", obj ? "unterminated object" : "unterminated array");
            return -1;
        }
        if (*j->p == ',') {
            j->p++;
            continue;
        }
        if (*j->p == close) {
            j->p++;
            break;
        }
        jerr(j, j->p, "%s", obj ? "expected ',' or '}'" : "expected ',' or ']'");
        return -1;
    }
    return obj ? check_duplicates(j, v) : 0;
}

static int match_word(jp *j, const char *w)
{
    size_t n = strlen(w);
    if ((size_t)(j->end - j->p) < n || memcmp(j->p, w, n) != 0)
        return 0;
    const char *after = j->p + n;
    if (after < j->end && ((*after >= 'a' && *after <= 'z') ||
                           (*after >= 'A' && *after <= 'Z') || (*after >= '0' && *after <= '9')))
        return 0;
    j->p += n;
    return 1;
}

static int parse_value(jp *j, vd_jvalue *v, int depth)
{
    skip_ws(j);
    memset(v, 0, sizeof *v);
    if (j->p >= j->end) {
        jerr(j, j->end, "%s", "expected a value, found the end of the text");
        return -1;
    }
    v->line = j->line;
    v->col = col_of(j, j->p);
    char c = *j->p;
    if (c == '{' || c == '[')
        return parse_container(j, v, depth);
    if (c == '"') {
        v->kind = VD_JSTRING;
        return parse_string(j, &v->string, &v->len);
    }
    if (match_word(j, "null")) {
        v->kind = VD_JNULL;
        return 0;
    }
    if (match_word(j, "true")) {
        v->kind = VD_JBOOL;
        v->boolean = 1;
        return 0;
    }
    if (match_word(j, "false")) {
        v->kind = VD_JBOOL;
        return 0;
    }
    if (c == '-' || (c >= '0' && c <= '9')) {
        const char *s = j->p;
        while (j->p < j->end && (strchr("+-.eE", *j->p) || (*j->p >= '0' && *j->p <= '9')))
            j->p++;
        int r = gnum_parse(s, (size_t)(j->p - s), &v->number, NULL);
        if (r != GNUM_OK) {
            j->p = s;
            jerr(j, s, "%s", r == GNUM_NONFINITE ? "number out of range" : "invalid number");
            return -1;
        }
        v->kind = VD_JNUMBER;
        return 0;
    }
    if ((c == 'N' || c == 'I') && (match_word(j, "NaN") || match_word(j, "Infinity"))) {
        j->p = j->line_start + v->col - 1;
        jerr(j, j->p, "%s", "NaN and Infinity are not JSON (write null)");
        return -1;
    }
    jerr(j, j->p, "%s", "expected a value (object, array, string, number, true, false, null)");
    return -1;
}

vd_status vd_jparse(const char *text, size_t len, const char *file, vd_jvalue *out, vd_error *err)
{
    memset(out, 0, sizeof *out);
    jp j = {text, text + len, text, file ? file : "", 1, text, err, VD_OK};
    /* a UTF-8 byte-order mark is not allowed by RFC 8259 for JSON text
       exchanged between systems; accepting it costs nothing */
    if (len >= 3 && memcmp(text, "\xef\xbb\xbf", 3) == 0)
        j.p = j.line_start = text + 3;
    if (parse_value(&j, out, 0) != 0) {
        vd_jfree(out);
        if (j.st == VD_OK)
            j.st = vd_error_set(err, VD_ERR_INPUT, j.file, 0, 0, "invalid JSON");
        return j.st;
    }
    skip_ws(&j);
    if (j.p < j.end) {
        jerr(&j, j.p, "%s", "text after the JSON value");
        vd_jfree(out);
        return j.st;
    }
    return VD_OK;
}

vd_status vd_jparse_file(const char *path, vd_jvalue *out, vd_error *err)
{
    memset(out, 0, sizeof *out);
    char *data;
    size_t len;
    vd_status st = gfile_read(path, JSON_MAX_FILE, &data, &len, err);
    if (st != VD_OK)
        return st;
    if (len == 0) {
        free(data);
        return vd_error_set(err, VD_ERR_INPUT, path, 0, 0, "empty file, expected JSON");
    }
    st = vd_jparse(data, len, path, out, err);
    free(data);
    return st;
}
