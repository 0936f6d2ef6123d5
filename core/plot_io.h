/* What every PLplot figure of the host shares (internal): the one lock that serialises PLplot,
 * whose state is global, and the commit of a figure's temporary file. */
#ifndef TENTACLE_PLOT_IO_H
#define TENTACLE_PLOT_IO_H

#include <tentacle/context.h>

/** Takes and releases the lock every PLplot call of the process runs under. */
void tn_plot_lock(void);
void tn_plot_unlock(void);

/** Renames the figure PLplot's device dev wrote into tmp to path; refuses (and removes tmp)
 * when the device wrote nothing or the rename fails, with a message naming the file. */
int tn_plot_commit(tn_context *ctx, const char *dev, const char *tmp, const char *path);

#endif
