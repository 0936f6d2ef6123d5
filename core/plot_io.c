/* The PLplot lock and the commit of a figure's temporary file (plot_io.h). */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "plot_io.h"

static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;

void tn_plot_lock(void) { pthread_mutex_lock(&plot_lock); }

void tn_plot_unlock(void) { pthread_mutex_unlock(&plot_lock); }

int tn_plot_commit(tn_context *ctx, const char *dev, const char *tmp, const char *path) {
    struct stat st;
    if (stat(tmp, &st) != 0 || st.st_size == 0) {
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "plot: PLplot's %s device wrote nothing for '%s' (is "
                        "plplot-driver-cairo installed?)", dev, path);
    }
    if (rename(tmp, path) != 0) {
        int e = errno;
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "cannot write '%s': %s", path, strerror(e));
    }
    return 0;
}
