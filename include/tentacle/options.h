/* tentacle: typed option tables, one engine for every plugin and core section.
 *
 * A plugin declares a table of tn_option, terminated by an entry with a NULL name. Each entry
 * names a field of the plugin's private state by offset. The core applies the defaults,
 * parses configured strings, checks ranges and choices, refuses unknown keys (naming the
 * closest known one) and prints help. No plugin parses its own options.
 *
 * Field types: TN_OPT_BOOL and TN_OPT_INT an int, TN_OPT_DOUBLE a double, TN_OPT_STRING a
 * char[TN_STR_MAX], TN_OPT_ENUM an int (the index of the choice), TN_OPT_DLIST a tn_dlist.
 * Ranges bound ints, doubles and each element of a list; lists also bound their length by
 * min_len and max_len. */
#ifndef TENTACLE_OPTIONS_H
#define TENTACLE_OPTIONS_H

#include <math.h>
#include <stddef.h>
#include <stdio.h>

#include "tentacle/context.h"
#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

#define TN_STR_MAX 256
#define TN_LIST_MAX 32

typedef enum tn_opt_type {
    TN_OPT_BOOL = 1,
    TN_OPT_INT,
    TN_OPT_DOUBLE,
    TN_OPT_STRING,
    TN_OPT_ENUM,
    TN_OPT_DLIST
} tn_opt_type;

/** A list of doubles, stored inline. */
typedef struct tn_dlist {
    int n;
    double v[TN_LIST_MAX];
} tn_dlist;

typedef struct tn_option {
    const char *name;            /* key in the configuration; NULL ends the table */
    const char *help;            /* one line */
    tn_opt_type type;
    size_t offset;               /* offset of the field in the state */
    const char *def;             /* the default, as it would be written in the file */
    double min, max;             /* range (ints, doubles, list elements); +-INFINITY if open */
    const char *const *choices;  /* TN_OPT_ENUM: NULL-terminated names */
    int min_len, max_len;        /* TN_OPT_DLIST: bounds on the number of elements */
    const char *unit;            /* optional, for help ("m", "Hz", ...) */
} tn_option;

/* Table-building helpers. F is the field, S the state type. */
#define TN_OPT_BOOL_(S, F, name, def, help) \
    { name, help, TN_OPT_BOOL, offsetof(S, F), def, 0, 1, NULL, 0, 0, NULL }
#define TN_OPT_INT_(S, F, name, def, lo, hi, help) \
    { name, help, TN_OPT_INT, offsetof(S, F), def, lo, hi, NULL, 0, 0, NULL }
#define TN_OPT_DOUBLE_(S, F, name, def, lo, hi, unit, help) \
    { name, help, TN_OPT_DOUBLE, offsetof(S, F), def, lo, hi, NULL, 0, 0, unit }
#define TN_OPT_STRING_(S, F, name, def, help) \
    { name, help, TN_OPT_STRING, offsetof(S, F), def, 0, 0, NULL, 0, 0, NULL }
#define TN_OPT_ENUM_(S, F, name, def, choices, help) \
    { name, help, TN_OPT_ENUM, offsetof(S, F), def, 0, 0, choices, 0, 0, NULL }
#define TN_OPT_DLIST_(S, F, name, def, lo, hi, minlen, maxlen, unit, help) \
    { name, help, TN_OPT_DLIST, offsetof(S, F), def, lo, hi, NULL, minlen, maxlen, unit }
#define TN_OPT_END { NULL, NULL, (tn_opt_type)0, 0, NULL, 0, 0, NULL, 0, 0, NULL }

/** The option of a table with this name, or NULL. */
TN_API const tn_option *tn_option_find(const tn_option *table, const char *name);

/** The name in the table closest to name (edit distance), or NULL if nothing is close. */
TN_API const char *tn_option_closest(const tn_option *table, const char *name);

/** Parses value into the option's field of state, checking type, range and choices. On
 * failure records "expected ..." in ctx (without the key; the caller adds where) and returns
 * TN_ERR_INVALID. */
TN_API int tn_option_parse(tn_context *ctx, const tn_option *opt, void *state, const char *value);

/** Sets the option named key of a table; refuses an unknown key naming the closest one. */
TN_API int tn_option_set(tn_context *ctx, const tn_option *table, void *state, const char *key,
                         const char *value);

/** Writes every default of a table into state. A default that does not parse is a bug in the
 * table, reported as TN_ERR_INVALID naming the option. */
TN_API int tn_options_defaults(tn_context *ctx, const tn_option *table, void *state);

/** Formats the option's current value in state as it would be written in a file, so that it
 * parses back to the same value (doubles with 17 significant digits when needed). */
TN_API int tn_option_format(const tn_option *opt, const void *state, char *buf, size_t size);

/** Formats a double in the fewest significant digits that read back to it exactly (the
 * shortest round-trip text: 0.1 stays "0.1", the double below it is "0.09999999999999999"). */
TN_API int tn_format_double(char *buf, size_t size, double v);

/** Reads text (blanks around it allowed) as a finite decimal double into *out: the one number
 * rule of the option engine and of `simulate NAME=VALUE`. Subnormal numbers such as 1e-310 are
 * finite and accepted; hexadecimal (0x10, 0x1p-1), which strtod reads, is not. Returns NULL, or
 * why the text is refused, worded to follow "is": "not a number", "not a decimal number"
 * (hexadecimal), "not finite" (nan, inf), "too large for a double (above about
 * 1.8e308)", "too small for a double (below about 4.9e-324, it would read as 0)". */
TN_API const char *tn_parse_double(const char *text, double *out);

/** The longest value that messages quote whole (tn_value_excerpt). */
#define TN_EXCERPT_CHARS 60

/** A value as messages quote it: the value itself when it has at most TN_EXCERPT_CHARS bytes,
 * else its first TN_EXCERPT_CHARS bytes (not cutting a UTF-8 character), "..." and its length,
 * as in "xxxx... (100000 characters)". size should be at least 100. Returns buf. */
TN_API const char *tn_value_excerpt(const char *value, char *buf, size_t size);

/** Describes the option's type and range in words: "a number in [0, 1]", "one of tanh, relu". */
TN_API void tn_option_expected(const tn_option *opt, char *buf, size_t size);

/** The number of entries in a table. */
TN_API int tn_options_count(const tn_option *table);

/** Prints a table's options (name, type, default, range, help) as aligned text. */
TN_API void tn_options_print_help(FILE *out, const tn_option *table);

#ifdef __cplusplus
}
#endif
#endif
