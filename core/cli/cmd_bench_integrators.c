/* tentacle bench integrators: every integrator (and Jacobian choice) through a ladder of
 * tolerances on a set of designs, against a reference integrator at a tight tolerance whose own
 * error is estimated by a second reference at a tenth of its tolerances. Each row holds the
 * relative error of every output of the model by its name, steps, evaluations, wall time
 * (median and spread over --repeat runs) and CPU time, and the status: ok, failed (with the
 * integrator's message) or not applicable (a method the model cannot give what it needs, such
 * as an analytic Jacobian). --plot DIR draws the work-precision diagrams. */
#define _POSIX_C_SOURCE 200809L
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "json_lazy.h"

#include <tentacle/host/plot_wp.h>
#include <tentacle/host/sim.h>

#include "bench.h"
#include "commands.h"
#include "common.h"

static const char *const usage =
    "tentacle bench integrators [-c FILE] [--set S.K=V]... [--json] [--csv F.csv] [--plot DIR]\n"
    "       [--quick] [--only NAME,...] [--design VAR=V,...]... [--designs F.csv]\n"
    "       [--tolerances RTOL[:ATOL],...] [--reference RTOL,ATOL] [--reference-integrator NAME]\n"
    "       [--repeat K]";

typedef struct method {
    const char *integrator, *jacobian, *max_steps;
} method;
/* Every loaded integrator, at every choice of its `jacobian` option when it has one, in the
 * registry's order; each with a budget of steps where it has `max_steps` (an explicit method
 * spends it on a stiff model; a stiff one needs far fewer). */
#define MAX_METHODS 128
static method methods[MAX_METHODS];
static int NMETHODS;

static void build_methods(const tn_registry *reg) {
    NMETHODS = 0;
    for (int i = 0; i < tn_registry_count(reg); i++) {
        const tn_plugin_desc *d = tn_registry_at(reg, i, NULL);
        if ((int)d->kind != TN_KIND_INTEGRATOR) continue;
        const tn_option *jac = NULL;
        const char *steps = NULL;
        for (const tn_option *o = d->options; o && o->name; o++) {
            if (strcmp(o->name, "jacobian") == 0 && o->type == TN_OPT_ENUM && o->choices) jac = o;
            if (strcmp(o->name, "max_steps") == 0) steps = "200000";
        }
        for (int c = 0; NMETHODS < MAX_METHODS && (c == 0 || (jac && jac->choices[c])); c++)
            methods[NMETHODS++] = (method){ d->name, jac ? jac->choices[c] : NULL, steps };
        if (jac && !jac->choices[0]) NMETHODS--;
    }
}
#define MAX_TOLS 16

static const char *const noise_note =
    "wall times are of a machine shared with other work: noisy, upper bounds; CPU time, steps "
    "and evaluations are repeatable";

/* Whether name is in a comma-separated list (NULL: everything is). */
static int in_list(const char *list, const char *name) {
    if (!list) return 1;
    size_t n = strlen(name);
    for (const char *p = list; *p;) {
        const char *q = strchr(p, ',');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        if (l == n && strncmp(p, name, n) == 0) return 1;
        if (!q) break;
        p = q + 1;
    }
    return 0;
}

/* --only: every name must be an integrator of the table. */
static int check_only(const char *only) {
    for (const char *p = only; *p;) {
        const char *q = strchr(p, ',');
        size_t l = q ? (size_t)(q - p) : strlen(p);
        int known = 0;
        for (int m = 0; m < NMETHODS && !known; m++)
            known = strlen(methods[m].integrator) == l && strncmp(methods[m].integrator, p, l) == 0;
        if (!known) {
            fprintf(stderr, "tentacle: bench integrators: --only: unknown integrator '%.*s' (known:", (int)l, p);
            for (int m = 0; m < NMETHODS; m++)
                if (m == 0 || strcmp(methods[m].integrator, methods[m - 1].integrator) != 0)
                    fprintf(stderr, " %s", methods[m].integrator);
            fprintf(stderr, ")\n");
            return 2;
        }
        if (!q) break;
        p = q + 1;
    }
    return 0;
}

static int parse_pos(const char *s, const char *end, double *v) {
    char *e;
    *v = strtod(s, &e);
    return e == end && e != s && *v > 0 && *v < 1e10 && isfinite(*v);
}

/* --tolerances 1e-3,1e-4:1e-7,...: rtol values, each with its atol (default rtol / 100). */
static int parse_tols(const char *arg, double *rt, double *at, int *n) {
    *n = 0;
    for (const char *p = arg; *p;) {
        const char *q = strchr(p, ',');
        const char *end = q ? q : p + strlen(p), *colon = memchr(p, ':', (size_t)(end - p));
        if (*n >= MAX_TOLS || !parse_pos(p, colon ? colon : end, &rt[*n]) || !(rt[*n] < 1) ||
            (colon && !parse_pos(colon + 1, end, &at[*n]))) {
            fprintf(stderr, "tentacle: bench integrators: --tolerances: expected up to %d "
                    "RTOL[:ATOL] with 0 < RTOL < 1 and ATOL > 0, got '%.*s'\n", MAX_TOLS,
                    (int)(end - p), p);
            return 2;
        }
        if (!colon) at[*n] = rt[*n] / 100;
        ++*n;
        if (!q) break;
        p = q + 1;
    }
    return *n ? 0 : 2;
}

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

/* The median of the finite values of v (n of them, reordered); NAN when none. */
static double median(double *v, int n) {
    int m = 0;
    for (int i = 0; i < n; i++)
        if (isfinite(v[i])) v[m++] = v[i];
    if (!m) return NAN;
    qsort(v, (size_t)m, sizeof *v, cmp_double);
    return m % 2 ? v[m / 2] : 0.5 * (v[m / 2 - 1] + v[m / 2]);
}

static double rel_err(double v, double ref) {
    return fabs(v - ref) / (fabs(ref) > 1e-300 ? fabs(ref) : 1e-300);
}

static double cpu_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

typedef struct bench {
    tn_cli *cli;
    const tn_space *sp;
    int nd, nt, nout, repeat;
    double x[TN_BENCH_MAX_DESIGNS][TN_MAX_DIM];
    double rt[MAX_TOLS], at[MAX_TOLS];
    double ref[TN_BENCH_MAX_DESIGNS][TN_MAX_OUTPUTS], ref_err[TN_BENCH_MAX_DESIGNS][TN_MAX_OUTPUTS];
    const char *out[TN_MAX_OUTPUTS];
    json_t *rows;
} bench;

/* The reference on every design, and its own error: against a run at a tenth of its
 * tolerances. Returns the exit status. */
static int references(bench *b, const char *name, double rtol, double atol) {
    char r1[32], a1[32], r2[32], a2[32];
    snprintf(r1, sizeof r1, "%.17g", rtol);
    snprintf(a1, sizeof a1, "%.17g", atol);
    snprintf(r2, sizeof r2, "%.17g", rtol / 10 < 1e-14 ? 1e-14 : rtol / 10);
    snprintf(a2, sizeof a2, "%.17g", atol / 10);
    const char *const kv1[] = { "rtol", r1, "atol", a1, "max_steps", "50000000", NULL };
    const char *const kv2[] = { "rtol", r2, "atol", a2, "max_steps", "50000000", NULL };
    tn_sim *s1 = NULL, *s2 = NULL;
    int rc = tn_sim_new_with(b->cli->rt, b->cli->ctx, name, kv1, &s1);
    if (!rc) rc = tn_sim_new_with(b->cli->rt, b->cli->ctx, name, kv2, &s2);
    if (rc) {
        tn_sim_free(s1);
        fprintf(stderr, "tentacle: bench integrators: the reference: %s\n", tn_errmsg(b->cli->ctx));
        return tn_cli_exit_code(rc);
    }
    const tn_output_desc *od = tn_sim_outputs(s1, &b->nout);
    for (int o = 0; o < b->nout; o++) b->out[o] = od[o].name;
    if (!b->cli->json)
        printf("reference: %s, rtol %g, atol %g; its error estimated against rtol %g, atol %g\n",
               name, rtol, atol, atof(r2), atol / 10);
    for (int d = 0; d < b->nd && !rc; d++) {
        tn_sim_result r, f;
        tn_sim_run(s1, b->x[d], &r);
        if (!r.status) tn_sim_run(s2, b->x[d], &f);
        if (r.status || f.status) {
            fprintf(stderr, "tentacle: bench integrators: the reference failed on design %d: %s\n",
                    d, r.status ? r.message : f.message);
            rc = 1;
            break;
        }
        for (int o = 0; o < b->nout; o++) {
            b->ref[d][o] = r.outputs[o];
            b->ref_err[d][o] = rel_err(r.outputs[o], f.outputs[o]);
        }
        if (!b->cli->json) {
            printf("  design %d:", d);
            for (int k = 0; k < b->sp->dim; k++) printf(" %s=%g", b->sp->name[k], b->x[d][k]);
            printf("\n   ");
            for (int o = 0; o < b->nout; o++)
                printf(" %s %.9g %s (error ~%.1e)", b->out[o], r.outputs[o], od[o].unit, b->ref_err[d][o]);
            printf("; %ld steps, %.3f s\n", r.steps, r.wall_s);
        }
    }
    tn_sim_free(s1);
    tn_sim_free(s2);
    return rc;
}

static double row_num(json_t *row, const char *key, const char *sub) {
    json_t *v = json_object_get(row, key);
    if (sub) v = json_object_get(v, sub);
    return json_is_number(v) ? json_number_value(v) : NAN;
}

static json_t *num_or_null(double v) { return isfinite(v) ? json_real(v) : json_null(); }

/* One row: method m at tolerance t on design d, run b->repeat times. Returns the run's status
 * (TN_ERR_INTERRUPTED stops the bench). */
static int run_row(bench *b, tn_sim *sim, int create_rc, const char *create_msg, int m, int t, int d) {
    tn_sim_result r;
    double walls[100], cpus[100];
    int reps = 0;
    if (create_rc) {
        memset(&r, 0, sizeof r);
        r.status = create_rc;
        snprintf(r.message, sizeof r.message, "%s", create_msg);
    } else {
        for (; reps < b->repeat; reps++) {
            double c0 = cpu_now();
            tn_sim_run(sim, b->x[d], &r);
            cpus[reps] = cpu_now() - c0;
            walls[reps] = r.wall_s;
            if (r.status) {
                reps++;
                break;
            }
        }
    }
    const char *status = r.status == 0 ? "ok" : r.status == TN_ERR_UNSUPPORTED ? "not applicable" : "failed";
    json_t *o = json_object(), *dj = json_object(), *ej = json_object(), *rj = json_object();
    json_object_set_new(o, "integrator", json_string(methods[m].integrator));
    json_object_set_new(o, "jacobian", methods[m].jacobian ? json_string(methods[m].jacobian) : json_null());
    json_object_set_new(o, "rtol", json_real(b->rt[t]));
    json_object_set_new(o, "atol", json_real(b->at[t]));
    for (int k = 0; k < b->sp->dim; k++) json_object_set_new(dj, b->sp->name[k], json_real(b->x[d][k]));
    json_object_set_new(o, "design", dj);
    json_object_set_new(o, "design_index", json_integer(d));
    json_object_set_new(o, "status", json_string(status));
    json_object_set_new(o, "message", json_string(r.message));
    for (int q = 0; q < b->nout; q++) {
        json_object_set_new(ej, b->out[q], r.status ? json_null() : num_or_null(rel_err(r.outputs[q], b->ref[d][q])));
        json_object_set_new(rj, b->out[q], num_or_null(b->ref_err[d][q]));
    }
    json_object_set_new(o, "error", ej);
    json_object_set_new(o, "reference_error", rj);
    int ran = reps > 0;
    json_object_set_new(o, "steps", ran ? json_integer(r.steps) : json_null());
    json_object_set_new(o, "rhs_evals", ran ? json_integer(r.rhs_evals) : json_null());
    json_object_set_new(o, "jac_evals", ran ? json_integer(r.jac_evals) : json_null());
    double wmin = INFINITY, wmax = -INFINITY;
    for (int i = 0; i < reps; i++) {
        wmin = fmin(wmin, walls[i]);
        wmax = fmax(wmax, walls[i]);
    }
    json_object_set_new(o, "wall_s", ran ? num_or_null(median(walls, reps)) : json_null());
    json_object_set_new(o, "wall_min_s", ran ? json_real(wmin) : json_null());
    json_object_set_new(o, "wall_max_s", ran ? json_real(wmax) : json_null());
    json_object_set_new(o, "cpu_s", ran ? num_or_null(median(cpus, reps)) : json_null());
    json_object_set_new(o, "repeats", json_integer(reps));
    json_array_append_new(b->rows, o);
    if (!b->cli->json) {
        printf("%-11s %-9s %-7g %-3d %-14s", methods[m].integrator,
               methods[m].jacobian ? methods[m].jacobian : "-", b->rt[t], d, status);
        for (int q = 0; q < b->nout; q++)
            printf(" %12.2e", row_num(o, "error", b->out[q]));
        if (ran)
            printf(" %8ld %9ld %6ld %9.1f %9.1f\n", r.steps, r.rhs_evals, r.jac_evals,
                   1e3 * json_number_value(json_object_get(o, "wall_s")),
                   1e3 * json_number_value(json_object_get(o, "cpu_s")));
        else
            printf("  %s\n", r.message);
    }
    return r.status;
}

/* The work-precision diagrams: for each output, error against wall time, CPU time and
 * right-hand-side evaluations; a panel per design (up to 11) and the median over designs. */
static int plots(bench *b, const char *dir, const int *ms, int nm) {
    if (mkdir(dir, 0777) != 0 && errno != EEXIST) {
        fprintf(stderr, "tentacle: bench integrators: cannot create '%s': %s\n", dir, strerror(errno));
        return 1;
    }
    int per = b->nd <= 11 ? b->nd : 0, np = per + 1, rc = 0;
    size_t cells = (size_t)np * (size_t)nm * (size_t)b->nt;
    double *cost = calloc(cells, sizeof *cost), *err = calloc(cells, sizeof *err);
    char (*lab)[48] = calloc((size_t)nm, sizeof *lab), (*pt)[160] = calloc((size_t)np, sizeof *pt);
    const char **labp = calloc((size_t)nm, sizeof *labp), **ptp = calloc((size_t)np, sizeof *ptp);
    if (!cost || !err || !lab || !pt || !labp || !ptp) {
        fprintf(stderr, "tentacle: bench integrators: no memory for the figures\n");
        rc = 1;
    }
    for (int s = 0; !rc && s < nm; s++) {
        const method *me = &methods[ms[s]];
        snprintf(lab[s], sizeof lab[s], "%s%s%s", me->integrator, me->jacobian ? " " : "",
                 me->jacobian ? me->jacobian : "");
        labp[s] = lab[s];
    }
    for (int p = 0; !rc && p < np; p++) {
        if (p < per) {
            int u = snprintf(pt[p], sizeof pt[p], "design %d:", p);
            for (int k = 0; k < b->sp->dim && u < (int)sizeof pt[p]; k++)
                u += snprintf(pt[p] + u, sizeof pt[p] - (size_t)u, " %s=%g", b->sp->name[k], b->x[p][k]);
        } else {
            snprintf(pt[p], sizeof pt[p], "median over %d designs", b->nd);
        }
        ptp[p] = pt[p];
    }
    static const char *const xk[3] = { "wall_s", "cpu_s", "rhs_evals" };
    static const char *const xl[3] = { "wall time per simulation [s]", "CPU time per simulation [s]",
                                       "right-hand-side evaluations" };
    static const char *const xf[3] = { "wall", "cpu", "rhs" };
    for (int q = 0; !rc && q < b->nout; q++)
        for (int a = 0; !rc && a < 3; a++) {
            /* rows are in order method, tolerance, design */
            for (int s = 0; s < nm; s++)
                for (int t = 0; t < b->nt; t++) {
                    double ev[TN_BENCH_MAX_DESIGNS], cv[TN_BENCH_MAX_DESIGNS];
                    for (int d = 0; d < b->nd; d++) {
                        json_t *row = json_array_get(b->rows, ((size_t)s * b->nt + t) * b->nd + d);
                        ev[d] = row_num(row, "error", b->out[q]);
                        cv[d] = ev[d] == ev[d] ? row_num(row, xk[a], NULL) : NAN;
                        if (d < per) {
                            size_t i = ((size_t)d * nm + s) * b->nt + t;
                            err[i] = ev[d];
                            cost[i] = cv[d];
                        }
                    }
                    int failed = 0;
                    for (int d = 0; d < b->nd; d++) failed += !(ev[d] == ev[d]);
                    size_t i = ((size_t)per * nm + s) * b->nt + t;
                    /* the median only when every design ran */
                    err[i] = failed ? NAN : median(ev, b->nd);
                    cost[i] = failed ? NAN : median(cv, b->nd);
                }
            char path[4200], title[256], yl[128];
            snprintf(path, sizeof path, "%s/wp_%s_%s", dir, b->out[q], xf[a]);
            snprintf(title, sizeof title, "%s: error against the reference", b->out[q]);
            snprintf(yl, sizeof yl, "relative error");
            if ((rc = tn_plot_wp(b->cli->ctx, path, title, xl[a], yl, np, ptp, nm, labp, b->nt, cost, err)) != 0) {
                fprintf(stderr, "tentacle: bench integrators: %s\n", tn_errmsg(b->cli->ctx));
                rc = 1;
            }
        }
    free(cost); free(err); free(lab); free(pt); free(labp); free(ptp);
    return rc;
}

static int bench_run(bench *b, const char *only, const char *csv_path, const char *plot_dir) {
    int ms[NMETHODS], nm = 0, counts[3] = { 0, 0, 0 };
    for (int m = 0; m < NMETHODS; m++)
        if (in_list(only, methods[m].integrator)) ms[nm++] = m;
    if (!b->cli->json) {
        printf("\n%-11s %-9s %-7s %-3s %-14s", "integrator", "jacobian", "rtol", "d", "status");
        for (int q = 0; q < b->nout; q++) printf(" %12.12s", b->out[q]);
        printf(" %8s %9s %6s %9s %9s\n", "steps", "rhs", "jac", "wall_ms", "cpu_ms");
    }
    for (int s = 0; s < nm; s++) {
        int m = ms[s];
        for (int t = 0; t < b->nt; t++) {
            char rt_s[32], at_s[32];
            snprintf(rt_s, sizeof rt_s, "%.17g", b->rt[t]);
            snprintf(at_s, sizeof at_s, "%.17g", b->at[t]);
            const char *kv[10];
            int q = 0;
            kv[q++] = "rtol"; kv[q++] = rt_s; kv[q++] = "atol"; kv[q++] = at_s;
            if (methods[m].jacobian) { kv[q++] = "jacobian"; kv[q++] = methods[m].jacobian; }
            if (methods[m].max_steps) { kv[q++] = "max_steps"; kv[q++] = methods[m].max_steps; }
            kv[q] = NULL;
            tn_sim *sim = NULL;
            int crc = tn_sim_new_with(b->cli->rt, b->cli->ctx, methods[m].integrator, kv, &sim);
            char cmsg[512] = "";
            if (crc) snprintf(cmsg, sizeof cmsg, "%s", tn_errmsg(b->cli->ctx));
            size_t first = json_array_size(b->rows);
            int stop = 0;
            for (int d = 0; d < b->nd && !stop; d++) stop = run_row(b, sim, crc, cmsg, m, t, d) == TN_ERR_INTERRUPTED;
            tn_sim_free(sim);
            if (stop) {
                fprintf(stderr, "tentacle: bench integrators: interrupted; %s and the figures are left as they were\n",
                        csv_path);
                return 1;
            }
            double w[TN_BENCH_MAX_DESIGNS];
            for (int d = 0; d < b->nd; d++) {
                json_t *row = json_array_get(b->rows, first + (size_t)d);
                const char *st = json_string_value(json_object_get(row, "status"));
                counts[st[0] == 'o' ? 0 : st[0] == 'f' ? 1 : 2]++;
                w[d] = row_num(row, "wall_s", NULL);
            }
            if (!b->cli->json) printf("  median wall %.1f ms over the designs that ran\n\n", 1e3 * median(w, b->nd));
        }
    }
    int rc = tn_bench_write_csv(csv_path, b->rows, b->sp, b->nout, b->out);
    if (!rc && plot_dir) rc = plots(b, plot_dir, ms, nm);
    if (!b->cli->json)
        printf("%d ok, %d failed, %d not applicable (each shown as such above); CSV in %s%s%s\n%s\n",
               counts[0], counts[1], counts[2], csv_path, plot_dir ? "; figures in " : "",
               plot_dir ? plot_dir : "", noise_note);
    return rc;
}

int tn_cmd_bench_integrators(int argc, char **argv) {
    tn_cli cli;
    static const char *const extra[] = { "--csv=", "--quick", "--only=", "--plot=", "--design=",
                                         "--designs=", "--tolerances=", "--reference=",
                                         "--reference-integrator=", "--repeat=", NULL };
    int rc = tn_cli_parse(&cli, argc, argv, usage, extra);
    if (rc) return rc;
    if (cli.nrest) {
        fprintf(stderr, "tentacle: bench integrators: unexpected argument '%s'\nusage: %s\n", cli.rest[0], usage);
        return 2;
    }
    /* every argument is checked before anything runs or any file is written */
    int quick = tn_cli_flag(&cli, "--quick") != NULL;
    const char *only = tn_cli_flag(&cli, "--only"), *s;
    static bench b;
    memset(&b, 0, sizeof b);
    b.cli = &cli;
    b.repeat = 1;
    if ((s = tn_cli_flag(&cli, "--repeat"))) {
        char *e;
        long k = strtol(s, &e, 10);
        if (e == s || *e || k < 1 || k > 100) {
            fprintf(stderr, "tentacle: bench integrators: --repeat: expected 1 to 100, got '%s'\n", s);
            return 2;
        }
        b.repeat = (int)k;
    }
    static const double ladder[] = { 1e-3, 1e-4, 1e-5, 1e-6 };
    if ((s = tn_cli_flag(&cli, "--tolerances"))) {
        if ((rc = parse_tols(s, b.rt, b.at, &b.nt)) != 0) return rc;
    } else {
        b.nt = quick ? 2 : 4;
        for (int t = 0; t < b.nt; t++) {
            b.rt[t] = ladder[quick ? t + 1 : t];
            b.at[t] = b.rt[t] / 100;
        }
    }
    double ref_rt = 1e-10, ref_at = 1e-12;
    if ((s = tn_cli_flag(&cli, "--reference"))) {
        const char *c = strchr(s, ',');
        if (!c || !parse_pos(s, c, &ref_rt) || !(ref_rt < 1) || !parse_pos(c + 1, c + strlen(c), &ref_at)) {
            fprintf(stderr, "tentacle: bench integrators: --reference: expected RTOL,ATOL "
                    "(0 < RTOL < 1, ATOL > 0), got '%s'\n", s);
            return 2;
        }
    }
    const char *ref_name = tn_cli_flag(&cli, "--reference-integrator");
    const char *csv_path = tn_cli_flag(&cli, "--csv"), *plot_dir = tn_cli_flag(&cli, "--plot");
    if (!csv_path) csv_path = "bench-integrators.csv";
    if ((rc = tn_cli_open(&cli)) != 0) return rc;
    build_methods(tn_runtime_registry(cli.rt));
    if (only && (rc = check_only(only)) != 0) {
        tn_cli_close(&cli);
        return rc;
    }
    if (!ref_name) ref_name = tn_runtime_plugin(cli.rt, TN_KIND_INTEGRATOR)->name;
    b.sp = tn_runtime_space(cli.rt);
    const char *what = NULL;
    rc = tn_bench_designs(&cli, b.sp, quick, tn_runtime_study(cli.rt)->seed, b.x, &b.nd, &what);
    if (!rc) {
        if (!cli.json) printf("designs: %d, %s\n%s\n", b.nd, what, noise_note);
        rc = references(&b, ref_name, ref_rt, ref_at);
    }
    if (!rc) {
        b.rows = json_array();
        rc = bench_run(&b, only, csv_path, plot_dir);
        if (!rc && cli.json) {
            json_t *top = json_object(), *ref = json_object();
            json_object_set_new(ref, "integrator", json_string(ref_name));
            json_object_set_new(ref, "rtol", json_real(ref_rt));
            json_object_set_new(ref, "atol", json_real(ref_at));
            json_object_set_new(top, "reference", ref);
            json_object_set_new(top, "designs_from", json_string(what));
            json_object_set_new(top, "note", json_string(noise_note));
            json_object_set_new(top, "rows", b.rows);
            b.rows = NULL;
            char *txt = json_dumps(top, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(10));
            if (txt) printf("%s\n", txt);
            free(txt);
            json_decref(top);
        }
        json_decref(b.rows);
    }
    tn_cli_close(&cli);
    return rc;
}
