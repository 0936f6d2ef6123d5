/* tentacle: the report and the figures of a study's output folder: the paper's tables 3 and 4
 * and the iteration history as text or Markdown, and figures 4 to 7 drawn with PLplot; and the
 * small CSV reader they share. */
#ifndef TENTACLE_REPORT_H
#define TENTACLE_REPORT_H

#include <stdio.h>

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

/** Options of tn_report_folder. */
typedef enum tn_report_flags {
    TN_REPORT_TEXT = 0,      /* aligned plain text (the default) */
    TN_REPORT_MARKDOWN = 1,  /* Markdown tables, for docs/results.md */
    TN_REPORT_PAPER = 2      /* add a column with the paper's values (tables 3 and 4) */
} tn_report_flags;

/** Builds the report of an output folder into a malloc'd string: table 3 (the best simulated
 * design per objective), table 4 (min, max and mean of each objective on the final front, from
 * summary.json), the iteration history (history.csv), the number of samples and failures and
 * the stop reason. flags: TN_REPORT_* or'ed. Refuses a missing file (TN_ERR_IO) or malformed
 * content (TN_ERR_INVALID), naming the file. */
TN_API int tn_report_build(tn_context *ctx, const char *dir, int flags, char **text);

/** Prints the report of tn_report_build to out; nothing is printed unless every file of the
 * folder it needs was read and checked. */
TN_API int tn_report_folder_ex(tn_context *ctx, const char *dir, int flags, FILE *out);

/** tn_report_folder_ex with the default flags (plain text, no paper values). */
TN_API int tn_report_folder(tn_context *ctx, const char *dir, FILE *out);

/** The axis label of a design variable or output with its unit: "l [m]", "c [-]", "f [Hz]",
 * "A [deg]", "thrust [mN]", "velocity [cm/s]", "power [mW]"; other names as they are. */
TN_API const char *tn_report_label(const char *name);

/** Draws figures 4 to 7 of an output folder into DIR/figures/ (created if missing), each as
 * figN.png and figN.svg, each written under a temporary name and renamed: fig4 the training
 * and validation losses and |delta HV| per iteration with the tolerance of study.ini; fig5 the
 * final front, thrust against velocity coloured by power, simulated points marked; fig6 each
 * design variable against thrust and velocity along the front; fig7 the surrogate's sweeps
 * around each optimum (sweeps.csv). Reads history.csv, pareto.csv and sweeps.csv (TN_ERR_IO
 * when missing, TN_ERR_INVALID when malformed). Thread-safe (PLplot's state is guarded by a
 * lock). Returns TN_ERR_UNSUPPORTED when libtentacle was built without PLplot. */
TN_API int tn_plot_folder(tn_context *ctx, const char *dir);

#ifdef __cplusplus
}
#endif
#endif
