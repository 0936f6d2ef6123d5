/* tentacle bench studies: whole studies, each active-learning strategy on problems with known
 * (or best known) fronts, several seeds each, each study in a temporary folder; the
 * hypervolume of the simulated designs' non-dominated set after each batch, as a fraction of
 * the front's, against the simulations so far: a table (or JSON) and, with --plot DIR, a
 * figure. The strategies are the choices of the core's [active] strategy option, so that a new
 * one is benchmarked without editing this command (only `perturb` where the option does not
 * exist). */
#define _XOPEN_SOURCE 700 /* nftw */
#include <errno.h>
#include <fcntl.h>
#include <ftw.h>
#include "json_lazy.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include <tentacle/host/plot_hvcurve.h>
#include <tentacle/host/store.h>
#include <tentacle/host/study.h>

#include "bench_curve.h"
#include "bench_fronts.h"
#include "commands.h"
#include "common.h"

static const char *const usage_text =
    "tentacle bench studies [--json] [--plot DIR] [--seeds N] [--only NAME,...]\n"
    "                       [--plugin-path DIR]\n"
    "  Runs whole studies (the built-in configuration with each problem's --set overrides,\n"
    "  docs/benchmarks.md) for every [active] strategy on branin-currin, zdt1 (4 variables),\n"
    "  dtlz2-2 (4 variables, 2 objectives) and paper (the paper's model), seeds 1..N, each in\n"
    "  a temporary folder, and prints the hypervolume of the simulated designs' non-dominated\n"
    "  set after each batch as a fraction of the true (or best known) front's.\n"
    "  --seeds N    seeds per problem and strategy (default 3, at most 100)\n"
    "  --only LIST  problems and/or strategies to run, comma-separated\n"
    "  --plot DIR   draws DIR/bench-studies.png and .svg (DIR must exist)\n"
    "  --json       one JSON object on stdout instead of the table\n";

#define COMMON "study.progress=false", "waveform.plugin=none", "surrogate.plugin=gp", \
               "surrogate.warm_start=true", "active.polish=false", "active.patience=1000", \
               "active.hv_tolerance=0", "sampler.plugin=sobol"

static const char *const bc_sets[] = { COMMON, "model.plugin=branin-currin", "sampler.count=10",
                                       "optimizer.population=60", "optimizer.generations=60",
                                       "active.batch=10", "active.max_iterations=9",
                                       "active.verify=10", "active.hv_reference=18 6",
                                       "active.hv_scale=1", NULL };
static const char *const zdt1_sets[] = { COMMON, "model.plugin=zdt1", "sampler.count=20",
                                         "optimizer.population=60", "optimizer.generations=60",
                                         "active.batch=10", "active.max_iterations=9",
                                         "active.verify=10", "active.hv_reference=1.1 1.1",
                                         "active.hv_scale=1", NULL };
static const char *const dtlz2_sets[] = { COMMON, "model.plugin=dtlz2-2", "sampler.count=20",
                                          "optimizer.population=60", "optimizer.generations=60",
                                          "active.batch=10", "active.max_iterations=9",
                                          "active.verify=10", "active.hv_reference=1.1 1.1",
                                          "active.hv_scale=1", NULL };
/* the paper's model as configured by default (its best known front is of that configuration) */
static const char *const paper_sets[] = { "study.progress=false", "surrogate.plugin=gp",
                                          "surrogate.warm_start=true", "active.polish=false",
                                          "active.patience=1000", "active.hv_tolerance=0",
                                          "sampler.plugin=sobol", "sampler.count=48",
                                          "optimizer.population=100",
                                          "optimizer.generations=100", "active.batch=16",
                                          "active.max_iterations=4", "active.verify=16", NULL };

typedef struct bproblem {
    const char *name;
    int family;
    const char *const *sets;
} bproblem;

static const bproblem problems[] = {
    { "branin-currin", TN_FRONT_BRANIN_CURRIN, bc_sets },
    { "zdt1", TN_FRONT_ZDT1, zdt1_sets },
    { "dtlz2-2", TN_FRONT_DTLZ2_2, dtlz2_sets },
    { "paper", TN_FRONT_PAPER, paper_sets },
};
enum { NPROB = sizeof problems / sizeof problems[0], MAX_STRAT = 32, MAX_SETS = 64 };

typedef struct brun {
    int problem, strategy, seed;
    int nc;             /* checkpoints */
    long *sims;
    double *hv, *frac;
    double hv_true, wall;
} brun;

typedef struct bench {
    const tn_cli *cli;
    const char *strat[MAX_STRAT];
    int nstrat, has_strategy; /* has_strategy: [active] strategy exists */
    int use_problem[NPROB], use_strat[MAX_STRAT];
    char tmp[4096];
} bench;

/* The strategies: the choices of [active] strategy, or perturb alone. */
static int strategies(bench *b) {
    const tn_option *t = tn_runtime_core_table("active");
    for (const tn_option *o = t; o && o->name; o++)
        if (strcmp(o->name, "strategy") == 0 && o->type == TN_OPT_ENUM && o->choices) {
            for (int i = 0; o->choices[i] && b->nstrat < MAX_STRAT; i++) b->strat[b->nstrat++] = o->choices[i];
            return 1;
        }
    b->strat[b->nstrat++] = "perturb";
    return 0;
}

/* --only: each name a problem or a strategy; a kind none of whose names is listed runs all. */
static int parse_only(bench *b, const char *list) {
    int anyp = 0, anys = 0;
    char buf[1024];
    snprintf(buf, sizeof buf, "%s", list);
    for (char *save = NULL, *w = strtok_r(buf, ",", &save); w; w = strtok_r(NULL, ",", &save)) {
        int found = 0;
        for (int p = 0; p < NPROB; p++)
            if (strcmp(w, problems[p].name) == 0) b->use_problem[p] = anyp = found = 1;
        for (int s = 0; s < b->nstrat; s++)
            if (strcmp(w, b->strat[s]) == 0) b->use_strat[s] = anys = found = 1;
        if (!found) {
            fprintf(stderr, "tentacle: bench studies: --only: unknown problem or strategy '%s' (problems:", w);
            for (int p = 0; p < NPROB; p++) fprintf(stderr, " %s", problems[p].name);
            fprintf(stderr, "; strategies:");
            for (int s = 0; s < b->nstrat; s++) fprintf(stderr, " %s", b->strat[s]);
            fprintf(stderr, ")\n");
            return 2;
        }
    }
    if (!anyp)
        for (int p = 0; p < NPROB; p++) b->use_problem[p] = 1;
    if (!anys)
        for (int s = 0; s < b->nstrat; s++) b->use_strat[s] = 1;
    return 0;
}

static int rm_entry(const char *path, const struct stat *st, int flag, struct FTW *ftw) {
    (void)st;
    (void)flag;
    (void)ftw;
    return remove(path);
}

/* The curve of the study in dir: its objectives from rt, its designs from the store. */
static int read_curve(tn_context *ctx, const tn_runtime *rt, const char *dir, brun *r) {
    const tn_objectives *O = tn_runtime_objectives(rt);
    tn_store *st = NULL;
    tn_samples smp;
    memset(&smp, 0, sizeof smp);
    int rc = tn_store_open(ctx, dir, TN_STORE_READ, NULL, NULL, 0, &st);
    if (!rc) rc = tn_store_read(st, ctx, &smp);
    tn_store_close(st);
    if (rc) return rc;
    int col[TN_MAX_OUTPUTS];
    for (int j = 0; j < O->n; j++) {
        col[j] = -1;
        for (int c = 0; c < smp.nout; c++)
            if (strcmp(smp.outnames[c], O->name[j]) == 0) col[j] = c;
        if (col[j] < 0) {
            tn_samples_free(&smp);
            return tn_error(ctx, TN_ERR_IO, "%s/samples.db has no column for the objective %s", dir, O->name[j]);
        }
    }
    double *f = malloc((size_t)(smp.n ? smp.n : 1) * O->n * sizeof *f);
    r->sims = malloc((size_t)(smp.n ? smp.n : 1) * sizeof *r->sims);
    r->hv = malloc((size_t)(smp.n ? smp.n : 1) * sizeof *r->hv);
    r->frac = malloc((size_t)(smp.n ? smp.n : 1) * sizeof *r->frac);
    if (!f || !r->sims || !r->hv || !r->frac) rc = TN_ERR_NOMEM;
    for (int i = 0; !rc && i < smp.n; i++)
        for (int j = 0; j < O->n; j++) {
            double y = smp.y[(size_t)i * smp.nout + col[j]];
            f[(size_t)i * O->n + j] = smp.status[i] == 0 ? O->sign[j] * y : NAN;
        }
    if (!rc) {
        r->nc = tn_bench_hv_curve(smp.n, O->n, f, smp.iteration, O->ref, r->sims, r->hv);
        if (r->nc < 0) rc = r->nc;
    }
    r->hv_true = tn_bench_true_hv(problems[r->problem].family, O->ref);
    for (int k = 0; !rc && k < r->nc; k++) r->frac[k] = r->hv[k] / r->hv_true;
    free(f);
    tn_samples_free(&smp);
    return rc ? tn_error(ctx, rc, "no memory for the curve of %s", dir) : 0;
}

/* Runs one study into tmp/NAME-STRATEGY-SEED, its stderr into the folder's stderr.log; the
 * folder is removed when it succeeded. Returns 0, or the exit status after printing why. */
static int run_one(bench *b, brun *r) {
    const bproblem *pb = &problems[r->problem];
    char dir[4400], log[4500], seed[32], strat[TN_STR_MAX + 32];
    snprintf(dir, sizeof dir, "%s/%s-%s-%d", b->tmp, pb->name, b->strat[r->strategy], r->seed);
    snprintf(log, sizeof log, "%s.log", dir);
    snprintf(seed, sizeof seed, "study.seed=%d", r->seed);
    snprintf(strat, sizeof strat, "active.strategy=%s", b->strat[r->strategy]);
    const char *sets[MAX_SETS];
    int ns = 0;
    for (int i = 0; pb->sets[i] && ns < MAX_SETS - 2; i++) sets[ns++] = pb->sets[i];
    sets[ns++] = seed;
    if (b->has_strategy) sets[ns++] = strat;
    tn_context *ctx = tn_context_new((uint64_t)r->seed);
    tn_runtime *rt = NULL;
    if (!ctx) {
        fprintf(stderr, "tentacle: bench studies: out of memory\n");
        return 1;
    }
    tn_runtime_args a = { NULL, sets, ns, b->cli->paths, b->cli->npaths };
    int rc = tn_runtime_open(ctx, &a, &rt);
    if (rc) {
        fprintf(stderr, "tentacle: bench studies: %s: %s\n", pb->name, tn_errmsg(ctx));
        tn_context_free(ctx);
        return tn_cli_exit_code(rc);
    }
    tn_context_set_seed(ctx, (uint64_t)r->seed);
    fflush(stderr);
    int saved = dup(2), fd = open(log, O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) dup2(fd, 2);
    double t0 = tn_now();
    rc = tn_study_run(rt, ctx, dir, 0);
    r->wall = tn_now() - t0;
    fflush(stderr);
    if (saved >= 0) {
        dup2(saved, 2);
        close(saved);
    }
    if (fd >= 0) close(fd);
    if (!rc) rc = read_curve(ctx, rt, dir, r);
    int code = 0;
    if (rc) {
        fprintf(stderr, "tentacle: bench studies: %s, %s, seed %d: %s (the study's folder and log are kept: %s, %s)\n",
                pb->name, b->strat[r->strategy], r->seed, tn_errmsg(ctx), dir, log);
        code = tn_cli_exit_code(rc) == 2 ? 2 : 1;
    } else {
        nftw(dir, rm_entry, 16, FTW_DEPTH | FTW_PHYS);
        remove(log);
        fprintf(stderr, "bench studies: %s, %s, seed %d: %ld simulations, hv_fraction %.6f (%.1f s)\n", pb->name,
                b->strat[r->strategy], r->seed, r->nc ? r->sims[r->nc - 1] : 0L, r->nc ? r->frac[r->nc - 1] : NAN,
                r->wall);
    }
    tn_runtime_free(rt);
    tn_context_free(ctx);
    return code;
}

static json_t *reach(long s) { return s >= 0 ? json_integer(s) : json_null(); }

static void print_json(const bench *b, const brun *runs, int nr) {
    json_t *root = json_object(), *arr = json_array();
    for (int i = 0; i < nr; i++) {
        const brun *r = &runs[i];
        json_t *o = json_object(), *c = json_array();
        json_object_set_new(o, "problem", json_string(problems[r->problem].name));
        json_object_set_new(o, "strategy", json_string(b->strat[r->strategy]));
        json_object_set_new(o, "seed", json_integer(r->seed));
        json_object_set_new(o, "hv_true", json_real(r->hv_true));
        json_object_set_new(o, "wall_s", json_real(r->wall));
        for (int k = 0; k < r->nc; k++) {
            json_t *p = json_object();
            json_object_set_new(p, "simulations", json_integer(r->sims[k]));
            json_object_set_new(p, "hv", json_real(r->hv[k]));
            json_object_set_new(p, "hv_fraction", json_real(r->frac[k]));
            json_array_append_new(c, p);
        }
        json_object_set_new(o, "curve", c);
        json_object_set_new(o, "simulations_to_99", reach(tn_bench_sims_to_reach(r->nc, r->sims, r->frac, 0.99)));
        json_object_set_new(o, "simulations_to_99_5", reach(tn_bench_sims_to_reach(r->nc, r->sims, r->frac, 0.995)));
        json_array_append_new(arr, o);
    }
    json_object_set_new(root, "runs", arr);
    json_dumpf(root, stdout, JSON_INDENT(2) | JSON_REAL_PRECISION(10));
    fputc('\n', stdout);
    json_decref(root);
}

static void print_table(const bench *b, const brun *runs, int nr) {
    printf("%-14s %-10s %4s %11s %14s %11s\n", "problem", "strategy", "seed", "simulations", "hv", "hv_fraction");
    for (int i = 0; i < nr; i++)
        for (int k = 0; k < runs[i].nc; k++)
            printf("%-14s %-10s %4d %11ld %14.8g %11.6f\n", problems[runs[i].problem].name, b->strat[runs[i].strategy],
                   runs[i].seed, runs[i].sims[k], runs[i].hv[k], runs[i].frac[k]);
    printf("\n%-14s %-10s %4s %11s %11s %13s %15s\n", "problem", "strategy", "seed", "simulations", "hv_fraction",
           "sims_to_99%", "sims_to_99.5%");
    for (int i = 0; i < nr; i++) {
        const brun *r = &runs[i];
        long a = tn_bench_sims_to_reach(r->nc, r->sims, r->frac, 0.99);
        long c = tn_bench_sims_to_reach(r->nc, r->sims, r->frac, 0.995);
        char sa[32], sc[32];
        snprintf(sa, sizeof sa, a >= 0 ? "%ld" : "-", a);
        snprintf(sc, sizeof sc, c >= 0 ? "%ld" : "-", c);
        printf("%-14s %-10s %4d %11ld %11.6f %13s %15s\n", problems[r->problem].name, b->strat[r->strategy], r->seed,
               r->nc ? r->sims[r->nc - 1] : 0L, r->nc ? r->frac[r->nc - 1] : NAN, sa, sc);
    }
}

static int plot(const bench *b, const brun *runs, int nr, const char *dir) {
    const char *ptitle[NPROB];
    int pmap[NPROB], np = 0;
    for (int p = 0; p < NPROB; p++) {
        pmap[p] = -1;
        for (int i = 0; i < nr; i++)
            if (runs[i].problem == p && pmap[p] < 0) {
                pmap[p] = np;
                ptitle[np++] = problems[p].name;
            }
    }
    int total = 0;
    for (int i = 0; i < nr; i++) total += runs[i].nc;
    int *panel = malloc((size_t)(nr ? nr : 1) * sizeof *panel), *series = malloc((size_t)(nr ? nr : 1) * sizeof *series),
        *len = malloc((size_t)(nr ? nr : 1) * sizeof *len);
    long *sims = malloc((size_t)(total ? total : 1) * sizeof *sims);
    double *frac = malloc((size_t)(total ? total : 1) * sizeof *frac);
    tn_context *ctx = tn_context_new(0);
    int code = 0;
    if (!panel || !series || !len || !sims || !frac || !ctx) {
        fprintf(stderr, "tentacle: bench studies: out of memory\n");
        code = 1;
    }
    for (int i = 0, off = 0; !code && i < nr; i++) {
        panel[i] = pmap[runs[i].problem];
        series[i] = runs[i].strategy;
        len[i] = runs[i].nc;
        memcpy(sims + off, runs[i].sims, (size_t)runs[i].nc * sizeof *sims);
        memcpy(frac + off, runs[i].frac, (size_t)runs[i].nc * sizeof *frac);
        off += runs[i].nc;
    }
    if (!code) {
        char path[4200];
        snprintf(path, sizeof path, "%s/bench-studies", dir);
        int rc = tn_plot_hv_curves(ctx, path, "hv fraction: simulated designs / best front (a line a seed)",
                                   np, ptitle, b->nstrat, b->strat, nr, panel, series, len, sims, frac);
        if (rc) {
            fprintf(stderr, "tentacle: bench studies: --plot: %s\n", tn_errmsg(ctx));
            code = tn_cli_exit_code(rc);
        } else if (!b->cli->json) {
            printf("figure: %s.png and %s.svg\n", path, path);
        }
    }
    free(panel);
    free(series);
    free(len);
    free(sims);
    free(frac);
    tn_context_free(ctx);
    return code;
}

int tn_cmd_bench_studies(int argc, char **argv) {
    static const char *const extra[] = { "--seeds=", "--only=", "--plot=", NULL };
    tn_cli cli;
    if (tn_cli_parse(&cli, argc, argv, usage_text, extra)) return 2;
    if (cli.nrest > 0) {
        fprintf(stderr, "tentacle: bench studies: unexpected argument '%s'\n%s", cli.rest[0], usage_text);
        return 2;
    }
    if (tn_cli_no_config(&cli, "bench studies", "each problem has its own configuration (docs/benchmarks.md)",
                         usage_text))
        return 2;
    bench b;
    memset(&b, 0, sizeof b);
    b.cli = &cli;
    b.has_strategy = strategies(&b);
    int nseeds = 3;
    const char *s;
    if ((s = tn_cli_flag(&cli, "--seeds"))) {
        char *end;
        long v = strtol(s, &end, 10);
        if (!*s || *end || v < 1 || v > 100) {
            fprintf(stderr, "tentacle: bench studies: --seeds = '%s', expected an integer in [1, 100]\n", s);
            return 2;
        }
        nseeds = (int)v;
    }
    if ((s = tn_cli_flag(&cli, "--only"))) {
        if (parse_only(&b, s)) return 2;
    } else {
        for (int p = 0; p < NPROB; p++) b.use_problem[p] = 1;
        for (int i = 0; i < b.nstrat; i++) b.use_strat[i] = 1;
    }
    const char *plot_dir = tn_cli_flag(&cli, "--plot");
    if (plot_dir) {
        struct stat st;
        const char *why = NULL;
        if (!*plot_dir) why = "empty";
        else if (stat(plot_dir, &st) != 0) why = strerror(errno);
        else if (!S_ISDIR(st.st_mode)) why = strerror(ENOTDIR);
        else if (access(plot_dir, W_OK) != 0) why = strerror(errno);
        if (why) {
            fprintf(stderr, "tentacle: bench studies: --plot '%s': not a folder this user can write (%s)\n", plot_dir,
                    why);
            return 2;
        }
    }
    const char *tdir = getenv("TMPDIR");
    snprintf(b.tmp, sizeof b.tmp, "%s/tentacle-bench-studies-XXXXXX", tdir && *tdir ? tdir : "/tmp");
    if (!mkdtemp(b.tmp)) {
        fprintf(stderr, "tentacle: bench studies: cannot create a temporary folder '%s': %s\n", b.tmp, strerror(errno));
        return 1;
    }
    int maxr = NPROB * b.nstrat * nseeds, nr = 0, code = 0;
    brun *runs = calloc((size_t)maxr, sizeof *runs);
    if (!runs) {
        fprintf(stderr, "tentacle: bench studies: out of memory\n");
        code = 1;
    }
    for (int p = 0; !code && p < NPROB; p++)
        for (int st = 0; !code && b.use_problem[p] && st < b.nstrat; st++)
            for (int seed = 1; !code && b.use_strat[st] && seed <= nseeds; seed++) {
                brun *r = &runs[nr];
                r->problem = p;
                r->strategy = st;
                r->seed = seed;
                code = run_one(&b, r);
                if (!code) nr++;
                if (!code && tn_interrupted()) {
                    fprintf(stderr, "tentacle: bench studies: interrupted\n");
                    code = 1;
                }
            }
    if (!code) {
        if (cli.json) print_json(&b, runs, nr);
        else print_table(&b, runs, nr);
        if (plot_dir) code = plot(&b, runs, nr, plot_dir);
    }
    if (rmdir(b.tmp) != 0 && !code) /* only a failed study's folder stays */
        fprintf(stderr, "tentacle: bench studies: %s is not empty\n", b.tmp);
    for (int i = 0; runs && i < maxr; i++) {
        free(runs[i].sims);
        free(runs[i].hv);
        free(runs[i].frac);
    }
    free(runs);
    return code;
}
