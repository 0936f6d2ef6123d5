/* Work-precision diagrams drawn with PLplot's cairo devices (PNG and SVG), for `tentacle bench
 * integrators --plot DIR`: log10 of the error against log10 of the cost, one line with marks
 * per method, one panel per design plus the median over designs. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/plot_wp.h>
#include <tentacle/status.h>

#include "plot_io.h"

#ifndef TN_HAVE_PLPLOT

int tn_plot_wp(tn_context *ctx, const char *path, const char *title, const char *xlabel,
               const char *ylabel, int npanels, const char *const *panel_title, int nseries,
               const char *const *label, int ntol, const double *cost, const double *err) {
    (void)path; (void)title; (void)xlabel; (void)ylabel; (void)npanels; (void)panel_title;
    (void)nseries; (void)label; (void)ntol; (void)cost; (void)err;
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "bench --plot: this libtentacle was built without "
                    "PLplot (install libplplot-dev and plplot-driver-cairo, and rebuild)");
}

#else

#include <plplot.h>

#define WP_COLOURS 12
/* Colours of cmap0 from 2 on (0 white background, 1 black); Okabe-Ito first. */
static const int palette[WP_COLOURS][3] = {
    { 0, 114, 178 }, { 230, 159, 0 }, { 0, 158, 115 }, { 213, 94, 0 }, { 204, 121, 167 },
    { 86, 180, 233 }, { 120, 120, 120 }, { 0, 0, 0 }, { 150, 40, 40 }, { 40, 40, 150 },
    { 100, 150, 30 }, { 160, 100, 200 } };
static const char *const glyphs[] = { "●", "■", "▲", "◆", "▼", "○", "□", "△", "◇", "▽", "★", "✕" };

typedef struct wp {
    const char *title, *xlabel, *ylabel;
    int npanels, nseries, ntol;
    const char *const *panel_title, *const *label;
    const double *cost, *err;
} wp;

static double lg(double v) { return v > 0 && isfinite(v) ? log10(v) : NAN; }

/* The decades holding every point of panel p (all panels when p < 0), at least one wide. */
static void extent(const wp *w, const double *v, double *lo, double *hi) {
    double a = INFINITY, b = -INFINITY;
    size_t n = (size_t)w->npanels * (size_t)w->nseries * (size_t)w->ntol;
    for (size_t i = 0; i < n; i++) {
        double l = lg(v[i]);
        if (!isfinite(l)) continue;
        if (l < a) a = l;
        if (l > b) b = l;
    }
    if (!(a <= b)) a = b = 0;
    *lo = floor(a + 1e-9);
    *hi = ceil(b - 1e-9);
    if (*hi <= *lo) *hi = *lo + 1;
}

static void draw_panel(const wp *w, int p, double x0, double x1, double y0, double y1) {
    pladv(0);
    plvpor(0.17, 0.95, 0.2, 0.88);
    plwind(x0, x1, y0, y1);
    plcol0(15);
    plwidth(1.0);
    plbox("gl", 0, 0, "gl", 0, 0);
    plcol0(1);
    plwidth(1.5);
    plbox("bcnstl", 0, 0, "bcnstlv", 0, 0);
    pllab(w->xlabel, w->ylabel, w->panel_title[p]);
    double px[64], py[64];
    for (int s = 0; s < w->nseries; s++) {
        const double *c = w->cost + ((size_t)p * w->nseries + s) * w->ntol;
        const double *e = w->err + ((size_t)p * w->nseries + s) * w->ntol;
        int m = 0;
        for (int t = 0; t < w->ntol && m < 64; t++) {
            double xx = lg(c[t]), yy = lg(e[t]);
            if (!isfinite(xx) || !isfinite(yy)) continue;
            px[m] = xx;
            py[m++] = yy;
        }
        plcol0(2 + s % WP_COLOURS);
        plwidth(2.0);
        pllsty(1 + (s / WP_COLOURS) % 8);
        if (m > 1) plline(m, px, py);
        pllsty(1);
        for (int i = 0; i < m; i++) plstring(1, &px[i], &py[i], glyphs[s % WP_COLOURS]);
    }
}

static void draw_legend(const wp *w) {
    int n = w->nseries < 32 ? w->nseries : 32;
    PLINT opt[32], tcol[32], lcol[32], lsty[32], scol[32], snum[32];
    PLFLT lw[32], ssc[32];
    const char *sym[32], *text[32];
    for (int i = 0; i < n; i++) {
        opt[i] = PL_LEGEND_LINE | PL_LEGEND_SYMBOL;
        tcol[i] = 1;
        lcol[i] = scol[i] = 2 + i % WP_COLOURS;
        lsty[i] = 1 + (i / WP_COLOURS) % 8;
        lw[i] = 2.0;
        ssc[i] = n > 12 ? 0.6 : 1.0;
        snum[i] = 1;
        sym[i] = glyphs[i % WP_COLOURS];
        text[i] = w->label[i];
    }
    PLFLT lwid, lht;
    /* one column, in smaller type beyond 12 entries, so that every method fits the subpage */
    PLINT ncol = 1, nrow = n;
    plcol0(1);
    plwidth(1.0);
    plschr(0, n > 12 ? 0.6 * 12.0 / n > 0.3 ? 0.6 * 12.0 / n : 0.3 : 0.6);
    pllegend(&lwid, &lht, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_VIEWPORT, 0.0, 0.12, 0.1 / ncol, 0,
             1, 1, nrow, ncol, n, opt, 0.6, 0.8, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol,
             lsty, lw, scol, ssc, snum, sym);
    plschr(0, 1.0);
}

static int draw_dev(tn_context *ctx, const wp *w, const char *dev, const char *path) {
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    FILE *probe = fopen(tmp, "wb"); /* PLplot exits the process when it cannot open its file */
    if (!probe) return tn_error(ctx, TN_ERR_IO, "cannot write '%s': %s", tmp, strerror(errno));
    fclose(probe);
    int nx = w->npanels < 3 ? w->npanels + 1 : 3, ny = (w->npanels + 1 + nx - 1) / nx;
    PLINT old = 0, strm = -1;
    tn_plot_lock();
    plgstrm(&old);
    plmkstrm(&strm);
    if (strm < 0) {
        tn_plot_unlock();
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "bench --plot: PLplot has no free stream for '%s'", path);
    }
    plsdev(dev);
    plsfnam(tmp);
    plscolbg(255, 255, 255);
    plspage(0, 0, 520 * nx, 420 * ny, 0, 0);
    plssub(nx, ny);
    plinit();
    plscol0(0, 255, 255, 255);
    plscol0(1, 0, 0, 0);
    for (int i = 0; i < WP_COLOURS; i++) plscol0(2 + i, palette[i][0], palette[i][1], palette[i][2]);
    plscol0(15, 200, 200, 200);
    plfont(1);
    plschr(0, 0.9);
    double x0, x1, y0, y1;
    extent(w, w->cost, &x0, &x1);
    extent(w, w->err, &y0, &y1);
    for (int p = 0; p < w->npanels; p++) draw_panel(w, p, x0, x1, y0, y1);
    pladv(0); /* the legend and the title get a subpage of their own */
    plvpor(0.05, 0.95, 0.1, 0.85);
    plwind(0, 1, 0, 1);
    draw_legend(w);
    plcol0(1);
    plschr(0, 0.75);
    plmtex("t", 0.0, 0.02, 0.0, w->title);
    plend1();
    plsstrm(old);
    tn_plot_unlock();
    return tn_plot_commit(ctx, dev, tmp, path);
}

int tn_plot_wp(tn_context *ctx, const char *path, const char *title, const char *xlabel,
               const char *ylabel, int npanels, const char *const *panel_title, int nseries,
               const char *const *label, int ntol, const double *cost, const double *err) {
    if (npanels < 1 || nseries < 1 || ntol < 1)
        return tn_error(ctx, TN_ERR_INVALID, "bench --plot: nothing to draw for '%s'", path);
    wp w = { title, xlabel, ylabel, npanels, nseries, ntol, panel_title, label, cost, err };
    static const char *const dev[2][2] = { { "pngcairo", "png" }, { "svgcairo", "svg" } };
    for (int j = 0; j < 2; j++) {
        char out[4200];
        snprintf(out, sizeof out, "%s.%s", path, dev[j][1]);
        int rc = draw_dev(ctx, &w, dev[j][0], out);
        if (rc) return rc;
    }
    return 0;
}

#endif
