/* The report of an output folder: the paper's tables 3 and 4, the iteration history and the
 * study's counts, as aligned text or Markdown, built in memory before anything is printed. */
#define _POSIX_C_SOURCE 200809L

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include <tentacle/host/report.h>

#define REP_MAXV 32    /* design variables */
#define REP_MAXC 40    /* columns of a table */
#define REP_CELL 96

/* A table of text cells; row 0 is the header. */
typedef struct rep_table {
    int ncols, nrows;
    char (*cell)[REP_MAXC][REP_CELL];
    int left[REP_MAXC];  /* left-aligned column */
} rep_table;

typedef struct rep_best {
    int present;
    int nv;
    char name[REP_MAXV][64];
    double value[REP_MAXV];
    double thrust, velocity;
} rep_best;

typedef struct rep_stats {
    double min, max, mean;
} rep_stats;

typedef struct rep_summary {
    rep_best best[2];     /* thrust, velocity */
    rep_stats stats[2];
    long iterations, samples, failed;
    int has_failed;
    double hv, wall;
    char stop[256];
} rep_summary;

static const char *const obj_key[2] = { "thrust_mN", "velocity_cms" };

const char *tn_report_label(const char *name) {
    static const char *const map[][2] = {
        { "l", "l [m]" }, { "c", "c [-]" }, { "f", "f [Hz]" }, { "A", "A [deg]" },
        { "duty", "duty [-]" }, { "thrust_mN", "thrust [mN]" },
        { "velocity_cms", "velocity [cm/s]" }, { "power_mW", "power [mW]" },
        { "thrust", "thrust [mN]" }, { "velocity", "velocity [cm/s]" },
        { "power", "power [mW]" }, { "hv_mW", "HV [mW]" },
    };
    for (size_t i = 0; i < sizeof map / sizeof map[0]; i++)
        if (strcmp(map[i][0], name) == 0) return map[i][1];
    return name;
}

/* A design variable's value with the paper's precision. */
static void fmt_var(char *buf, size_t n, const char *name, double v) {
    if (!isfinite(v)) snprintf(buf, n, "-");
    else if (strcmp(name, "A") == 0) snprintf(buf, n, "%.1f", v);
    else if (!strcmp(name, "l") || !strcmp(name, "c") || !strcmp(name, "f"))
        snprintf(buf, n, "%.3f", v);
    else snprintf(buf, n, "%.4g", v);
}

static void fmt_num(char *buf, size_t n, const char *fmt, double v) {
    if (!isfinite(v)) snprintf(buf, n, "-");
    else snprintf(buf, n, fmt, v);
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

static int read_best(tn_context *ctx, const char *file, json_t *root, const char *key,
                     rep_best *b) {
    memset(b, 0, sizeof *b);
    b->thrust = b->velocity = NAN;
    json_t *o = json_object_get(root, key);
    if (!o) return tn_error(ctx, TN_ERR_INVALID, "'%s': missing \"%s\"", file, key);
    if (json_is_null(o)) return 0;  /* no successful simulation */
    if (!json_is_object(o))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s\" is not an object", file, key);
    char path[80];
    snprintf(path, sizeof path, "%s.", key);
    json_t *d = json_object_get(o, "design");
    if (!json_is_object(d))
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s.design\" is missing or not an object",
                        file, key);
    const char *name;
    json_t *val;
    json_object_foreach(d, name, val) {
        if (b->nv == REP_MAXV)
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s.design\" has more than %d variables",
                            file, key, REP_MAXV);
        if (!json_is_number(val) && !json_is_null(val))
            return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s.design.%s\" is not a number", file,
                            key, name);
        snprintf(b->name[b->nv], sizeof b->name[0], "%s", name);
        b->value[b->nv++] = json_is_number(val) ? json_number_value(val) : NAN;
    }
    if (b->nv == 0)
        return tn_error(ctx, TN_ERR_INVALID, "'%s': \"%s.design\" is empty", file, key);
    int rc = get_num(ctx, file, o, path, "thrust_mN", 1, &b->thrust);
    if (!rc) rc = get_num(ctx, file, o, path, "velocity_cms", 1, &b->velocity);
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
    rc = read_best(ctx, file, root, "best_thrust", &s->best[0]);
    if (!rc) rc = read_best(ctx, file, root, "best_velocity", &s->best[1]);
    json_t *ps = json_object_get(root, "pareto_stats");
    if (!rc && !json_is_object(ps))
        rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"pareto_stats\" is missing or not an object",
                      file);
    for (int k = 0; k < 2 && !rc; k++) {
        json_t *o = json_object_get(ps, obj_key[k]);
        char path[64];
        snprintf(path, sizeof path, "pareto_stats.%s.", obj_key[k]);
        if (!json_is_object(o)) {
            rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"pareto_stats.%s\" is missing or not an "
                          "object", file, obj_key[k]);
            break;
        }
        rc = get_num(ctx, file, o, path, "min", 1, &s->stats[k].min);
        if (!rc) rc = get_num(ctx, file, o, path, "max", 1, &s->stats[k].max);
        if (!rc) rc = get_num(ctx, file, o, path, "mean", 1, &s->stats[k].mean);
    }
    if (!rc) rc = get_count(ctx, file, root, "iterations", 1, &s->iterations, NULL);
    if (!rc) rc = get_count(ctx, file, root, "samples", 1, &s->samples, NULL);
    if (!rc) rc = get_count(ctx, file, root, "failed", 0, &s->failed, &s->has_failed);
    if (!rc) rc = get_num(ctx, file, root, "", "hv_mW", 0, &s->hv);
    if (!rc) rc = get_num(ctx, file, root, "", "wall_s", 0, &s->wall);
    if (!rc) {
        json_t *sr = json_object_get(root, "stop_reason");
        if (!json_is_string(sr))
            rc = tn_error(ctx, TN_ERR_INVALID, "'%s': \"stop_reason\" is missing or not a string",
                          file);
        else
            snprintf(s->stop, sizeof s->stop, "%s", json_string_value(sr));
    }
done:
    json_decref(root);
    return rc;
}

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
            int l = (int)strlen(t->cell[r][c]);
            if (l > w[c]) w[c] = l;
        }
    }
    for (int r = 0; r < t->nrows; r++) {
        if (markdown) fputs("|", f);
        for (int c = 0; c < t->ncols; c++) {
            const char *s = t->cell[r][c];
            if (markdown) fprintf(f, " %s |", s);
            else if (t->left[c]) fprintf(f, "%s%-*s", c ? "  " : "  ", w[c], s);
            else fprintf(f, "  %*s", w[c], s);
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

/* Table 3: the best design per objective. */
static int table3(tn_context *ctx, FILE *f, const rep_summary *s, int flags) {
    static const char *const paper[2] = { "l=0.317 c=0.645 f=3.000 A=135.0",
                                          "l=0.171 c=0.815 f=1.435 A=67.5" };
    static const char *const rowname[2] = { "thrust", "velocity" };
    int paper_col = (flags & TN_REPORT_PAPER) != 0;
    /* the variables: the union of both designs' names, in order */
    char names[REP_MAXV][64];
    int nv = 0;
    for (int b = 0; b < 2; b++)
        for (int i = 0; i < s->best[b].nv; i++) {
            int seen = 0;
            for (int k = 0; k < nv; k++) seen |= strcmp(names[k], s->best[b].name[i]) == 0;
            if (!seen && nv < REP_MAXV) snprintf(names[nv++], sizeof names[0], "%s", s->best[b].name[i]);
        }
    rep_table t;
    int rc = table_init(ctx, &t, 1 + nv + 2 + paper_col, 2);
    if (rc) return rc;
    t.left[0] = 1;
    snprintf(cellp(&t, 0, 0), REP_CELL, "best");
    for (int k = 0; k < nv; k++) snprintf(cellp(&t, 0, 1 + k), REP_CELL, "%s", tn_report_label(names[k]));
    snprintf(cellp(&t, 0, 1 + nv), REP_CELL, "thrust [mN]");
    snprintf(cellp(&t, 0, 2 + nv), REP_CELL, "velocity [cm/s]");
    if (paper_col) {
        snprintf(cellp(&t, 0, 3 + nv), REP_CELL, "paper");
        t.left[3 + nv] = 1;
    }
    for (int b = 0; b < 2; b++) {
        const rep_best *bb = &s->best[b];
        snprintf(cellp(&t, 1 + b, 0), REP_CELL, "%s", rowname[b]);
        for (int k = 0; k < nv; k++) {
            double v = NAN;
            for (int i = 0; i < bb->nv; i++)
                if (strcmp(bb->name[i], names[k]) == 0) v = bb->value[i];
            fmt_var(cellp(&t, 1 + b, 1 + k), REP_CELL, names[k], v);
        }
        fmt_num(cellp(&t, 1 + b, 1 + nv), REP_CELL, "%.2f", bb->thrust);
        fmt_num(cellp(&t, 1 + b, 2 + nv), REP_CELL, "%.2f", bb->velocity);
        if (paper_col) snprintf(cellp(&t, 1 + b, 3 + nv), REP_CELL, "%s", paper[b]);
    }
    heading(f, flags & TN_REPORT_MARKDOWN, "Table 3: best design per objective (simulated)");
    table_print(f, &t, flags & TN_REPORT_MARKDOWN);
    free(t.cell);
    return 0;
}

/* Table 4: min, max and mean of each objective on the final front. */
static int table4(tn_context *ctx, FILE *f, const rep_summary *s, int flags) {
    static const char *const paper[2] = { "7.33 / 53.36 / 25.57", "5.29 / 7.67 / 6.35" };
    int paper_col = (flags & TN_REPORT_PAPER) != 0;
    rep_table t;
    int rc = table_init(ctx, &t, 4 + paper_col, 2);
    if (rc) return rc;
    t.left[0] = 1;
    snprintf(cellp(&t, 0, 0), REP_CELL, "objective");
    snprintf(cellp(&t, 0, 1), REP_CELL, "min");
    snprintf(cellp(&t, 0, 2), REP_CELL, "max");
    snprintf(cellp(&t, 0, 3), REP_CELL, "mean");
    if (paper_col) {
        snprintf(cellp(&t, 0, 4), REP_CELL, "paper (min / max / mean)");
        t.left[4] = 1;
    }
    for (int k = 0; k < 2; k++) {
        snprintf(cellp(&t, 1 + k, 0), REP_CELL, "%s", tn_report_label(obj_key[k]));
        fmt_num(cellp(&t, 1 + k, 1), REP_CELL, "%.2f", s->stats[k].min);
        fmt_num(cellp(&t, 1 + k, 2), REP_CELL, "%.2f", s->stats[k].max);
        fmt_num(cellp(&t, 1 + k, 3), REP_CELL, "%.2f", s->stats[k].mean);
        if (paper_col) snprintf(cellp(&t, 1 + k, 4), REP_CELL, "%s", paper[k]);
    }
    heading(f, flags & TN_REPORT_MARKDOWN, "Table 4: Pareto front statistics");
    table_print(f, &t, flags & TN_REPORT_MARKDOWN);
    free(t.cell);
    return 0;
}

static const char *history_format(const char *name) {
    if (!strcmp(name, "iteration") || !strcmp(name, "samples") || !strcmp(name, "epochs"))
        return "%.0f";
    if (!strcmp(name, "hv_mW")) return "%.4f";
    if (!strcmp(name, "delta_hv_mW")) return "%.4g";
    if (!strcmp(name, "train_loss") || !strcmp(name, "val_loss")) return "%.3e";
    if (!strcmp(name, "wall_s")) return "%.1f";
    return "%.6g";
}

static int history(tn_context *ctx, FILE *f, const tn_csv *h, int flags) {
    heading(f, flags & TN_REPORT_MARKDOWN, "Iteration history");
    if (h->nrows == 0) {
        fprintf(f, "%s(no iterations)\n", flags & TN_REPORT_MARKDOWN ? "" : "  ");
        return 0;
    }
    rep_table t;
    int rc = table_init(ctx, &t, h->ncols, h->nrows);
    if (rc) return rc;
    for (int c = 0; c < h->ncols; c++) {
        snprintf(cellp(&t, 0, c), REP_CELL, "%s", h->names[c]);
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
    if (isfinite(s->hv)) {
        fmt_num(buf, sizeof buf, "%.4f", s->hv);
        fprintf(f, "%sfinal hypervolume: %s mW\n", b, buf);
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
        rc = history(ctx, f, &h, flags);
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
