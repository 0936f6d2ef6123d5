/* tentacle: work-precision diagrams (error against cost, log-log, one line per method through
 * its tolerance ladder), as `tentacle bench integrators --plot DIR` draws them. */
#ifndef TENTACLE_PLOT_WP_H
#define TENTACLE_PLOT_WP_H

#include "tentacle/context.h"
#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** A work-precision figure: npanels panels (titles panel_title) of nseries lines (labels
 * label) of ntol points each; the point t of series s in panel p is
 * (cost[(p * nseries + s) * ntol + t], err[same]), and points that are not positive and finite
 * are left out. The legend goes into the last panel. Writes path.png and path.svg (PLplot's
 * cairo devices, each through a temporary file). TN_ERR_UNSUPPORTED without PLplot. */
TN_API int tn_plot_wp(tn_context *ctx, const char *path, const char *title, const char *xlabel,
                      const char *ylabel, int npanels, const char *const *panel_title,
                      int nseries, const char *const *label, int ntol, const double *cost,
                      const double *err);

#ifdef __cplusplus
}
#endif
#endif
