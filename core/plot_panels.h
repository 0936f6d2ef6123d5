/* A figure of panels (internal to the plot module): the bench's work-precision diagrams and
 * hypervolume curves. One subpage a panel, at most three a row, then a subpage of its own for
 * the legend and the title; the palette's colours from cmap0 2 on (0 the white background, 1
 * black, 15 the grid's grey). */
#ifndef TENTACLE_PLOT_PANELS_H
#define TENTACLE_PLOT_PANELS_H

#include <tentacle/context.h>

typedef struct tn_panel_figure {
    const char *title;
    int npanels;
    int width, height;                /* a subpage's pixels */
    int ncolours;                     /* the palette: cmap0 2 .. 1 + ncolours */
    const int (*palette)[3];
    int grid;                         /* the grid's grey level (cmap0 15) */
    double title_chr;                 /* the title's character height */
    void (*panel)(const void *user, int p); /* draws panel p on its subpage (tn_plot_frame) */
    void (*legend)(const void *user); /* draws the legend in the last subpage (tn_plot_legend) */
    const void *user;
} tn_panel_figure;

/** Draws fig into stem.png and stem.svg (tn_plot_files). */
int tn_plot_panel_figure(tn_context *ctx, const char *stem, const tn_panel_figure *fig);

/** Starts a panel on the next subpage: the viewport vp (x0, x1, y0, y1 of the subpage), the
 * window [x0, x1] x [y0, y1], a grey grid and black axes (log-scaled labels when loglog is
 * nonzero, the window then in decades), the axis labels and the panel's title. */
void tn_plot_frame(const double vp[4], double x0, double x1, double y0, double y1, int loglog,
                   const char *xlabel, const char *ylabel, const char *title);

/** The legend of n series (n <= 32) at the top left of the viewport, in black text of height
 * chr: series i's line in colour 2 + i % ncolours, solid, or with dashed nonzero in style
 * 1 + (i / ncolours) % 8; with glyphs, also its mark glyphs[i % ncolours] at scale mark. */
void tn_plot_legend(int n, const char *const *label, int ncolours, int dashed,
                    const char *const *glyphs, double mark, double chr);

#endif
