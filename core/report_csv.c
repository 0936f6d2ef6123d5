/* A small CSV reader for the files of an output folder (RFC 4180 quoting). */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/report.h>

typedef struct csv_fields {
    char **v;
    int n, cap;
} csv_fields;

static int fields_push(csv_fields *f, const char *s, size_t len) {
    if (f->n == f->cap) {
        int cap = f->cap ? 2 * f->cap : 64;
        char **v = realloc(f->v, (size_t)cap * sizeof *v);
        if (!v) return -1;
        f->v = v;
        f->cap = cap;
    }
    char *c = malloc(len + 1);
    if (!c) return -1;
    memcpy(c, s, len);
    c[len] = 0;
    f->v[f->n++] = c;
    return 0;
}

static void fields_free(csv_fields *f) {
    if (f->v)
        for (int i = 0; i < f->n; i++) free(f->v[i]);
    free(f->v);
    memset(f, 0, sizeof *f);
}

static char *read_whole(const char *path, size_t *len) {
    FILE *fp = fopen(path, "rb");
    if (!fp) return NULL;
    size_t cap = 4096, n = 0;
    char *buf = malloc(cap);
    while (buf) {
        if (n + 4096 + 1 > cap) {
            char *b = realloc(buf, cap * 2);
            if (!b) {
                free(buf);
                buf = NULL;
                break;
            }
            buf = b;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n - 1, fp);
        n += got;
        if (got == 0) break;
    }
    int err = ferror(fp);
    fclose(fp);
    if (!buf || err) {
        free(buf);
        return NULL;
    }
    buf[n] = 0;
    *len = n;
    return buf;
}

/* Parses one record starting at *pos into rec (cleared first); advances *pos and *line.
 * Returns 1 for a record, 0 at the end, -1 for an unterminated quote, -2 for no memory. */
static int next_record(const char *s, size_t len, size_t *pos, int *line, csv_fields *rec,
                       char **tmp, size_t *tmpcap) {
    for (int i = 0; i < rec->n; i++) free(rec->v[i]);
    rec->n = 0;
    while (*pos < len) {
        /* skip blank lines */
        if (s[*pos] == '\n') { (*line)++; (*pos)++; continue; }
        if (s[*pos] == '\r' && *pos + 1 < len && s[*pos + 1] == '\n') {
            (*line)++; *pos += 2; continue;
        }
        break;
    }
    if (*pos >= len) return 0;
    size_t i = *pos, n = 0;
    int quoted = 0, in_quote = 0;
    for (;;) {
        if (n + 2 > *tmpcap) {
            size_t cap = *tmpcap ? 2 * *tmpcap : 256;
            char *t = realloc(*tmp, cap);
            if (!t) return -2;
            *tmp = t;
            *tmpcap = cap;
        }
        if (i >= len) {
            if (in_quote) return -1;
            if (fields_push(rec, *tmp, n)) return -2;
            break;
        }
        char c = s[i];
        if (in_quote) {
            if (c == '"') {
                if (i + 1 < len && s[i + 1] == '"') { (*tmp)[n++] = '"'; i += 2; }
                else { in_quote = 0; i++; }
            } else {
                if (c == '\n') (*line)++;
                (*tmp)[n++] = c;
                i++;
            }
            continue;
        }
        if (c == '"' && (n == 0 && !quoted)) {
            in_quote = quoted = 1;
            i++;
        } else if (c == ',') {
            if (fields_push(rec, *tmp, n)) return -2;
            n = 0;
            quoted = 0;
            i++;
        } else if (c == '\n' || (c == '\r' && i + 1 < len && s[i + 1] == '\n')) {
            if (fields_push(rec, *tmp, n)) return -2;
            i += c == '\r' ? 2 : 1;
            (*line)++;
            break;
        } else {
            (*tmp)[n++] = c;
            i++;
        }
    }
    *pos = i;
    return 1;
}

int tn_csv_read(tn_context *ctx, const char *path, tn_csv *t) {
    memset(t, 0, sizeof *t);
    size_t len = 0;
    char *s = read_whole(path, &len);
    if (!s) return tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", path, strerror(errno));
    csv_fields rec = { 0 }, cells = { 0 };
    char *tmp = NULL;
    size_t tmpcap = 0, pos = 0;
    int line = 1, rc = 0, start = 1;
    if (len >= 3 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
        pos = 3;
    int r = next_record(s, len, &pos, &line, &rec, &tmp, &tmpcap);
    if (r == 0) {
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s' is empty (no header line)", path);
        goto done;
    }
    if (r < 0) goto bad;
    t->ncols = rec.n;
    t->names = rec.v;
    rec.v = NULL;
    rec.n = rec.cap = 0;
    for (;;) {
        start = line;
        r = next_record(s, len, &pos, &line, &rec, &tmp, &tmpcap);
        if (r == 0) break;
        if (r < 0) goto bad;
        if (rec.n != t->ncols) {
            rc = tn_error(ctx, TN_ERR_INVALID, "'%s' line %d: %d fields, the header has %d",
                          path, start, rec.n, t->ncols);
            goto done;
        }
        for (int k = 0; k < rec.n; k++) {
            if (fields_push(&cells, rec.v[k], strlen(rec.v[k]))) {
                rc = tn_error(ctx, TN_ERR_NOMEM, "reading '%s': out of memory", path);
                goto done;
            }
        }
        t->nrows++;
    }
    t->cells = cells.v;
    cells.v = NULL;
    cells.n = cells.cap = 0;
    goto done;
bad:
    rc = r == -1 ? tn_error(ctx, TN_ERR_INVALID, "'%s' line %d: unterminated quote", path, start)
                 : tn_error(ctx, TN_ERR_NOMEM, "reading '%s': out of memory", path);
done:
    fields_free(&rec);
    fields_free(&cells);
    free(tmp);
    free(s);
    if (rc) tn_csv_free(t);
    return rc;
}

void tn_csv_free(tn_csv *t) {
    if (!t) return;
    if (t->names)
        for (int i = 0; i < t->ncols; i++) free(t->names[i]);
    if (t->cells)
        for (long i = 0; i < (long)t->nrows * t->ncols; i++) free(t->cells[i]);
    free(t->names);
    free(t->cells);
    memset(t, 0, sizeof *t);
}

int tn_csv_col(const tn_csv *t, const char *name) {
    for (int i = 0; i < t->ncols; i++)
        if (strcmp(t->names[i], name) == 0) return i;
    return -1;
}

const char *tn_csv_cell(const tn_csv *t, int row, int col) {
    if (row < 0 || row >= t->nrows || col < 0 || col >= t->ncols || !t->cells) return "";
    return t->cells[(long)row * t->ncols + col];
}

double tn_csv_num(const tn_csv *t, int row, int col) {
    const char *c = tn_csv_cell(t, row, col);
    while (*c == ' ' || *c == '\t') c++;
    if (!*c) return NAN;
    char *end;
    double v = strtod(c, &end);
    while (*end == ' ' || *end == '\t') end++;
    return *end ? NAN : v;
}
