/* The figures of an output folder (the paper's figures 4 to 7), drawn with PLplot's cairo
 * devices into DIR/figures/. PLplot keeps global state: every figure is drawn on a stream of
 * its own, under a lock, and ended with plend1. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/config.h>
#include <tentacle/host/report.h>

#ifndef TN_HAVE_PLPLOT

int tn_plot_folder(tn_context *ctx, const char *dir) {
    (void)dir;
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "plot: this libtentacle was built without PLplot "
                    "(install libplplot-dev and plplot-driver-cairo, and rebuild)");
}

#else

#include <plplot.h>
#include <pthread.h>

/* PLplot's state is process-wide. */
static pthread_mutex_t plot_lock = PTHREAD_MUTEX_INITIALIZER;

#define PL_MAXV 32

/* Colours of cmap0 (0 is the white background, 1 black for axes and text). */
enum { C_BG = 0, C_FG = 1, C_BLUE = 2, C_ORANGE = 3, C_GREEN = 4, C_RED = 5, C_GREY = 6,
       C_LIGHT = 7 };

typedef struct plot_data {
    tn_csv hist, front, sweeps;
    double tol;
    /* history columns */
    int h_it, h_train, h_val, h_dhv;
    /* front columns */
    int nv;
    int f_var[PL_MAXV];
    int f_tp, f_vp, f_ts, f_vs, f_pw;
    /* sweeps */
    int s_opt, s_var, s_val, s_t, s_v;
    int nsv;
    char sweep_var[PL_MAXV][64];
    /* [design] bounds, NAN when unknown */
    double lo[PL_MAXV], hi[PL_MAXV];
} plot_data;

typedef struct plot_fig {
    const char *name;
    int width, height, nx, ny;
    double chr;  /* text scale */
    void (*draw)(const plot_data *d);
} plot_fig;

/* ---- reading the folder ---- */

static int need_col(tn_context *ctx, const tn_csv *t, const char *path, const char *name,
                    int *col) {
    *col = tn_csv_col(t, name);
    if (*col < 0) return tn_error(ctx, TN_ERR_INVALID, "'%s': no column \"%s\"", path, name);
    return 0;
}

/* Reads two numbers "lo hi" (or "lo, hi") from a [design] entry. */
static void parse_bounds(const char *v, double *lo, double *hi) {
    char *end;
    double a = strtod(v, &end);
    if (end == v) return;
    while (*end == ' ' || *end == ',' || *end == '\t') end++;
    char *end2;
    double b = strtod(end, &end2);
    if (end2 == end || !isfinite(a) || !isfinite(b) || b <= a) return;
    *lo = a;
    *hi = b;
}

static void read_ini(tn_context *ctx, const char *dir, plot_data *d) {
    char path[4096];
    snprintf(path, sizeof path, "%s/study.ini", dir);
    d->tol = 0.01;
    if (access(path, R_OK) != 0) {
        tn_log(ctx, TN_LOG_WARN, "plot: no '%s': the tolerance line is drawn at 0.01 mW", path);
        return;
    }
    tn_config *cfg = tn_config_new();
    tn_context *sub = tn_context_clone(ctx);
    if (!cfg || !sub || tn_config_read_file(cfg, sub, path)) {
        tn_log(ctx, TN_LOG_WARN, "plot: cannot read '%s' (%s): the tolerance line is drawn at "
               "0.01 mW", path, sub ? tn_errmsg(sub) : "out of memory");
    } else {
        const tn_config_entry *e = tn_config_find(cfg, "active", "hv_tolerance");
        if (e) {
            char *end;
            double t = strtod(e->value, &end);
            if (end != e->value && isfinite(t) && t > 0) d->tol = t;
        }
        for (int k = 0; k < d->nv; k++) {
            e = tn_config_find(cfg, "design", d->front.names[d->f_var[k]]);
            if (e) parse_bounds(e->value, &d->lo[k], &d->hi[k]);
        }
    }
    tn_config_free(cfg);
    tn_context_free(sub);
}

static int is_output_col(const char *n) {
    size_t l = strlen(n);
    return strcmp(n, "power_mW") == 0 || (l > 5 && strcmp(n + l - 5, "_pred") == 0) ||
           (l > 4 && strcmp(n + l - 4, "_sim") == 0);
}

static int read_data(tn_context *ctx, const char *dir, plot_data *d) {
    char path[4096];
    memset(d, 0, sizeof *d);
    snprintf(path, sizeof path, "%s/history.csv", dir);
    int rc = tn_csv_read(ctx, path, &d->hist);
    if (!rc) rc = need_col(ctx, &d->hist, path, "iteration", &d->h_it);
    if (!rc) rc = need_col(ctx, &d->hist, path, "train_loss", &d->h_train);
    if (!rc) rc = need_col(ctx, &d->hist, path, "val_loss", &d->h_val);
    if (!rc) rc = need_col(ctx, &d->hist, path, "delta_hv_mW", &d->h_dhv);
    if (rc) return rc;

    snprintf(path, sizeof path, "%s/pareto.csv", dir);
    rc = tn_csv_read(ctx, path, &d->front);
    if (!rc) rc = need_col(ctx, &d->front, path, "thrust_mN_pred", &d->f_tp);
    if (!rc) rc = need_col(ctx, &d->front, path, "velocity_cms_pred", &d->f_vp);
    if (rc) return rc;
    d->f_ts = tn_csv_col(&d->front, "thrust_mN_sim");
    d->f_vs = tn_csv_col(&d->front, "velocity_cms_sim");
    d->f_pw = tn_csv_col(&d->front, "power_mW");
    for (int c = 0; c < d->front.ncols; c++) {
        if (is_output_col(d->front.names[c])) continue;
        if (d->nv == PL_MAXV)
            return tn_error(ctx, TN_ERR_INVALID, "'%s': more than %d design variables", path,
                            PL_MAXV);
        d->lo[d->nv] = d->hi[d->nv] = NAN;
        d->f_var[d->nv++] = c;
    }
    if (d->nv == 0)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': no design variable columns", path);

    snprintf(path, sizeof path, "%s/sweeps.csv", dir);
    rc = tn_csv_read(ctx, path, &d->sweeps);
    if (!rc) rc = need_col(ctx, &d->sweeps, path, "optimum", &d->s_opt);
    if (!rc) rc = need_col(ctx, &d->sweeps, path, "variable", &d->s_var);
    if (!rc) rc = need_col(ctx, &d->sweeps, path, "value", &d->s_val);
    if (!rc) rc = need_col(ctx, &d->sweeps, path, "thrust_mN", &d->s_t);
    if (!rc) rc = need_col(ctx, &d->sweeps, path, "velocity_cms", &d->s_v);
    if (rc) return rc;
    for (int r = 0; r < d->sweeps.nrows; r++) {
        const char *v = tn_csv_cell(&d->sweeps, r, d->s_var);
        int seen = 0;
        for (int k = 0; k < d->nsv; k++) seen |= strcmp(d->sweep_var[k], v) == 0;
        if (seen) continue;
        if (d->nsv == PL_MAXV)
            return tn_error(ctx, TN_ERR_INVALID, "'%s': more than %d variables", path, PL_MAXV);
        snprintf(d->sweep_var[d->nsv++], sizeof d->sweep_var[0], "%s", v);
    }
    read_ini(ctx, dir, d);
    return 0;
}

static void free_data(plot_data *d) {
    tn_csv_free(&d->hist);
    tn_csv_free(&d->front);
    tn_csv_free(&d->sweeps);
}

/* ---- drawing helpers ---- */

/* The padded range of the finite values of x (log10 of the positive ones when logscale), or
 * 0..1 when there is none; returns the number of values counted. */
static int range_of(int n, const double *x, int logscale, double *lo, double *hi) {
    int count = 0;
    double a = INFINITY, b = -INFINITY;
    for (int i = 0; i < n; i++) {
        double v = x[i];
        if (logscale) v = v > 0 ? log10(v) : NAN;
        if (!isfinite(v)) continue;
        count++;
        if (v < a) a = v;
        if (v > b) b = v;
    }
    if (!(a <= b)) {
        a = 0;
        b = 1;
    }
    if (b - a < 1e-12 * (fabs(a) + fabs(b)) || b == a) {
        double w = logscale ? 0.5 : (fabs(a) > 0 ? 0.1 * fabs(a) : 1);
        a -= w;
        b += w;
    } else {
        double p = 0.06 * (b - a);
        a -= p;
        b += p;
    }
    *lo = a;
    *hi = b;
    return count;
}

/* Merges a second range into the first. */
static void range_merge(double *lo, double *hi, double lo2, double hi2) {
    if (lo2 < *lo) *lo = lo2;
    if (hi2 > *hi) *hi = hi2;
}

/* A round tick interval giving about target ticks over span. */
static double nice_step(double span, int target) {
    double raw = span / target;
    if (!(raw > 0) || !isfinite(raw)) return 0;
    double p = pow(10, floor(log10(raw))), m = raw / p;
    return (m < 1.5 ? 1 : m < 3 ? 2 : m < 7 ? 5 : 10) * p;
}

/* Snaps a log10 range outward to whole decades, so that the axis has labels. */
static void snap_decades(double *lo, double *hi) {
    *lo = floor(*lo + 1e-9);
    *hi = ceil(*hi - 1e-9);
    if (*hi <= *lo) *hi = *lo + 1;
}

/* Sets up the current subpage's viewport (vp: x0 x1 y0 y1 in subpage fractions), window, light
 * grid, box and labels. */
static void frame(const double *vp, double x0, double x1, double y0, double y1, int logy,
                  const char *xl, const char *yl, const char *title) {
    plvpor(vp[0], vp[1], vp[2], vp[3]);
    plwind(x0, x1, y0, y1);
    double xt = nice_step(x1 - x0, 4), yt = logy ? 0 : nice_step(y1 - y0, 5);
    plwidth(1.0);
    plcol0(C_LIGHT);
    plbox("g", xt, 0, logy ? "gl" : "g", yt, 0);
    plcol0(C_FG);
    plwidth(1.5);
    plbox("bcnst", xt, 0, logy ? "bcnstlv" : "bcnstv", yt, 0);
    pllab(xl, yl, title);
}

/* Draws the runs of consecutive finite points of (x, y) as lines; log10 of y when logy. */
static void series_line(int n, const double *x, const double *y, int logy, int colour,
                        double width) {
    double *px = malloc((size_t)(n > 0 ? n : 1) * sizeof *px);
    double *py = malloc((size_t)(n > 0 ? n : 1) * sizeof *py);
    if (!px || !py) {
        free(px);
        free(py);
        return;
    }
    plcol0(colour);
    plwidth(width);
    int m = 0;
    for (int i = 0; i <= n; i++) {
        double yy = i < n ? (logy ? (y[i] > 0 ? log10(y[i]) : NAN) : y[i]) : NAN;
        if (i < n && isfinite(x[i]) && isfinite(yy)) {
            px[m] = x[i];
            py[m++] = yy;
            continue;
        }
        if (m > 1) plline(m, px, py);
        m = 0;
    }
    free(px);
    free(py);
}

/* Draws a glyph (UTF-8) at each finite point, size times the text's height; log10 of y when
 * logy. */
static void series_marks(int n, const double *x, const double *y, int logy, int colour,
                         const char *glyph, double size) {
    PLFLT def, ht;
    plgchr(&def, &ht);
    double scale = def > 0 ? ht / def : 1;
    plschr(0, scale * size);
    plcol0(colour);
    for (int i = 0; i < n; i++) {
        double yy = logy ? (y[i] > 0 ? log10(y[i]) : NAN) : y[i];
        if (!isfinite(x[i]) || !isfinite(yy)) continue;
        double xx = x[i];
        plstring(1, &xx, &yy, glyph);
    }
    plschr(0, scale);
}

/* A legend of up to 4 entries, each a line and/or a glyph. */
static void legend(int n, const char *const *text, const int *colour, const int *line,
                   const char *const *glyph, int position, const double *size) {
    PLINT opt[4], tcol[4], lcol[4], lsty[4], scol[4], snum[4];
    PLFLT lw[4], ssc[4];
    const char *sym[4];
    for (int i = 0; i < n && i < 4; i++) {
        opt[i] = (line[i] ? PL_LEGEND_LINE : 0) | (glyph[i] ? PL_LEGEND_SYMBOL : 0);
        if (!opt[i]) opt[i] = PL_LEGEND_NONE;
        tcol[i] = C_FG;
        lcol[i] = scol[i] = colour[i];
        lsty[i] = line[i] > 0 ? line[i] : 1;
        lw[i] = 2.5;
        ssc[i] = size ? size[i] : 1.0;
        snum[i] = 1;
        sym[i] = glyph[i] ? glyph[i] : "";
    }
    PLFLT w, h;
    plcol0(C_FG);
    plwidth(1.0);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             position | PL_POSITION_VIEWPORT, 0.02, 0.03, 0.06, C_BG,
             C_FG, 1, 0, 0, n, opt, 0.6, 0.9, 2.0, 0.0, tcol, (const char *const *)text, NULL,
             NULL, NULL, NULL, lcol, lsty, lw, scol, ssc, snum, (const char *const *)sym);
}

static void note(const char *text) {
    plcol0(C_GREY);
    plmtex("t", -3.0, 0.5, 0.5, text);
}

/* A zeroed vector of n doubles (at least one). */
static double *vec(int n) { return calloc((size_t)(n > 0 ? n : 1), sizeof(double)); }

static void col_values(const tn_csv *t, int col, double *out) {
    for (int r = 0; r < t->nrows; r++) out[r] = col >= 0 ? tn_csv_num(t, r, col) : NAN;
}

/* ---- figure 4: losses and |delta HV| per iteration ---- */

static void draw_fig4(const plot_data *d) {
    int n = d->hist.nrows;
    double *it = vec(n), *tr = vec(n), *va = vec(n), *dh = vec(n);
    if (!it || !tr || !va || !dh) goto done;
    col_values(&d->hist, d->h_it, it);
    col_values(&d->hist, d->h_train, tr);
    col_values(&d->hist, d->h_val, va);
    col_values(&d->hist, d->h_dhv, dh);
    /* |delta HV|; a zero drawn at the bottom of the log axis */
    double minpos = d->tol;
    for (int i = 0; i < n; i++) {
        dh[i] = fabs(dh[i]);
        if (dh[i] > 0 && dh[i] < minpos) minpos = dh[i];
    }
    for (int i = 0; i < n; i++)
        if (dh[i] == 0) dh[i] = minpos / 10;
    double x0, x1, y0, y1, y2, y3;
    range_of(n, it, 0, &x0, &x1);
    if (x1 - x0 < 2) {  /* iterations are whole numbers */
        double c = 0.5 * (x0 + x1);
        x0 = c - 1;
        x1 = c + 1;
    }

    static const double vp[4] = { 0.15, 0.62, 0.18, 0.88 };
    const int lpos = PL_POSITION_RIGHT | PL_POSITION_OUTSIDE;
    pladv(1);
    int ntr = range_of(n, tr, 1, &y0, &y1);
    int nva = range_of(n, va, 1, &y2, &y3);
    if (!ntr) y0 = y2, y1 = y3;
    else if (nva) range_merge(&y0, &y1, y2, y3);
    if (!ntr && !nva) y0 = -3, y1 = 0;
    snap_decades(&y0, &y1);
    frame(vp, x0, x1, y0, y1, 1, "iteration", "loss (MSE)", "Surrogate training");
    if (n == 0) note("no iterations");
    series_line(n, it, tr, 1, C_BLUE, 2.5);
    series_marks(n, it, tr, 1, C_BLUE, "●", 1.0);
    series_line(n, it, va, 1, C_ORANGE, 2.5);
    series_marks(n, it, va, 1, C_ORANGE, "■", 1.0);
    {
        const char *text[2] = { "training", "validation" };
        int col[2] = { C_BLUE, C_ORANGE }, line[2] = { 1, 1 };
        const char *g[2] = { "●", "■" };
        legend(2, text, col, line, g, lpos, NULL);
    }

    pladv(2);
    double lt = log10(d->tol);
    if (range_of(n, dh, 1, &y0, &y1)) range_merge(&y0, &y1, lt - 0.3, lt + 0.3);
    else y0 = lt - 1, y1 = lt + 1;
    snap_decades(&y0, &y1);
    frame(vp, x0, x1, y0, y1, 1, "iteration", "|#gDHV| [mW]", "Hypervolume change");
    if (n < 2) note("fewer than two iterations");
    {
        double lx[2] = { x0, x1 }, ly[2] = { lt, lt };
        plcol0(C_RED);
        plwidth(2.0);
        pllsty(2);
        plline(2, lx, ly);
        pllsty(1);
    }
    series_line(n, it, dh, 1, C_BLUE, 2.5);
    series_marks(n, it, dh, 1, C_BLUE, "●", 1.0);
    {
        char tl[64];
        snprintf(tl, sizeof tl, "tol. %g mW", d->tol);
        const char *text[2] = { "|#gDHV|", tl };
        int col[2] = { C_BLUE, C_RED }, line[2] = { 1, 2 };
        const char *g[2] = { "●", NULL };
        legend(2, text, col, line, g, lpos, NULL);
    }
done:
    free(it);
    free(tr);
    free(va);
    free(dh);
}

/* ---- figure 5: the final front, coloured by power ---- */

static void set_cmap1(void) {
    /* viridis, by five control points */
    PLFLT pos[5] = { 0, 0.25, 0.5, 0.75, 1 };
    PLFLT r[5] = { 68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0 };
    PLFLT g[5] = { 1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0 };
    PLFLT b[5] = { 84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0 };
    plscmap1n(256);
    plscmap1l(1, 5, pos, r, g, b, NULL);
}

static void draw_fig5(const plot_data *d) {
    int n = d->front.nrows;
    double *tp = vec(n), *vp = vec(n), *ts = vec(n), *vs = vec(n),
           *pw = vec(n);
    if (!tp || !vp || !ts || !vs || !pw) goto done;
    col_values(&d->front, d->f_tp, tp);
    col_values(&d->front, d->f_vp, vp);
    col_values(&d->front, d->f_ts, ts);
    col_values(&d->front, d->f_vs, vs);
    col_values(&d->front, d->f_pw, pw);
    int nsim = 0;
    for (int i = 0; i < n; i++) {
        if (!isfinite(pw[i])) {
            double t = isfinite(ts[i]) ? ts[i] : tp[i], v = isfinite(vs[i]) ? vs[i] : vp[i];
            pw[i] = t * v / 100.0;
        }
        nsim += isfinite(ts[i]) && isfinite(vs[i]);
    }
    double x0, x1, y0, y1, a, b, p0 = INFINITY, p1 = -INFINITY;
    int nfin = range_of(n, tp, 0, &x0, &x1);
    range_of(n, vp, 0, &y0, &y1);
    if (nsim) {
        range_of(n, ts, 0, &a, &b);
        range_merge(&x0, &x1, a, b);
        range_of(n, vs, 0, &a, &b);
        range_merge(&y0, &y1, a, b);
    }
    for (int i = 0; i < n; i++)
        if (isfinite(pw[i])) {
            if (pw[i] < p0) p0 = pw[i];
            if (pw[i] > p1) p1 = pw[i];
        }
    if (!(p0 <= p1)) p0 = 0, p1 = 1;
    if (p1 - p0 < 1e-12) p0 -= 0.5, p1 += 0.5;

    static const double vpt[4] = { 0.12, 0.80, 0.12, 0.91 };
    pladv(1);
    frame(vpt, x0, x1, y0, y1, 0, "thrust [mN]", "velocity [cm/s]",
          "Final Pareto front, coloured by power");
    if (nfin == 0) note("no front point");
    series_line(n, tp, vp, 0, C_LIGHT, 1.5);
    PLFLT def, ht;
    plgchr(&def, &ht);
    double scale = def > 0 ? ht / def : 1;
    plschr(0, 1.3 * scale);
    for (int i = 0; i < n; i++) {
        if (!isfinite(tp[i]) || !isfinite(vp[i])) continue;
        plcol1(isfinite(pw[i]) ? (pw[i] - p0) / (p1 - p0) : 0);
        double xx = tp[i], yy = vp[i];
        plstring(1, &xx, &yy, "●");
    }
    plschr(0, scale);
    if (nsim) {
        plcol0(C_GREY);
        plwidth(1.0);
        for (int i = 0; i < n; i++) {
            if (!isfinite(ts[i]) || !isfinite(vs[i]) || !isfinite(tp[i]) || !isfinite(vp[i]))
                continue;
            double lx[2] = { tp[i], ts[i] }, ly[2] = { vp[i], vs[i] };
            plline(2, lx, ly);
        }
        series_marks(n, ts, vs, 0, C_FG, "◇", 1.8);
    }
    {
        const char *text[2] = { "predicted (colour: power)", "simulated" };
        int col[2] = { C_BLUE, C_FG }, line[2] = { 0, 0 };
        const char *g[2] = { "●", "◇" };
        const double size[2] = { 1.3, 1.8 };
        legend(nsim ? 2 : 1, text, col, line, g,
               PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, size);
    }
    {
        PLFLT w, h;
        PLINT lopt[1] = { PL_COLORBAR_LABEL_RIGHT };
        const char *labels[1] = { "power [mW]" };
        const char *axopt[1] = { "bcvtm" };
        PLFLT ticks[1] = { 0.0 };
        PLINT sub[1] = { 0 }, nval[1] = { 2 };
        PLFLT vals[2] = { p0, p1 };
        const PLFLT *values[1] = { vals };
        plcol0(C_FG);
        plwidth(1.0);
        plcolorbar(&w, &h, PL_COLORBAR_GRADIENT | PL_COLORBAR_ORIENT_TOP,
                   PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT, 0.02, 0.0,
                   0.04, 1.0, C_BG, C_FG, 1, 0, 0, C_FG, 1.0, 1, lopt, labels, 1, axopt, ticks,
                   sub, nval, values);
    }
done:
    free(tp);
    free(vp);
    free(ts);
    free(vs);
    free(pw);
}

/* The configured bounds of a design variable, padded, when [design] gives them. */
static int bounds_of(const plot_data *d, const char *name, double *x0, double *x1) {
    for (int k = 0; k < d->nv; k++)
        if (strcmp(d->front.names[d->f_var[k]], name) == 0 && isfinite(d->lo[k])) {
            double p = 0.04 * (d->hi[k] - d->lo[k]);
            *x0 = d->lo[k] - p;
            *x1 = d->hi[k] + p;
            return 1;
        }
    return 0;
}

/* The viewport of a small panel in a grid. */
static const double grid_vp[4] = { 0.24, 0.95, 0.20, 0.86 };

/* ---- figure 6: each design variable against the objectives along the front ---- */

static void draw_fig6(const plot_data *d) {
    int n = d->front.nrows;
    double *x = vec(n), *obj[2] = { vec(n), vec(n) }, *sim[2] = { vec(n), vec(n) };
    if (!x || !obj[0] || !obj[1] || !sim[0] || !sim[1]) goto done;
    col_values(&d->front, d->f_tp, obj[0]);
    col_values(&d->front, d->f_vp, obj[1]);
    col_values(&d->front, d->f_ts, sim[0]);
    col_values(&d->front, d->f_vs, sim[1]);
    static const char *const ylab[2] = { "thrust [mN]", "velocity [cm/s]" };
    for (int row = 0; row < 2; row++) {
        double y0, y1, a, b;
        range_of(n, obj[row], 0, &y0, &y1);
        range_of(n, sim[row], 0, &a, &b);
        for (int i = 0; i < n; i++)
            if (isfinite(sim[row][i])) {
                range_merge(&y0, &y1, a, b);
                break;
            }
        for (int k = 0; k < d->nv; k++) {
            col_values(&d->front, d->f_var[k], x);
            const char *name = d->front.names[d->f_var[k]];
            double x0, x1;
            if (!bounds_of(d, name, &x0, &x1)) range_of(n, x, 0, &x0, &x1);
            char title[128];
            snprintf(title, sizeof title, "front: %s vs %s", row ? "velocity" : "thrust", name);
            pladv(1 + row * d->nv + k);
            frame(grid_vp, x0, x1, y0, y1, 0, tn_report_label(name), ylab[row], title);
            if (n == 0) note("empty front");
            series_marks(n, x, obj[row], 0, row ? C_ORANGE : C_BLUE, "●", 1.2);
            series_marks(n, x, sim[row], 0, C_FG, "◇", 1.6);
        }
    }
done:
    free(x);
    for (int r = 0; r < 2; r++) {
        free(obj[r]);
        free(sim[r]);
    }
}

/* ---- figure 7: the surrogate's sweeps around each optimum ---- */

static void draw_fig7(const plot_data *d) {
    int n = d->sweeps.nrows;
    double *x = vec(n), *y = vec(n);
    if (!x || !y) goto done;
    static const char *const opt[2] = { "thrust", "velocity" };
    static const char *const ylab[2] = { "thrust [mN]", "velocity [cm/s]" };
    int ycol[2] = { d->s_t, d->s_v };
    int nv = d->nsv > 0 ? d->nsv : 1;
    for (int row = 0; row < 2; row++) {
        for (int k = 0; k < nv; k++) {
            int m = 0;
            for (int r = 0; r < n && d->nsv; r++) {
                if (strcmp(tn_csv_cell(&d->sweeps, r, d->s_opt), opt[row]) != 0 ||
                    strcmp(tn_csv_cell(&d->sweeps, r, d->s_var), d->sweep_var[k]) != 0)
                    continue;
                x[m] = tn_csv_num(&d->sweeps, r, d->s_val);
                y[m++] = tn_csv_num(&d->sweeps, r, ycol[row]);
            }
            /* sort by value, for the line */
            for (int i = 1; i < m; i++)
                for (int j = i; j > 0 && x[j - 1] > x[j]; j--) {
                    double t = x[j]; x[j] = x[j - 1]; x[j - 1] = t;
                    t = y[j]; y[j] = y[j - 1]; y[j - 1] = t;
                }
            double x0, x1, y0, y1;
            const char *name = d->nsv ? d->sweep_var[k] : "variable";
            if (!bounds_of(d, name, &x0, &x1)) range_of(m, x, 0, &x0, &x1);
            range_of(m, y, 0, &y0, &y1);
            char title[128];
            snprintf(title, sizeof title, "predicted %s, %s varied", opt[row], name);
            pladv(1 + row * nv + k);
            frame(grid_vp, x0, x1, y0, y1, 0, tn_report_label(name), ylab[row], title);
            if (m == 0) note("no sweep");
            int colour = row ? C_ORANGE : C_BLUE;
            series_line(m, x, y, 0, colour, 2.5);
            int best = -1;
            for (int i = 0; i < m; i++)
                if (isfinite(y[i]) && (best < 0 || y[i] > y[best])) best = i;
            if (best >= 0 && isfinite(x[best]))
                series_marks(1, &x[best], &y[best], 0, C_RED, "●", 1.2);
        }
    }
done:
    free(x);
    free(y);
}

/* ---- output ---- */

static void set_cmap0(void) {
    plscol0(C_BG, 255, 255, 255);
    plscol0(C_FG, 0, 0, 0);
    plscol0(C_BLUE, 0, 114, 178);
    plscol0(C_ORANGE, 230, 159, 0);
    plscol0(C_GREEN, 0, 158, 115);
    plscol0(C_RED, 213, 94, 0);
    plscol0(C_GREY, 110, 110, 110);
    plscol0(C_LIGHT, 190, 190, 190);
}

/* Draws one figure on one device into path (through a temporary file). */
static int draw_one(tn_context *ctx, const plot_data *d, const plot_fig *fg, const char *dev,
                    const char *path) {
    char tmp[4400];
    snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
    /* PLplot exits the process when it cannot open its file: check first */
    FILE *probe = fopen(tmp, "wb");
    if (!probe) return tn_error(ctx, TN_ERR, "cannot write '%s': %s", tmp, strerror(errno));
    fclose(probe);

    pthread_mutex_lock(&plot_lock);
    PLINT old = 0, strm = -1;
    plgstrm(&old);
    plmkstrm(&strm);
    if (strm < 0) {
        pthread_mutex_unlock(&plot_lock);
        unlink(tmp);
        return tn_error(ctx, TN_ERR, "plot: PLplot has no free stream for '%s'", path);
    }
    plsdev(dev);
    plsfnam(tmp);
    plscolbg(255, 255, 255);
    plspage(0, 0, fg->width, fg->height, 0, 0);
    plssub(fg->nx, fg->ny);
    plinit();
    set_cmap0();
    set_cmap1();
    plschr(0, fg->chr);
    plfont(1);
    fg->draw(d);
    plend1();
    plsstrm(old);
    pthread_mutex_unlock(&plot_lock);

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

int tn_plot_folder(tn_context *ctx, const char *dir) {
    plot_data d;
    int rc = read_data(ctx, dir, &d);
    if (rc) {
        free_data(&d);
        return rc;
    }
    char figdir[4096];
    snprintf(figdir, sizeof figdir, "%s/figures", dir);
    if (mkdir(figdir, 0777) != 0 && errno != EEXIST) {
        free_data(&d);
        return tn_error(ctx, TN_ERR, "cannot create '%s': %s", figdir, strerror(errno));
    }
    int nv6 = d.nv, nv7 = d.nsv > 0 ? d.nsv : 1;
    plot_fig figs[4] = {
        { "fig4", 1600, 600, 2, 1, 0.9, draw_fig4 },
        { "fig5", 1000, 720, 1, 1, 1.0, draw_fig5 },
        { "fig6", 400 * nv6, 800, nv6, 2, 0.85, draw_fig6 },
        { "fig7", 400 * nv7, 800, nv7, 2, 0.85, draw_fig7 },
    };
    static const char *const dev[2][2] = { { "pngcairo", "png" }, { "svgcairo", "svg" } };
    for (int i = 0; i < 4 && !rc; i++)
        for (int j = 0; j < 2 && !rc; j++) {
            char path[4200];
            snprintf(path, sizeof path, "%s/%s.%s", figdir, figs[i].name, dev[j][1]);
            rc = draw_one(ctx, &d, &figs[i], dev[j][0], path);
        }
    free_data(&d);
    return rc;
}

#endif
