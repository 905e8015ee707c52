/* vdtest — yaml: values with units ("55 km/h", "8deg", "2.1 bar") -> SI.
 *
 * A value is a decimal number (no hex, no "inf"/"nan") and an optional unit
 * suffix, with or without a space. The unit is compared in a canonical
 * spelling: multiplication written as '*', ' ', U+00B7 or U+22C5 becomes
 * '*', '^' is dropped ("m/s^2" = "m/s2"), superscript digits become digits
 * and U+00B0 (degree sign) becomes "deg". */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "vdtest/util.h"
#include "vdtest/yaml.h"

typedef struct unit_def {
    const char *name; /* canonical spelling */
    double factor;    /* SI = value * factor */
} unit_def;

typedef struct dim_def {
    const char *name;
    const char *article;
    const char *si;
    const char *shown[8]; /* the spellings named in messages */
    unit_def units[12];
} dim_def;

static const dim_def dims[VD_DIM_COUNT] = {
    [VD_DIM_NONE] = {"plain number", "a", "", {"%"}, {{"%", 0.01}}},
    [VD_DIM_LENGTH] = {"length",
                       "a",
                       "m",
                       {"m", "mm", "cm", "km"},
                       {{"m", 1}, {"mm", 1e-3}, {"cm", 1e-2}, {"km", 1e3}}},
    [VD_DIM_MASS] = {"mass", "a", "kg", {"kg", "g", "t"}, {{"kg", 1}, {"g", 1e-3}, {"t", 1e3}}},
    [VD_DIM_TIME] = {"time",
                     "a",
                     "s",
                     {"s", "ms", "min", "h"},
                     {{"s", 1}, {"ms", 1e-3}, {"min", 60}, {"h", 3600}}},
    [VD_DIM_SPEED] = {"speed",
                      "a",
                      "m/s",
                      {"m/s", "km/h", "kph", "mph"},
                      {{"m/s", 1}, {"km/h", 1 / 3.6}, {"kph", 1 / 3.6}, {"mph", 0.44704}}},
    [VD_DIM_ACCEL] =
        {"acceleration", "an", "m/s^2", {"m/s^2", "m/s2", "g"}, {{"m/s2", 1}, {"g", 9.80665}}},
    [VD_DIM_ANGLE] = {"angle",
                      "an",
                      "rad",
                      {"rad", "deg", "mrad"},
                      {{"rad", 1}, {"deg", VD_PI / 180}, {"mrad", 1e-3}}},
    [VD_DIM_ANGVEL] = {"angular velocity",
                       "an",
                       "rad/s",
                       {"rad/s", "deg/s", "rpm"},
                       {{"rad/s", 1}, {"deg/s", VD_PI / 180}, {"rpm", VD_PI / 30}}},
    [VD_DIM_FORCE] = {"force", "a", "N", {"N", "kN"}, {{"N", 1}, {"kN", 1e3}}},
    [VD_DIM_TORQUE] = {"torque",
                       "a",
                       "N*m",
                       {"N*m", "Nm", "N m", "kN*m"},
                       {{"N*m", 1}, {"Nm", 1}, {"kN*m", 1e3}, {"kNm", 1e3}}},
    [VD_DIM_PRESSURE] = {"pressure",
                         "a",
                         "Pa",
                         {"Pa", "kPa", "MPa", "bar", "mbar"},
                         {{"Pa", 1}, {"kPa", 1e3}, {"MPa", 1e6}, {"bar", 1e5}, {"mbar", 100}}},
    [VD_DIM_STIFFNESS] = {"stiffness",
                          "a",
                          "N/m",
                          {"N/m", "kN/m", "N/mm"},
                          {{"N/m", 1}, {"kN/m", 1e3}, {"N/mm", 1e3}}},
    [VD_DIM_DAMPING] = {"damping rate",
                        "a",
                        "N*s/m",
                        {"N*s/m", "Ns/m", "kN*s/m"},
                        {{"N*s/m", 1}, {"Ns/m", 1}, {"kN*s/m", 1e3}, {"kNs/m", 1e3}}},
    [VD_DIM_ROTSTIFF] = {"rotational stiffness",
                         "a",
                         "N*m/rad",
                         {"N*m/rad", "Nm/rad", "kN*m/rad", "N*m/deg", "Nm/deg"},
                         {{"N*m/rad", 1},
                          {"Nm/rad", 1},
                          {"kN*m/rad", 1e3},
                          {"kNm/rad", 1e3},
                          {"N*m/deg", 180 / VD_PI},
                          {"Nm/deg", 180 / VD_PI},
                          {"kN*m/deg", 180e3 / VD_PI},
                          {"kNm/deg", 180e3 / VD_PI}}},
    [VD_DIM_INERTIA] = {"moment of inertia",
                        "a",
                        "kg*m^2",
                        {"kg*m^2", "kg m^2", "kgm2"},
                        {{"kg*m2", 1}, {"kgm2", 1}}},
    [VD_DIM_AREA] = {"area", "an", "m^2", {"m^2", "m2"}, {{"m2", 1}}},
    [VD_DIM_DENSITY] = {"density", "a", "kg/m^3", {"kg/m^3"}, {{"kg/m3", 1}}},
    [VD_DIM_FREQ] =
        {"frequency", "a", "Hz", {"Hz", "1/s", "kHz"}, {{"Hz", 1}, {"1/s", 1}, {"kHz", 1e3}}},
    [VD_DIM_PER_ANGLE] = {"value per angle",
                          "a",
                          "1/rad",
                          {"1/rad", "1/deg"},
                          {{"1/rad", 1}, {"1/deg", 180 / VD_PI}}},
    [VD_DIM_PRESSURE_RATE] = {"pressure rate",
                              "a",
                              "Pa/s",
                              {"Pa/s", "kPa/s", "MPa/s", "bar/s"},
                              {{"Pa/s", 1}, {"kPa/s", 1e3}, {"MPa/s", 1e6}, {"bar/s", 1e5}}},
    [VD_DIM_ANGLE_PER_FORCE] =
        {"angle per force",
         "an",
         "rad/N",
         {"rad/N", "deg/kN", "deg/N", "mrad/kN"},
         {{"rad/N", 1}, {"deg/kN", VD_PI / 180e3}, {"deg/N", VD_PI / 180}, {"mrad/kN", 1e-6}}},
    [VD_DIM_ANGLE_PER_TORQUE] = {"angle per torque",
                                 "an",
                                 "rad/(N*m)",
                                 {"rad/(N*m)", "deg/(kN*m)", "deg/kNm"},
                                 {{"rad/(N*m)", 1},
                                  {"rad/Nm", 1},
                                  {"deg/(kN*m)", VD_PI / 180e3},
                                  {"deg/(kNm)", VD_PI / 180e3},
                                  {"deg/kNm", VD_PI / 180e3},
                                  {"deg/kN*m", VD_PI / 180e3}}},
};

static int dim_ok(vd_dim d)
{
    return (unsigned)d < (unsigned)VD_DIM_COUNT;
}

const char *vd_dim_si_unit(vd_dim d)
{
    return dim_ok(d) ? dims[d].si : "";
}

const char *cfg_dim_name(vd_dim d)
{
    return dim_ok(d) ? dims[d].name : "value";
}

const char *cfg_dim_article(vd_dim d)
{
    return dim_ok(d) ? dims[d].article : "a";
}

static void units_list(vd_dim d, char *buf, size_t n, const char *last_sep)
{
    size_t o = 0;
    buf[0] = '\0';
    if (!dim_ok(d))
        return;
    int count = 0;
    while (count < 8 && dims[d].shown[count])
        count++;
    for (int i = 0; i < count && o < n; i++) {
        const char *sep = i == 0 ? "" : i == count - 1 ? last_sep : ", ";
        int r = snprintf(buf + o, n - o, "%s%s", sep, dims[d].shown[i]);
        if (r < 0)
            break;
        o += (size_t)r;
    }
}

void cfg_dim_units(vd_dim d, char *buf, size_t n)
{
    units_list(d, buf, n, ", ");
}

/* Canonical unit spelling (see the top of the file); -1 when too long. */
static int canon_unit(const char *s, size_t len, char *out, size_t n)
{
    size_t o = 0;
#define PUT(c)          \
    do {                \
        if (o + 1 >= n) \
            return -1;  \
        out[o++] = (c); \
    } while (0)
    for (size_t i = 0; i < len;) {
        unsigned char c = (unsigned char)s[i];
        int mul = 0;
        if (c == ' ' || c == '\t' || c == '*') {
            mul = 1;
            i++;
        } else if (c == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB7) {
            mul = 1; /* U+00B7 middle dot */
            i += 2;
        } else if (c == 0xE2 && i + 2 < len && (unsigned char)s[i + 1] == 0x8B &&
                   (unsigned char)s[i + 2] == 0x85) {
            mul = 1; /* U+22C5 dot operator */
            i += 3;
        }
        if (mul) {
            if (o > 0 && out[o - 1] != '*')
                PUT('*');
            continue;
        }
        if (c == '^') {
            i++;
        } else if (c == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB2) {
            PUT('2'); /* superscript two */
            i += 2;
        } else if (c == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB3) {
            PUT('3');
            i += 2;
        } else if (c == 0xC2 && i + 1 < len && (unsigned char)s[i + 1] == 0xB0) {
            PUT('d'); /* degree sign */
            PUT('e');
            PUT('g');
            i += 2;
        } else {
            PUT((char)c);
            i++;
        }
    }
#undef PUT
    while (o > 0 && out[o - 1] == '*')
        o--;
    out[o] = '\0';
    return 0;
}

static int find_unit(vd_dim d, const char *canon, double *factor)
{
    for (int i = 0; i < 12 && dims[d].units[i].name; i++)
        if (strcmp(dims[d].units[i].name, canon) == 0) {
            *factor = dims[d].units[i].factor;
            return 1;
        }
    return 0;
}

static int is_space(char c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r';
}

static int is_digit(char c)
{
    return c >= '0' && c <= '9';
}

static int lower(int c)
{
    return c >= 'A' && c <= 'Z' ? c - 'A' + 'a' : c;
}

/* Does s start with the word w (case-insensitive), not followed by a letter? */
static int starts_word(const char *s, const char *w)
{
    size_t i = 0;
    for (; w[i]; i++)
        if (lower((unsigned char)s[i]) != w[i])
            return 0;
    int c = lower((unsigned char)s[i]);
    return !(c >= 'a' && c <= 'z');
}

cfg_ures cfg_units_parse(const char *text, vd_dim dim, cfg_uparse *r)
{
    memset(r, 0, sizeof *r);
    r->found_dim = dim;
    if (!dim_ok(dim))
        dim = VD_DIM_NONE;
    const char *s = text ? text : "";
    while (is_space(*s))
        s++;
    size_t len = strlen(s);
    while (len > 0 && is_space(s[len - 1]))
        len--;
    if (len == 0)
        return CFG_U_EMPTY;
    const char *p = s;
    if (*p == '+' || *p == '-')
        p++;
    static const char *const nonfinite[] = {".inf", "infinity", "inf", ".nan", "nan"};
    for (size_t i = 0; i < sizeof nonfinite / sizeof nonfinite[0]; i++)
        if (starts_word(p, nonfinite[i]))
            return CFG_U_NONFINITE;
    /* [+-] (digits [. digits*] | . digits) [e [+-] digits] */
    const char *q = p;
    int digits = 0;
    while (is_digit(*q)) {
        q++;
        digits++;
    }
    if (*q == '.') {
        q++;
        while (is_digit(*q)) {
            q++;
            digits++;
        }
    }
    if (digits == 0)
        return CFG_U_NOTNUM;
    if (*q == 'e' || *q == 'E') {
        const char *e = q + 1;
        if (*e == '+' || *e == '-')
            e++;
        if (is_digit(*e)) {
            while (is_digit(*e))
                e++;
            q = e;
        }
    }
    size_t nlen = (size_t)(q - s);
    char small[64], *num = nlen < sizeof small ? small : malloc(nlen + 1);
    if (!num)
        return CFG_U_NOTNUM;
    memcpy(num, s, nlen);
    num[nlen] = '\0';
    double v = strtod(num, NULL);
    if (num != small)
        free(num);
    if (!isfinite(v))
        return CFG_U_NONFINITE;
    /* unit */
    const char *u = q;
    while (is_space(*u))
        u++;
    size_t ulen = len - (size_t)(u - s);
    double factor = 1.0;
    if (ulen > 0) {
        r->has_unit = 1;
        size_t ucut = ulen < sizeof r->unit ? ulen : sizeof r->unit - 1;
        memcpy(r->unit, u, ucut);
        r->unit[ucut] = '\0';
        char canon[64];
        if (canon_unit(u, ulen, canon, sizeof canon) != 0)
            return CFG_U_UNKNOWN_UNIT;
        if (!find_unit(dim, canon, &factor)) {
            for (int d = 0; d < VD_DIM_COUNT; d++) {
                double f;
                if (d != (int)dim && find_unit((vd_dim)d, canon, &f)) {
                    r->found_dim = (vd_dim)d;
                    return CFG_U_WRONG_DIM;
                }
            }
            return CFG_U_UNKNOWN_UNIT;
        }
    }
    v *= factor;
    if (!isfinite(v))
        return CFG_U_NONFINITE;
    r->value = v;
    return CFG_U_OK;
}

vd_status vd_units_parse(const char *text, vd_dim dim, double *out, char *why, size_t n)
{
    cfg_uparse r;
    cfg_ures res = cfg_units_parse(text, dim, &r);
    if (res == CFG_U_OK) {
        if (out)
            *out = r.value;
        if (why && n)
            why[0] = '\0';
        return VD_OK;
    }
    if (!why || n == 0)
        return VD_ERR_INPUT;
    char list[160];
    units_list(dim, list, sizeof list, " or ");
    switch (res) {
    case CFG_U_EMPTY:
        snprintf(why, n, "empty value (expected a number)");
        break;
    case CFG_U_NOTNUM:
        snprintf(why, n, "'%.60s' is not a number", text);
        break;
    case CFG_U_NONFINITE:
        snprintf(why, n, "value must be finite (got '%.60s')", text);
        break;
    case CFG_U_UNKNOWN_UNIT:
        if (dim == VD_DIM_NONE)
            snprintf(why, n, "unit '%s' is not allowed here; use a plain number or %%", r.unit);
        else
            snprintf(why, n, "unit '%s' is not %s %s; use %s", r.unit, cfg_dim_article(dim),
                     cfg_dim_name(dim), list);
        break;
    case CFG_U_WRONG_DIM:
        if (dim == VD_DIM_NONE)
            snprintf(why, n, "'%s' is %s %s; use a plain number or %%", r.unit,
                     cfg_dim_article(r.found_dim), cfg_dim_name(r.found_dim));
        else
            snprintf(why, n, "'%s' is %s %s, not %s %s; use %s", r.unit,
                     cfg_dim_article(r.found_dim), cfg_dim_name(r.found_dim),
                     cfg_dim_article(dim), cfg_dim_name(dim), list);
        break;
    case CFG_U_OK:
        break;
    }
    return VD_ERR_INPUT;
}
