/* tentacle: the report and the figures of a study's output folder: the paper's tables 3 and 4
 * and the iteration history as text or Markdown, and figures 4 to 7 drawn with PLplot. The CSV
 * reader they share is report_csv.h, included here. */
#ifndef TENTACLE_REPORT_H
#define TENTACLE_REPORT_H

#include <stdio.h>

#include "tentacle/context.h"
#include "tentacle/export.h"
#include "tentacle/host/report_csv.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Options of tn_report_folder. */
typedef enum tn_report_flags {
    TN_REPORT_TEXT = 0,      /* aligned plain text (the default) */
    TN_REPORT_MARKDOWN = 1,  /* Markdown tables, for docs/results.md */
    TN_REPORT_PAPER = 2      /* add a column with the paper's values (tables 3 and 4) */
} tn_report_flags;

/** Builds the report of an output folder into a malloc'd string: table 3 (one row per
 * objective, its best simulated design: every design variable and every output), table 4 (min,
 * max and mean of every output on the simulated front), with the names and units summary.json
 * declares; the iteration history (history.csv), the number of samples and failures and the
 * stop reason. flags: TN_REPORT_* or'ed; TN_REPORT_PAPER adds the paper's values only when the
 * objectives are the paper's model's. Refuses a missing file (TN_ERR_IO) or malformed
 * content (TN_ERR_INVALID), naming the file. */
TN_API int tn_report_build(tn_context *ctx, const char *dir, int flags, char **text);

/** Prints the report of tn_report_build to out; nothing is printed unless every file of the
 * folder it needs was read and checked. */
TN_API int tn_report_folder_ex(tn_context *ctx, const char *dir, int flags, FILE *out);

/** tn_report_folder_ex with the default flags (plain text, no paper values). */
TN_API int tn_report_folder(tn_context *ctx, const char *dir, FILE *out);

/** Draws figures 4 to 7 of an output folder into DIR/figures/ (created if missing), each as
 * figN.png and figN.svg, each written under a temporary name and renamed: fig4 the training
 * and validation losses and |delta HV| per iteration with the tolerance of study.ini; fig5 the
 * final front (two objectives: one scatter; more: a matrix of pairwise scatters) coloured by
 * [plot] colour of study.ini (default the first reported-only output, or none), simulated
 * points marked; fig6 each design variable against each objective along the front; fig7 the
 * surrogate's sweeps around each objective's optimum (sweeps.csv). Labels come from the names
 * and units of summary.json. Reads summary.json, history.csv, pareto.csv and sweeps.csv
 * (TN_ERR_IO when missing, TN_ERR_INVALID when malformed or when [plot] colour names a column
 * pareto.csv lacks). Thread-safe (PLplot's state is guarded by a
 * lock). Returns TN_ERR_UNSUPPORTED when libtentacle was built without PLplot. */
TN_API int tn_plot_folder(tn_context *ctx, const char *dir);

#ifdef __cplusplus
}
#endif
#endif
