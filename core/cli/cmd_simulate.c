/* tentacle simulate [-c FILE] [--set S.K=V]... l=0.4 c=0.4 f=0.5 A=60 [--json]
 *                   [--timeseries F.csv]
 * Simulates one design with the configured model, waveform and integrator. Every design
 * variable must be given, inside its bounds. */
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
    "tentacle simulate [-c FILE] [--set S.K=V]... l=0.4 c=0.4 f=0.5 A=60 [--json] "
    "[--timeseries F.csv]";

/* Reads NAME=VALUE words into x (space order); prints the error and returns 2 on bad input. */
static int read_design(const tn_space *sp, char **words, int n, double *x) {
    int given[TN_MAX_DIM] = { 0 };
    char names[512] = "";
    for (int i = 0; i < sp->dim; i++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "", sp->name[i]);
    for (int w = 0; w < n; w++) {
        const char *eq = strchr(words[w], '=');
        if (!eq || eq == words[w]) {
            fprintf(stderr, "tentacle: simulate: '%s' is not NAME=VALUE (design variables: %s)\nusage: %s\n",
                    words[w], names, usage);
            return 2;
        }
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(eq - words[w]), words[w]);
        int k = tn_space_index(sp, name);
        if (k < 0) {
            fprintf(stderr, "tentacle: simulate: unknown design variable '%s' (design variables: %s)\n",
                    name, names);
            return 2;
        }
        char *end;
        errno = 0;
        double v = strtod(eq + 1, &end);
        if (eq[1] == 0 || *end != 0 || errno || !isfinite(v)) {
            fprintf(stderr, "tentacle: simulate: design variable %s = '%s' is not a finite number\n",
                    name, eq + 1);
            return 2;
        }
        if (given[k]) {
            fprintf(stderr, "tentacle: simulate: design variable %s is given twice\n", name);
            return 2;
        }
        if (v < sp->lo[k] || v > sp->hi[k]) {
            fprintf(stderr, "tentacle: simulate: design variable %s = %g %s is outside its bounds "
                    "[%g, %g] (change them in [design], e.g. --set design.%s=\"LO HI\")\n",
                    name, v, sp->unit[k], sp->lo[k], sp->hi[k], name);
            return 2;
        }
        given[k] = 1;
        x[k] = v;
    }
    for (int k = 0; k < sp->dim; k++) {
        if (!given[k]) {
            fprintf(stderr, "tentacle: simulate: missing design variable %s [%s], bounds [%g, %g] "
                    "(give every one of: %s)\n", sp->name[k], sp->unit[k], sp->lo[k], sp->hi[k], names);
            return 2;
        }
    }
    return 0;
}

static void print_json(const tn_cli *cli, const tn_space *sp, const double *x, const tn_sim *sim,
                       const tn_sim_result *res) {
    json_t *o = json_object(), *d = json_object();
    for (int k = 0; k < sp->dim; k++) json_object_set_new(d, sp->name[k], json_real(x[k]));
    json_object_set_new(o, "design", d);
    int no;
    const tn_output_desc *outs = tn_sim_outputs(sim, &no);
    for (int i = 0; i < no; i++)
        json_object_set_new(o, outs[i].name, res->status ? json_null() : json_real(res->outputs[i]));
    json_object_set_new(o, "steps", json_integer(res->steps));
    json_object_set_new(o, "rhs_evals", json_integer(res->rhs_evals));
    json_object_set_new(o, "jac_evals", json_integer(res->jac_evals));
    json_object_set_new(o, "wall_s", json_real(res->wall_s));
    json_object_set_new(o, "t_reached", json_real(res->t_reached));
    json_object_set_new(o, "status", json_string(res->status ? tn_status_name(res->status) : "ok"));
    json_object_set_new(o, "message", json_string(res->message));
    const int kinds[3] = { TN_KIND_MODEL, TN_KIND_WAVEFORM, TN_KIND_INTEGRATOR };
    for (int i = 0; i < 3; i++)
        json_object_set_new(o, tn_kind_name(kinds[i]),
                            json_string(tn_runtime_plugin(cli->rt, kinds[i])->name));
    char *s = json_dumps(o, JSON_INDENT(2) | JSON_PRESERVE_ORDER | JSON_REAL_PRECISION(10));
    if (s) printf("%s\n", s);
    free(s);
    json_decref(o);
}

static void print_plain(const tn_cli *cli, const tn_sim *sim, const tn_sim_result *res) {
    int no;
    const tn_output_desc *outs = tn_sim_outputs(sim, &no);
    for (int i = 0; i < no; i++)
        printf("%-14s %14.6g %s\n", outs[i].name, res->outputs[i], outs[i].unit);
    printf("%-14s %14ld\n", "steps", res->steps);
    printf("%-14s %14ld\n", "rhs_evals", res->rhs_evals);
    printf("%-14s %14ld\n", "jac_evals", res->jac_evals);
    printf("%-14s %14.4f s (%s, %s, %s)\n", "wall", res->wall_s,
           tn_runtime_plugin(cli->rt, TN_KIND_MODEL)->name,
           tn_runtime_plugin(cli->rt, TN_KIND_WAVEFORM)->name,
           tn_runtime_plugin(cli->rt, TN_KIND_INTEGRATOR)->name);
}

int tn_cmd_simulate(int argc, char **argv) {
    tn_cli cli;
    static const char *const extra[] = { "--timeseries=", NULL };
    int rc = tn_cli_parse(&cli, argc, argv, usage, extra);
    if (rc) return rc;
    if ((rc = tn_cli_open(&cli)) != 0) return rc;
    const tn_space *sp = tn_runtime_space(cli.rt);
    double x[TN_MAX_DIM];
    if ((rc = read_design(sp, cli.rest, cli.nrest, x)) != 0) {
        tn_cli_close(&cli);
        return rc;
    }
    tn_sim *sim = NULL;
    if ((rc = tn_sim_new(cli.rt, cli.ctx, &sim)) != 0) {
        rc = tn_cli_fail(&cli, rc);
        tn_cli_close(&cli);
        return rc;
    }
    const char *ts = tn_cli_flag(&cli, "--timeseries");
    tn_sim_result res;
    if (ts) {
        FILE *f = fopen(ts, "w");
        if (!f) {
            fprintf(stderr, "tentacle: simulate: cannot write the time series '%s': %s\n", ts,
                    strerror(errno));
            tn_sim_free(sim);
            tn_cli_close(&cli);
            return 1;
        }
        tn_sim_series(sim, x, 0, f, &res);
        if (fclose(f) != 0 && res.status == 0) {
            fprintf(stderr, "tentacle: simulate: writing '%s' failed: %s\n", ts, strerror(errno));
            res.status = TN_ERR_IO;
        }
    } else {
        tn_sim_run(sim, x, &res);
    }
    if (cli.json) print_json(&cli, sp, x, sim, &res);
    else if (res.status == 0) print_plain(&cli, sim, &res);
    if (res.status) {
        fprintf(stderr, "tentacle: simulate: the simulation failed (%s): %s\n",
                tn_status_name(res.status), res.message);
        rc = 1;
    }
    tn_sim_free(sim);
    tn_cli_close(&cli);
    return rc;
}
