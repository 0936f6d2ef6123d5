/* tentacle bench integrators [-c FILE] [--set ...] [--json] [--csv F] [--quick] [--only NAME,...]
 * Every integrator at a ladder of tolerances on a fixed set of designs spanning the box,
 * against a reference (cvode-bdf, rtol 1e-10, atol 1e-12): relative errors of the mean thrust
 * and velocity, steps, evaluations and wall time per simulation. Failures are reported. */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <jansson.h>

#include <tentacle/host/sim.h>

#include "commands.h"
#include "common.h"

static const char *const usage =
    "tentacle bench integrators [-c FILE] [--set S.K=V]... [--json] [--csv F.csv] [--quick] [--only NAME,...]";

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

/* Designs (l [m], c, f [Hz], A [deg]) spanning the box; other variables at their centre. */
static const double designs[][4] = {
    { 0.40, 0.40, 0.50, 60 },  /* the paper's figure 2 */
    { 0.10, 0.00, 0.10, 20 },  /* short, soft, slow, small */
    { 0.60, 1.00, 3.00, 135 }, /* long, stiff, fast, large */
    { 0.60, 0.00, 3.00, 135 }, /* long, soft, fast, large */
    { 0.10, 1.00, 3.00, 135 }, /* short, stiff, fast, large */
    { 0.25, 0.70, 1.00, 90 },
    { 0.50, 0.20, 0.05, 120 }, /* very slow */
    { 0.15, 0.50, 2.00, 10 },  /* fast, small */
};
static const double rtols[] = { 1e-3, 1e-4, 1e-5, 1e-6 };

typedef struct method {
    const char *integrator, *jacobian, *max_steps;
} method;
static const method methods[] = {
    { "cvode-bdf", "auto", NULL },     { "cvode-bdf", "analytic", NULL },
    { "cvode-bdf", "dq-dense", NULL }, { "cvode-bdf", "dq-band", NULL },
    { "cvode-adams", "auto", "200000" }, { "arkode-dirk", "auto", "200000" },
    { "arkode-erk", NULL, "200000" },
};

static int cmp_double(const void *a, const void *b) {
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

static double rel_err(double v, double ref) {
    return fabs(v - ref) / (fabs(ref) > 1e-12 ? fabs(ref) : 1e-12);
}

int tn_cmd_bench_integrators(int argc, char **argv) {
    tn_cli cli;
    static const char *const extra[] = { "--csv=", "--quick", "--only=", NULL };
    int rc = tn_cli_parse(&cli, argc, argv, usage, extra);
    if (rc) return rc;
    if (cli.nrest) {
        fprintf(stderr, "tentacle: bench integrators: unexpected argument '%s'\nusage: %s\n", cli.rest[0], usage);
        return 2;
    }
    if ((rc = tn_cli_open(&cli)) != 0) return rc;
    int quick = tn_cli_flag(&cli, "--quick") != NULL;
    const char *only = tn_cli_flag(&cli, "--only");
    const char *csv_path = tn_cli_flag(&cli, "--csv");
    if (!csv_path) csv_path = "bench-integrators.csv";
    const tn_space *sp = tn_runtime_space(cli.rt);
    int nd = quick ? 2 : (int)(sizeof designs / sizeof designs[0]);
    int nr = quick ? 2 : (int)(sizeof rtols / sizeof rtols[0]);
    int nm = (int)(sizeof methods / sizeof methods[0]);
    static const char *const names[4] = { "l", "c", "f", "A" };
    double x[8][TN_MAX_DIM];
    for (int d = 0; d < nd; d++) {
        for (int k = 0; k < sp->dim; k++) x[d][k] = 0.5 * (sp->lo[k] + sp->hi[k]);
        for (int j = 0; j < 4; j++) {
            int k = tn_space_index(sp, names[j]);
            if (k >= 0) x[d][k] = fmin(fmax(designs[d][j], sp->lo[k]), sp->hi[k]);
        }
    }
    FILE *csv = fopen(csv_path, "w");
    if (!csv) {
        fprintf(stderr, "tentacle: bench integrators: cannot write '%s': %s\n", csv_path, strerror(errno));
        tn_cli_close(&cli);
        return 1;
    }
    fprintf(csv, "integrator,jacobian,rtol,atol");
    for (int k = 0; k < sp->dim; k++) fprintf(csv, ",%s", sp->name[k]);
    fprintf(csv, ",status,error_thrust,error_velocity,steps,rhs_evals,jac_evals,wall_s,message\n");

    /* references */
    double ref[8][2];
    tn_sim *rs = NULL;
    const char *const rkv[] = { "rtol", "1e-10", "atol", "1e-12", "max_steps", "50000000", NULL };
    if ((rc = tn_sim_new_with(cli.rt, cli.ctx, "cvode-bdf", rkv, &rs)) != 0) {
        fclose(csv);
        rc = tn_cli_fail(&cli, rc);
        tn_cli_close(&cli);
        return rc;
    }
    if (!cli.json) printf("reference: cvode-bdf, rtol 1e-10, atol 1e-12\n");
    for (int d = 0; d < nd; d++) {
        tn_sim_result r;
        tn_sim_run(rs, x[d], &r);
        if (r.status) {
            fprintf(stderr, "tentacle: bench integrators: the reference failed on design %d: %s\n", d, r.message);
            tn_sim_free(rs);
            fclose(csv);
            tn_cli_close(&cli);
            return 1;
        }
        ref[d][0] = r.outputs[0];
        ref[d][1] = r.outputs[1];
        if (!cli.json) {
            printf("  design %d:", d);
            for (int k = 0; k < sp->dim; k++) printf(" %s=%g", sp->name[k], x[d][k]);
            printf("  thrust %.6g mN, velocity %.6g cm/s (%ld steps, %.3f s)\n", r.outputs[0],
                   r.outputs[1], r.steps, r.wall_s);
        }
    }
    tn_sim_free(rs);

    json_t *arr = json_array();
    if (!cli.json)
        printf("\n%-12s %-9s %-6s %-6s %-8s %10s %10s %8s %9s %7s %9s\n", "integrator", "jacobian",
               "rtol", "design", "status", "err_T", "err_v", "steps", "rhs", "jac", "wall_ms");
    int failures = 0;
    for (int m = 0; m < nm; m++) {
        if (!in_list(only, methods[m].integrator)) continue;
        for (int t = 0; t < nr; t++) {
            char rt_s[32], at_s[32];
            double rtol = rtols[quick ? t + 1 : t];
            snprintf(rt_s, sizeof rt_s, "%g", rtol);
            snprintf(at_s, sizeof at_s, "%g", rtol / 100);
            const char *kv[10];
            int q = 0;
            kv[q++] = "rtol"; kv[q++] = rt_s; kv[q++] = "atol"; kv[q++] = at_s;
            if (methods[m].jacobian) { kv[q++] = "jacobian"; kv[q++] = methods[m].jacobian; }
            if (methods[m].max_steps) { kv[q++] = "max_steps"; kv[q++] = methods[m].max_steps; }
            kv[q] = NULL;
            tn_sim *sim = NULL;
            if ((rc = tn_sim_new_with(cli.rt, cli.ctx, methods[m].integrator, kv, &sim)) != 0) {
                fprintf(stderr, "tentacle: bench integrators: %s: %s\n", methods[m].integrator,
                        tn_errmsg(cli.ctx));
                continue;
            }
            double walls[8];
            for (int d = 0; d < nd; d++) {
                tn_sim_result r;
                tn_sim_run(sim, x[d], &r);
                double eT = r.status ? NAN : rel_err(r.outputs[0], ref[d][0]);
                double ev = r.status ? NAN : rel_err(r.outputs[1], ref[d][1]);
                walls[d] = r.wall_s;
                failures += r.status != 0;
                const char *jac = methods[m].jacobian ? methods[m].jacobian : "-";
                const char *status = r.status ? tn_status_name(r.status) : "ok";
                if (!cli.json)
                    printf("%-12s %-9s %-6s %-6d %-8s %10.2e %10.2e %8ld %9ld %7ld %9.1f\n",
                           methods[m].integrator, jac, rt_s, d, status, eT, ev, r.steps,
                           r.rhs_evals, r.jac_evals, 1e3 * r.wall_s);
                fprintf(csv, "%s,%s,%s,%s", methods[m].integrator, jac, rt_s, at_s);
                for (int k = 0; k < sp->dim; k++) fprintf(csv, ",%.10g", x[d][k]);
                fprintf(csv, ",%s,%.6e,%.6e,%ld,%ld,%ld,%.6f,\"", status, eT, ev, r.steps,
                        r.rhs_evals, r.jac_evals, r.wall_s);
                for (const char *c = r.message; *c; c++) fputs(*c == '"' ? "\"\"" : (char[2]){ *c, 0 }, csv);
                fputs("\"\n", csv);
                json_t *o = json_object(), *dj = json_object();
                json_object_set_new(o, "integrator", json_string(methods[m].integrator));
                json_object_set_new(o, "jacobian", methods[m].jacobian ? json_string(jac) : json_null());
                json_object_set_new(o, "rtol", json_real(rtol));
                json_object_set_new(o, "atol", json_real(rtol / 100));
                for (int k = 0; k < sp->dim; k++) json_object_set_new(dj, sp->name[k], json_real(x[d][k]));
                json_object_set_new(o, "design", dj);
                json_object_set_new(o, "status", json_string(status));
                json_object_set_new(o, "message", json_string(r.message));
                json_object_set_new(o, "error_thrust", r.status ? json_null() : json_real(eT));
                json_object_set_new(o, "error_velocity", r.status ? json_null() : json_real(ev));
                json_object_set_new(o, "steps", json_integer(r.steps));
                json_object_set_new(o, "rhs_evals", json_integer(r.rhs_evals));
                json_object_set_new(o, "jac_evals", json_integer(r.jac_evals));
                json_object_set_new(o, "wall_s", json_real(r.wall_s));
                json_array_append_new(arr, o);
            }
            qsort(walls, (size_t)nd, sizeof walls[0], cmp_double);
            if (!cli.json)
                printf("%-12s %-9s %-6s median %.1f ms, max %.1f ms over %d designs\n\n",
                       methods[m].integrator, methods[m].jacobian ? methods[m].jacobian : "-", rt_s,
                       1e3 * (nd % 2 ? walls[nd / 2] : 0.5 * (walls[nd / 2 - 1] + walls[nd / 2])),
                       1e3 * walls[nd - 1], nd);
            tn_sim_free(sim);
        }
    }
    fclose(csv);
    if (cli.json) {
        char *s = json_dumps(arr, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(10));
        if (s) printf("%s\n", s);
        free(s);
    } else {
        printf("%d failed simulations (shown as such above); CSV in %s\n", failures, csv_path);
    }
    json_decref(arr);
    tn_cli_close(&cli);
    return 0;
}
