/* The CSV files of an output folder, read with libcsv (RFC 4180 quoting: quoted fields with
 * commas, doubled quotes and newlines, CRLF); this file adds what the messages need: a file
 * that is refused is parsed again a line at a time, so that a ragged row or an unterminated
 * quote is reported with the line its record starts on. Unquoted fields keep their spaces
 * (libcsv would trim them); a UTF-8 byte-order mark and blank lines are skipped. */
#define _POSIX_C_SOURCE 200809L

#include <csv.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/fileguard.h>
#include <tentacle/host/report_csv.h>

typedef struct csv_fields {
    char **v;
    long n, cap;
} csv_fields;

static int fields_push(csv_fields *f, const char *s, size_t len) {
    if (f->n == f->cap) {
        long cap = f->cap ? 2 * f->cap : 64;
        char **v = realloc(f->v, (size_t)cap * sizeof *v);
        if (!v) return -1;
        f->v = v;
        f->cap = cap;
    }
    char *c = malloc(len + 1);
    if (!c) return -1;
    if (len) memcpy(c, s, len);
    c[len] = 0;
    f->v[f->n++] = c;
    return 0;
}

static void fields_free(csv_fields *f) {
    if (f->v)
        for (long i = 0; i < f->n; i++) free(f->v[i]);
    free(f->v);
    memset(f, 0, sizeof *f);
}

/* The table as libcsv's callbacks build it: the header's fields, then every cell. */
typedef struct reader {
    csv_fields names, cells;
    long row_fields;       /* fields of the record in progress */
    int ncols, nrows;      /* ncols < 0 until the header's end */
    int line, start;       /* the line being fed; the line the record in progress starts on */
    int ragged, ragged_line, ragged_n; /* a row of another length: its line and field count */
    int nomem;
    int bad_line;          /* where a quote stood inside an unquoted field (by_line), or 0 */
} reader;

static void on_field(void *s, size_t len, void *user) {
    reader *r = user;
    if (r->nomem || r->ragged) return;
    if (fields_push(r->ncols < 0 ? &r->names : &r->cells, s, len)) r->nomem = 1;
    r->row_fields++;
}

static void on_row(int term, void *user) {
    reader *r = user;
    (void)term;
    if (r->ncols < 0) r->ncols = (int)r->row_fields;
    else if (!r->ragged && r->row_fields != r->ncols) {
        r->ragged = 1;
        r->ragged_line = r->start;
        r->ragged_n = (int)r->row_fields;
    } else if (!r->ragged) r->nrows++;
    r->row_fields = 0;
    r->start = 0;
}

static int keep_spaces(unsigned char c) { (void)c; return 0; }

/* Parses s[pos..len) into r (zeroed but for ncols = -1), strictly: 0, TN_ERR_INVALID for an
 * unterminated quote or a stray one (r->bad_line), TN_ERR_NOMEM. The whole buffer at once; or, by_line, a line at a time (its newline
 * included), which tells each record's first line (r->start) for the messages. */
static int parse(const char *s, size_t len, size_t pos, reader *r, int by_line) {
    struct csv_parser p;
    if (csv_init(&p, CSV_STRICT | CSV_STRICT_FINI | CSV_APPEND_NULL) != 0) return TN_ERR_NOMEM;
    csv_set_space_func(&p, keep_spaces);
    r->line = 1;
    while (pos < len && !r->nomem && !r->ragged) {
        size_t n = len - pos;
        if (by_line) {
            const char *nl = memchr(s + pos, '\n', n);
            if (nl) n = (size_t)(nl - (s + pos)) + 1;
            int blank = n == 1 || (n == 2 && s[pos] == '\r');
            if (!r->start && !blank) r->start = r->line;
        }
        if (csv_parse(&p, s + pos, n, on_field, on_row, r) != n) {
            int bad = csv_error(&p) == CSV_EPARSE;
            csv_free(&p);
            if (!bad) return TN_ERR_NOMEM;
            r->bad_line = r->line;
            return TN_ERR_INVALID;
        }
        pos += n;
        r->line++;
    }
    int rc = 0;
    if (!r->nomem && !r->ragged && csv_fini(&p, on_field, on_row, r) != 0)
        rc = csv_error(&p) == CSV_EPARSE ? TN_ERR_INVALID : TN_ERR_NOMEM;
    csv_free(&p);
    return r->nomem ? TN_ERR_NOMEM : rc;
}

int tn_csv_read(tn_context *ctx, const char *path, tn_csv *t) {
    memset(t, 0, sizeof *t);
    size_t len = 0;
    int frc;
    char *s = tn_file_read(ctx, path, TN_MAX_TABLE_BYTES, &len, &frc);
    if (!s) return frc;
    size_t pos = 0;
    if (len >= 3 && (unsigned char)s[0] == 0xEF && (unsigned char)s[1] == 0xBB &&
        (unsigned char)s[2] == 0xBF)
        pos = 3;
    reader r = { .ncols = -1 };
    int rc = parse(s, len, pos, &r, 0);
    if (rc == TN_ERR_INVALID || (!rc && r.ragged)) {
        /* again a line at a time, for the line the message names */
        fields_free(&r.names);
        fields_free(&r.cells);
        r = (reader){ .ncols = -1 };
        rc = parse(s, len, pos, &r, 1);
    }
    if (rc == TN_ERR_INVALID && r.bad_line)
        rc = tn_error(ctx, rc, "'%s' line %d: a quote inside an unquoted field, or text after a "
                      "closing quote", path, r.bad_line);
    else if (rc == TN_ERR_INVALID)
        rc = tn_error(ctx, rc, "'%s' line %d: unterminated quote", path, r.start ? r.start : r.line);
    else if (rc)
        rc = tn_error(ctx, TN_ERR_NOMEM, "reading '%s': out of memory", path);
    else if (r.ragged)
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s' line %d: %d fields, the header has %d", path,
                      r.ragged_line, r.ragged_n, r.ncols);
    else if (r.ncols < 0)
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s' is empty (no header line)", path);
    else {
        t->ncols = r.ncols;
        t->nrows = r.nrows;
        t->names = r.names.v;
        t->cells = r.cells.v;
        memset(&r.names, 0, sizeof r.names);
        memset(&r.cells, 0, sizeof r.cells);
    }
    fields_free(&r.names);
    fields_free(&r.cells);
    free(s);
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
