/* tentacle bench optimizers: each optimizer on ZDT1, ZDT2, ZDT3 and DTLZ2, evaluated through
 * the testproblems model plugins (tn_model_problem), the hypervolume it reaches as a fraction
 * of the true front's, its evaluations and its wall time; and the time of the exact
 * hypervolume of 100,000 random 2-D points. */
#define _POSIX_C_SOURCE 200809L
#include "json_lazy.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/instance.h>
#include <tentacle/optimizer.h>
#include <tentacle/pareto.h>
#include <tentacle/host/registry.h>
#include <tentacle/host/model_problem.h>

#include "bench_fronts.h"
#include "commands.h"
#include "common.h"

static const char *const usage_text =
    "tentacle bench optimizers [--json] [--csv FILE] [--quick] [--k K] [--seed N]\n"
    "                                 [--plugin-path DIR]\n"
    "  Runs nsga2 and nsga3 (their defaults, 200 x 250) and nlopt (a weighted-sum sweep of K weight\n"
    "  vectors, DIRECT-L then BOBYQA, without gradients) on the model plugins zdt1-n12,\n"
    "  zdt2-n12, zdt3-n12 (reference 1.1 1.1) and dtlz2-3-n12 (reference 1.1 1.1 1.1), each\n"
    "  with 12 variables.\n"
    "  --csv FILE   where the table goes (default bench-optimizers.csv)\n"
    "  --quick      small budgets (nsga2, nsga3 100 x 100, K = 4, 300 + 300 evaluations a weight)\n"
    "  --k K        weight vectors of the nlopt sweep (default 10)\n"
    "  --json       a JSON array on stdout instead of the table\n";

typedef struct bench_row {
    const char *optimizer, *problem;
    double hv, hv_true;
    int points;
    long evals;
    double wall;
} bench_row;

typedef struct bench {
    tn_context *ctx;
    tn_registry *reg;
    int quick, k;
    uint64_t seed;
} bench;

static int fail(tn_context *ctx, const char *what) {
    fprintf(stderr, "tentacle: bench optimizers: %s: %s\n", what, tn_errmsg(ctx));
    return 1;
}

/* Creates an instance of the optimizer named with key-value options. */
static int make(bench *b, const char *name, const char *const *kv, tn_instance **in) {
    const tn_plugin_desc *d = tn_registry_find(b->reg, TN_KIND_OPTIMIZER, name);
    if (!d) {
        tn_error(b->ctx, TN_ERR_PLUGIN, "optimizer plugin '%s' not found (try --plugin-path)", name);
        return TN_ERR_PLUGIN;
    }
    return tn_instance_create(b->ctx, d, kv, in);
}

/* A benchmark problem: the model plugin's problem with the reference point 1.1 in each
 * objective. */
typedef struct bench_problem {
    tn_model_problem *mp;
    tn_problem *problem;
    double ref[3];
} bench_problem;

/* A population-based optimizer (nsga2, nsga3) with its defaults, or 100 x 100 with --quick. */
static int run_ga(bench *b, const char *name, bench_problem *tp, bench_row *row) {
    const char *quick[] = { "population", "100", "generations", "100", NULL };
    tn_instance *in = NULL;
    int rc = make(b, name, b->quick ? quick : NULL, &in);
    if (rc) return rc;
    tn_rng *rng = tn_rng_new(b->ctx, "bench-optimizers", 0);
    tn_opt_result res;
    double t0 = tn_now();
    rc = ((const tn_optimizer_ops *)in->ops)->minimize(in->state, b->ctx, tp->problem, rng, &res);
    row->wall = tn_now() - t0;
    if (rc == 0) {
        row->hv = tn_pareto_hv(res.n, res.nobj, res.f, tp->ref);
        row->points = res.n;
        row->evals = res.evals[res.ngen - 1];
        tn_opt_result_free(&res);
    }
    tn_rng_free(rng);
    tn_instance_free(in);
    return rc;
}

/* The weight vectors of the sweep: K evenly spaced for two objectives, the simplex lattice
 * with the fewest divisions H giving at least K vectors for three. A zero weight becomes 1e-3
 * so that the ends are non-dominated points rather than any point of least f_j. */
static int weights(int m, int k, double *w) {
    int n = 0;
    if (m == 2) {
        for (int i = 0; i < k; i++) {
            double t = k > 1 ? (double)i / (k - 1) : 0.5;
            w[2 * n] = t;
            w[2 * n + 1] = 1 - t;
            n++;
        }
    } else {
        int h = 1;
        while ((h + 1) * (h + 2) / 2 < k) h++;
        for (int i = 0; i <= h; i++)
            for (int j = 0; j <= h - i; j++) {
                w[3 * n] = (double)i / h;
                w[3 * n + 1] = (double)j / h;
                w[3 * n + 2] = (double)(h - i - j) / h;
                n++;
            }
    }
    for (int i = 0; i < n * m; i++)
        if (w[i] < 1e-3) w[i] = 1e-3;
    return n;
}

static int run_nlopt(bench *b, bench_problem *tp, int has_grad, bench_row *row) {
    const int m = tp->problem->nobj;
    int cap = b->k * 4 + 64;
    double *w = malloc((size_t)cap * m * sizeof *w), *front = NULL;
    if (!w) return tn_error(b->ctx, TN_ERR_NOMEM, "out of memory");
    int nw = weights(m, b->k, w);
    front = malloc((size_t)nw * m * sizeof *front);
    if (!front) {
        free(w);
        return tn_error(b->ctx, TN_ERR_NOMEM, "out of memory");
    }
    tn_problem p = *tp->problem;
    p.has_grad = has_grad;
    long evals0 = tn_model_problem_evals(tp->mp);
    int rc = 0, np = 0;
    double t0 = tn_now();
    for (int i = 0; i < nw && rc == 0; i++) {
        char ws[128];
        if (m == 2) snprintf(ws, sizeof ws, "%.6g %.6g", w[2 * i], w[2 * i + 1]);
        else snprintf(ws, sizeof ws, "%.6g %.6g %.6g", w[3 * i], w[3 * i + 1], w[3 * i + 2]);
        const char *kv[] = { "mode", "weighted", "weights", ws,
                             "global_evals", b->quick ? "300" : "2000",
                             "local_evals", b->quick ? "300" : "3000", NULL };
        tn_instance *in = NULL;
        if ((rc = make(b, "nlopt", kv, &in))) break;
        tn_rng *rng = tn_rng_new(b->ctx, "bench-optimizers", (uint64_t)i + 1);
        tn_opt_result res;
        rc = ((const tn_optimizer_ops *)in->ops)->minimize(in->state, b->ctx, &p, rng, &res);
        if (rc == 0) {
            memcpy(front + (size_t)np++ * m, res.f, (size_t)m * sizeof *res.f);
            tn_opt_result_free(&res);
        }
        tn_rng_free(rng);
        tn_instance_free(in);
    }
    row->wall = tn_now() - t0;
    if (rc == 0) {
        row->hv = tn_pareto_hv(np, m, front, tp->ref);
        int *nd = malloc((size_t)np * sizeof *nd);
        row->points = nd ? tn_pareto_nondominated(np, m, front, 1, nd) : np;
        free(nd);
        row->evals = tn_model_problem_evals(tp->mp) - evals0; /* the differences' too */
    }
    free(w);
    free(front);
    return rc;
}

/* The median time in ms of five exact hypervolumes of n random points in [0, 1]^m; *first
 * gets the first one's (with the cost of fresh memory). */
static double hv_time(bench *b, int n, int m, double *first) {
    double *f = malloc((size_t)n * m * sizeof *f), t[5];
    if (!f) return NAN;
    tn_rng *rng = tn_rng_new(b->ctx, "bench-hv", (uint64_t)m);
    for (int i = 0; i < n * m; i++) f[i] = tn_rng_uniform(rng);
    tn_rng_free(rng);
    const double ref[3] = { 1.1, 1.1, 1.1 };
    for (int r = 0; r < 5; r++) {
        double t0 = tn_now();
        volatile double hv = tn_pareto_hv(n, m, f, ref);
        (void)hv;
        t[r] = (tn_now() - t0) * 1e3;
    }
    free(f);
    *first = t[0];
    for (int i = 1; i < 5; i++) /* insertion sort, then the middle */
        for (int j = i; j > 0 && t[j] < t[j - 1]; j--) {
            double s = t[j];
            t[j] = t[j - 1];
            t[j - 1] = s;
        }
    return t[2];
}

static int write_csv(const char *path, const bench_row *rows, int n) {
    FILE *f = fopen(path, "w");
    if (!f) return -1;
    fprintf(f, "optimizer,problem,hv,hv_true,hv_fraction,points,evaluations,wall_s\n");
    for (int i = 0; i < n; i++)
        fprintf(f, "%s,%s,%.10g,%.10g,%.6f,%d,%ld,%.4f\n", rows[i].optimizer, rows[i].problem,
                rows[i].hv, rows[i].hv_true, rows[i].hv / rows[i].hv_true, rows[i].points,
                rows[i].evals, rows[i].wall);
    return fclose(f) == 0 ? 0 : -1;
}

static void print_json(const bench_row *rows, int n, double hv_ms, double first) {
    json_t *arr = json_array();
    for (int i = 0; i < n; i++) {
        json_t *o = json_object();
        json_object_set_new(o, "optimizer", json_string(rows[i].optimizer));
        json_object_set_new(o, "problem", json_string(rows[i].problem));
        json_object_set_new(o, "hv_fraction", json_real(rows[i].hv / rows[i].hv_true));
        json_object_set_new(o, "evaluations", json_integer(rows[i].evals));
        json_object_set_new(o, "wall_s", json_real(rows[i].wall));
        json_object_set_new(o, "hv", json_real(rows[i].hv));
        json_object_set_new(o, "hv_true", json_real(rows[i].hv_true));
        json_object_set_new(o, "points", json_integer(rows[i].points));
        json_array_append_new(arr, o);
    }
    json_dumpf(arr, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(arr);
    fprintf(stderr, "hypervolume of 100,000 random 2-D points: %.1f ms (median of 5; the first "
            "%.1f ms)\n", hv_ms, first);
}

static int parse_int(const char *s, long lo, long hi, long *out) {
    char *end;
    long v = strtol(s, &end, 10);
    if (!*s || *end || v < lo || v > hi) return -1;
    *out = v;
    return 0;
}

int tn_cmd_bench_optimizers(int argc, char **argv) {
    static const char *const extra[] = { "--csv=", "--quick", "--k=", "--seed=", NULL };
    tn_cli cli;
    if (tn_cli_parse(&cli, argc, argv, usage_text, extra)) return 2;
    if (cli.nrest > 0) {
        fprintf(stderr, "tentacle: bench optimizers: unexpected argument '%s'\n%s", cli.rest[0],
                usage_text);
        return 2;
    }
    if (tn_cli_no_config(&cli, "bench optimizers",
                         "the benchmark runs each optimizer at fixed settings on the test problems", usage_text))
        return 2;
    bench b = { .quick = tn_cli_flag(&cli, "--quick") != NULL, .k = 10, .seed = 1 };
    if (b.quick) b.k = 4;
    long v;
    const char *s;
    if ((s = tn_cli_flag(&cli, "--k"))) {
        if (parse_int(s, 2, 1000, &v)) {
            fprintf(stderr, "tentacle: bench optimizers: --k = %s, expected an integer in [2, 1000]\n", s);
            return 2;
        }
        b.k = (int)v;
    }
    if ((s = tn_cli_flag(&cli, "--seed"))) {
        if (parse_int(s, 0, 2147483647L, &v)) {
            fprintf(stderr, "tentacle: bench optimizers: --seed = %s, expected a non-negative integer\n", s);
            return 2;
        }
        b.seed = (uint64_t)v;
    }
    const char *csv = tn_cli_flag(&cli, "--csv");
    if (!csv || !*csv) csv = "bench-optimizers.csv";

    b.ctx = tn_context_new(b.seed);
    b.reg = tn_registry_new();
    if (!b.ctx || !b.reg) {
        fprintf(stderr, "tentacle: bench optimizers: out of memory\n");
        tn_registry_free(b.reg);
        tn_context_free(b.ctx);
        return 1;
    }
    int code = 0;
    if (tn_registry_load_search_path(b.reg, b.ctx, cli.paths, cli.npaths) < 0) {
        code = fail(b.ctx, "loading plugins");
        goto out;
    }

    static const struct { const char *label, *model; int family; } problems[] = {
        { "zdt1", "zdt1-n12", TN_FRONT_ZDT1 }, { "zdt2", "zdt2-n12", TN_FRONT_ZDT2 },
        { "zdt3", "zdt3-n12", TN_FRONT_ZDT3 }, { "dtlz2", "dtlz2-3-n12", TN_FRONT_DTLZ2 },
    };
    static const struct { const char *label, *plugin; int grad; } opts[] = {
        { "nsga2", "nsga2", 0 },
        { "nsga3", "nsga3", 0 },
        /* No gradient-based row: the models give no gradients, and L-BFGS on central
         * differences fails (NLopt's FAILURE) on the 12-variable ZDT1 (docs/benchmarks.md). */
        { "nlopt-nograd", "nlopt", 0 },    /* weighted sum, DIRECT-L + BOBYQA */
    };
    enum { NP = 4, NO = 3 };
    bench_row rows[NP * NO];
    int nrows = 0;
    if (!cli.json)
        printf("%-13s %-6s %12s %12s %9s %7s %12s %9s\n", "optimizer", "problem", "hv", "true hv",
               "fraction", "points", "evaluations", "wall s");
    for (int o = 0; o < NO; o++)
        for (int p = 0; p < NP; p++) {
            bench_problem tp = { .ref = { 1.1, 1.1, 1.1 } };
            bench_row *r = &rows[nrows];
            memset(r, 0, sizeof *r);
            r->optimizer = opts[o].label;
            r->problem = problems[p].label;
            int rc = tn_model_problem_new(b.ctx, b.reg, problems[p].model, NULL, NULL,
                                          opts[o].grad, &tp.mp);
            if (rc == 0) {
                tp.problem = tn_model_problem_get(tp.mp);
                tp.problem->ref = tp.ref;
                r->hv_true = tn_bench_true_hv(problems[p].family, tp.ref);
                rc = strcmp(opts[o].plugin, "nlopt") != 0 ? run_ga(&b, opts[o].plugin, &tp, r)
                                                           : run_nlopt(&b, &tp, opts[o].grad, r);
            }
            tn_model_problem_free(tp.mp);
            if (rc) {
                char what[96];
                snprintf(what, sizeof what, "%s on %s", r->optimizer, r->problem);
                code = fail(b.ctx, what);
                goto out;
            }
            if (!cli.json) {
                printf("%-13s %-6s %12.6f %12.6f %9.4f %7d %12ld %9.3f\n", r->optimizer,
                       r->problem, r->hv, r->hv_true, r->hv / r->hv_true, r->points, r->evals,
                       r->wall);
                fflush(stdout);
            }
            nrows++;
        }
    double first2, first3;
    double hv_ms = hv_time(&b, 100000, 2, &first2);
    if (cli.json) {
        print_json(rows, nrows, hv_ms, first2);
    } else {
        printf("hypervolume of 100,000 random 2-D points: %.1f ms (median of 5; the first %.1f ms)\n",
               hv_ms, first2);
        double ms3 = hv_time(&b, 10000, 3, &first3);
        printf("hypervolume of 10,000 random 3-D points: %.1f ms (median of 5; the first %.1f ms)\n",
               ms3, first3);
    }
    if (write_csv(csv, rows, nrows)) {
        fprintf(stderr, "tentacle: bench optimizers: cannot write %s\n", csv);
        code = 1;
    } else if (!cli.json) {
        printf("table written to %s\n", csv);
    }
out:
    tn_registry_free(b.reg);
    tn_context_free(b.ctx);
    return code;
}
