/* Work-precision diagrams drawn with PLplot's cairo devices (PNG and SVG), for `tentacle bench
 * integrators --plot DIR`: log10 of the error against log10 of the cost, one line with marks
 * per method, one panel per design plus the median over designs. */
#include <math.h>

#include <tentacle/host/plot_wp.h>
#include <tentacle/status.h>

#include "plot_panels.h"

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
    const char *xlabel, *ylabel;
    int npanels, nseries, ntol;
    const char *const *panel_title, *const *label;
    const double *cost, *err;
    double x0, x1, y0, y1; /* the decades of every panel */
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

static void draw_panel(const void *user, int p) {
    const wp *w = user;
    static const double vp[4] = { 0.17, 0.95, 0.2, 0.88 };
    tn_plot_frame(vp, w->x0, w->x1, w->y0, w->y1, 1, w->xlabel, w->ylabel, w->panel_title[p]);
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

/* One column, in smaller type beyond 12 entries, so that every method fits the subpage. */
static void draw_legend(const void *user) {
    const wp *w = user;
    int n = w->nseries < 32 ? w->nseries : 32;
    plwidth(1.0);
    tn_plot_legend(n, w->label, WP_COLOURS, 1, glyphs, n > 12 ? 0.6 : 1.0,
                   n > 12 ? 0.6 * 12.0 / n > 0.3 ? 0.6 * 12.0 / n : 0.3 : 0.6);
}

int tn_plot_wp(tn_context *ctx, const char *path, const char *title, const char *xlabel,
               const char *ylabel, int npanels, const char *const *panel_title, int nseries,
               const char *const *label, int ntol, const double *cost, const double *err) {
    if (npanels < 1 || nseries < 1 || ntol < 1)
        return tn_error(ctx, TN_ERR_INVALID, "bench --plot: nothing to draw for '%s'", path);
    wp w = { xlabel, ylabel, npanels, nseries, ntol, panel_title, label, cost, err, 0, 0, 0, 0 };
    extent(&w, cost, &w.x0, &w.x1);
    extent(&w, err, &w.y0, &w.y1);
    tn_panel_figure fig = { title, npanels, 520, 420, WP_COLOURS, palette, 200, 0.75,
                            draw_panel, draw_legend, &w };
    return tn_plot_panel_figure(ctx, path, &fig);
}

#endif
