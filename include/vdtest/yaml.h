/* vdtest — YAML documents as a small tree of nodes with positions, the
 * error collection behind "FILE:LINE:COL: message" (all errors, sorted,
 * with a did-you-mean), values with units and path normalisation. A low
 * layer (src/yaml): used by the configuration loader, the tolerance files,
 * the golden summaries' readers and the sweep files; it knows nothing of
 * vehicles, scenarios or the loader's key tables.
 *
 *   tree.c     libyaml events -> the node tree, bounded (size, depth, node
 *              count incl. alias expansion)
 *   errs.c     error collection, did-you-mean, path normalisation
 *   units.c    "55 km/h" -> SI, unit tables per dimension (keys.h's vd_dim)
 *
 * The names keep the loader's cfg_ prefix: src/config is where they grew. */
#ifndef VDTEST_YAML_H
#define VDTEST_YAML_H

#include <stdarg.h>
#include <stddef.h>

#include "vdtest/keys.h"
#include "vdtest/status.h"

/* Hostile-input bounds. */
#define CFG_MAX_FILE_BYTES (1024L * 1024L) /* 1 MiB */
#define CFG_MAX_DEPTH 32                   /* nested mappings/lists */
#define CFG_MAX_NODES 100000               /* nodes, alias expansions counted */
#define CFG_MAX_STORED_ERRORS 1024         /* beyond: only counted */

/* ---- error collection ---------------------------------------------------- */
typedef struct cfg_err {
    int file; /* index into cfg_errs.files */
    int line; /* 1-based, 0 = no position */
    int col;
    long seq; /* insertion order, for a stable sort */
    char *msg;
} cfg_err;

typedef struct cfg_file {
    char *name;
    int rank; /* sort order of the files' errors */
} cfg_file;

typedef struct cfg_errs {
    cfg_err *v;
    int n, cap;
    long seq;
    int dropped;
    int oom; /* an allocation failed: report as an internal error */
    cfg_file *files;
    int nfiles, fcap;
} cfg_errs;

void cfg_errs_init(cfg_errs *e);
void cfg_errs_free(cfg_errs *e);
/* Index of the file called name (registered on first use with rank). */
int cfg_errs_file(cfg_errs *e, const char *name, int rank);
void cfg_errs_add(cfg_errs *e, int file, int line, int col, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));
void cfg_errs_vadd(cfg_errs *e, int file, int line, int col, const char *fmt, va_list ap)
    __attribute__((format(printf, 5, 0)));
/* Sort by (file rank, position), drop exact repeats (a node reached twice
 * through an alias), copy the first VD_MAX_ERRORS into out. */
void cfg_errs_export(cfg_errs *e, vd_errlist *out);

/* Best "did you mean" among cand[0..n) for word (Damerau-Levenshtein <= 2
 * scaled to the word's length, case-insensitive equality, or a prefix), or
 * NULL. */
const char *cfg_suggest(const char *word, const char *const *cand, int n);
/* "a, b, c" into buf (truncated to len). */
void cfg_list_names(const char *const *names, int n, char *buf, size_t len);
/* The message for an unknown key among valid[0..n): "unknown key 'K' in
 * WHERE (did you mean 'S'?)", else "(valid keys: a, b, c)"; key NULL (a key
 * that is not a plain name): "WHERE: a key must be a plain name (valid
 * keys: ...)". Returns the suggestion or NULL. */
const char *cfg_unknown_key_msg(const char *key, const char *where, const char *const *valid,
                                int n, char *buf, size_t len);
int cfg_edit_distance(const char *a, const char *b);

/* ---- YAML tree ------------------------------------------------------------ */
typedef enum cfg_nkind { CFG_SCALAR, CFG_SEQ, CFG_MAP } cfg_nkind;

typedef struct cfg_node cfg_node;

typedef struct cfg_entry {
    cfg_node *key; /* NULL in a sequence */
    cfg_node *val;
    int dup; /* this key repeats an earlier one (already reported) */
} cfg_entry;

struct cfg_node {
    cfg_nkind kind;
    int line, col; /* 1-based */
    int fi;        /* file index (cfg_errs) it was read from; -1: made by the program */
    int refs;      /* shared through aliases */
    int size;      /* nodes in this subtree, aliases expanded */
    int ov;        /* -1: from the file; else index of the --set that made it */
    int ov_value;  /* 1: part of a --set value (0: a container made for its path) */
    int quoted;    /* scalar not written plain (quoted, literal, folded) */
    int bound;     /* reached by the binder */
    char *text;    /* scalar text, NUL-terminated (may contain NULs: len) */
    size_t len;
    /* The number the binder last read from this scalar's text: num_value
     * (SI) for the dimension num_dim - 1 (0: none yet), num_unit when the
     * text has a unit. A scalar's text never changes once it is made, so a
     * tree kept across loads (vd_config_load_cached) parses each of its
     * numbers once. */
    int num_dim, num_unit;
    double num_value;
    cfg_entry *e; /* map entries or sequence items */
    int n, cap;
};

typedef struct cfg_tree {
    cfg_node *root; /* NULL: empty document */
    int nodes;      /* counted with alias expansions */
} cfg_tree;

/* Parse data[0..len) (UTF-8 YAML, one document) into a tree. Errors go to
 * errs under file index fi. origin: -1 for a file, else the override index
 * stamped into every node. A mapping's merge key (`<<: *anchor` or
 * `<<: [*a, *b]`, YAML's merge-key type) is expanded as it closes: the
 * mapping takes the named mappings' keys it does not have itself, an
 * earlier one in the list winning over a later one; a merge key whose value
 * is not a mapping (or a list of them) is an error at the value. Returns 0, or -1 when the text is not usable
 * (YAML syntax error, a bound exceeded); then *t is empty. */
int cfg_tree_parse(const char *data, size_t len, cfg_errs *errs, int fi, int origin, cfg_tree *t);
void cfg_tree_free(cfg_tree *t);

cfg_node *cfg_node_new(cfg_nkind kind, int line, int col, int origin);
/* A deep merge of over onto base, as `base:` files combine: mappings merge
 * key by key (recursively), anything else -- lists, scalars, a mapping
 * against a non-mapping -- is replaced by over's. Keys of over named skip
 * (NULL: none) are left out at the top. Returns a new reference (nodes are
 * shared, not copied), or NULL when out of memory. */
cfg_node *cfg_node_merge(cfg_node *base, cfg_node *over, const char *skip);
void cfg_node_unref(cfg_node *n);
int cfg_node_add(cfg_node *map_or_seq, cfg_node *key, cfg_node *val); /* 0 or -1 (oom) */
/* First (non-duplicate) entry of map with this key, or NULL. */
cfg_entry *cfg_map_find(const cfg_node *map, const char *key);
int cfg_scalar_is(const cfg_node *n, const char *s);
/* Plain empty, "~", "null": no value. */
int cfg_scalar_is_null(const cfg_node *n);
/* "a mapping", "a list", "the string \"x\"", ... for messages. */
void cfg_node_describe(const cfg_node *n, char *buf, size_t len);

/* ---- units ---------------------------------------------------------------- */
typedef enum cfg_ures {
    CFG_U_OK = 0,
    CFG_U_EMPTY,        /* no text */
    CFG_U_NOTNUM,       /* does not start with a number */
    CFG_U_NONFINITE,    /* nan, inf, overflow */
    CFG_U_UNKNOWN_UNIT, /* suffix is no unit we know */
    CFG_U_WRONG_DIM     /* a unit of another dimension (found_dim) */
} cfg_ures;

typedef struct cfg_uparse {
    double value;     /* SI */
    int has_unit;     /* a suffix was given */
    vd_dim found_dim; /* for CFG_U_WRONG_DIM */
    char unit[32];    /* the suffix as written (truncated) */
} cfg_uparse;

cfg_ures cfg_units_parse(const char *text, vd_dim dim, cfg_uparse *r);
/* "length", "speed", ... and with the article: "a length", "an angle". */
const char *cfg_dim_name(vd_dim d);
const char *cfg_dim_article(vd_dim d);
/* "m, mm, cm, km" (sep ", "). */
void cfg_dim_units(vd_dim d, char *buf, size_t n);

/* Parse "12.5", "55 km/h", "8deg", ... into SI. On failure returns
 * VD_ERR_INPUT and writes a reason (e.g. "unit 'kmh' is not a speed; use
 * m/s, km/h, kph or mph") into why. */
vd_status vd_units_parse(const char *text, vd_dim dim, double *out, char *why, size_t n);

/* Name of a dimension's SI unit, for messages and docs ("m/s"). */
const char *vd_dim_si_unit(vd_dim dim);

/* ---- lookups ---------------------------------------------------------------- */
/* Where a vd_vehicle_check message "vehicle.a.b: ..." points in the tree. */
const cfg_node *cfg_tree_lookup(const cfg_node *root, const char *dotted);

/* ---- paths ---------------------------------------------------------------- */
/* Lexically normalise "a/./b/../c" -> "a/c" into out; -1 when too long. */
int cfg_path_normalize(const char *in, char *out, size_t n);
/* Resolve a vehicle path against the scenario file's path (keeps the
 * "embedded:" prefix). -1 when too long. */
int cfg_path_resolve(const char *scenario_path, const char *rel, int rel_to_cwd, char *out,
                     size_t n);

#endif
