/* tentacle simulate [-c FILE] [--set S.K=V]... l=0.4 c=0.4 f=0.5 A=60 [--json]
 *                   [--timeseries F.csv] [--plot DIR] [--animate FILE.gif [--frames N]
 *                   [--fps R] [--size WxH] [--span FROM:TO]]
 * Simulates one design with the configured model, waveform and integrator. Every design
 * variable must be given, inside its bounds. --plot draws figures 1 and 2 and the shapes,
 * --animate the motion (simplot.h). */
#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_lazy.h"

#include <tentacle/options.h>
#include <tentacle/host/sim.h>
#include <tentacle/host/simplot.h>

#include "commands.h"
#include "common.h"
#include "text_width.h"

static const char *const usage =
    "tentacle simulate [-c FILE] [--set S.K=V]... l=0.4 c=0.4 f=0.5 A=60 [--json] "
    "[--timeseries F.csv] [--plot DIR] [--animate FILE.gif [--frames N] [--fps R] [--size WxH] "
    "[--span FROM:TO]]";

/* Reads the animation's flags; prints the error and returns 2 on bad input. */
static int read_anim(const tn_cli *cli, tn_context *ctx, tn_anim_opts *a) {
    *a = tn_anim_defaults();
    const char *v;
    char *end;
    if ((v = tn_cli_flag(cli, "--frames")) != NULL) {
        errno = 0;
        long n = strtol(v, &end, 10);
        if (!*v || *end || errno || n < 1 || n > 10000) {
            fprintf(stderr, "tentacle: simulate: --frames '%s' is not a whole number from 1 to 10000\n", v);
            return 2;
        }
        a->frames = (int)n;
    }
    if ((v = tn_cli_flag(cli, "--fps")) != NULL) {
        a->fps = NAN;
        if (tn_parse_double(v, &a->fps) || !(a->fps > 0 && a->fps <= 100)) {
            fprintf(stderr, "tentacle: simulate: --fps '%s' is not a number in (0, 100]\n", v);
            return 2;
        }
    }
    if ((v = tn_cli_flag(cli, "--size")) != NULL) {
        int w = 0, h = 0, used = 0;
        if (sscanf(v, "%dx%d%n", &w, &h, &used) != 2 || v[used] || w < 32 || h < 32 || w > 4096 ||
            h > 4096) {
            fprintf(stderr, "tentacle: simulate: --size '%s' is not WIDTHxHEIGHT in pixels, each 32 to 4096\n", v);
            return 2;
        }
        a->width = w;
        a->height = h;
    }
    if ((v = tn_cli_flag(cli, "--span")) != NULL) {
        const char *colon = strchr(v, ':');
        char from[128];
        int ok = colon && colon > v && (size_t)(colon - v) < sizeof from;
        if (ok) {
            snprintf(from, sizeof from, "%.*s", (int)(colon - v), v);
            ok = !tn_parse_double(from, &a->from) && !tn_parse_double(colon + 1, &a->to) && a->from < a->to;
        }
        if (!ok) {
            fprintf(stderr, "tentacle: simulate: --span '%s' is not FROM:TO in seconds with FROM < TO\n", v);
            return 2;
        }
    }
    if (tn_anim_check(ctx, a)) {
        fprintf(stderr, "tentacle: simulate: %s\n", tn_errmsg(ctx));
        return 2;
    }
    return 0;
}

/* Reads NAME=VALUE words into x (space order); prints the error and returns 2 on bad input. */
static int read_design(const tn_space *sp, char **words, int n, double *x) {
    int given[TN_MAX_DIM] = { 0 };
    char names[512] = "";
    for (int i = 0; i < sp->dim; i++)
        snprintf(names + strlen(names), sizeof names - strlen(names), "%s%s", i ? ", " : "", sp->name[i]);
    for (int w = 0; w < n; w++) {
        const char *eq = strchr(words[w], '=');
        char wx[128];
        if (!eq || eq == words[w]) {
            fprintf(stderr, "tentacle: simulate: '%s' is not NAME=VALUE (design variables: %s)\nusage: %s\n",
                    tn_value_excerpt(words[w], wx, sizeof wx), names, usage);
            return 2;
        }
        char name[64];
        snprintf(name, sizeof name, "%.*s", (int)(eq - words[w]), words[w]);
        int k = tn_space_index(sp, name);
        if (k < 0) {
            fprintf(stderr, "tentacle: simulate: unknown design variable '%s' (design variables: %s)\n",
                    tn_value_excerpt(name, wx, sizeof wx), names);
            return 2;
        }
        double v;
        const char *why = tn_parse_double(eq + 1, &v);
        if (why) {
            fprintf(stderr, "tentacle: simulate: design variable %s = '%s' is %s\n", name,
                    tn_value_excerpt(eq + 1, wx, sizeof wx), why);
            return 2;
        }
        if (given[k]) {
            fprintf(stderr, "tentacle: simulate: design variable %s is given twice\n", name);
            return 2;
        }
        if (v < sp->lo[k] || v > sp->hi[k]) {
            char vt[40], lo[40], hi[40]; /* round-trip digits: 0.09999999999999999 is not 0.1 */
            tn_format_double(vt, sizeof vt, v);
            tn_format_double(lo, sizeof lo, sp->lo[k]);
            tn_format_double(hi, sizeof hi, sp->hi[k]);
            fprintf(stderr, "tentacle: simulate: design variable %s = %s %s is outside its bounds "
                    "[%s, %s] (change them in [design], e.g. --set design.%s=\"LO HI\")\n",
                    name, vt, sp->unit[k], lo, hi, name);
            return 2;
        }
        given[k] = 1;
        x[k] = v;
    }
    for (int k = 0; k < sp->dim; k++) {
        if (!given[k]) {
            char lo[40], hi[40];
            tn_format_double(lo, sizeof lo, sp->lo[k]);
            tn_format_double(hi, sizeof hi, sp->hi[k]);
            fprintf(stderr, "tentacle: simulate: missing design variable %s [%s], bounds [%s, %s] "
                    "(give every one of: %s)\n", sp->name[k], sp->unit[k], lo, hi, names);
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
    for (int i = 0; i < no; i++) {
        tn_text_pad(stdout, outs[i].name, -14);
        printf(" %14.6g %s\n", res->outputs[i], outs[i].unit && *outs[i].unit ? outs[i].unit : "-");
    }
    printf("%-14s %14ld\n", "steps", res->steps);
    printf("%-14s %14ld\n", "rhs_evals", res->rhs_evals);
    printf("%-14s %14ld\n", "jac_evals", res->jac_evals);
    printf("%-14s %14.4f s (%s, %s, %s)\n", "wall", res->wall_s,
           tn_runtime_plugin(cli->rt, TN_KIND_MODEL)->name,
           tn_runtime_plugin(cli->rt, TN_KIND_WAVEFORM)->name,
           tn_runtime_plugin(cli->rt, TN_KIND_INTEGRATOR)->name);
}

/* The integrator's configured double option name, or NAN when it has none. */
static double integ_option(const tn_cli *cli, const char *name) {
    tn_instance *in = NULL;
    tn_context *sub = tn_context_clone(cli->ctx);
    double v = NAN;
    if (sub && tn_runtime_instance(cli->rt, sub, TN_KIND_INTEGRATOR, &in) == 0) {
        const tn_option *o = tn_option_find(in->desc->options, name);
        char buf[64];
        if (o && o->type == TN_OPT_DOUBLE && tn_option_format(o, in->state, buf, sizeof buf) > 0) v = strtod(buf, NULL);
    }
    tn_instance_free(in);
    tn_context_free(sub);
    return v;
}

/* Warns when a quadrature the model's means come from changed by less than the absolute
 * tolerance that governs it (the integrator's atol_quadrature, or its atol when that is 0)
 * summed over the steps, the bound of its accumulated local errors: such a mean is not
 * controlled, and may be wrong even in sign. */
static void warn_quadratures(const tn_cli *cli, const tn_sim *sim, long steps) {
    double span[TN_SIM_MAX_QUAD];
    int nq = tn_sim_quadratures(sim, span);
    if (nq <= 0) return;
    double tol = integ_option(cli, "atol_quadrature");
    const char *which = "integrator.atol_quadrature";
    if (!(tol > 0)) {
        tol = integ_option(cli, "atol");
        which = "integrator.atol, as atol_quadrature is 0";
    }
    if (!(tol > 0)) return;
    double bound = tol * (double)(steps > 1 ? steps : 1);
    for (int i = 0; i < nq; i++)
        if (fabs(span[i]) < bound)
            fprintf(stderr, "tentacle: simulate: warning: quadrature %d of %d (an integral the model's means come from) is %.3g "
                    "over the averaging window, below its absolute tolerance %g (%s) summed over the %ld steps (%.3g): the "
                    "means from it are not controlled and may be wrong even in sign; a smaller --set "
                    "integrator.atol_quadrature=... controls them\n",
                    i + 1, nq, span[i], tol, which, steps, bound);
}

int tn_cmd_simulate(int argc, char **argv) {
    tn_cli cli;
    static const char *const extra[] = { "--timeseries=", "--plot=", "--animate=", "--frames=",
                                         "--fps=", "--size=", "--span=", NULL };
    int rc = tn_cli_parse(&cli, argc, argv, usage, extra);
    if (rc) return rc;
    /* simulate runs the model, waveform and integrator only: the others are checked, from the
     * plugin cache when it is warm, not loaded */
    cli.peek_kinds = 1u << TN_KIND_SAMPLER | 1u << TN_KIND_SURROGATE | 1u << TN_KIND_OPTIMIZER;
    if ((rc = tn_cli_open(&cli)) != 0) return rc;
    const tn_space *sp = tn_runtime_space(cli.rt);
    double x[TN_MAX_DIM];
    if ((rc = read_design(sp, cli.rest, cli.nrest, x)) != 0) {
        tn_cli_close(&cli);
        return rc;
    }
    const char *plot_dir = tn_cli_flag(&cli, "--plot"), *gif = tn_cli_flag(&cli, "--animate");
    tn_anim_opts anim;
    if ((rc = read_anim(&cli, cli.ctx, &anim)) != 0) {
        tn_cli_close(&cli);
        return rc;
    }
    if (!gif && (tn_cli_flag(&cli, "--frames") || tn_cli_flag(&cli, "--fps") ||
                 tn_cli_flag(&cli, "--size") || tn_cli_flag(&cli, "--span"))) {
        fprintf(stderr, "tentacle: simulate: --frames, --fps, --size and --span set the animation: "
                "give --animate FILE.gif\nusage: %s\n", usage);
        tn_cli_close(&cli);
        return 2;
    }
    if ((plot_dir && !*plot_dir) || (gif && !*gif)) {
        fprintf(stderr, "tentacle: simulate: --%s needs a path\n", plot_dir && !*plot_dir ? "plot" : "animate");
        tn_cli_close(&cli);
        return 2;
    }
    tn_sim *sim = NULL;
    if ((rc = tn_sim_new(cli.rt, cli.ctx, &sim)) != 0) {
        rc = tn_cli_fail(&cli, rc);
        tn_cli_close(&cli);
        return rc;
    }
    const char *ts = tn_cli_flag(&cli, "--timeseries");
    tn_sim_result res;
    if (ts && !tn_sim_series_columns(sim, NULL)) { /* refused before the file is created */
        fprintf(stderr, "tentacle: simulate: --timeseries %s: the model '%s' has no time series (its plugin has no series op)\n",
                ts, tn_runtime_plugin(cli.rt, TN_KIND_MODEL)->name);
        tn_sim_free(sim);
        tn_cli_close(&cli);
        return 2;
    }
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
        /* A failed write stops the simulation with "cannot write the time series: REASON";
         * the buffer's last bytes reach the file at fflush, so a full disk may show only then. */
        const char *pre = "cannot write the time series: ";
        char why[sizeof res.message] = "";
        int failed_write = ferror(f) && res.status == TN_ERR_IO && strncmp(res.message, pre, strlen(pre)) == 0;
        if (failed_write) memcpy(why, res.message + strlen(pre), strlen(res.message + strlen(pre)) + 1);
        else if (fflush(f) != 0) snprintf(why, sizeof why, "%s", strerror(errno));
        if (fclose(f) != 0 && !*why) snprintf(why, sizeof why, "%s", strerror(errno));
        if (*why && (failed_write || res.status == 0)) {
            res.status = TN_ERR_IO;
            char msg[sizeof res.message + sizeof why + 32];
            snprintf(msg, sizeof msg, "cannot write '%s': %s", ts, why);
            size_t len = strlen(msg) < sizeof res.message ? strlen(msg) : sizeof res.message - 1;
            memcpy(res.message, msg, len); /* cut to the result's message, as its writer does */
            res.message[len] = 0;
        }
    }
    if (plot_dir || gif) {
        rc = tn_plot_sim(cli.ctx, cli.rt, sim, x, plot_dir, "", gif, &anim, cli.quiet || cli.json,
                         &res);
        if (rc && res.status == 0) { /* not the simulation: the figures or their input */
            rc = tn_cli_fail(&cli, rc);
            tn_sim_free(sim);
            tn_cli_close(&cli);
            return rc;
        }
        rc = 0;
        /* the figures' run stops at every row time; the printed numbers are a plain run's */
        if (res.status == 0 && !ts) tn_sim_run(sim, x, &res);
    } else if (!ts) {
        tn_sim_run(sim, x, &res);
        if (res.status == 0) warn_quadratures(&cli, sim, res.steps);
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
