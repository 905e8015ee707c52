/* vdtest — yaml: libyaml events -> a small node tree with positions.
 *
 * Bounded against hostile input: nesting depth (CFG_MAX_DEPTH), total
 * nodes with alias expansions counted (CFG_MAX_NODES; an alias costs the
 * size of the subtree it names, so a "billion laughs" fails after a few
 * levels), one document. Aliases share the anchored node (reference
 * count); the overrides copy a shared map before they change it. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <yaml.h>

#include "vdtest/util.h"
#include "vdtest/yaml.h"

/* ---- nodes ------------------------------------------------------------- */
cfg_node *cfg_node_new(cfg_nkind kind, int line, int col, int origin)
{
    cfg_node *n = calloc(1, sizeof *n);
    if (!n)
        return NULL;
    n->kind = kind;
    n->line = line;
    n->col = col;
    n->fi = -1;
    n->refs = 1;
    n->size = 1;
    n->ov = origin;
    n->ov_value = origin >= 0;
    return n;
}

void cfg_node_unref(cfg_node *n)
{
    if (!n || --n->refs > 0)
        return;
    for (int i = 0; i < n->n; i++) {
        cfg_node_unref(n->e[i].key);
        cfg_node_unref(n->e[i].val);
    }
    free(n->e);
    free(n->text);
    free(n);
}

int cfg_node_add(cfg_node *c, cfg_node *key, cfg_node *val)
{
    if (c->n == c->cap) {
        int cap = c->cap ? 2 * c->cap : 4;
        cfg_entry *e = realloc(c->e, (size_t)cap * sizeof *e);
        if (!e)
            return -1;
        c->e = e;
        c->cap = cap;
    }
    c->e[c->n].key = key;
    c->e[c->n].val = val;
    c->e[c->n].dup = 0;
    c->n++;
    return 0;
}

static int text_eq(const cfg_node *k, const char *s, size_t len)
{
    /* the first byte before the call: most keys tried against a name differ there */
    return k && k->kind == CFG_SCALAR && k->len == len && (len == 0 || k->text[0] == s[0]) &&
           memcmp(k->text, s, len) == 0;
}

static int same_key(const cfg_node *a, const cfg_node *b)
{
    return a && b && a->kind == CFG_SCALAR && text_eq(b, a->text, a->len);
}

static long subtree_size(const cfg_node *n)
{
    long size = 1;
    for (int i = 0; i < n->n; i++)
        size += (n->e[i].key ? n->e[i].key->size : 0) + n->e[i].val->size;
    return size;
}

static void set_size(cfg_node *n)
{
    long size = subtree_size(n);
    n->size = size > CFG_MAX_NODES ? CFG_MAX_NODES + 1 : (int)size;
}

/* Add a new reference to key: val into c; -1 when out of memory. */
static int add_ref(cfg_node *c, cfg_node *key, cfg_node *val, int dup)
{
    if (cfg_node_add(c, key, val) != 0)
        return -1;
    if (key)
        key->refs++;
    val->refs++;
    c->e[c->n - 1].dup = dup;
    return 0;
}

cfg_node *cfg_node_merge(cfg_node *base, cfg_node *over, const char *skip)
{
    if (!base || !over || base->kind != CFG_MAP || over->kind != CFG_MAP) {
        if (over)
            over->refs++;
        return over;
    }
    cfg_node *m = cfg_node_new(CFG_MAP, over->line, over->col, over->ov);
    if (!m)
        return NULL;
    m->fi = over->fi;
    m->ov_value = over->ov_value;
    /* base's keys in base's order, each merged with over's value of it */
    for (int i = 0; i < base->n; i++) {
        cfg_entry *be = &base->e[i];
        cfg_entry *oe = NULL;
        for (int j = 0; !be->dup && j < over->n && !oe; j++)
            if (!over->e[j].dup && same_key(be->key, over->e[j].key) &&
                !(skip && cfg_scalar_is(be->key, skip)))
                oe = &over->e[j];
        if (!oe) {
            if (add_ref(m, be->key, be->val, be->dup) != 0)
                goto oom;
            continue;
        }
        cfg_node *v = cfg_node_merge(be->val, oe->val, NULL);
        if (!v || cfg_node_add(m, oe->key, v) != 0) {
            cfg_node_unref(v);
            goto oom;
        }
        oe->key->refs++;
    }
    /* then over's keys that base does not have */
    for (int j = 0; j < over->n; j++) {
        cfg_entry *oe = &over->e[j];
        if (skip && cfg_scalar_is(oe->key, skip))
            continue;
        int found = 0;
        for (int i = 0; !oe->dup && i < base->n && !found; i++)
            found = !base->e[i].dup && same_key(oe->key, base->e[i].key);
        if (!found && add_ref(m, oe->key, oe->val, oe->dup) != 0)
            goto oom;
    }
    set_size(m);
    return m;
oom:
    cfg_node_unref(m);
    return NULL;
}

cfg_entry *cfg_map_find(const cfg_node *map, const char *key)
{
    if (!map || map->kind != CFG_MAP)
        return NULL;
    size_t len = strlen(key);
    for (int i = 0; i < map->n; i++)
        if (!map->e[i].dup && text_eq(map->e[i].key, key, len))
            return &map->e[i];
    return NULL;
}

int cfg_scalar_is(const cfg_node *n, const char *s)
{
    /* the first byte before the length (text_eq compares it again): most
     * names a key is tried against, the binder's schema tables, differ there */
    if (n && n->kind == CFG_SCALAR && n->len > 0 && n->text[0] != s[0])
        return 0;
    return text_eq(n, s, strlen(s));
}

int cfg_scalar_is_null(const cfg_node *n)
{
    return n && n->kind == CFG_SCALAR && !n->quoted &&
           (n->len == 0 || cfg_scalar_is(n, "~") || cfg_scalar_is(n, "null") ||
            cfg_scalar_is(n, "Null") || cfg_scalar_is(n, "NULL"));
}

void cfg_node_describe(const cfg_node *n, char *buf, size_t len)
{
    if (!n) {
        snprintf(buf, len, "nothing");
        return;
    }
    switch (n->kind) {
    case CFG_MAP:
        snprintf(buf, len, "a mapping");
        return;
    case CFG_SEQ:
        snprintf(buf, len, "a list");
        return;
    case CFG_SCALAR:
        break;
    }
    if (cfg_scalar_is_null(n)) {
        snprintf(buf, len, "no value");
        return;
    }
    /* At most 40 bytes of the text, cut on a UTF-8 character boundary. */
    size_t show = n->len;
    if (show > 40) {
        show = 40;
        while (show > 0 && ((unsigned char)n->text[show] & 0xC0) == 0x80)
            show--;
    }
    const char *more = show < n->len ? "..." : "";
    if (n->quoted)
        snprintf(buf, len, "the string \"%.*s%s\"", (int)show, n->text, more);
    else
        snprintf(buf, len, "'%.*s%s'", (int)show, n->text, more);
}

const cfg_node *cfg_tree_lookup(const cfg_node *root, const char *dotted)
{
    const cfg_node *cur = root, *found = NULL;
    const char *s = dotted;
    while (cur && cur->kind == CFG_MAP && *s) {
        const char *e = strchr(s, '.');
        size_t len = e ? (size_t)(e - s) : strlen(s);
        const cfg_node *next = NULL;
        for (int i = 0; i < cur->n; i++)
            if (!cur->e[i].dup && text_eq(cur->e[i].key, s, len)) {
                next = cur->e[i].val;
                break;
            }
        if (!next)
            break;
        found = cur = next;
        if (!e)
            break;
        s = e + 1;
    }
    return found;
}

/* ---- anchors: open-addressing hash table ------------------------------- */
typedef struct anchor {
    char *name;
    cfg_node *node;
} anchor;

typedef struct anchors {
    anchor *v;
    size_t cap, n;
} anchors;

static size_t hash_str(const char *s)
{
    size_t h = 1469598103934665603ULL & (size_t)-1;
    for (; *s; s++)
        h = (h ^ (unsigned char)*s) * (size_t)1099511628211ULL;
    return h;
}

static anchor *anchors_slot(anchors *a, const char *name)
{
    size_t i = hash_str(name) & (a->cap - 1);
    while (a->v[i].name && strcmp(a->v[i].name, name) != 0)
        i = (i + 1) & (a->cap - 1);
    return &a->v[i];
}

static cfg_node *anchors_get(anchors *a, const char *name)
{
    if (!a->cap)
        return NULL;
    anchor *s = anchors_slot(a, name);
    return s->name ? s->node : NULL;
}

static int anchors_put(anchors *a, const char *name, cfg_node *node)
{
    if (2 * (a->n + 1) > a->cap) {
        size_t cap = a->cap ? 2 * a->cap : 16;
        anchor *old = a->v;
        size_t oldcap = a->cap;
        a->v = calloc(cap, sizeof *a->v);
        if (!a->v) {
            a->v = old;
            return -1;
        }
        a->cap = cap;
        for (size_t i = 0; i < oldcap; i++)
            if (old[i].name)
                *anchors_slot(a, old[i].name) = old[i];
        free(old);
    }
    anchor *s = anchors_slot(a, name);
    node->refs++;
    if (s->name) { /* redefined: the later one wins (YAML 1.2) */
        cfg_node_unref(s->node);
        s->node = node;
        return 0;
    }
    s->name = malloc(strlen(name) + 1);
    if (!s->name) {
        node->refs--;
        return -1;
    }
    strcpy(s->name, name);
    s->node = node;
    a->n++;
    return 0;
}

static void anchors_free(anchors *a)
{
    for (size_t i = 0; i < a->cap; i++)
        if (a->v[i].name) {
            free(a->v[i].name);
            cfg_node_unref(a->v[i].node);
        }
    free(a->v);
}

/* ---- builder ------------------------------------------------------------- */
typedef struct frame {
    cfg_node *node;
    char *anchor;  /* registered when the node is complete */
    cfg_node *key; /* map: key waiting for its value */
} frame;

typedef struct builder {
    const char *data;
    size_t len;
    cfg_errs *errs;
    int fi;
    int origin;
    cfg_node *root;
    frame st[CFG_MAX_DEPTH + 1];
    int sp;
    int nodes;
    anchors an;
    int failed;
} builder;

/* An error at a libyaml mark (0-based) that ends the parse. */
#define BERR(b, m, ...)                                                                        \
    do {                                                                                       \
        cfg_errs_add((b)->errs, (b)->fi, (int)(m).line + 1, (int)(m).column + 1, __VA_ARGS__); \
        (b)->failed = 1;                                                                       \
    } while (0)

static void oom(builder *b)
{
    b->errs->oom = 1;
    b->failed = 1;
}

/* Attach n to the open container (or make it the root). Takes n's ref. */
static int attach(builder *b, cfg_node *n)
{
    if (b->sp == 0) {
        if (b->root) { /* cannot happen with one document; be safe */
            cfg_node_unref(n);
            return 0;
        }
        b->root = n;
        return 0;
    }
    frame *f = &b->st[b->sp - 1];
    if (f->node->kind == CFG_SEQ) {
        if (cfg_node_add(f->node, NULL, n) != 0) {
            cfg_node_unref(n);
            oom(b);
            return -1;
        }
        return 0;
    }
    if (!f->key) {
        f->key = n;
        return 0;
    }
    if (cfg_node_add(f->node, f->key, n) != 0) {
        cfg_node_unref(n);
        oom(b);
        return -1;
    }
    f->key = NULL;
    return 0;
}

static int count_node(builder *b, int cost, yaml_mark_t m)
{
    if (cost > CFG_MAX_NODES - b->nodes) {
        BERR(b, m,
             "too many YAML nodes (more than %d, aliases counted as the nodes they expand "
             "to%s)",
             CFG_MAX_NODES, cost > 1 ? "; an alias bomb?" : "");
        return -1;
    }
    b->nodes += cost;
    return 0;
}

typedef struct key_ref {
    const cfg_node *key;
    int idx;
} key_ref;

static int cmp_key_ref(const void *pa, const void *pb)
{
    const key_ref *a = pa, *b = pb;
    if (a->key->len != b->key->len)
        return a->key->len < b->key->len ? -1 : 1;
    int c = memcmp(a->key->text, b->key->text, a->key->len);
    if (c)
        return c;
    return a->idx < b->idx ? -1 : a->idx > b->idx;
}

/* Mark and report repeated keys: O(n log n), a map may have 10^5 keys. */
static void check_duplicates(builder *b, cfg_node *map)
{
    if (map->n < 2)
        return;
    key_ref *r = malloc((size_t)map->n * sizeof *r);
    if (!r) {
        oom(b);
        return;
    }
    int m = 0;
    for (int i = 0; i < map->n; i++)
        if (map->e[i].key && map->e[i].key->kind == CFG_SCALAR) {
            r[m].key = map->e[i].key;
            r[m].idx = i;
            m++;
        }
    qsort(r, (size_t)m, sizeof *r, cmp_key_ref);
    for (int i = 1, first = 0; i < m; i++) {
        if (r[i].key->len == r[first].key->len &&
            memcmp(r[i].key->text, r[first].key->text, r[i].key->len) == 0) {
            cfg_entry *e = &map->e[r[i].idx];
            const cfg_node *k0 = r[first].key;
            e->dup = 1;
            char where[48];
            snprintf(where, sizeof where, "%d:%d", k0->line, k0->col);
            /* The key's text may be long or contain odd bytes: cut it. */
            char shown[80];
            snprintf(shown, sizeof shown, "%.*s", (int)(e->key->len < 60 ? e->key->len : 60),
                     e->key->text);
            cfg_errs_add(b->errs, b->fi, e->key->line, e->key->col,
                         "duplicate key '%s' (first at %s)", shown, where);
        } else {
            first = i;
        }
    }
    free(r);
}

/* ---- merge keys ------------------------------------------------------------ */
static int is_merge_key(const cfg_node *k)
{
    return k && k->kind == CFG_SCALAR && !k->quoted && k->len == 2 && k->text[0] == '<' &&
           k->text[1] == '<';
}

/* The mappings a merge key's value names, into src[] (at most max); the
 * count, or -1 when the value is not a mapping or a list of mappings
 * (reported). */
static int merge_sources(builder *b, cfg_node *v, cfg_node **src, int max)
{
    char what[128];
    if (v->kind == CFG_MAP) {
        src[0] = v;
        return 1;
    }
    if (v->kind == CFG_SEQ && v->n > 0 && v->n <= max) {
        for (int i = 0; i < v->n; i++) {
            if (v->e[i].val->kind != CFG_MAP) {
                cfg_node_describe(v->e[i].val, what, sizeof what);
                /* at the list: an item may be an alias of a node elsewhere */
                cfg_errs_add(b->errs, b->fi, v->line, v->col,
                             "merge key '<<': item %d of the list is %s, not a mapping (write "
                             "an alias of a mapping, e.g. *base)",
                             i + 1, what);
                return -1;
            }
            src[i] = v->e[i].val;
        }
        return v->n;
    }
    if (v->kind == CFG_SEQ && v->n > max) {
        cfg_errs_add(b->errs, b->fi, v->line, v->col,
                     "merge key '<<': a list of %d mappings (at most %d)", v->n, max);
        return -1;
    }
    cfg_node_describe(v, what, sizeof what);
    cfg_errs_add(b->errs, b->fi, v->line, v->col,
                 "merge key '<<' takes a mapping or a list of mappings (e.g. <<: *base), "
                 "found %s",
                 what);
    return -1;
}

/* A candidate key of the merged mapping: its own (pri 0) or from the
 * merge source pri (1, 2, ...); the first of equal keys wins. */
typedef struct merge_ref {
    const cfg_node *key;
    int pri, idx, src;
    int keep;
} merge_ref;

static int cmp_merge_ref(const void *pa, const void *pb)
{
    const merge_ref *a = pa, *b = pb;
    if (a->key->len != b->key->len)
        return a->key->len < b->key->len ? -1 : 1;
    int c = memcmp(a->key->text, b->key->text, a->key->len);
    if (c)
        return c;
    if (a->pri != b->pri)
        return a->pri < b->pri ? -1 : 1;
    return a->idx < b->idx ? -1 : a->idx > b->idx;
}

static int cmp_merge_order(const void *pa, const void *pb)
{
    const merge_ref *a = pa, *b = pb;
    if (a->pri != b->pri)
        return a->pri < b->pri ? -1 : 1;
    return a->idx < b->idx ? -1 : a->idx > b->idx;
}

#define MAX_MERGE_SOURCES 64

/* Expand map's merge key (YAML merge-key type): its own keys first, then
 * each source's keys it does not have yet. O(n log n). */
static void merge_keys(builder *b, cfg_node *map)
{
    int mk = -1;
    for (int i = 0; i < map->n && mk < 0; i++)
        if (!map->e[i].dup && is_merge_key(map->e[i].key))
            mk = i;
    if (mk < 0)
        return;
    cfg_node *src[MAX_MERGE_SOURCES];
    int ns = merge_sources(b, map->e[mk].val, src, MAX_MERGE_SOURCES);
    if (ns < 0) {
        map->e[mk].dup = 1; /* reported: the binder passes over it */
        return;
    }
    long total = map->n;
    for (int s = 0; s < ns; s++)
        total += src[s]->n;
    merge_ref *r = malloc((size_t)total * sizeof *r);
    cfg_entry *e = malloc((size_t)total * sizeof *e);
    if (!r || !e) {
        free(r);
        free(e);
        oom(b);
        return;
    }
    int m = 0;
    for (int i = 0; i < map->n; i++)
        if (i != mk && map->e[i].key && map->e[i].key->kind == CFG_SCALAR)
            r[m++] = (merge_ref){map->e[i].key, 0, i, -1, 0};
    for (int s = 0; s < ns; s++)
        for (int i = 0; i < src[s]->n; i++)
            if (!src[s]->e[i].dup && src[s]->e[i].key && src[s]->e[i].key->kind == CFG_SCALAR)
                r[m++] = (merge_ref){src[s]->e[i].key, s + 1, i, s, 0};
    qsort(r, (size_t)m, sizeof *r, cmp_merge_ref);
    for (int i = 0; i < m; i++)
        r[i].keep = r[i].pri > 0 && (i == 0 || !same_key(r[i].key, r[i - 1].key));
    qsort(r, (size_t)m, sizeof *r, cmp_merge_order);
    int n = 0;
    for (int i = 0; i < map->n; i++)
        if (i != mk)
            e[n++] = map->e[i];
    for (int i = 0; i < m; i++)
        if (r[i].keep) {
            cfg_entry *se = &src[r[i].src]->e[r[i].idx];
            se->key->refs++;
            se->val->refs++;
            e[n++] = *se;
        }
    free(r);
    cfg_node_unref(map->e[mk].key);
    cfg_node_unref(map->e[mk].val);
    free(map->e);
    map->e = e;
    map->n = n;
    map->cap = (int)total;
}

static int close_container(builder *b)
{
    frame *f = &b->st[--b->sp];
    cfg_node *n = f->node;
    if (f->key) { /* a key without value cannot come from libyaml; be safe */
        cfg_node_unref(f->key);
        f->key = NULL;
    }
    if (n->kind == CFG_MAP) {
        check_duplicates(b, n);
        merge_keys(b, n);
    }
    set_size(n);
    int r = 0;
    if (f->anchor && anchors_put(&b->an, f->anchor, n) != 0) {
        oom(b);
        r = -1;
    }
    free(f->anchor);
    f->anchor = NULL;
    return r;
}

static char *dup_cstr(const unsigned char *s)
{
    return s ? vd_strdup((const char *)s) : NULL;
}

/* Line and column (1-based, in characters) of a byte offset. */
static void offset_pos(const char *data, size_t len, size_t off, int *line, int *col)
{
    int l = 1, c = 1;
    if (off > len)
        off = len;
    for (size_t i = 0; i < off; i++) {
        unsigned char ch = (unsigned char)data[i];
        if (ch == '\n') {
            l++;
            c = 1;
        } else if ((ch & 0xC0) != 0x80) {
            c++;
        }
    }
    *line = l;
    *col = c;
}

/* 1-based position of a mark. At the end of the text libyaml adds a line
 * break of its own; report the real end instead. */
static void mark_pos(const builder *b, yaml_mark_t m, int *line, int *col)
{
    if (m.index >= b->len && b->len > 0) {
        offset_pos(b->data, b->len, b->len, line, col);
        return;
    }
    *line = (int)m.line + 1;
    *col = (int)m.column + 1;
}

static void parser_error(builder *b, const yaml_parser_t *p)
{
    b->failed = 1;
    switch (p->error) {
    case YAML_MEMORY_ERROR:
        b->errs->oom = 1;
        return;
    case YAML_READER_ERROR: {
        int line, col;
        offset_pos(b->data, b->len, p->problem_offset, &line, &col);
        const char *problem = p->problem ? p->problem : "cannot read the text";
        if (p->problem_value != -1)
            cfg_errs_add(b->errs, b->fi, line, col,
                         "while reading the file as UTF-8 text: %s #x%02X (%s)", problem,
                         (unsigned)p->problem_value,
                         strstr(problem, "control") ? "is this a binary file?"
                                                    : "the file must be UTF-8 encoded");
        else
            cfg_errs_add(b->errs, b->fi, line, col,
                         "while reading the file as UTF-8 text: %s (the file must be UTF-8 "
                         "encoded)",
                         problem);
        return;
    }
    default:
        break;
    }
    const char *problem = p->problem ? p->problem : "invalid YAML";
    int line, col, cline, ccol;
    mark_pos(b, p->problem_mark, &line, &col);
    mark_pos(b, p->context_mark, &cline, &ccol);
    if (p->context)
        cfg_errs_add(b->errs, b->fi, line, col, "%s at %d:%d: %s", p->context, cline, ccol,
                     problem);
    else
        cfg_errs_add(b->errs, b->fi, line, col, "while parsing YAML: %s", problem);
}

static int is_str_tag(const yaml_char_t *tag)
{
    return tag &&
           (strcmp((const char *)tag, YAML_STR_TAG) == 0 || strcmp((const char *)tag, "!") == 0);
}

/* One event; returns 1 at the end of the stream, -1 on error, else 0. */
static int on_event(builder *b, yaml_event_t *ev, int *docs)
{
    yaml_mark_t m = ev->start_mark;
    int line = (int)m.line + 1, col = (int)m.column + 1;
    switch (ev->type) {
    case YAML_STREAM_END_EVENT:
        return 1;
    case YAML_DOCUMENT_START_EVENT:
        if (++*docs > 1) {
            BERR(b, m, "a second YAML document starts here; a file holds exactly one");
            return -1;
        }
        return 0;
    case YAML_SCALAR_EVENT: {
        if (count_node(b, 1, m) != 0)
            return -1;
        cfg_node *n = cfg_node_new(CFG_SCALAR, line, col, b->origin);
        if (!n) {
            oom(b);
            return -1;
        }
        n->fi = b->fi;
        n->len = ev->data.scalar.length;
        n->text = malloc(n->len + 1);
        if (!n->text) {
            cfg_node_unref(n);
            oom(b);
            return -1;
        }
        memcpy(n->text, ev->data.scalar.value, n->len);
        n->text[n->len] = '\0';
        n->quoted = ev->data.scalar.style != YAML_PLAIN_SCALAR_STYLE ||
                    (!ev->data.scalar.plain_implicit && is_str_tag(ev->data.scalar.tag));
        if (ev->data.scalar.anchor &&
            anchors_put(&b->an, (const char *)ev->data.scalar.anchor, n) != 0) {
            cfg_node_unref(n);
            oom(b);
            return -1;
        }
        return attach(b, n);
    }
    case YAML_ALIAS_EVENT: {
        const char *name = (const char *)ev->data.alias.anchor;
        cfg_node *target = anchors_get(&b->an, name);
        if (!target) {
            for (int i = 0; i < b->sp; i++)
                if (b->st[i].anchor && strcmp(b->st[i].anchor, name) == 0) {
                    BERR(b, m, "alias '*%s' refers to a node that contains it (recursive alias)",
                         name);
                    return -1;
                }
            BERR(b, m, "alias '*%s' has no anchor '&%s' before it", name, name);
            return -1;
        }
        if (count_node(b, target->size, m) != 0)
            return -1;
        target->refs++;
        return attach(b, target);
    }
    case YAML_SEQUENCE_START_EVENT:
    case YAML_MAPPING_START_EVENT: {
        if (b->sp >= CFG_MAX_DEPTH) {
            BERR(b, m, "nesting deeper than %d levels of mappings and lists", CFG_MAX_DEPTH);
            return -1;
        }
        if (count_node(b, 1, m) != 0)
            return -1;
        int is_map = ev->type == YAML_MAPPING_START_EVENT;
        cfg_node *n = cfg_node_new(is_map ? CFG_MAP : CFG_SEQ, line, col, b->origin);
        if (!n) {
            oom(b);
            return -1;
        }
        n->fi = b->fi;
        const yaml_char_t *anchor = is_map ? ev->data.mapping_start.anchor
                                           : ev->data.sequence_start.anchor;
        char *a = NULL;
        if (anchor && !(a = dup_cstr(anchor))) {
            cfg_node_unref(n);
            oom(b);
            return -1;
        }
        if (attach(b, n) != 0) {
            free(a);
            return -1;
        }
        frame *f = &b->st[b->sp++];
        f->node = n;
        f->anchor = a;
        f->key = NULL;
        return 0;
    }
    case YAML_SEQUENCE_END_EVENT:
    case YAML_MAPPING_END_EVENT:
        if (b->sp > 0)
            return close_container(b);
        return 0;
    default:
        return 0;
    }
}

int cfg_tree_parse(const char *data, size_t len, cfg_errs *errs, int fi, int origin, cfg_tree *t)
{
    memset(t, 0, sizeof *t);
    builder *b = calloc(1, sizeof *b);
    if (!b) {
        errs->oom = 1;
        return -1;
    }
    b->data = data;
    b->len = len;
    b->errs = errs;
    b->fi = fi;
    b->origin = origin;
    yaml_parser_t p;
    if (!yaml_parser_initialize(&p)) {
        free(b);
        errs->oom = 1;
        return -1;
    }
    yaml_parser_set_input_string(&p, (const unsigned char *)data, len);
    int docs = 0;
    for (;;) {
        yaml_event_t ev;
        if (!yaml_parser_parse(&p, &ev)) {
            parser_error(b, &p);
            break;
        }
        int r = on_event(b, &ev, &docs);
        yaml_event_delete(&ev);
        if (r != 0 || b->failed)
            break;
    }
    yaml_parser_delete(&p);
    while (b->sp > 0) { /* unwind after an error */
        frame *f = &b->st[--b->sp];
        cfg_node_unref(f->key);
        free(f->anchor);
    }
    anchors_free(&b->an);
    int failed = b->failed;
    if (failed) {
        cfg_node_unref(b->root);
    } else {
        t->root = b->root;
        t->nodes = b->nodes;
    }
    free(b);
    return failed ? -1 : 0;
}

void cfg_tree_free(cfg_tree *t)
{
    cfg_node_unref(t->root);
    t->root = NULL;
}
