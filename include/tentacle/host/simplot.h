/* tentacle: one simulation, seen. The paper's figure 1 (the waveform over two periods), its
 * figure 2 (the model's time series over the run, with their means and averaging window, and
 * a zoom on the last periods), the body's shape at 8 phases of the last period, and an
 * animated GIF of the motion. Drawn with PLplot (PNG and SVG) and giflib. */
#ifndef TENTACLE_SIMPLOT_H
#define TENTACLE_SIMPLOT_H

#include "tentacle/host/sim.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The animation's settings. from/to: the span [s] (both NaN: the last period); frames >= 1
 * evenly spaced over [from, to) so that a period loops without a repeated frame. */
typedef struct tn_anim_opts {
    int frames;        /* default 48 */
    double fps;        /* frames per second, default 24 */
    int width, height; /* pixels, default 480 x 400 */
    double from, to;   /* default NaN, NaN: the last period */
} tn_anim_opts;

/** The defaults above. */
TN_API tn_anim_opts tn_anim_defaults(void);

/** Checks the animation's settings alone: frames >= 1, 0 < fps <= 100, 32 <= width, height <=
 * 4096, from < to when given. 0, or TN_ERR_INVALID with the value named. */
TN_API int tn_anim_check(tn_context *ctx, const tn_anim_opts *a);

/** Simulates the design and draws into the folder dir (created when missing; NULL: no
 * figures, the animation only): prefix +
 * "fig1", "fig2" and, when the model has a shape op, "shapes" (.png and .svg); and, when gif
 * is not NULL, the animation there (needs the shape op). The result is in res. Bad input
 * (an unwritable dir or gif path, an animation span outside the run, a model without a shape
 * op asked for an animation) fails with TN_ERR_INVALID before any file is written; a failed
 * simulation with its status; a failed drawing with TN_ERR. quiet = 0 prints a line per
 * file. Files are written through temporary files and renamed. */
TN_API int tn_plot_sim(tn_context *ctx, const tn_runtime *rt, tn_sim *sim, const double *design,
                       const char *dir, const char *prefix, const char *gif,
                       const tn_anim_opts *anim, int quiet, tn_sim_result *res);

/** Draws figures 1 and 2 and the shapes of a study's best design for each objective
 * (summary.json's best[] in the output folder dir) into dir/figures/ as
 * best_OBJECTIVE_fig1.png, ..., simulating each with the runtime rt (the study's configuration). */
TN_API int tn_plot_best(tn_context *ctx, const tn_runtime *rt, const char *dir);

/** Writes an animated GIF (looping forever) of n frames of w x h pixels, 8-bit indices into
 * the palette (ncolours RGB triples, at most 256), delay_cs hundredths of a second each.
 * With giflib, through path.tmp.PID renamed to path. 0, or TN_ERR with the reason. */
TN_API int tn_gif_write(tn_context *ctx, const char *path, int w, int h, int n,
                        const unsigned char *const *frames, const unsigned char *palette,
                        int ncolours, int delay_cs);

#ifdef __cplusplus
}
#endif
#endif
