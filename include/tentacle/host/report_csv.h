/* tentacle: the CSV reader of a study's output folder (samples.csv, pareto.csv, history.csv,
 * ...), which the report, the figures and the bench share: a file with a header line, every
 * cell kept as text. */
#ifndef TENTACLE_REPORT_CSV_H
#define TENTACLE_REPORT_CSV_H

#include "tentacle/context.h"
#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A CSV file as read: the header's names and every cell as text, row-major. */
typedef struct tn_csv {
    int ncols;
    int nrows;      /* data rows, without the header */
    char **names;   /* ncols names from the header */
    char **cells;   /* nrows x ncols cells, unquoted */
} tn_csv;

/** Reads a CSV file with a header line (RFC 4180 quoting: "a,b" and "" for a quote; CRLF or
 * LF; blank lines skipped). Refuses a missing file (TN_ERR_IO) and a row whose number of
 * fields differs from the header's or an unterminated quote (TN_ERR_INVALID), naming the file
 * and line. *t is zeroed on failure. */
TN_API int tn_csv_read(tn_context *ctx, const char *path, tn_csv *t);

/** Frees what tn_csv_read made and zeroes *t. NULL is allowed. */
TN_API void tn_csv_free(tn_csv *t);

/** The index of the named column, or -1. */
TN_API int tn_csv_col(const tn_csv *t, const char *name);

/** The cell at row, col as text ("" when out of range). */
TN_API const char *tn_csv_cell(const tn_csv *t, int row, int col);

/** The cell at row, col as a number: NAN when out of range, empty or not a number. */
TN_API double tn_csv_num(const tn_csv *t, int row, int col);

#ifdef __cplusplus
}
#endif
#endif
