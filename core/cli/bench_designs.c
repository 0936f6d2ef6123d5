/* The designs of `tentacle bench integrators`: --design, --designs FILE.csv, or the defaults. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <gsl/gsl_qrng.h>

#include <tentacle/host/report_csv.h>

#include "bench.h"

/* The built-in designs, by variable name: they span the paper's box (l [m], c, f [Hz],
 * A [deg]); the space's other variables sit at the centre of their range. */
static const char *const def_names[4] = { "l", "c", "f", "A" };
static const double def_designs[8][4] = {
    { 0.40, 0.40, 0.50, 60 },  /* the paper's figure 2 */
    { 0.10, 0.00, 0.10, 20 },  /* short, soft, slow, small */
    { 0.60, 1.00, 3.00, 135 }, /* long, stiff, fast, large */
    { 0.60, 0.00, 3.00, 135 }, /* long, soft, fast, large */
    { 0.10, 1.00, 3.00, 135 }, /* short, stiff, fast, large */
    { 0.25, 0.70, 1.00, 90 },
    { 0.50, 0.20, 0.05, 120 }, /* very slow */
    { 0.15, 0.50, 2.00, 10 },  /* fast, small */
};

static int in_box(const tn_space *sp, int k, double v) { return v >= sp->lo[k] && v <= sp->hi[k]; }

static int outside(const char *where, const tn_space *sp, int k, double v) {
    fprintf(stderr, "tentacle: bench integrators: %s: %s = %.10g is outside the box [%g, %g] "
            "(values are never clipped)\n", where, sp->name[k], v, sp->lo[k], sp->hi[k]);
    return 2;
}

static int parse_num(const char *s, double *v) {
    char *end;
    *v = strtod(s, &end);
    while (*end == ' ') end++;
    return end != s && *end == 0 && isfinite(*v);
}

static void list_vars(const tn_space *sp, char *buf, size_t len) {
    buf[0] = 0;
    for (int k = 0; k < sp->dim; k++) {
        size_t u = strlen(buf);
        snprintf(buf + u, len - u, "%s%s", k ? ", " : "", sp->name[k]);
    }
}

/* One --design name=value,... with every variable of the space. */
static int parse_design(const char *arg, const tn_space *sp, double *x) {
    char where[600], vars[512];
    snprintf(where, sizeof where, "--design '%s'", arg);
    list_vars(sp, vars, sizeof vars);
    int seen[TN_MAX_DIM] = { 0 };
    const char *p = arg;
    while (*p) {
        const char *q = strchr(p, ','), *e = strchr(p, '=');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        if (!e || (size_t)(e - p) >= l) {
            fprintf(stderr, "tentacle: bench integrators: %s: expected name=value, got '%.*s'\n",
                    where, (int)l, p);
            return 2;
        }
        char name[64], val[64];
        snprintf(name, sizeof name, "%.*s", (int)(e - p), p);
        snprintf(val, sizeof val, "%.*s", (int)(l - (size_t)(e - p) - 1), e + 1);
        int k = tn_space_index(sp, name);
        if (k < 0) {
            fprintf(stderr, "tentacle: bench integrators: %s: '%s' is not a design variable "
                    "(they are %s)\n", where, name, vars);
            return 2;
        }
        double v;
        if (!parse_num(val, &v)) {
            fprintf(stderr, "tentacle: bench integrators: %s: %s = '%s' is not a number\n", where,
                    name, val);
            return 2;
        }
        if (!in_box(sp, k, v)) return outside(where, sp, k, v);
        x[k] = v;
        seen[k] = 1;
        p += l;
        if (*p == ',') p++;
    }
    for (int k = 0; k < sp->dim; k++)
        if (!seen[k]) {
            fprintf(stderr, "tentacle: bench integrators: %s: no value for %s (give every design "
                    "variable: %s)\n", where, sp->name[k], vars);
            return 2;
        }
    return 0;
}

/* The rows of --designs FILE.csv. */
static int read_designs(const char *path, const tn_space *sp, double x[][TN_MAX_DIM], int *n) {
    tn_context *ctx = tn_context_new(0);
    tn_csv t;
    int rc = tn_csv_read(ctx, path, &t);
    if (rc) {
        fprintf(stderr, "tentacle: bench integrators: --designs: %s\n", tn_errmsg(ctx));
        tn_context_free(ctx);
        return 2;
    }
    tn_context_free(ctx);
    char vars[512];
    list_vars(sp, vars, sizeof vars);
    int col[TN_MAX_DIM];
    for (int c = 0; c < t.ncols; c++)
        if (tn_space_index(sp, t.names[c]) < 0) {
            fprintf(stderr, "tentacle: bench integrators: %s: column '%s' is not a design variable "
                    "(they are %s)\n", path, t.names[c], vars);
            tn_csv_free(&t);
            return 2;
        }
    for (int k = 0; k < sp->dim; k++)
        if ((col[k] = tn_csv_col(&t, sp->name[k])) < 0) {
            fprintf(stderr, "tentacle: bench integrators: %s: no column for %s (give a column per "
                    "design variable: %s)\n", path, sp->name[k], vars);
            tn_csv_free(&t);
            return 2;
        }
    if (t.nrows < 1 || *n + t.nrows > TN_BENCH_MAX_DESIGNS) {
        fprintf(stderr, "tentacle: bench integrators: %s: %d designs; give 1 to %d in all\n", path,
                t.nrows, TN_BENCH_MAX_DESIGNS);
        tn_csv_free(&t);
        return 2;
    }
    for (int r = 0; r < t.nrows; r++)
        for (int k = 0; k < sp->dim; k++) {
            double v;
            const char *cell = tn_csv_cell(&t, r, col[k]);
            char where[4200];
            snprintf(where, sizeof where, "%s, line %d", path, r + 2);
            if (!parse_num(cell, &v)) {
                fprintf(stderr, "tentacle: bench integrators: %s: %s = '%s' is not a number\n",
                        where, sp->name[k], cell);
                tn_csv_free(&t);
                return 2;
            }
            if (!in_box(sp, k, v)) {
                tn_csv_free(&t);
                return outside(where, sp, k, v);
            }
            x[*n + r][k] = v;
        }
    *n += t.nrows;
    tn_csv_free(&t);
    return 0;
}

int tn_bench_designs(const tn_cli *cli, const tn_space *sp, int quick, int seed,
                     double x[][TN_MAX_DIM], int *n, const char **what) {
    *n = 0;
    for (int i = 0; i < cli->nflags; i++) {
        if (strcmp(cli->flag_name[i], "--design") != 0) continue;
        if (*n >= TN_BENCH_MAX_DESIGNS) {
            fprintf(stderr, "tentacle: bench integrators: more than %d designs\n", TN_BENCH_MAX_DESIGNS);
            return 2;
        }
        int rc = parse_design(cli->flag_value[i], sp, x[*n]);
        if (rc) return rc;
        ++*n;
        *what = "given by --design";
    }
    const char *file = tn_cli_flag(cli, "--designs");
    if (file) {
        int rc = read_designs(file, sp, x, n);
        if (rc) return rc;
        *what = *what ? "given by --design and --designs" : "read from --designs";
    }
    if (*n) return 0;
    int nd = quick ? 2 : 8, fits = 1, col[4];
    for (int j = 0; j < 4; j++) {
        col[j] = tn_space_index(sp, def_names[j]);
        fits = fits && col[j] >= 0;
    }
    for (int d = 0; d < nd && fits; d++)
        for (int j = 0; j < 4; j++) fits = fits && in_box(sp, col[j], def_designs[d][j]);
    for (int d = 0; d < nd; d++)
        for (int k = 0; k < sp->dim; k++) x[d][k] = 0.5 * (sp->lo[k] + sp->hi[k]);
    if (fits) {
        for (int d = 0; d < nd; d++)
            for (int j = 0; j < 4; j++) x[d][col[j]] = def_designs[d][j];
        *what = "the built-in designs (l, c, f, A; other variables at the box's centre)";
    } else {
        gsl_qrng *q = gsl_qrng_alloc(gsl_qrng_sobol, (unsigned)sp->dim);
        if (!q) {
            fprintf(stderr, "tentacle: bench integrators: no Sobol sequence in %d dimensions\n", sp->dim);
            return 2;
        }
        double u[TN_MAX_DIM];
        for (int i = 0; i < seed; i++) gsl_qrng_get(q, u);
        for (int d = 0; d < nd; d++) {
            gsl_qrng_get(q, u);
            tn_space_from_unit(sp, u, x[d]);
        }
        gsl_qrng_free(q);
        *what = "a Sobol set of the box (the built-in designs need l, c, f and A inside it)";
    }
    *n = nd;
    return 0;
}
