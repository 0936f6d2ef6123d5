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
#include <tentacle/host/objectives.h>
#include <tentacle/host/report.h>

#include "plot_io.h"

#ifndef TN_HAVE_PLPLOT

int tn_plot_folder(tn_context *ctx, const char *dir) {
    (void)dir;
    return tn_error(ctx, TN_ERR_UNSUPPORTED, "plot: this libtentacle was built without PLplot "
                    "(install libplplot-dev and plplot-driver-cairo, and rebuild)");
}

#else

#include <jansson.h>
#include <plplot.h>
#include <pthread.h>

/* PLplot's state is process-wide. */

#define PL_MAXV 32

/* Colours of cmap0 (0 is the white background, 1 black for axes and text). */
enum { C_BG = 0, C_FG = 1, C_BLUE = 2, C_ORANGE = 3, C_GREEN = 4, C_RED = 5, C_GREY = 6,
       C_LIGHT = 7 };

#define PL_MAXO 16

/* A declared name with its unit, from summary.json. */
typedef struct pl_named {
    char name[64], unit[32];
    int max;  /* objectives: 1 maximised, 0 minimised */
} pl_named;

typedef struct plot_data {
    tn_csv hist, front, sweeps;
    double tol;
    char hv_unit[128];
    /* the declared objectives and outputs (summary.json) */
    int nobj, nout;
    pl_named obj[PL_MAXO], out[PL_MAXO];
    pl_named var_decl[PL_MAXV];
    int nvar_decl;
    char colour[64];  /* the output figure 5 colours by, "" for none */
    char cons[256];   /* summary.json's constraints, "label <= value, ..."; "": none */
    int obj_max[PL_MAXO];  /* 1: the objective is maximised */
    /* history columns */
    int h_it, h_train, h_val, h_dhv;
    /* front columns */
    int nv;
    int f_var[PL_MAXV];
    int f_pred[PL_MAXO], f_sim[PL_MAXO], f_col;
    /* sweeps */
    int s_opt, s_var, s_val, s_obj[PL_MAXO];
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
        tn_log(ctx, TN_LOG_WARN, "plot: no '%s': the tolerance line is drawn at 0.01 [%s]", path, d->hv_unit);
        return;
    }
    tn_config *cfg = tn_config_new();
    tn_context *sub = tn_context_clone(ctx);
    if (!cfg || !sub || tn_config_read_file(cfg, sub, path)) {
        tn_log(ctx, TN_LOG_WARN, "plot: cannot read '%s' (%s): the tolerance line is drawn at "
               "0.01 [%s]", path, sub ? tn_errmsg(sub) : "out of memory", d->hv_unit);
    } else {
        const tn_config_entry *e = tn_config_find(cfg, "active", "hv_tolerance");
        if (e) {
            char *end;
            double t = strtod(e->value, &end);
            if (end != e->value && isfinite(t) && t > 0) d->tol = t;
        }
        e = tn_config_find(cfg, "plot", "colour");
        if (e) snprintf(d->colour, sizeof d->colour, "%s", e->value);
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
    return (l > 5 && strcmp(n + l - 5, "_pred") == 0) || (l > 4 && strcmp(n + l - 4, "_sim") == 0);
}

/* An array of {name, unit} at root[key] of summary.json. */
static int read_named(tn_context *ctx, const char *file, json_t *root, const char *key, int max,
                      pl_named *v, int *n) {
    json_t *a = json_object_get(root, key);
    *n = 0;
    if (!json_is_array(a) || (int)json_array_size(a) > max)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s\" is missing, not an array or longer than %d",
                        file, key, max);
    size_t i;
    json_t *o;
    json_array_foreach(a, i, o) {
        json_t *nm = json_object_get(o, "name"), *u = json_object_get(o, "unit");
        if (!json_is_string(nm))
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s[%zu].name\" is missing or not a string",
                            file, key, i);
        snprintf(v[*n].name, sizeof v[*n].name, "%s", json_string_value(nm));
        snprintf(v[*n].unit, sizeof v[*n].unit, "%s", json_is_string(u) ? json_string_value(u) : "");
        json_t *sense = json_object_get(o, "sense");
        v[*n].max = !json_is_string(sense) || strcmp(json_string_value(sense), "min") != 0;
        (*n)++;
    }
    return 0;
}

/* The declared objectives, outputs, variables and the hypervolume's unit. */
static int read_summary(tn_context *ctx, const char *dir, plot_data *d) {
    char path[4096];
    snprintf(path, sizeof path, "%s/summary.json", dir);
    json_error_t je;
    json_t *root = json_load_file(path, 0, &je);
    if (!root) return tn_error(ctx, access(path, R_OK) ? TN_ERR_IO : TN_ERR_INVALID, "cannot read '%s': %s", path, je.text);
    int rc = read_named(ctx, path, root, "objectives", PL_MAXO, d->obj, &d->nobj);
    if (!rc) rc = read_named(ctx, path, root, "outputs", PL_MAXO, d->out, &d->nout);
    if (!rc) rc = read_named(ctx, path, root, "variables", PL_MAXV, d->var_decl, &d->nvar_decl);
    if (!rc && d->nobj == 0) rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"objectives\" is empty", path);
    for (int j = 0; j < d->nobj; j++) d->obj_max[j] = d->obj[j].max;
    json_t *u = json_object_get(root, "hv_unit");
    snprintf(d->hv_unit, sizeof d->hv_unit, "%s", json_is_string(u) ? json_string_value(u) : "");
    json_t *jc = json_object_get(root, "constraints");
    size_t len = 0;
    for (size_t i = 0; json_is_array(jc) && i < json_array_size(jc) && len < sizeof d->cons; i++) {
        json_t *o = json_array_get(jc, i);
        const char *name = json_string_value(json_object_get(o, "output")), *op = json_string_value(json_object_get(o, "op"));
        const char *unit = json_string_value(json_object_get(o, "unit"));
        json_t *v = json_object_get(o, "value");
        if (!name || !op || !json_is_number(v)) continue;
        char label[128];
        tn_label(name, unit, label, sizeof label);
        len += (size_t)snprintf(d->cons + len, sizeof d->cons - len, "%s%s %s %g", len ? ", " : "", label, op, json_number_value(v));
    }
    json_decref(root);
    return rc;
}

/* "name [unit]" of a variable, objective or output from its declaration. */
static void label_of(const plot_data *d, const char *name, char *buf, size_t n) {
    for (int i = 0; i < d->nvar_decl; i++)
        if (!strcmp(d->var_decl[i].name, name)) {
            tn_label(name, d->var_decl[i].unit, buf, n);
            return;
        }
    for (int i = 0; i < d->nout; i++)
        if (!strcmp(d->out[i].name, name)) {
            tn_label(name, d->out[i].unit, buf, n);
            return;
        }
    snprintf(buf, n, "%s", name);
}

static void stem_of(const plot_data *d, int j, char *buf, size_t n) {
    tn_label_stem(d->obj[j].name, d->obj[j].unit, buf, n);
}

static int read_data(tn_context *ctx, const char *dir, plot_data *d) {
    char path[4096], col[160];
    memset(d, 0, sizeof *d);
    int rc = read_summary(ctx, dir, d);
    if (rc) return rc;
    snprintf(path, sizeof path, "%s/history.csv", dir);
    rc = tn_csv_read(ctx, path, &d->hist);
    if (!rc) rc = need_col(ctx, &d->hist, path, "iteration", &d->h_it);
    if (!rc) rc = need_col(ctx, &d->hist, path, "train_loss", &d->h_train);
    if (!rc) rc = need_col(ctx, &d->hist, path, "val_loss", &d->h_val);
    if (!rc) rc = need_col(ctx, &d->hist, path, "delta_hv", &d->h_dhv);
    if (rc) return rc;

    snprintf(path, sizeof path, "%s/pareto.csv", dir);
    rc = tn_csv_read(ctx, path, &d->front);
    for (int j = 0; !rc && j < d->nobj; j++) {
        snprintf(col, sizeof col, "%s_pred", d->obj[j].name);
        rc = need_col(ctx, &d->front, path, col, &d->f_pred[j]);
        snprintf(col, sizeof col, "%s_sim", d->obj[j].name);
        d->f_sim[j] = tn_csv_col(&d->front, col);
    }
    if (rc) return rc;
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
    for (int j = 0; !rc && j < d->nobj; j++) rc = need_col(ctx, &d->sweeps, path, d->obj[j].name, &d->s_obj[j]);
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
    /* the colour: [plot] colour, or the first reported-only output; its simulated column */
    if (!d->colour[0])
        for (int k = 0; k < d->nout && !d->colour[0]; k++) {
            int isobj = 0;
            for (int j = 0; j < d->nobj; j++) isobj |= strcmp(d->obj[j].name, d->out[k].name) == 0;
            if (!isobj) snprintf(d->colour, sizeof d->colour, "%s", d->out[k].name);
        }
    d->f_col = -1;
    if (d->colour[0]) {
        snprintf(col, sizeof col, "%s_sim", d->colour);
        d->f_col = tn_csv_col(&d->front, col);
        if (d->f_col < 0) {
            snprintf(col, sizeof col, "%s_pred", d->colour);
            d->f_col = tn_csv_col(&d->front, col);
        }
        if (d->f_col < 0)
            return tn_error(ctx, TN_ERR_INVALID, "[plot] colour = %s: '%s/pareto.csv' has no column "
                            "\"%s_sim\"", d->colour, dir, d->colour);
    }
    return 0;
}

static void free_data(plot_data *d) {
    tn_csv_free(&d->hist);
    tn_csv_free(&d->front);
    tn_csv_free(&d->sweeps);
}

/* ---- drawing helpers ---- */

/* Widens [*lo, *hi] about its middle when it is too narrow for ticks: a span below 1e-9 of its
 * magnitude (a range one ulp wide, or none) would give a tick step PLplot cannot step by. */
static void ensure_span(double *lo, double *hi) {
    double a = *lo, b = *hi;
    if (!isfinite(a) || !isfinite(b)) {
        *lo = 0;
        *hi = 1;
        return;
    }
    if (b - a > 1e-9 * fmax(fabs(a), fabs(b))) return;
    double mid = 0.5 * a + 0.5 * b, w = fabs(mid) > 0 ? 0.1 * fabs(mid) : 1;
    *lo = mid - w;
    *hi = mid + w;
}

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
    if (b - a <= 1e-9 * fmax(fabs(a), fabs(b))) {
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
    ensure_span(&x0, &x1);
    ensure_span(&y0, &y1);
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
    char yl[160];
    snprintf(yl, sizeof yl, "|#gDHV| [%s]", d->hv_unit);
    frame(vp, x0, x1, y0, y1, 1, "iteration", yl, "Hypervolume change");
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
        char tl[200];
        snprintf(tl, sizeof tl, "tol. %g [%s]", d->tol, d->hv_unit);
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

/* ---- figure 5: the final front, coloured by an output ---- */

static void set_cmap1(void) {
    /* viridis, by five control points */
    PLFLT pos[5] = { 0, 0.25, 0.5, 0.75, 1 };
    PLFLT r[5] = { 68 / 255.0, 59 / 255.0, 33 / 255.0, 94 / 255.0, 253 / 255.0 };
    PLFLT g[5] = { 1 / 255.0, 82 / 255.0, 145 / 255.0, 201 / 255.0, 231 / 255.0 };
    PLFLT b[5] = { 84 / 255.0, 139 / 255.0, 140 / 255.0, 98 / 255.0, 37 / 255.0 };
    plscmap1n(256);
    plscmap1l(1, 5, pos, r, g, b, NULL);
}

/* A vertical colour bar of cmap1 from p0 to p1, labelled, at position (PL_POSITION_*) of the
 * current viewport. */
static void colour_bar(const char *label, double p0, double p1, int position) {
    PLFLT w, h;
    PLINT lopt[1] = { PL_COLORBAR_LABEL_RIGHT };
    const char *labels[1] = { label };
    const char *axopt[1] = { "bcvtm" };
    PLFLT ticks[1] = { 0.0 };
    PLINT subt[1] = { 0 }, nval[1] = { 2 };
    PLFLT vals[2] = { p0, p1 };
    const PLFLT *values[1] = { vals };
    plcol0(C_FG);
    plwidth(1.0);
    plcolorbar(&w, &h, PL_COLORBAR_GRADIENT | PL_COLORBAR_ORIENT_TOP, position, 0.02, 0.0, 0.04, 1.0, C_BG, C_FG, 1,
               0, 0, C_FG, 1.0, 1, lopt, labels, 1, axopt, ticks, subt, nval, values);
}

/* One panel of figure 5: objective yj against objective xj on the subpage sub, coloured by
 * pw (NAN: grey); the legend and the colour bar on the first panel only. */
static void fig5_panel(const plot_data *d, int sub, int xj, int yj, int first, const double *pw,
                       double p0, double p1) {
    int n = d->front.nrows;
    double *tp = vec(n), *vp = vec(n), *ts = vec(n), *vs = vec(n);
    if (!tp || !vp || !ts || !vs) goto done;
    col_values(&d->front, d->f_pred[xj], tp);
    col_values(&d->front, d->f_pred[yj], vp);
    col_values(&d->front, d->f_sim[xj], ts);
    col_values(&d->front, d->f_sim[yj], vs);
    int nsim = 0;
    for (int i = 0; i < n; i++) nsim += isfinite(ts[i]) && isfinite(vs[i]);
    double x0, x1, y0, y1, a, b;
    int nfin = range_of(n, tp, 0, &x0, &x1);
    range_of(n, vp, 0, &y0, &y1);
    if (nsim) {
        range_of(n, ts, 0, &a, &b);
        range_merge(&x0, &x1, a, b);
        range_of(n, vs, 0, &a, &b);
        range_merge(&y0, &y1, a, b);
    }
    static const double vpt[4] = { 0.12, 0.80, 0.12, 0.91 };
    char xl[160], yl[160], title[480], cl[160] = "";
    label_of(d, d->obj[xj].name, xl, sizeof xl);
    label_of(d, d->obj[yj].name, yl, sizeof yl);
    if (d->f_col >= 0) label_of(d, d->colour, cl, sizeof cl);
    /* constrained: the constraints in the title (the colour bar keeps its own label) */
    if (d->cons[0]) snprintf(title, sizeof title, "Feasible front: %s", d->cons);
    else if (d->f_col >= 0) snprintf(title, sizeof title, "Final Pareto front, coloured by %s", cl);
    else snprintf(title, sizeof title, "Final Pareto front");
    pladv(sub);
    frame(vpt, x0, x1, y0, y1, 0, xl, yl, title);
    if (nfin == 0) note("no front point");
    if (d->nobj == 2) series_line(n, tp, vp, 0, C_LIGHT, 1.5);
    PLFLT def, ht;
    plgchr(&def, &ht);
    double scale = def > 0 ? ht / def : 1;
    plschr(0, 1.3 * scale);
    for (int i = 0; i < n; i++) {
        if (!isfinite(tp[i]) || !isfinite(vp[i])) continue;
        if (pw && isfinite(pw[i])) plcol1((pw[i] - p0) / (p1 - p0));
        else if (pw) plcol0(C_GREY);
        else plcol0(C_BLUE);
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
    if (first) {
        char lt[240];
        if (pw) snprintf(lt, sizeof lt, "predicted (colour: %s; grey: not simulated)", cl);
        else snprintf(lt, sizeof lt, "predicted");
        const char *text[2] = { lt, "simulated" };
        int col[2] = { C_BLUE, C_FG }, line[2] = { 0, 0 };
        const char *g[2] = { "●", "◇" };
        const double size[2] = { 1.3, 1.8 };
        legend(nsim ? 2 : 1, text, col, line, g,
               PL_POSITION_TOP | PL_POSITION_RIGHT | PL_POSITION_INSIDE, size);
    }
    if (first && pw) colour_bar(cl, p0, p1, PL_POSITION_RIGHT | PL_POSITION_OUTSIDE | PL_POSITION_VIEWPORT);
done:
    free(tp);
    free(vp);
    free(ts);
    free(vs);
}

/* Figure 5: the final front; two objectives one scatter, more a lower-triangular matrix of
 * pairwise scatters (row r: objective r + 1, column c: objective c). */
static void draw_fig5(const plot_data *d) {
    int n = d->front.nrows, m = d->nobj;
    double *pw = d->f_col >= 0 ? vec(n) : NULL;
    double p0 = INFINITY, p1 = -INFINITY;
    if (pw) {
        col_values(&d->front, d->f_col, pw);
        for (int i = 0; i < n; i++)
            if (isfinite(pw[i])) {
                if (pw[i] < p0) p0 = pw[i];
                if (pw[i] > p1) p1 = pw[i];
            }
        if (!(p0 <= p1)) p0 = 0, p1 = 1;
        if (p1 - p0 < 1e-12) p0 -= 0.5, p1 += 0.5;
    }
    if (m < 2) {
        pladv(1);
        static const double vpt[4] = { 0.12, 0.80, 0.12, 0.91 };
        frame(vpt, 0, 1, 0, 1, 0, "", "", "one objective: no front to draw");
        note("a single objective has a single best design (table 3)");
    } else if (m == 2) fig5_panel(d, 1, 0, 1, 1, pw, p0, p1);
    else {
        for (int r = 0; r < m - 1; r++)
            for (int c = 0; c <= r; c++) fig5_panel(d, 1 + r * (m - 1) + c, c, r + 1, 0, pw, p0, p1);
        /* the legend and the colour bar in the empty top-right panel */
        pladv(m - 1);
        if (pw) {  /* drawn as filled bands: a vertical bar of cmap1 with its own axis */
            char cl[160];
            label_of(d, d->colour, cl, sizeof cl);
            plvpor(0.12, 0.18, 0.12, 0.91);
            plwind(0, 1, p0, p1);
            for (int k = 0; k < 64; k++) {
                double y0 = p0 + (p1 - p0) * k / 64.0, y1 = p0 + (p1 - p0) * (k + 1) / 64.0;
                PLFLT fx[4] = { 0, 1, 1, 0 }, fy[4] = { y0, y0, y1, y1 };
                plcol1((k + 0.5) / 64.0);
                plfill(4, fx, fy);
            }
            plcol0(C_FG);
            plwidth(1.0);
            plbox("bc", 0, 0, "bcmstv", nice_step(p1 - p0, 5), 0);
            plmtex("r", 5.0, 0.5, 0.5, cl);
        }
        const char *text[2] = { pw ? "predicted (grey: not simulated)" : "predicted", "simulated" };
        int col[2] = { pw ? C_GREY : C_BLUE, C_FG }, line[2] = { 0, 0 };
        const char *g[2] = { "●", "◇" };
        const double size[2] = { 1.3, 1.8 };
        plvpor(0.45, 0.95, 0.12, 0.91);
        legend(2, text, col, line, g, PL_POSITION_TOP | PL_POSITION_LEFT | PL_POSITION_INSIDE, size);
    }
    free(pw);
}

/* The configured bounds of a design variable, padded (and widened when too narrow for ticks),
 * when [design] gives them. */
static int bounds_of(const plot_data *d, const char *name, double *x0, double *x1) {
    for (int k = 0; k < d->nv; k++)
        if (strcmp(d->front.names[d->f_var[k]], name) == 0 && isfinite(d->lo[k])) {
            double lo = d->lo[k], hi = d->hi[k];
            ensure_span(&lo, &hi);
            double p = 0.04 * (hi - lo);
            *x0 = lo - p;
            *x1 = hi + p;
            return 1;
        }
    return 0;
}

/* The viewport of a small panel in a grid. */
static const double grid_vp[4] = { 0.24, 0.95, 0.20, 0.86 };

/* ---- figure 6: each design variable against the objectives along the front ---- */

static void draw_fig6(const plot_data *d) {
    int n = d->front.nrows;
    double *x = vec(n), *obj = vec(n), *sim = vec(n);
    if (!x || !obj || !sim) goto done;
    for (int row = 0; row < d->nobj; row++) {
        col_values(&d->front, d->f_pred[row], obj);
        col_values(&d->front, d->f_sim[row], sim);
        double y0, y1, a, b;
        range_of(n, obj, 0, &y0, &y1);
        range_of(n, sim, 0, &a, &b);
        for (int i = 0; i < n; i++)
            if (isfinite(sim[i])) {
                range_merge(&y0, &y1, a, b);
                break;
            }
        char yl[160], stem[64];
        label_of(d, d->obj[row].name, yl, sizeof yl);
        stem_of(d, row, stem, sizeof stem);
        for (int k = 0; k < d->nv; k++) {
            col_values(&d->front, d->f_var[k], x);
            const char *name = d->front.names[d->f_var[k]];
            double x0, x1;
            if (!bounds_of(d, name, &x0, &x1)) range_of(n, x, 0, &x0, &x1);
            char title[160], xl[160];
            snprintf(title, sizeof title, "front: %s vs %s", stem, name);
            label_of(d, name, xl, sizeof xl);
            pladv(1 + row * d->nv + k);
            frame(grid_vp, x0, x1, y0, y1, 0, xl, yl, title);
            if (n == 0) note("empty front");
            series_marks(n, x, obj, 0, row % 2 ? C_ORANGE : C_BLUE, "●", 1.2);
            series_marks(n, x, sim, 0, C_FG, "◇", 1.6);
        }
    }
done:
    free(x);
    free(obj);
    free(sim);
}

/* ---- figure 7: the surrogate's sweeps around each optimum ---- */

static void draw_fig7(const plot_data *d) {
    int n = d->sweeps.nrows;
    double *x = vec(n), *y = vec(n);
    if (!x || !y) goto done;
    int nv = d->nsv > 0 ? d->nsv : 1;
    for (int row = 0; row < d->nobj; row++) {
        char ylab[160], stem[64];
        label_of(d, d->obj[row].name, ylab, sizeof ylab);
        stem_of(d, row, stem, sizeof stem);
        for (int k = 0; k < nv; k++) {
            int m = 0;
            for (int r = 0; r < n && d->nsv; r++) {
                if (strcmp(tn_csv_cell(&d->sweeps, r, d->s_opt), d->obj[row].name) != 0 ||
                    strcmp(tn_csv_cell(&d->sweeps, r, d->s_var), d->sweep_var[k]) != 0)
                    continue;
                x[m] = tn_csv_num(&d->sweeps, r, d->s_val);
                y[m++] = tn_csv_num(&d->sweeps, r, d->s_obj[row]);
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
            char title[200];
            char xl[160];
            snprintf(title, sizeof title, "predicted %s, %s varied", stem, name);
            label_of(d, name, xl, sizeof xl);
            pladv(1 + row * nv + k);
            frame(grid_vp, x0, x1, y0, y1, 0, xl, ylab, title);
            if (m == 0) note("no sweep");
            int colour = row % 2 ? C_ORANGE : C_BLUE;
            series_line(m, x, y, 0, colour, 2.5);
            int best = -1, mx = d->obj_max[row];
            for (int i = 0; i < m; i++)
                if (isfinite(y[i]) && (best < 0 || (mx ? y[i] > y[best] : y[i] < y[best]))) best = i;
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

/* One figure of an output folder on its stream (tn_plot_file). */
typedef struct fig_job {
    const plot_data *d;
    const plot_fig *fg;
} fig_job;

static void draw_job(const void *user) {
    const fig_job *j = user;
    set_cmap0();
    set_cmap1();
    plschr(0, j->fg->chr);
    plfont(1);
    j->fg->draw(j->d);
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
    int nv6 = d.nv, nv7 = d.nsv > 0 ? d.nsv : 1, m = d.nobj, k5 = m > 2 ? m - 1 : 1;
    plot_fig figs[4] = {
        { "fig4", 1600, 600, 2, 1, 0.9, draw_fig4 },
        { "fig5", 1000 * k5 - 200 * (k5 - 1), 720 * k5, k5, k5, m > 2 ? 0.8 : 1.0, draw_fig5 },
        { "fig6", 400 * nv6, 400 * m, nv6, m, 0.85, draw_fig6 },
        { "fig7", 400 * nv7, 400 * m, nv7, m, 0.85, draw_fig7 },
    };
    static const char *const dev[2][2] = { { "pngcairo", "png" }, { "svgcairo", "svg" } };
    for (int i = 0; i < 4 && !rc; i++)
        for (int j = 0; j < 2 && !rc; j++) {
            char path[4200];
            snprintf(path, sizeof path, "%s/%s.%s", figdir, figs[i].name, dev[j][1]);
            fig_job job = { &d, &figs[i] };
            if (tn_interrupted()) rc = tn_error(ctx, TN_ERR_INTERRUPTED, "interrupted while plotting");
            else rc = tn_plot_file(ctx, dev[j][0], path, figs[i].width, figs[i].height, figs[i].nx,
                                   figs[i].ny, draw_job, &job);
        }
    free_data(&d);
    return rc;
}

#endif
