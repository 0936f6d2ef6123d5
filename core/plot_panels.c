/* A figure of panels (plot_panels.h): the subpages' layout, a panel's frame and the legend
 * that the bench's work-precision diagrams and hypervolume curves share. */
#include "plot_panels.h"

#ifdef TN_HAVE_PLPLOT

#include <plplot.h>

#include "plot_io.h"

/* The figure on its stream: colours, the panels, then the legend and the title. */
static void draw(const void *user) {
    const tn_panel_figure *f = user;
    plscol0(0, 255, 255, 255);
    plscol0(1, 0, 0, 0);
    for (int i = 0; i < f->ncolours; i++) plscol0(2 + i, f->palette[i][0], f->palette[i][1], f->palette[i][2]);
    plscol0(15, f->grid, f->grid, f->grid);
    plfont(1);
    plschr(0, 0.9);
    for (int p = 0; p < f->npanels; p++) f->panel(f->user, p);
    pladv(0); /* the legend and the title get a subpage of their own */
    plvpor(0.05, 0.95, 0.1, 0.85);
    plwind(0, 1, 0, 1);
    f->legend(f->user);
    plcol0(1);
    plschr(0, f->title_chr);
    plmtex("t", 0.0, 0.02, 0.0, f->title);
}

int tn_plot_panel_figure(tn_context *ctx, const char *stem, const tn_panel_figure *fig) {
    int nx = fig->npanels < 2 ? fig->npanels + 1 : 3, ny = (fig->npanels + 1 + nx - 1) / nx;
    return tn_plot_files(ctx, stem, fig->width * nx, fig->height * ny, nx, ny, draw, fig);
}

void tn_plot_frame(const double vp[4], double x0, double x1, double y0, double y1, int loglog,
                   const char *xlabel, const char *ylabel, const char *title) {
    pladv(0);
    plvpor(vp[0], vp[1], vp[2], vp[3]);
    plwind(x0, x1, y0, y1);
    plcol0(15);
    plwidth(1.0);
    plbox(loglog ? "gl" : "g", 0, 0, loglog ? "gl" : "g", 0, 0);
    plcol0(1);
    plwidth(1.5);
    plbox(loglog ? "bcnstl" : "bcnst", 0, 0, loglog ? "bcnstlv" : "bcnstv", 0, 0);
    pllab(xlabel, ylabel, title);
}

void tn_plot_legend(int n, const char *const *label, int ncolours, int dashed,
                    const char *const *glyphs, double mark, double chr) {
    PLINT opt[32], tcol[32], lcol[32], lsty[32], scol[32], snum[32];
    PLFLT lw[32], ssc[32];
    const char *sym[32], *text[32];
    if (n > 32) n = 32;
    for (int i = 0; i < n; i++) {
        opt[i] = PL_LEGEND_LINE | (glyphs ? PL_LEGEND_SYMBOL : 0);
        tcol[i] = 1;
        lcol[i] = scol[i] = 2 + i % ncolours;
        lsty[i] = dashed ? 1 + (i / ncolours) % 8 : 1;
        lw[i] = 2.0;
        ssc[i] = mark;
        snum[i] = 1;
        sym[i] = glyphs ? glyphs[i % ncolours] : NULL;
        text[i] = label[i];
    }
    PLFLT lwid, lht;
    plcol0(1);
    plschr(0, chr);
    pllegend(&lwid, &lht, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_INSIDE | PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_VIEWPORT, 0.0, 0.12, 0.1, 0,
             1, 1, n, 1, n, opt, 0.6, 0.8, 2.0, 0.0, tcol, text, NULL, NULL, NULL, NULL, lcol, lsty, lw,
             glyphs ? scol : NULL, glyphs ? ssc : NULL, glyphs ? snum : NULL, glyphs ? sym : NULL);
    plschr(0, 1.0);
}

#endif
