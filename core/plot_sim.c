/* One simulation, seen (simplot.h): figures 1 and 2 and the shapes with PLplot's cairo
 * devices, the animation's frames with its memory driver "mem" (each an RGB raster turned
 * into palette indices) written by gif.c. PLplot keeps global state: every picture is drawn
 * on a stream of its own, under a lock, and ended with plend1. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/simplot.h>

#include "plot_io.h"

#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif

#ifndef TN_HAVE_PLPLOT

int tn_plot_sim(tn_context *ctx, const tn_runtime *rt, tn_sim *sim, const double *design,
                const char *dir, const char *prefix, const char *gif, const tn_anim_opts *anim,
                int quiet, tn_sim_result *res) {
    (void)rt; (void)sim; (void)design; (void)dir; (void)prefix; (void)gif; (void)anim; (void)quiet;
    memset(res, 0, sizeof *res);
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "plot: this libtentacle was built without PLplot "
                    "(install libplplot-dev and plplot-driver-cairo, and rebuild)");
}

#else

#include <plplot.h>
#include <pthread.h>


enum { C_BG = 0, C_FG = 1, C_BLUE = 2, C_ORANGE = 3, C_GREEN = 4, C_RED = 5, C_GREY = 6,
       C_LIGHT = 7, C_PHASE = 8 /* 8 phase colours: 8..15 */, C_BAND = 16 };

#define NPHASE 8
#define MAXMAT 8

/* What the trace keeps: every row, and the shapes from `lo` on. */
typedef struct trace {
    tn_context *ctx;
    tn_sim *sim;
    double period;
    const tn_anim_opts *anim;
    int ncols;
    int n, cap;
    double *t, *rows;
    int started;
    double t0, t1, mean_from, lo;
    int npts; /* points of a shape; 0: none */
    int ns, scap;
    double *st, *sxy;
    int *smat;
    int err;           /* the trace's own failure, and its message */
    char msg[512];
} trace;

static int trace_fail(trace *d, int status) {
    d->err = status;
    snprintf(d->msg, sizeof d->msg, "%s", tn_errmsg(d->ctx));
    return 1;
}

static int grow(void **p, int need, size_t elem) {
    void *q = realloc(*p, (size_t)need * elem);
    if (!q) return -1;
    *p = q;
    return 0;
}

static int trace_fn(void *user, double t, const double *y, const double *row) {
    trace *d = user;
    if (!d->started) {
        d->started = 1;
        tn_sim_span(d->sim, &d->t0, &d->t1, &d->mean_from);
        double lo = d->t1 - d->period;
        if (d->anim && !isnan(d->anim->from) && d->anim->from < lo) lo = d->anim->from;
        d->lo = lo - d->period / 50;
        if (tn_sim_shape_materials(d->sim)) {
            int n = tn_sim_shape(d->sim, t, y, 0, NULL, NULL);
            if (n < 0) return trace_fail(d, n);
            d->npts = n;
        }
    }
    if (d->n == d->cap) {
        int c = d->cap ? 2 * d->cap : 4096;
        if (grow((void **)&d->t, c, sizeof(double)) ||
            grow((void **)&d->rows, c * (d->ncols ? d->ncols : 1), sizeof(double))) {
            return trace_fail(d, tn_error(d->ctx, TN_ERR_NOMEM, "no memory for %d rows", c));
        }
        d->cap = c;
    }
    d->t[d->n] = t;
    memcpy(d->rows + (size_t)d->n * (size_t)d->ncols, row, (size_t)d->ncols * sizeof(double));
    d->n++;
    if (d->npts && t >= d->lo) {
        if (d->ns == d->scap) {
            int c = d->scap ? 2 * d->scap : 1024;
            if (grow((void **)&d->st, c, sizeof(double)) ||
                grow((void **)&d->sxy, c * 2 * d->npts, sizeof(double)) ||
                grow((void **)&d->smat, c * d->npts, sizeof(int))) {
                return trace_fail(d, tn_error(d->ctx, TN_ERR_NOMEM, "no memory for %d shapes", c));
            }
            d->scap = c;
        }
        int r = tn_sim_shape(d->sim, t, y, d->npts, d->sxy + (size_t)d->ns * 2 * (size_t)d->npts,
                             d->smat + (size_t)d->ns * (size_t)d->npts);
        if (r != d->npts)
            return trace_fail(d, r < 0 ? r : tn_error(d->ctx, TN_ERR_PLUGIN, "the model's shape "
                                                      "changed from %d to %d points within one "
                                                      "design", d->npts, r));
        d->st[d->ns++] = t;
    }
    return 0;
}

static void trace_free(trace *d) {
    free(d->t);
    free(d->rows);
    free(d->st);
    free(d->sxy);
    free(d->smat);
}

/* The stored shape nearest to time t. */
static int nearest_shape(const trace *d, double t) {
    int lo = 0, hi = d->ns - 1;
    while (hi - lo > 1) {
        int mid = (lo + hi) / 2;
        if (d->st[mid] <= t) lo = mid;
        else hi = mid;
    }
    return fabs(d->st[hi] - t) < fabs(d->st[lo] - t) ? hi : lo;
}

/* ---- what the drawings read ---- */

typedef struct picture {
    const trace *d;
    char design[512], wave[512], model[128];
    const char *const *cols;
    const char *const *mats;
    int nmats;
    double period;
    /* figure 1 */
    int nw;
    double *wt, *wv; /* nw times, 3 nw values */
    /* shapes: NPHASE snapshot indices, or the frame's */
    int shape_idx[NPHASE];
    double shape_t[NPHASE];
    int frame;       /* the animation: the shape index of this frame, -1 otherwise */
    double frame_t, frame_phase;
    double box[4];   /* the shapes' window */
} picture;

static double nice_step(double span, int target) {
    if (!(span > 0)) return 1;
    double raw = span / target, mag = pow(10, floor(log10(raw))), f = raw / mag;
    return (f < 1.5 ? 1 : f < 3.5 ? 2 : f < 7.5 ? 5 : 10) * mag;
}

static void frame_box(double x0, double x1, double y0, double y1, const char *xl, const char *yl,
                      const char *title) {
    plwind(x0, x1, y0, y1);
    double xt = nice_step(x1 - x0, 5), yt = nice_step(y1 - y0, 4);
    plwidth(1.0);
    plcol0(C_LIGHT);
    plbox("g", xt, 0, "g", yt, 0);
    plcol0(C_FG);
    plwidth(1.5);
    plbox("bcnst", xt, 0, "bcnstv", yt, 0);
    pllab(xl, yl, title);
}

static void yrange(int n, const double *y, int stride, double *lo, double *hi) {
    *lo = INFINITY;
    *hi = -INFINITY;
    for (int i = 0; i < n; i++) {
        double v = y[(size_t)i * (size_t)stride];
        if (!isfinite(v)) continue;
        if (v < *lo) *lo = v;
        if (v > *hi) *hi = v;
    }
    if (!(*lo <= *hi)) *lo = -1, *hi = 1;
    double pad = 0.06 * (*hi - *lo);
    if (!(pad > 0)) pad = fabs(*lo) > 0 ? 0.1 * fabs(*lo) : 1;
    *lo -= pad;
    *hi += pad;
}

static void line(int n, const double *x, const double *y, int colour, double width, int style) {
    if (n < 2) return;
    plcol0(colour);
    plwidth(width);
    pllsty(style);
    plline(n, x, y);
    pllsty(1);
}

/* ---- figure 1: the waveform's angle, rate and acceleration over two periods ---- */

static void draw_fig1(const picture *p) {
    static const char *const yl[3] = { "angle [deg]", "rate [deg/s]", "acceleration [deg/s#u2#d]" };
    double *y = malloc((size_t)p->nw * sizeof *y);
    if (!y) return;
    for (int k = 0; k < 3; k++) {
        for (int i = 0; i < p->nw; i++) y[i] = p->wv[3 * i + k] * 180.0 / M_PI;
        pladv(0);
        plvpor(0.1, 0.95, 0.15, 0.85);
        double lo, hi;
        yrange(p->nw, y, 1, &lo, &hi);
        char title[640];
        snprintf(title, sizeof title, "figure 1: %s", p->wave);
        frame_box(0, p->wt[p->nw - 1], lo, hi, k == 2 ? "t [s]" : "", yl[k], k == 0 ? title : "");
        line(p->nw, p->wt, y, C_BLUE, 2.5, 1);
    }
    free(y);
}

/* ---- figure 2: the time series over the run and over the last periods ---- */

static double window_mean(const trace *d, int c, double from) {
    double s = 0, w = 0;
    for (int i = 1; i < d->n; i++) {
        if (d->t[i] <= from) continue;
        double a = fmax(d->t[i - 1], from), h = d->t[i] - a;
        double y0 = d->rows[(size_t)(i - 1) * (size_t)d->ncols + (size_t)c];
        double y1 = d->rows[(size_t)i * (size_t)d->ncols + (size_t)c];
        s += 0.5 * (y0 + y1) * h;
        w += h;
    }
    return w > 0 ? s / w : NAN;
}

static void draw_fig2(const picture *p) {
    const trace *d = p->d;
    if (d->ncols == 0) {
        pladv(0);
        plvpor(0.1, 0.9, 0.1, 0.9);
        plwind(0, 1, 0, 1);
        plcol0(C_FG);
        plbox("bc", 0, 0, "bc", 0, 0);
        plptex(0.5, 0.5, 1, 0, 0.5, "the model declares no time series");
        pllab("", "", "figure 2");
        return;
    }
    double *x = malloc((size_t)d->n * sizeof *x), *y = malloc((size_t)d->n * sizeof *y);
    if (!x || !y) {
        free(x);
        free(y);
        return;
    }
    double zoom0 = fmax(d->t0, d->t1 - 3 * p->period);
    for (int c = 0; c < d->ncols; c++) {
        double mean = window_mean(d, c, d->mean_from);
        for (int half = 0; half < 2; half++) {
            pladv(0);
            plvpor(0.1, 0.95, 0.18, 0.82);
            /* at most ~2000 points a panel (the rows are 1 ms apart, the motion far slower) */
            int first = 0;
            if (half == 1)
                while (first < d->n - 1 && d->t[first] < zoom0 - 1e-12) first++;
            int span = d->n - first, stride = span > 2000 ? (span + 1999) / 2000 : 1, m = 0;
            for (int i = first; i < d->n; i++) {
                if ((i - first) % stride && i != d->n - 1) continue;
                x[m] = d->t[i];
                y[m++] = d->rows[(size_t)i * (size_t)d->ncols + (size_t)c];
            }
            if (m < 2) continue;
            double lo, hi;
            yrange(m, y, 1, &lo, &hi);
            char title[900];
            if (c == 0 && half == 0)
                snprintf(title, sizeof title, "figure 2: %s; %s", p->model, p->design);
            else if (half == 1)
                snprintf(title, sizeof title, "%s, the last %.3g s", p->cols[c], x[m - 1] - x[0]);
            else
                snprintf(title, sizeof title, "%s", p->cols[c]);
            plwind(x[0], x[m - 1], lo, hi);
            /* the averaging window, shaded */
            double wx[4] = { fmax(d->mean_from, x[0]), d->t1, d->t1, fmax(d->mean_from, x[0]) };
            double wy[4] = { lo, lo, hi, hi };
            plcol0(C_BAND);
            plfill(4, wx, wy);
            frame_box(x[0], x[m - 1], lo, hi, c == d->ncols - 1 ? "t [s]" : "", p->cols[c], title);
            line(m, x, y, C_BLUE, half ? 2.0 : 1.2, 1);
            if (isfinite(mean)) {
                double mx[2] = { fmax(d->mean_from, x[0]), d->t1 }, my[2] = { mean, mean };
                line(2, mx, my, C_RED, 2.5, 2);
                char lab[160];
                snprintf(lab, sizeof lab, "mean %.4g over [%.3g, %.3g] s (shaded)", mean,
                         d->mean_from, d->t1);
                plcol0(C_RED);
                plmtex("t", -1.5, 0.02, 0.0, lab);
            }
        }
    }
    free(x);
    free(y);
}

/* ---- the shapes ---- */

/* One shape, each material its line (width and style); raster (the memory driver, which draws
 * every line one pixel wide) thickens the first material by parallel copies instead. */
static void draw_one_shape(const picture *p, int k, int colour, int raster) {
    const trace *d = p->d;
    const double *xy = d->sxy + (size_t)k * 2 * (size_t)d->npts;
    const int *mat = d->smat + (size_t)k * (size_t)d->npts;
    static const double width[MAXMAT] = { 4.0, 1.6, 2.6, 1.0, 3.0, 2.0, 1.4, 3.4 };
    static const int style[MAXMAT] = { 1, 1, 2, 3, 4, 5, 6, 7 };
    plcol0(colour);
    for (int i = 1; i < d->npts; i++) {
        int m = mat[i] >= 0 && mat[i] < MAXMAT ? mat[i] : 0;
        double sx[2] = { xy[2 * i - 2], xy[2 * i] }, sy[2] = { xy[2 * i - 1], xy[2 * i + 1] };
        plwidth(width[m]);
        pllsty(style[m]);
        plline(2, sx, sy);
        if (raster && m == 0) {
            double dx = sx[1] - sx[0], dy = sy[1] - sy[0], len = hypot(dx, dy);
            double u = 0.0025 * (p->box[1] - p->box[0]);
            for (int o = -1; o <= 1 && len > 0; o += 2) {
                double ox[2] = { sx[0] - o * u * dy / len, sx[1] - o * u * dy / len };
                double oy[2] = { sy[0] + o * u * dx / len, sy[1] + o * u * dx / len };
                plline(2, ox, oy);
            }
        }
    }
    pllsty(1);
}

static void shapes_window(picture *p, const int *idx, int n) {
    const trace *d = p->d;
    double x0 = 0, x1 = 0, y0 = 0, y1 = 0;
    for (int j = 0; j < n; j++) {
        const double *xy = d->sxy + (size_t)idx[j] * 2 * (size_t)d->npts;
        for (int i = 0; i < d->npts; i++) {
            x0 = fmin(x0, xy[2 * i]);
            x1 = fmax(x1, xy[2 * i]);
            y0 = fmin(y0, xy[2 * i + 1]);
            y1 = fmax(y1, xy[2 * i + 1]);
        }
    }
    double pad = 0.08 * fmax(x1 - x0, y1 - y0);
    if (!(pad > 0)) pad = 0.01;
    p->box[0] = x0 - pad;
    p->box[1] = x1 + pad;
    p->box[2] = y0 - pad;
    p->box[3] = y1 + pad;
}

static void shapes_axes(const picture *p, const char *title, double right) {
    pladv(0);
    plvpor(0.12, right, 0.12, 0.86);
    plwind(p->box[0], p->box[1], p->box[2], p->box[3]);
    plvasp((p->box[3] - p->box[2]) / (p->box[1] - p->box[0]));
    frame_box(p->box[0], p->box[1], p->box[2], p->box[3], "x [m] (swimming towards +x)", "y [m]", title);
    double ox = 0, oy = 0;
    plcol0(C_FG);
    plssym(0, 1.5);
    plpoin(1, &ox, &oy, 17);
}

static void draw_shapes(const picture *p) {
    char title[700];
    snprintf(title, sizeof title, "the shape at %d phases of the last period", NPHASE);
    shapes_axes(p, title, 0.62);
    plcol0(C_GREY);
    plmtex("t", 3.6, 0.5, 0.5, p->design);
    for (int k = 0; k < NPHASE; k++) draw_one_shape(p, p->shape_idx[k], C_PHASE + k, 0);
    /* legend: the phases in colour, the materials by line */
    int n = NPHASE + p->nmats;
    PLINT opt[NPHASE + MAXMAT], tcol[NPHASE + MAXMAT], lcol[NPHASE + MAXMAT], lsty[NPHASE + MAXMAT];
    PLFLT lw[NPHASE + MAXMAT];
    char text[NPHASE + MAXMAT][96];
    const char *tp[NPHASE + MAXMAT];
    static const double width[MAXMAT] = { 4.0, 1.6, 2.6, 1.0, 3.0, 2.0, 1.4, 3.4 };
    static const int style[MAXMAT] = { 1, 1, 2, 3, 4, 5, 6, 7 };
    for (int k = 0; k < n; k++) {
        opt[k] = PL_LEGEND_LINE;
        tcol[k] = C_FG;
        if (k < NPHASE) {
            snprintf(text[k], sizeof text[k], "%d/8: t = %.2f s", k, p->shape_t[k]);
            lcol[k] = C_PHASE + k;
            lsty[k] = 1;
            lw[k] = 3;
        } else {
            snprintf(text[k], sizeof text[k], "%s", p->mats[k - NPHASE]);
            lcol[k] = C_FG;
            lsty[k] = style[k - NPHASE];
            lw[k] = width[k - NPHASE];
        }
        tp[k] = text[k];
    }
    PLFLT w, h;
    plschr(0, 0.7);
    pllegend(&w, &h, PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX,
             PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT,
             0.02, 0.0, 0.08, C_BG, C_FG, 1, 0, 0, n, opt, 0.5, 0.8, 1.6, 0.0, tcol, tp, NULL,
             NULL, NULL, NULL, lcol, lsty, lw, NULL, NULL, NULL, NULL);
}

static void draw_frame(const picture *p) {
    char title[700];
    snprintf(title, sizeof title, "t = %.3f s", p->frame_t);
    shapes_axes(p, title, 0.95);
    int k = (int)floor(p->frame_phase * NPHASE);
    draw_one_shape(p, p->frame, C_PHASE + (k < 0 ? 0 : k > NPHASE - 1 ? NPHASE - 1 : k), 1);
    plcol0(C_GREY);
    plmtex("b", -1.5, 0.98, 1.0, p->design);
    if (p->nmats > 1) {
        char key[256];
        snprintf(key, sizeof key, "thick: %s, thin: %s%s%s", p->mats[0], p->mats[1],
                 p->nmats > 2 ? ", dashed: " : "", p->nmats > 2 ? p->mats[2] : "");
        plmtex("b", -2.8, 0.98, 1.0, key);
    }
}

/* ---- output ---- */

static void set_colours(void) {
    /* 0..7 as plot.c's; 8..15 the phases (viridis at k / 7); 16 the pale band */
    static const unsigned char base[8][3] = { { 255, 255, 255 }, { 0, 0, 0 }, { 0, 114, 178 },
                                              { 230, 159, 0 }, { 0, 158, 115 }, { 213, 94, 0 },
                                              { 110, 110, 110 }, { 190, 190, 190 } };
    static const unsigned char phase[NPHASE][3] = { { 68, 1, 84 }, { 70, 50, 127 },
                                                    { 54, 92, 141 }, { 39, 127, 142 },
                                                    { 31, 161, 135 }, { 74, 194, 109 },
                                                    { 159, 218, 58 }, { 230, 200, 30 } };
    plscmap0n(17);
    for (int i = 0; i < 8; i++) plscol0(i, base[i][0], base[i][1], base[i][2]);
    for (int i = 0; i < NPHASE; i++) plscol0(C_PHASE + i, phase[i][0], phase[i][1], phase[i][2]);
    plscol0(C_BAND, 236, 236, 246);
}

typedef void (*draw_fn)(const picture *p);

/* Starts a stream of its own for an animation's frame (the caller holds the lock). */
static int stream_begin(PLINT *old) {
    PLINT strm = -1;
    plgstrm(old);
    plmkstrm(&strm);
    return strm < 0 ? -1 : 0;
}

/* One picture on its stream (tn_plot_file). */
typedef struct pic_job {
    double chr;
    draw_fn fn;
    const picture *p;
} pic_job;

static void draw_job(const void *user) {
    const pic_job *j = user;
    set_colours();
    plschr(0, j->chr);
    plfont(1);
    j->fn(j->p);
}

/* Draws one picture into DIR/PREFIXNAME.png and .svg. */
static int draw_both(tn_context *ctx, const char *dir, const char *prefix, const char *name,
                     int w, int h, int nx, int ny, double chr, draw_fn fn, const picture *p,
                     int quiet) {
    char stem[4200];
    snprintf(stem, sizeof stem, "%s/%s%s", dir, prefix, name);
    pic_job job = { chr, fn, p };
    int rc = tn_plot_files(ctx, stem, w, h, nx, ny, draw_job, &job);
    if (!rc && !quiet) printf("wrote %s.png\nwrote %s.svg\n", stem, stem);
    return rc;
}

/* The palette index of an RGB pixel: exact colours first (the memory driver does not blend),
 * the nearest one once 256 are taken. */
static unsigned char palette_index(unsigned char *pal, int *npal, const unsigned char *rgb) {
    int best = 0;
    long bestd = -1;
    for (int i = 0; i < *npal; i++) {
        const unsigned char *c = pal + 3 * i;
        if (c[0] == rgb[0] && c[1] == rgb[1] && c[2] == rgb[2]) return (unsigned char)i;
        long d = 0;
        for (int k = 0; k < 3; k++) d += (long)(c[k] - rgb[k]) * (c[k] - rgb[k]);
        if (bestd < 0 || d < bestd) bestd = d, best = i;
    }
    if (*npal < 256) {
        memcpy(pal + 3 * *npal, rgb, 3);
        return (unsigned char)(*npal)++;
    }
    return (unsigned char)best;
}

static int write_gif(tn_context *ctx, const char *path, picture *p, const tn_anim_opts *a,
                     double from, double to) {
    const trace *d = p->d;
    int w = a->width, h = a->height, n = a->frames, rc = 0;
    size_t npx = (size_t)w * (size_t)h;
    unsigned char *rgb = malloc(npx * 3), **frames = calloc((size_t)n, sizeof *frames);
    unsigned char pal[768];
    int npal = 0, last = 0;
    int *idx = malloc((size_t)n * sizeof *idx);
    if (!rgb || !frames || !idx) {
        rc = tn_error(ctx, TN_ERR_NOMEM, "no memory for the animation");
        goto done;
    }
    for (int f = 0; f < n; f++) idx[f] = nearest_shape(d, from + (to - from) * f / n);
    shapes_window(p, idx, n);
    for (int f = 0; f < n && !rc; f++) {
        frames[f] = malloc(npx);
        if (!frames[f]) {
            rc = tn_error(ctx, TN_ERR_NOMEM, "no memory for the animation's frames");
            break;
        }
        p->frame = idx[f];
        p->frame_t = d->st[idx[f]];
        double ph = fmod(p->frame_t - d->t0, p->period) / p->period;
        p->frame_phase = ph < 0 ? ph + 1 : ph;
        memset(rgb, 255, npx * 3);
        tn_plot_lock();
        PLINT old;
        if (stream_begin(&old)) {
            tn_plot_unlock();
            rc = tn_error(ctx, TN_ERR, "plot: PLplot has no free stream for '%s'", path);
            break;
        }
        plsdev("mem");
        plsmem(w, h, rgb);
        plscolbg(255, 255, 255);
        plssub(1, 1);
        plinit();
        draw_job(&(pic_job){ 0.8, draw_frame, p });
        plend1();
        plsstrm(old);
        tn_plot_unlock();
        for (size_t i = 0; i < npx; i++) {
            const unsigned char *c = rgb + 3 * i;
            if (last < npal && memcmp(pal + 3 * last, c, 3) == 0) {
                frames[f][i] = (unsigned char)last;
                continue;
            }
            frames[f][i] = palette_index(pal, &npal, c);
            last = frames[f][i];
        }
    }
    if (!rc) {
        int delay = (int)lround(100.0 / a->fps);
        rc = tn_gif_write(ctx, path, w, h, n, (const unsigned char *const *)frames, pal, npal,
                          delay < 2 ? 2 : delay);
    }
done:
    for (int f = 0; frames && f < n; f++) free(frames[f]);
    free(frames);
    free(rgb);
    free(idx);
    return rc;
}

/* A folder that exists and can be written to, or can be made (its parent can). */
static int check_dir(tn_context *ctx, const char *dir, const char *what, int *exists) {
    struct stat st;
    if (stat(dir, &st) == 0) {
        *exists = 1;
        if (!S_ISDIR(st.st_mode))
            return tn_error(ctx, TN_ERR_INVALID, "%s '%s' is not a folder", what, dir);
        if (access(dir, W_OK | X_OK) != 0)
            return tn_error(ctx, TN_ERR_INVALID, "%s '%s' is not writable: %s", what, dir, strerror(errno));
        return 0;
    }
    *exists = 0;
    char parent[4096];
    snprintf(parent, sizeof parent, "%s", dir);
    char *sl = strrchr(parent, '/');
    while (sl && sl > parent && sl[1] == 0) { /* a trailing slash */
        *sl = 0;
        sl = strrchr(parent, '/');
    }
    if (!sl) snprintf(parent, sizeof parent, ".");
    else if (sl == parent) parent[1] = 0;
    else *sl = 0;
    if (stat(parent, &st) != 0 || !S_ISDIR(st.st_mode) || access(parent, W_OK | X_OK) != 0)
        return tn_error(ctx, TN_ERR_INVALID, "%s '%s' cannot be created (its parent '%s' is not a "
                        "writable folder)", what, dir, parent);
    return 0;
}

static void design_text(const tn_space *sp, const double *x, int from, int to, char *buf,
                        size_t size) {
    buf[0] = 0;
    for (int k = from; k < to; k++) {
        size_t l = strlen(buf);
        snprintf(buf + l, size - l, "%s%s = %.4g%s%s", k > from ? ", " : "", sp->name[k], x[k],
                 strcmp(sp->unit[k], "-") ? " " : "", strcmp(sp->unit[k], "-") ? sp->unit[k] : "");
    }
}

int tn_plot_sim(tn_context *ctx, const tn_runtime *rt, tn_sim *sim, const double *design,
                const char *dir, const char *prefix, const char *gif, const tn_anim_opts *anim,
                int quiet, tn_sim_result *res) {
    memset(res, 0, sizeof *res);
    const tn_space *sp = tn_runtime_space(rt);
    tn_anim_opts a = anim ? *anim : tn_anim_defaults();
    int rc = tn_anim_check(ctx, &a);
    if (rc) return rc;
    /* the waveform's frequency: its first design variable (f, as every waveform's) */
    double f = sp->nmodel < sp->dim ? design[sp->nmodel] : NAN;
    if (!(f > 0) || !isfinite(f))
        return tn_error(ctx, TN_ERR_INVALID, "plot: the waveform's frequency %s = %g is not "
                        "positive", sp->nmodel < sp->dim ? sp->name[sp->nmodel] : "(none)", f);
    int dir_exists = 0, gif_dir_exists = 0;
    if (dir && (rc = check_dir(ctx, dir, "the plot folder", &dir_exists)) != 0) return rc;
    char gifdir[4096] = "";
    if (gif) {
        snprintf(gifdir, sizeof gifdir, "%s", gif);
        char *sl = strrchr(gifdir, '/');
        if (!sl) snprintf(gifdir, sizeof gifdir, ".");
        else if (sl == gifdir) gifdir[1] = 0;
        else *sl = 0;
        int in_dir = dir && strcmp(gifdir, dir) == 0;
        if (!in_dir && (rc = check_dir(ctx, gifdir, "the animation's folder", &gif_dir_exists)) != 0)
            return rc;
        if (!in_dir && !gif_dir_exists)
            return tn_error(ctx, TN_ERR_INVALID, "the animation's folder '%s' does not exist", gifdir);
    }
    trace d = { .ctx = ctx, .sim = sim, .period = 1.0 / f, .anim = gif ? &a : NULL };
    tn_sim_series_columns(sim, &d.ncols);
    rc = tn_sim_trace(sim, design, 0, trace_fn, &d, res);
    if (d.err) { /* not the simulation's failure: the figures' own, with its message */
        memset(res, 0, sizeof *res);
        rc = tn_error(ctx, d.err, "%s", d.msg);
    }
    if (rc) {
        trace_free(&d);
        return rc;
    }
    picture p;
    memset(&p, 0, sizeof p);
    p.d = &d;
    p.period = d.period;
    p.frame = -1;
    p.cols = tn_sim_series_columns(sim, NULL);
    p.mats = tn_sim_shape_materials(sim);
    while (p.mats && p.mats[p.nmats] && p.nmats < MAXMAT) p.nmats++;
    design_text(sp, design, 0, sp->dim, p.design, sizeof p.design);
    char wv[400];
    design_text(sp, design, sp->nmodel, sp->dim, wv, sizeof wv);
    snprintf(p.wave, sizeof p.wave, "waveform %s: %s", tn_sim_plugin_name(sim, TN_KIND_WAVEFORM), wv);
    snprintf(p.model, sizeof p.model, "model %s", tn_sim_plugin_name(sim, TN_KIND_MODEL));
    /* bad input found after the run, before anything is written */
    double from = d.t1 - d.period, to = d.t1;
    if (!isnan(a.from)) {
        from = a.from;
        to = a.to;
    }
    if (gif && (from < d.t0 - 1e-9 || to > d.t1 + 1e-9)) {
        trace_free(&d);
        return tn_error(ctx, TN_ERR_INVALID, "animation: the span [%g, %g] s is outside the run "
                        "[%g, %g] s", from, to, d.t0, d.t1);
    }
    if (gif && !d.npts) {
        trace_free(&d);
        return tn_error(ctx, TN_ERR_INVALID, "animation: model %s has no shape op (ABI 1.2), "
                        "nothing to animate", tn_sim_plugin_name(sim, TN_KIND_MODEL));
    }
    if (dir && !dir_exists && mkdir(dir, 0777) != 0 && errno != EEXIST) {
        trace_free(&d);
        return tn_error(ctx, TN_ERR_INVALID, "cannot create the plot folder '%s': %s", dir, strerror(errno));
    }
    /* figure 1 over two periods */
    p.nw = 801;
    p.wt = malloc((size_t)p.nw * sizeof *p.wt);
    p.wv = malloc((size_t)p.nw * 3 * sizeof *p.wv);
    if (!p.wt || !p.wv) rc = tn_error(ctx, TN_ERR_NOMEM, "no memory for figure 1");
    for (int i = 0; !rc && i < p.nw; i++) p.wt[i] = 2 * d.period * i / (p.nw - 1);
    if (!rc) rc = tn_sim_waveform(sim, design, p.nw, p.wt, p.wv);
    if (!rc && dir) rc = draw_both(ctx, dir, prefix, "fig1", 1000, 900, 1, 3, 1.0, draw_fig1, &p, quiet);
    int nr = d.ncols > 0 ? d.ncols : 1;
    if (!rc && dir) rc = draw_both(ctx, dir, prefix, "fig2", 1600, 300 * nr + 60, 2, nr, 0.9, draw_fig2, &p, quiet);
    if (!rc && dir && d.npts) {
        for (int k = 0; k < NPHASE; k++) {
            p.shape_idx[k] = nearest_shape(&d, d.t1 - d.period + d.period * k / NPHASE);
            p.shape_t[k] = d.st[p.shape_idx[k]];
        }
        shapes_window(&p, p.shape_idx, NPHASE);
        rc = draw_both(ctx, dir, prefix, "shapes", 1300, 900, 1, 1, 1.0, draw_shapes, &p, quiet);
    } else if (!rc && dir && !quiet) {
        printf("no shapes: model %s has no shape op (ABI 1.2)\n", tn_sim_plugin_name(sim, TN_KIND_MODEL));
    }
    if (!rc && gif) {
        rc = write_gif(ctx, gif, &p, &a, from, to);
        if (!rc && !quiet) printf("wrote %s (%d frames)\n", gif, a.frames);
    }
    free(p.wt);
    free(p.wv);
    trace_free(&d);
    return rc;
}

#endif
