/* The PLplot lock, the commit of a figure's temporary file, and a figure drawn into its files
 * (plot_io.h). */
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

#ifdef TN_HAVE_PLPLOT

#include <plplot.h>

int tn_plot_file(tn_context *ctx, const char *dev, const char *path, int w, int h, int nx,
                 int ny, tn_plot_draw_fn draw, const void *user) {
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *probe = fopen(tmp, "wb"); /* PLplot exits the process when it cannot open its file */
    if (!probe) return tn_error(ctx, TN_ERR, "cannot write '%s': %s", tmp, strerror(errno));
    fclose(probe);
    tn_plot_lock();
    PLINT old = 0, strm = -1;
    plgstrm(&old);
    plmkstrm(&strm);
    if (strm < 0) {
        tn_plot_unlock();
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "plot: PLplot has no free stream for '%s'", path);
    }
    plsdev(dev);
    plsfnam(tmp);
    plscolbg(255, 255, 255);
    if (w) plspage(0, 0, w, h, 0, 0);
    plssub(nx, ny);
    plinit();
    draw(user);
    plend1();
    plsstrm(old);
    tn_plot_unlock();
    return tn_plot_commit(ctx, dev, tmp, path);
}

int tn_plot_files(tn_context *ctx, const char *stem, int w, int h, int nx, int ny,
                  tn_plot_draw_fn draw, const void *user) {
    static const char *const dev[2][2] = { { "pngcairo", "png" }, { "svgcairo", "svg" } };
    for (int j = 0; j < 2; j++) {
        char path[4200];
        snprintf(path, sizeof path, "%s.%s", stem, dev[j][1]);
        int rc = tn_plot_file(ctx, dev[j][0], path, w, h, nx, ny, draw, user);
        if (rc) return rc;
    }
    return 0;
}

#endif
