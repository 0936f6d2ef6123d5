/* The report of an output folder: tables 3 and 4 for the objectives and outputs summary.json
 * declares, the iteration history and the study's counts, as aligned text or Markdown, built in
 * memory before anything is printed. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_lazy.h"

#include <tentacle/host/report.h>

#include <tentacle/host/objectives.h>
#include "text_width.h"

#define REP_MAXV 32    /* design variables */
#define REP_MAXO 16    /* outputs */
#define REP_MAXC 48    /* columns of a table */
#define REP_CELL 96

/* A table of text cells; row 0 is the header. */
typedef struct rep_table {
    int ncols, nrows;
    char (*cell)[REP_MAXC][REP_CELL];
    int left[REP_MAXC];  /* left-aligned column */
} rep_table;

typedef struct rep_named {
    char name[64], unit[32];
    double lo, hi;         /* variables only; NAN when not given */
} rep_named;

typedef struct rep_best {
    int present;
    double var[REP_MAXV];  /* in the order of rep_summary.var; NAN when missing */
    double out[REP_MAXO];  /* in the order of rep_summary.out */
} rep_best;

typedef struct rep_stats {
    double min, max, mean;
} rep_stats;

typedef struct rep_summary {
    int nobj, nout, nvar;
    rep_named obj[REP_MAXO], out[REP_MAXO], var[REP_MAXV];
    int obj_out[REP_MAXO];  /* each objective's index among the outputs */
    rep_best best[REP_MAXO];
    rep_stats stats[REP_MAXO];
    long iterations, samples, failed;
    int has_failed;
    double hv, wall;
    char hv_unit[128];
    char stop[256];
    char cons[512];         /* "power [mW] <= 400, ..." of summary.json "constraints"; "": none */
    long verified, verified_feasible;
} rep_summary;

/* The optional "constraints" of summary.json as "label op value, ..." and the feasible count. */
static int read_constraints(tn_context *ctx, const char *file, json_t *root, rep_summary *s) {
    json_t *jc = json_object_get(root, "constraints");
    if (!jc) return 0;
    if (!json_is_array(jc)) return tn_error(ctx, TN_ERR_INVALID, "'%s': \"constraints\" is not an array", file);
    size_t len = 0;
    for (size_t i = 0; i < json_array_size(jc); i++) {
        json_t *o = json_array_get(jc, i);
        const char *name = json_string_value(json_object_get(o, "output"));
        const char *unit = json_string_value(json_object_get(o, "unit"));
        const char *op = json_string_value(json_object_get(o, "op"));
        json_t *v = json_object_get(o, "value");
        if (!name || !op || !json_is_number(v))
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"constraints\" entry %zu needs output, op and value", file, i);
        char label[128];
        tn_label(name, unit, label, sizeof label);
        if (len < sizeof s->cons)
            len += (size_t)snprintf(s->cons + len, sizeof s->cons - len, "%s%s %s %g", i ? ", " : "", label, op,
                                    json_number_value(v));
    }
    json_t *vf = json_object_get(root, "verified_feasible"), *vv = json_object_get(root, "verified");
    s->verified_feasible = json_is_integer(vf) ? (long)json_integer_value(vf) : -1;
    s->verified = json_is_integer(vv) ? (long)json_integer_value(vv) : -1;
    return 0;
}

/* A design variable's value: three decimals below 10, one fewer per decade of its upper
 * bound above (0.317, 3.000, 135.0 for l, f and A of the paper). */
static void fmt_var(char *buf, size_t n, const rep_named *v, double x) {
    if (!isfinite(x)) {
        snprintf(buf, n, "-");
        return;
    }
    double top = isfinite(v->hi) ? fmax(fabs(v->hi), isfinite(v->lo) ? fabs(v->lo) : 0) : fabs(x);
    int dec = 3;
    for (double t = top; t >= 10 && dec > 0; t /= 10) dec--;
    snprintf(buf, n, "%.*f", dec, x);
}

static void fmt_num(char *buf, size_t n, const char *fmt, double v) {
    if (!isfinite(v)) snprintf(buf, n, "-");
    else snprintf(buf, n, fmt, v);
}

/* An output's value: two decimals, or four significant digits below 1 in magnitude. */
static void fmt_out(char *buf, size_t n, double v) {
    fmt_num(buf, n, v != 0 && fabs(v) < 1 ? "%.4g" : "%.2f", v);
}

/* ---- summary.json ---- */

/* A number (or null for NaN) at obj[key]; missing is an error when required. */
static int get_num(tn_context *ctx, const char *file, json_t *obj, const char *path,
                   const char *key, int required, double *v) {
    json_t *j = json_object_get(obj, key);
    *v = NAN;
    if (!j) {
        if (!required) return 0;
        return tn_error(ctx, TN_ERR_INVALID, "'%s': missing \"%s%s\"", file, path, key);
    }
    if (json_is_null(j)) return 0;
    if (!json_is_number(j))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s%s\" is not a number", file, path, key);
    *v = json_number_value(j);
    return 0;
}

/* A string at obj[key] into buf; missing is an error when required. */
static int get_str(tn_context *ctx, const char *file, json_t *obj, const char *path,
                   const char *key, int required, char *buf, size_t n) {
    json_t *j = json_object_get(obj, key);
    buf[0] = 0;
    if (!j && !required) return 0;
    if (!json_is_string(j))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s%s\" is missing or not a string", file,
                        path, key);
    snprintf(buf, n, "%s", json_string_value(j));
    return 0;
}

/* An array of {name, unit[, lo, hi]} objects at root[key]. */
static int read_named(tn_context *ctx, const char *file, json_t *root, const char *key, int max,
                      rep_named *v, int *n) {
    json_t *a = json_object_get(root, key);
    *n = 0;
    if (!json_is_array(a))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s\" is missing or not an array", file, key);
    if ((int)json_array_size(a) > max)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s\" has more than %d entries", file, key, max);
    size_t i;
    json_t *o;
    json_array_foreach(a, i, o) {
        char path[80];
        snprintf(path, sizeof path, "%s[%zu].", key, i);
        if (!json_is_object(o))
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s[%zu]\" is not an object", file, key, i);
        rep_named *e = &v[(*n)++];
        int rc = get_str(ctx, file, o, path, "name", 1, e->name, sizeof e->name);
        if (!rc) rc = get_str(ctx, file, o, path, "unit", 0, e->unit, sizeof e->unit);
        if (!rc) rc = get_num(ctx, file, o, path, "lo", 0, &e->lo);
        if (!rc) rc = get_num(ctx, file, o, path, "hi", 0, &e->hi);
        if (rc) return rc;
        if (!e->name[0]) return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%sname\" is empty", file, path);
    }
    return 0;
}

static int find_named(const rep_named *v, int n, const char *name) {
    for (int i = 0; i < n; i++)
        if (strcmp(v[i].name, name) == 0) return i;
    return -1;
}

static int read_best(tn_context *ctx, const char *file, json_t *o, int j, rep_summary *s) {
    rep_best *b = &s->best[j];
    char path[96];
    snprintf(path, sizeof path, "best[%d].", j);
    for (int i = 0; i < REP_MAXV; i++) b->var[i] = NAN;
    for (int i = 0; i < REP_MAXO; i++) b->out[i] = NAN;
    if (!json_is_object(o))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d]\" is not an object", file, j);
    char name[64];
    int rc = get_str(ctx, file, o, path, "objective", 1, name, sizeof name);
    if (rc) return rc;
    if (strcmp(name, s->obj[j].name) != 0)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d].objective\" is '%s', not the "
                        "objective '%s'", file, j, name, s->obj[j].name);
    json_t *d = json_object_get(o, "design");
    if (json_is_null(d)) return 0;  /* no successful simulation */
    if (!json_is_object(d))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d].design\" is missing or not an "
                        "object", file, j);
    const char *key;
    json_t *val;
    json_object_foreach(d, key, val) {
        int k = find_named(s->var, s->nvar, key);
        if (k < 0)
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d].design.%s\" is not one of the "
                            "\"variables\"", file, j, key);
        if (!json_is_number(val) && !json_is_null(val))
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d].design.%s\" is not a number",
                            file, j, key);
        b->var[k] = json_is_number(val) ? json_number_value(val) : NAN;
    }
    json_t *ov = json_object_get(o, "outputs");
    if (!json_is_object(ov))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"best[%d].outputs\" is missing or not an "
                        "object", file, j);
    snprintf(path, sizeof path, "best[%d].outputs.", j);
    for (int k = 0; !rc && k < s->nout; k++)
        rc = get_num(ctx, file, ov, path, s->out[k].name, 1, &b->out[k]);
    b->present = 1;
    return rc;
}

static int get_count(tn_context *ctx, const char *file, json_t *root, const char *key,
                     int required, long *v, int *has) {
    json_t *j = json_object_get(root, key);
    *v = 0;
    if (has) *has = j != NULL;
    if (!j) return required ? tn_error(ctx, TN_ERR_INVALID, "'%s': missing \"%s\"", file, key) : 0;
    if (!json_is_integer(j) || json_integer_value(j) < 0)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s\" is not a count", file, key);
    *v = (long)json_integer_value(j);
    return 0;
}

static int read_summary(tn_context *ctx, const char *dir, rep_summary *s) {
    char file[4096];
    snprintf(file, sizeof file, "%s/summary.json", dir);
    memset(s, 0, sizeof *s);
    FILE *fp = fopen(file, "r");
    if (!fp) return tn_error(ctx, TN_ERR_IO, "cannot read '%s': %s", file, strerror(errno));
    json_error_t je;
    json_t *root = json_loadf(fp, 0, &je);
    fclose(fp);
    if (!root)
        return tn_error(ctx, TN_ERR_INVALID, "'%s' line %d: malformed JSON: %s", file, je.line,
                        je.text);
    int rc = 0;
    if (!json_is_object(root)) {
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s': not a JSON object", file);
        goto done;
    }
    rc = read_named(ctx, file, root, "variables", REP_MAXV, s->var, &s->nvar);
    if (!rc) rc = read_named(ctx, file, root, "outputs", REP_MAXO, s->out, &s->nout);
    if (!rc) rc = read_named(ctx, file, root, "objectives", REP_MAXO, s->obj, &s->nobj);
    if (!rc && s->nobj == 0) rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"objectives\" is empty", file);
    for (int j = 0; !rc && j < s->nobj; j++) {
        s->obj_out[j] = find_named(s->out, s->nout, s->obj[j].name);
        if (s->obj_out[j] < 0)
            rc = tn_error(ctx, TN_ERR_INVALID, "'%s': the objective '%s' is not one of the "
                          "\"outputs\"", file, s->obj[j].name);
    }
    json_t *best = json_object_get(root, "best");
    if (!rc && (!json_is_array(best) || (int)json_array_size(best) != s->nobj))
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"best\" is missing or not an array of one "
                      "entry per objective", file);
    for (int j = 0; !rc && j < s->nobj; j++) rc = read_best(ctx, file, json_array_get(best, (size_t)j), j, s);
    json_t *ps = json_object_get(root, "pareto_stats");
    if (!rc && !json_is_object(ps))
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"pareto_stats\" is missing or not an object",
                      file);
    for (int k = 0; k < s->nout && !rc; k++) {
        json_t *o = json_object_get(ps, s->out[k].name);
        char path[96];
        snprintf(path, sizeof path, "pareto_stats.%s.", s->out[k].name);
        if (!json_is_object(o)) {
            rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"pareto_stats.%s\" is missing or not an "
                          "object", file, s->out[k].name);
            break;
        }
        rc = get_num(ctx, file, o, path, "min", 1, &s->stats[k].min);
        if (!rc) rc = get_num(ctx, file, o, path, "max", 1, &s->stats[k].max);
        if (!rc) rc = get_num(ctx, file, o, path, "mean", 1, &s->stats[k].mean);
    }
    if (!rc) rc = get_count(ctx, file, root, "iterations", 1, &s->iterations, NULL);
    if (!rc) rc = get_count(ctx, file, root, "samples", 1, &s->samples, NULL);
    if (!rc) rc = get_count(ctx, file, root, "failed", 0, &s->failed, &s->has_failed);
    if (!rc) rc = get_num(ctx, file, root, "", "hv", 0, &s->hv);
    if (!rc) rc = get_str(ctx, file, root, "", "hv_unit", 0, s->hv_unit, sizeof s->hv_unit);
    if (!rc) rc = get_num(ctx, file, root, "", "wall_s", 0, &s->wall);
    if (!rc) rc = get_str(ctx, file, root, "", "stop_reason", 1, s->stop, sizeof s->stop);
    if (!rc) rc = read_constraints(ctx, file, root, s);
done:
    json_decref(root);
    return rc;
}

/* BEGIN the paper's comparison (the only place in core/ that knows the paper's output names;
 * tests/outputs/check_names.cmake enforces it). The paper's model: its objectives are the
 * paper's two outputs, in this order; only then does --paper add its columns. */
static int paper_model(const rep_summary *s) {
    return s->nobj == 2 && strcmp(s->obj[0].name, "thrust_mN") == 0 &&
           strcmp(s->obj[1].name, "velocity_cms") == 0;
}
/* END the paper's comparison */

/* ---- tables ---- */

static int table_init(tn_context *ctx, rep_table *t, int ncols, int nrows) {
    memset(t, 0, sizeof *t);
    if (ncols > REP_MAXC)
        return tn_error(ctx, TN_ERR_INVALID, "a table of %d columns (at most %d)", ncols, REP_MAXC);
    t->cell = calloc((size_t)nrows + 1, sizeof *t->cell);
    if (!t->cell) return tn_error(ctx, TN_ERR_NOMEM, "out of memory for a table");
    t->ncols = ncols;
    t->nrows = nrows + 1;
    return 0;
}

static char *cellp(rep_table *t, int row, int col) { return t->cell[row][col]; }

static void table_print(FILE *f, const rep_table *t, int markdown) {
    int w[REP_MAXC];
    for (int c = 0; c < t->ncols; c++) {
        w[c] = 3;
        for (int r = 0; r < t->nrows; r++) {
            int l = tn_text_width(t->cell[r][c]);
            if (l > w[c]) w[c] = l;
        }
    }
    for (int r = 0; r < t->nrows; r++) {
        if (markdown) fputs("|", f);
        for (int c = 0; c < t->ncols; c++) {
            const char *s = t->cell[r][c];
            if (markdown) fprintf(f, " %s |", s);
            else {
                fputs("  ", f);
                tn_text_pad(f, s, t->left[c] ? -w[c] : w[c]);
            }
        }
        fputs("\n", f);
        if (markdown && r == 0) {
            fputs("|", f);
            for (int c = 0; c < t->ncols; c++) fputs(t->left[c] ? ":---|" : "---:|", f);
            fputs("\n", f);
        }
    }
}

static void heading(FILE *f, int markdown, const char *title) {
    if (markdown) fprintf(f, "### %s\n\n", title);
    else fprintf(f, "%s\n", title);
}

/* Table 3: the best simulated design per objective, with every variable and output. */
static int table3(tn_context *ctx, FILE *f, const rep_summary *s, int flags) {
    static const char *const paper[2] = { "l=0.317 c=0.645 f=3.000 A=135.0",
                                          "l=0.171 c=0.815 f=1.435 A=67.5" };
    int paper_col = (flags & TN_REPORT_PAPER) && paper_model(s);
    int nv = s->nvar, no = s->nout;
    rep_table t;
    int rc = table_init(ctx, &t, 1 + nv + no + paper_col, s->nobj);
    if (rc) return rc;
    t.left[0] = 1;
    snprintf(cellp(&t, 0, 0), REP_CELL, "best");
    for (int k = 0; k < nv; k++) tn_label(s->var[k].name, s->var[k].unit, cellp(&t, 0, 1 + k), REP_CELL);
    for (int k = 0; k < no; k++) tn_label(s->out[k].name, s->out[k].unit, cellp(&t, 0, 1 + nv + k), REP_CELL);
    if (paper_col) {
        snprintf(cellp(&t, 0, 1 + nv + no), REP_CELL, "paper");
        t.left[1 + nv + no] = 1;
    }
    for (int j = 0; j < s->nobj; j++) {
        const rep_best *bb = &s->best[j];
        tn_label_stem(s->obj[j].name, s->obj[j].unit, cellp(&t, 1 + j, 0), REP_CELL);
        for (int k = 0; k < nv; k++) fmt_var(cellp(&t, 1 + j, 1 + k), REP_CELL, &s->var[k], bb->var[k]);
        for (int k = 0; k < no; k++) fmt_out(cellp(&t, 1 + j, 1 + nv + k), REP_CELL, bb->out[k]);
        if (paper_col) snprintf(cellp(&t, 1 + j, 1 + nv + no), REP_CELL, "%s", paper[j]);
    }
    char title[700];
    if (s->cons[0]) snprintf(title, sizeof title, "Table 3: best feasible design per objective (simulated; %s)", s->cons);
    else snprintf(title, sizeof title, "Table 3: best design per objective (simulated)");
    heading(f, flags & TN_REPORT_MARKDOWN, title);
    table_print(f, &t, flags & TN_REPORT_MARKDOWN);
    free(t.cell);
    return 0;
}

/* Table 4: min, max and mean of each output on the simulated front. */
static int table4(tn_context *ctx, FILE *f, const rep_summary *s, int flags) {
    static const char *const paper[2] = { "7.33 / 53.36 / 25.57", "5.29 / 7.67 / 6.35" };
    int paper_col = (flags & TN_REPORT_PAPER) && paper_model(s);
    rep_table t;
    int rc = table_init(ctx, &t, 4 + paper_col, s->nout);
    if (rc) return rc;
    t.left[0] = 1;
    snprintf(cellp(&t, 0, 0), REP_CELL, "output");
    snprintf(cellp(&t, 0, 1), REP_CELL, "min");
    snprintf(cellp(&t, 0, 2), REP_CELL, "max");
    snprintf(cellp(&t, 0, 3), REP_CELL, "mean");
    if (paper_col) {
        snprintf(cellp(&t, 0, 4), REP_CELL, "paper (min / max / mean)");
        t.left[4] = 1;
    }
    for (int k = 0; k < s->nout; k++) {
        tn_label(s->out[k].name, s->out[k].unit, cellp(&t, 1 + k, 0), REP_CELL);
        fmt_out(cellp(&t, 1 + k, 1), REP_CELL, s->stats[k].min);
        fmt_out(cellp(&t, 1 + k, 2), REP_CELL, s->stats[k].max);
        fmt_out(cellp(&t, 1 + k, 3), REP_CELL, s->stats[k].mean);
        int pj = -1;
        for (int j = 0; j < 2 && paper_col; j++) pj = s->obj_out[j] == k ? j : pj;
        if (paper_col) snprintf(cellp(&t, 1 + k, 4), REP_CELL, "%s", pj >= 0 ? paper[pj] : "");
    }
    char title[700];
    if (s->cons[0]) snprintf(title, sizeof title, "Table 4: feasible Pareto front statistics (simulated front designs; %s)", s->cons);
    else snprintf(title, sizeof title, "Table 4: Pareto front statistics (simulated front designs)");
    heading(f, flags & TN_REPORT_MARKDOWN, title);
    table_print(f, &t, flags & TN_REPORT_MARKDOWN);
    free(t.cell);
    return 0;
}

static const char *history_format(const char *name) {
    if (!strcmp(name, "iteration") || !strcmp(name, "samples") || !strcmp(name, "epochs") ||
        !strcmp(name, "new_designs"))
        return "%.0f";
    if (!strcmp(name, "hv")) return "%.4f";
    if (!strcmp(name, "delta_hv")) return "%.4g";
    if (!strcmp(name, "train_loss") || !strcmp(name, "val_loss")) return "%.3e";
    if (!strcmp(name, "wall_s")) return "%.1f";
    return "%.6g";
}

static int history(tn_context *ctx, FILE *f, const tn_csv *h, const rep_summary *s, int flags) {
    heading(f, flags & TN_REPORT_MARKDOWN, "Iteration history");
    if (h->nrows == 0) {
        fprintf(f, "%s(no iterations)\n", flags & TN_REPORT_MARKDOWN ? "" : "  ");
        return 0;
    }
    rep_table t;
    int rc = table_init(ctx, &t, h->ncols, h->nrows);
    if (rc) return rc;
    for (int c = 0; c < h->ncols; c++) {
        if (s->hv_unit[0] && (!strcmp(h->names[c], "hv") || !strcmp(h->names[c], "delta_hv")))
            snprintf(cellp(&t, 0, c), REP_CELL, "%.16s [%.64s]", h->names[c], s->hv_unit);
        else snprintf(cellp(&t, 0, c), REP_CELL, "%s", h->names[c]);
        const char *fmt = history_format(h->names[c]);
        for (int r = 0; r < h->nrows; r++) {
            double v = tn_csv_num(h, r, c);
            const char *raw = tn_csv_cell(h, r, c);
            if (isfinite(v)) snprintf(cellp(&t, 1 + r, c), REP_CELL, fmt, v);
            else if (isnan(v) && *raw && strcmp(raw, "nan") && strcmp(raw, "NaN"))
                snprintf(cellp(&t, 1 + r, c), REP_CELL, "%.*s", REP_CELL - 1, raw);
            else snprintf(cellp(&t, 1 + r, c), REP_CELL, "-");
        }
    }
    table_print(f, &t, flags & TN_REPORT_MARKDOWN);
    free(t.cell);
    return 0;
}

static void counts(FILE *f, const rep_summary *s, int flags) {
    const char *b = flags & TN_REPORT_MARKDOWN ? "- " : "";
    char buf[64];
    fprintf(f, "%ssamples: %ld", b, s->samples);
    if (s->has_failed) fprintf(f, " (failed: %ld)", s->failed);
    fprintf(f, "\n%siterations: %ld\n", b, s->iterations);
    if (s->cons[0]) fprintf(f, "%sconstraints: %s\n", b, s->cons);
    if (s->cons[0] && s->verified_feasible >= 0)
        fprintf(f, "%sfeasible by simulation: %ld of %ld verified front designs\n", b, s->verified_feasible, s->verified);
    if (isfinite(s->hv)) {
        fmt_num(buf, sizeof buf, "%.4f", s->hv);
        if (s->hv_unit[0]) fprintf(f, "%sfinal hypervolume: %s [%s]\n", b, buf, s->hv_unit);
        else fprintf(f, "%sfinal hypervolume: %s\n", b, buf);
    }
    fprintf(f, "%sstop reason: %s\n", b, s->stop);
    if (isfinite(s->wall)) fprintf(f, "%swall time: %.1f s\n", b, s->wall);
}

int tn_report_build(tn_context *ctx, const char *dir, int flags, char **text) {
    *text = NULL;
    rep_summary s;
    int rc = read_summary(ctx, dir, &s);
    if (rc) return rc;
    char path[4096];
    snprintf(path, sizeof path, "%s/history.csv", dir);
    tn_csv h;
    rc = tn_csv_read(ctx, path, &h);
    if (rc) return rc;
    if (tn_csv_col(&h, "iteration") < 0) {
        tn_csv_free(&h);
        return tn_error(ctx, TN_ERR_INVALID, "'%s': no column \"iteration\"", path);
    }
    char *buf = NULL;
    size_t len = 0;
    FILE *f = open_memstream(&buf, &len);
    if (!f) {
        tn_csv_free(&h);
        return tn_error(ctx, TN_ERR_NOMEM, "out of memory for the report");
    }
    int md = flags & TN_REPORT_MARKDOWN;
    if (md) fprintf(f, "## Study report: %s\n\n", dir);
    else fprintf(f, "Study report: %s\n\n", dir);
    rc = table3(ctx, f, &s, flags);
    if (!rc) {
        fputs("\n", f);
        rc = table4(ctx, f, &s, flags);
    }
    if (!rc) {
        fputs("\n", f);
        rc = history(ctx, f, &h, &s, flags);
    }
    if (!rc) {
        fputs("\n", f);
        counts(f, &s, flags);
    }
    fclose(f);
    tn_csv_free(&h);
    if (rc) {
        free(buf);
        return rc;
    }
    *text = buf;
    return 0;
}

int tn_report_folder_ex(tn_context *ctx, const char *dir, int flags, FILE *out) {
    char *text;
    int rc = tn_report_build(ctx, dir, flags, &text);
    if (rc) return rc;
    int bad = fputs(text, out) < 0 || fflush(out) != 0;
    free(text);
    return bad ? tn_error(ctx, TN_ERR_IO, "cannot write the report") : 0;
}

int tn_report_folder(tn_context *ctx, const char *dir, FILE *out) {
    return tn_report_folder_ex(ctx, dir, TN_REPORT_TEXT, out);
}
