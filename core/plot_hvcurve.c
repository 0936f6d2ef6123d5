/* Hypervolume curves drawn with PLplot's cairo devices (PNG and SVG), for `tentacle bench
 * studies --plot DIR`: hv_fraction against simulations, one panel per problem, one line per
 * study coloured by its strategy. */
#include <math.h>
#include <stdlib.h>

#include <tentacle/host/plot_hvcurve.h>
#include <tentacle/status.h>

#include "plot_panels.h"

#ifndef TN_HAVE_PLPLOT

int tn_plot_hv_curves(tn_context *ctx, const char *path, const char *title, int npanels,
                      const char *const *panel_title, int nseries, const char *const *label,
                      int ncurves, const int *panel, const int *series, const int *len,
                      const long *sims, const double *frac) {
    (void)path; (void)title; (void)npanels; (void)panel_title; (void)nseries; (void)label;
    (void)ncurves; (void)panel; (void)series; (void)len; (void)sims; (void)frac;
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "bench --plot: this libtentacle was built without "
                    "PLplot (install libplplot-dev and plplot-driver-cairo, and rebuild)");
}

#else

#include <plplot.h>

#define HC_COLOURS 8
static const int palette[HC_COLOURS][3] = { { 0, 114, 178 }, { 230, 159, 0 }, { 0, 158, 115 },
                                            { 213, 94, 0 }, { 204, 121, 167 }, { 86, 180, 233 },
                                            { 120, 120, 120 }, { 0, 0, 0 } };

typedef struct hc {
    int nseries, ncurves;
    const char *const *panel_title, *const *label;
    const int *panel, *series, *len;
    const long *sims;
    const double *frac;
} hc;

static void draw_panel(const void *user, int p) {
    const hc *h = user;
    double x1 = 1, y0 = 1;
    for (int c = 0, off = 0; c < h->ncurves; off += h->len[c], c++) {
        if (h->panel[c] != p) continue;
        for (int k = 0; k < h->len[c]; k++) {
            if ((double)h->sims[off + k] > x1) x1 = (double)h->sims[off + k];
            if (isfinite(h->frac[off + k]) && h->frac[off + k] < y0) y0 = h->frac[off + k];
        }
    }
    y0 = floor(y0 * 10) / 10;
    if (y0 < 0) y0 = 0;
    if (y0 > 0.9) y0 = 0.9;
    static const double vp[4] = { 0.19, 0.95, 0.15, 0.88 };
    tn_plot_frame(vp, 0, x1 * 1.02, y0, 1.02, 0, "simulations", "hv fraction", h->panel_title[p]);
    double gx[2] = { 0, x1 * 1.02 }, g1[2] = { 1, 1 }, g99[2] = { 0.99, 0.99 };
    plcol0(1);
    pllsty(2);
    plline(2, gx, g1);
    plcol0(8);
    pllsty(3);
    plline(2, gx, g99);
    pllsty(1);
    for (int c = 0, off = 0; c < h->ncurves; off += h->len[c], c++) {
        if (h->panel[c] != p || h->len[c] < 1) continue;
        double *px = malloc((size_t)h->len[c] * sizeof *px), *py = malloc((size_t)h->len[c] * sizeof *py);
        if (!px || !py) {
            free(px);
            free(py);
            continue;
        }
        int m = 0;
        for (int k = 0; k < h->len[c]; k++)
            if (isfinite(h->frac[off + k])) {
                px[m] = (double)h->sims[off + k];
                py[m++] = h->frac[off + k];
            }
        plcol0(2 + h->series[c] % HC_COLOURS);
        plwidth(1.5);
        if (m > 1) plline(m, px, py);
        plpoin(m, px, py, 17);
        free(px);
        free(py);
    }
}

static void draw_legend(const void *user) {
    const hc *h = user;
    tn_plot_legend(h->nseries < 16 ? h->nseries : 16, h->label, HC_COLOURS, 0, NULL, 0, 0.8);
}

int tn_plot_hv_curves(tn_context *ctx, const char *path, const char *title, int npanels,
                      const char *const *panel_title, int nseries, const char *const *label,
                      int ncurves, const int *panel, const int *series, const int *len,
                      const long *sims, const double *frac) {
    if (npanels < 1 || nseries < 1 || ncurves < 1)
        return tn_error(ctx, TN_ERR_INVALID, "bench --plot: nothing to draw for '%s'", path);
    hc h = { nseries, ncurves, panel_title, label, panel, series, len, sims, frac };
    tn_panel_figure fig = { title, npanels, 480, 380, HC_COLOURS, palette, 210, 0.7,
                            draw_panel, draw_legend, &h };
    return tn_plot_panel_figure(ctx, path, &fig);
}

#endif
