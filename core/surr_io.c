/* tentacle: tagged text values for the surrogate model files (surrogate.h). */
#include <stdio.h>
#include <string.h>

#include "tentacle/surrogate.h"

/* Reads the next word into buf; 0, or TN_ERR_IO saying what was expected. */
static int read_tag(FILE *f, tn_context *ctx, const char *tag)
{
    char word[128];
    if (fscanf(f, "%127s", word) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated: expected '%s' at the end of the file", tag);
    if (strcmp(word, tag) != 0)
        return tn_error(ctx, TN_ERR_IO, "expected '%s', found '%s'", tag, word);
    return 0;
}

int tn_surr_write_doubles(FILE *f, const char *tag, int n, const double *v)
{
    if (fprintf(f, "%s %d\n", tag, n) < 0)
        return TN_ERR_IO;
    for (int i = 0; i < n; i++) {
        if (fprintf(f, "%a%c", v[i], (i % 4 == 3 || i == n - 1) ? '\n' : ' ') < 0)
            return TN_ERR_IO;
    }
    return ferror(f) ? TN_ERR_IO : 0;
}

int tn_surr_read_doubles(FILE *f, tn_context *ctx, const char *tag, int n, double *v)
{
    int rc = read_tag(f, ctx, tag);
    if (rc)
        return rc;
    int m = -1;
    if (fscanf(f, "%d", &m) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated: no count after '%s'", tag);
    if (m != n)
        return tn_error(ctx, TN_ERR_IO, "'%s' has %d values, expected %d", tag, m, n);
    for (int i = 0; i < n; i++) {
        if (fscanf(f, "%lf", &v[i]) != 1)
            return tn_error(ctx, TN_ERR_IO, "truncated: '%s' has %d of its %d values", tag, i,
                            n);
    }
    return 0;
}

int tn_surr_read_int(FILE *f, tn_context *ctx, const char *tag, int *value)
{
    int rc = read_tag(f, ctx, tag);
    if (rc)
        return rc;
    if (fscanf(f, "%d", value) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated or not an integer: the value of '%s'", tag);
    return 0;
}

int tn_surr_read_word(FILE *f, tn_context *ctx, const char *tag, char *buf, size_t size)
{
    int rc = read_tag(f, ctx, tag);
    if (rc)
        return rc;
    char word[256];
    if (fscanf(f, "%255s", word) != 1)
        return tn_error(ctx, TN_ERR_IO, "truncated: no value after '%s'", tag);
    if (strlen(word) >= size)
        return tn_error(ctx, TN_ERR_IO, "the value of '%s' is too long: '%s'", tag, word);
    memcpy(buf, word, strlen(word) + 1);
    return 0;
}
