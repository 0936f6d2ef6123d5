/* What every PLplot figure of the host shares (internal): the one lock that serialises PLplot,
 * whose state is global, the commit of a figure's temporary file, and the drawing of a figure
 * into its PNG and SVG files. */
#ifndef TENTACLE_PLOT_IO_H
#define TENTACLE_PLOT_IO_H

#include <tentacle/context.h>

/** Takes and releases the lock every PLplot call of the process runs under. */
void tn_plot_lock(void);
void tn_plot_unlock(void);

/** Renames the figure PLplot's device dev wrote into tmp to path; refuses (and removes tmp)
 * when the device wrote nothing or the rename fails, with a message naming the file. */
int tn_plot_commit(tn_context *ctx, const char *dev, const char *tmp, const char *path);

/** Draws a figure: called after plinit on the figure's own stream, it sets its colours and
 * character size and draws. */
typedef void (*tn_plot_draw_fn)(const void *user);

/** Draws one figure into path on PLplot's device dev (pngcairo, svgcairo, ...), through a
 * temporary file beside it that tn_plot_commit renames: under the lock, on a stream of its
 * own, with a white background, a page of w x h pixels (the device's default when w is 0) in
 * nx x ny subpages, then draw(user). Refuses with a message naming the file (TN_ERR). */
int tn_plot_file(tn_context *ctx, const char *dev, const char *path, int w, int h, int nx,
                 int ny, tn_plot_draw_fn draw, const void *user);

/** tn_plot_file on the PNG and the SVG cairo devices, into stem.png then stem.svg. */
int tn_plot_files(tn_context *ctx, const char *stem, int w, int h, int nx, int ny,
                  tn_plot_draw_fn draw, const void *user);

#endif
