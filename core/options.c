/* The option engine: defaults, parsing, range checks, formatting and help for every table. */
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/options.h>
#include "text_width.h"

const tn_option *tn_option_find(const tn_option *table, const char *name) {
    for (const tn_option *o = table; o && o->name; o++)
        if (strcmp(o->name, name) == 0) return o;
    return NULL;
}

int tn_options_count(const tn_option *table) {
    int n = 0;
    for (const tn_option *o = table; o && o->name; o++) n++;
    return n;
}

static int edit_distance(const char *a, const char *b) {
    size_t la = strlen(a), lb = strlen(b);
    if (la > 63 || lb > 63) return 1000;
    int d[64][64];
    for (size_t i = 0; i <= la; i++) d[i][0] = (int)i;
    for (size_t j = 0; j <= lb; j++) d[0][j] = (int)j;
    for (size_t i = 1; i <= la; i++)
        for (size_t j = 1; j <= lb; j++) {
            int c = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
            int v = d[i - 1][j] + 1;
            if (d[i][j - 1] + 1 < v) v = d[i][j - 1] + 1;
            if (d[i - 1][j - 1] + c < v) v = d[i - 1][j - 1] + c;
            d[i][j] = v;
        }
    return d[la][lb];
}

/* The closest of a list of names, or NULL if none is within a third of the length (at least 2). */
static const char *closest_name(const char *const *names, int n, const char *name) {
    const char *best = NULL;
    int bestd = 1000;
    for (int i = 0; i < n; i++) {
        int d = edit_distance(names[i], name);
        if (d < bestd) { bestd = d; best = names[i]; }
    }
    int lim = (int)strlen(name) / 3;
    if (lim < 2) lim = 2;
    return bestd <= lim ? best : NULL;
}

const char *tn_option_closest(const tn_option *table, const char *name) {
    const char *names[256];
    int n = 0;
    for (const tn_option *o = table; o && o->name && n < 256; o++) names[n++] = o->name;
    return closest_name(names, n, name);
}

static void fmt_bound(double v, char *buf, size_t size) {
    if (isinf(v)) snprintf(buf, size, "%sinf", v < 0 ? "-" : "");
    else tn_format_double(buf, size, v);
}

static void range_text(const tn_option *o, char *buf, size_t size) {
    char lo[40], hi[40];
    fmt_bound(o->min, lo, sizeof lo);
    fmt_bound(o->max, hi, sizeof hi);
    if (isinf(o->min) && isinf(o->max)) snprintf(buf, size, "%s", "");
    else snprintf(buf, size, " in [%s, %s]", lo, hi);
}

void tn_option_expected(const tn_option *o, char *buf, size_t size) {
    char r[100];
    range_text(o, r, sizeof r);
    switch (o->type) {
    case TN_OPT_BOOL: snprintf(buf, size, "a boolean (true or false)"); break;
    case TN_OPT_INT: snprintf(buf, size, "an integer%s", r); break;
    case TN_OPT_DOUBLE: snprintf(buf, size, "a finite number%s", r); break;
    case TN_OPT_STRING: snprintf(buf, size, "a text of at most %d characters", TN_STR_MAX - 1); break;
    case TN_OPT_ENUM: {
        size_t k = (size_t)snprintf(buf, size, "one of ");
        for (int i = 0; o->choices && o->choices[i] && k < size; i++)
            k += (size_t)snprintf(buf + k, size - k, "%s%s", i ? ", " : "", o->choices[i]);
        break;
    }
    case TN_OPT_DLIST: {
        int lo = o->min_len > 0 ? o->min_len : 1, hi = o->max_len > 0 ? o->max_len : TN_LIST_MAX;
        if (lo == hi) snprintf(buf, size, "a list of %d numbers, each finite%s", lo, r);
        else snprintf(buf, size, "a list of %d to %d numbers, each finite%s", lo, hi, r);
        break;
    }
    default: snprintf(buf, size, "a value of an unknown type"); break;
    }
}

static int expected_error(tn_context *ctx, const tn_option *o) {
    char e[512];
    tn_option_expected(o, e, sizeof e);
    return tn_error(ctx, TN_ERR_INVALID, "expected %s", e);
}

const char *tn_parse_double(const char *text, double *out) {
    char *end;
    const char *s = text;
    while (isspace((unsigned char)*s)) s++;
    if (!*s) return "not a number";
    errno = 0;
    double v = strtod(s, &end);
    if (end == s) return "not a number";
    while (isspace((unsigned char)*end)) end++;
    if (*end) return "not a number";
    /* Decimal only: strtod's hexadecimal floats (0x1p-1, 0x10) are not this engine's numbers. */
    const char *d = s + (*s == '+' || *s == '-');
    if (d[0] == '0' && (d[1] == 'x' || d[1] == 'X')) return "not a decimal number";
    if (isnan(v)) return "not finite";
    /* strtod sets ERANGE for subnormal results too: only 0 and infinity are out of range. */
    if (errno == ERANGE && isinf(v)) return "too large for a double (above about 1.8e308)";
    if (errno == ERANGE && v == 0) return "too small for a double (below about 4.9e-324, it would read as 0)";
    if (isinf(v)) return "not finite";
    *out = v;
    return NULL;
}

const char *tn_value_excerpt(const char *value, char *buf, size_t size) {
    size_t n = strlen(value);
    if (n <= TN_EXCERPT_CHARS) {
        snprintf(buf, size, "%s", value);
        return buf;
    }
    size_t k = TN_EXCERPT_CHARS;
    while (k > 0 && ((unsigned char)value[k] & 0xC0) == 0x80) k--; /* not inside a character */
    snprintf(buf, size, "%.*s... (%zu characters)", (int)k, value, n);
    return buf;
}

/* Refuses a number: out of a double's range or hexadecimal, with its reason (naming the list
 * element text, or the value itself when text is NULL), else as expected_error. */
static int number_error(tn_context *ctx, const tn_option *o, const char *text, const char *why) {
    if (strncmp(why, "too ", 4) != 0 && strcmp(why, "not a decimal number") != 0) return expected_error(ctx, o);
    char e[512], t[128] = "the value";
    tn_option_expected(o, e, sizeof e);
    if (text) {
        while (isspace((unsigned char)*text)) text++;
        size_t n = strlen(text); /* the element's text: ASCII, as strtod read all of it */
        while (n && isspace((unsigned char)text[n - 1])) n--;
        if (n <= TN_EXCERPT_CHARS) snprintf(t, sizeof t, "%.*s", (int)n, text);
        else snprintf(t, sizeof t, "%.*s... (%zu characters)", TN_EXCERPT_CHARS, text, n);
    }
    return tn_error(ctx, TN_ERR_INVALID, "%s is %s: expected %s", t, why, e);
}

static int in_range(const tn_option *o, double v) { return v >= o->min && v <= o->max; }

int tn_option_parse(tn_context *ctx, const tn_option *o, void *state, const char *value) {
    char *field = (char *)state + o->offset;
    switch (o->type) {
    case TN_OPT_BOOL: {
        static const char *const yes[] = { "true", "yes", "on", "1", NULL };
        static const char *const no[] = { "false", "no", "off", "0", NULL };
        for (int i = 0; yes[i]; i++)
            if (strcmp(value, yes[i]) == 0) { *(int *)field = 1; return 0; }
        for (int i = 0; no[i]; i++)
            if (strcmp(value, no[i]) == 0) { *(int *)field = 0; return 0; }
        return expected_error(ctx, o);
    }
    case TN_OPT_INT: {
        char *end;
        errno = 0;
        long v = strtol(value, &end, 10);
        while (isspace((unsigned char)*end)) end++;
        if (!*value || *end || errno == ERANGE || !in_range(o, (double)v)) return expected_error(ctx, o);
        *(int *)field = (int)v;
        return 0;
    }
    case TN_OPT_DOUBLE: {
        double v;
        const char *why = tn_parse_double(value, &v);
        if (why) return number_error(ctx, o, NULL, why);
        if (!in_range(o, v)) return expected_error(ctx, o);
        *(double *)field = v;
        return 0;
    }
    case TN_OPT_STRING:
        if (strlen(value) >= TN_STR_MAX) return expected_error(ctx, o);
        memcpy(field, value, strlen(value) + 1);
        return 0;
    case TN_OPT_ENUM:
        for (int i = 0; o->choices && o->choices[i]; i++)
            if (strcmp(value, o->choices[i]) == 0) { *(int *)field = i; return 0; }
        return expected_error(ctx, o);
    case TN_OPT_DLIST: {
        tn_dlist l = { 0, { 0 } };
        char buf[4096];
        if (strlen(value) >= sizeof buf) return expected_error(ctx, o);
        strcpy(buf, value);
        int lo = o->min_len > 0 ? o->min_len : 1, hi = o->max_len > 0 ? o->max_len : TN_LIST_MAX;
        for (char *p = buf; *p;) {
            while (*p && (isspace((unsigned char)*p) || *p == ',')) p++;
            if (!*p) break;
            char *q = p;
            while (*q && !isspace((unsigned char)*q) && *q != ',') q++;
            char c = *q;
            *q = 0;
            double v;
            if (l.n >= hi) return expected_error(ctx, o);
            const char *why = tn_parse_double(p, &v);
            if (why) return number_error(ctx, o, p, why);
            if (!in_range(o, v)) return expected_error(ctx, o);
            l.v[l.n++] = v;
            if (!c) break;
            p = q + 1;
        }
        if (l.n < lo) return expected_error(ctx, o);
        *(tn_dlist *)field = l;
        return 0;
    }
    }
    return tn_error(ctx, TN_ERR_INVALID, "option '%s' has an unknown type %d", o->name, (int)o->type);
}

int tn_option_set(tn_context *ctx, const tn_option *table, void *state, const char *key,
                  const char *value) {
    const tn_option *o = tn_option_find(table, key);
    if (!o) {
        const char *near = tn_option_closest(table, key);
        if (near) return tn_error(ctx, TN_ERR_INVALID, "unknown key '%s' (did you mean '%s'?)", key, near);
        return tn_error(ctx, TN_ERR_INVALID, "unknown key '%s'", key);
    }
    int rc = tn_option_parse(ctx, o, state, value);
    char v[128];
    if (rc) return tn_error_prefix(ctx, "%s = %s", key, tn_value_excerpt(value, v, sizeof v));
    return 0;
}

int tn_options_defaults(tn_context *ctx, const tn_option *table, void *state) {
    for (const tn_option *o = table; o && o->name; o++) {
        if (!o->def) continue;
        if (tn_option_parse(ctx, o, state, o->def))
            return tn_error_prefix(ctx, "the default of option '%s' ('%s')", o->name, o->def);
    }
    return 0;
}

/* The shortest text that reads back to v exactly. A normal double's 15 significant digits
 * always survive (DBL_DIG), so a text of 15 or fewer digits that reads back is what %.15g
 * prints, trailing zeros dropped: the search starts there. A subnormal has fewer digits
 * (1e-310 would print as 9.99999999999997e-311): its search starts at 1. */
static int fmt_double(double v, char *buf, size_t size) {
    for (int p = fpclassify(v) == FP_SUBNORMAL ? 1 : 15; p <= 17; p++) {
        int n = snprintf(buf, size, "%.*g", p, v);
        if (strtod(buf, NULL) == v || p == 17) return n;
    }
    return 0;
}

int tn_format_double(char *buf, size_t size, double v) { return fmt_double(v, buf, size); }

int tn_option_format(const tn_option *o, const void *state, char *buf, size_t size) {
    const char *field = (const char *)state + o->offset;
    switch (o->type) {
    case TN_OPT_BOOL: return snprintf(buf, size, "%s", *(const int *)field ? "true" : "false");
    case TN_OPT_INT: return snprintf(buf, size, "%d", *(const int *)field);
    case TN_OPT_DOUBLE: return fmt_double(*(const double *)field, buf, size);
    case TN_OPT_STRING: return snprintf(buf, size, "%s", field);
    case TN_OPT_ENUM: {
        int i = *(const int *)field;
        return snprintf(buf, size, "%s", o->choices ? o->choices[i] : "?");
    }
    case TN_OPT_DLIST: {
        const tn_dlist *l = (const tn_dlist *)field;
        size_t k = 0;
        buf[0] = 0;
        for (int i = 0; i < l->n && k < size; i++) {
            if (i) k += (size_t)snprintf(buf + k, size - k, " ");
            if (k < size) k += (size_t)fmt_double(l->v[i], buf + k, size - k);
        }
        return (int)k;
    }
    }
    return snprintf(buf, size, "?");
}

static const char *type_name(tn_opt_type t) {
    switch (t) {
    case TN_OPT_BOOL: return "bool";
    case TN_OPT_INT: return "int";
    case TN_OPT_DOUBLE: return "double";
    case TN_OPT_STRING: return "string";
    case TN_OPT_ENUM: return "enum";
    case TN_OPT_DLIST: return "list";
    }
    return "?";
}

void tn_options_print_help(FILE *out, const tn_option *table) {
    if (!table || !table->name) {
        fprintf(out, "  (no options)\n");
        return;
    }
    for (const tn_option *o = table; o->name; o++) {
        char e[512];
        tn_option_expected(o, e, sizeof e);
        fputs("  ", out);
        tn_text_pad(out, o->name, -16);
        fprintf(out, " %-7s default %s%s%s\n", type_name(o->type),
                o->def && *o->def ? o->def : "(empty)", o->unit ? " " : "", o->unit ? o->unit : "");
        fprintf(out, "  %-16s         %s; %s\n", "", o->help ? o->help : "", e);
    }
}
