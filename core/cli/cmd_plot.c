/* tentacle plot DIR: figures 4 to 7 of an output folder, as PNG and SVG in DIR/figures/, and
 * figures 1 and 2 and the shapes of its best-thrust and best-velocity designs. */
#define _POSIX_C_SOURCE 200809L
#include <stdio.h>
#include <unistd.h>

#include <tentacle/host/report.h>
#include <tentacle/host/simplot.h>

#include "commands.h"
#include "common.h"

static const char *const plot_usage =
    "tentacle plot DIR\n"
    "  draws DIR/figures/fig4 to fig7 (.png and .svg) from the output folder DIR: the surrogate's\n"
    "  losses and |delta HV| per iteration, the final front (a matrix of pairwise scatters for 3\n"
    "  or more objectives) coloured by [plot] colour, each design variable against each objective\n"
    "  along the front, and the surrogate's sweeps around each objective's optimum; and\n"
    "  best_OBJECTIVE_fig1, _fig2 and _shapes for each objective (figures 1 and 2 and the shapes\n"
    "  of each objective's best design, simulated with DIR/study.ini; --plugin-path for its plugins).";

int tn_cmd_plot(int argc, char **argv) {
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, plot_usage, NULL);
    if (rc) return rc;
    if (cli.nrest != 1) {
        fprintf(stderr, "tentacle: plot needs one output folder\nusage: %s\n", plot_usage);
        return 2;
    }
    cli.ctx = tn_context_new(1);
    if (!cli.ctx) {
        fprintf(stderr, "tentacle: out of memory\n");
        return 1;
    }
    rc = tn_plot_folder(cli.ctx, cli.rest[0]);
    char ini[4200], sum[4200];
    snprintf(ini, sizeof ini, "%s/study.ini", cli.rest[0]);
    snprintf(sum, sizeof sum, "%s/summary.json", cli.rest[0]);
    if (!rc && (access(ini, R_OK) != 0 || access(sum, R_OK) != 0)) {
        fprintf(stderr, "tentacle: plot: no figures of the best designs: %s needs study.ini and "
                "summary.json\n", cli.rest[0]);
    } else if (!rc) {
        tn_runtime_args a = { ini, cli.sets, cli.nsets, cli.paths, cli.npaths };
        tn_runtime *rt = NULL;
        rc = tn_runtime_open(cli.ctx, &a, &rt);
        if (!rc) rc = tn_plot_best(cli.ctx, rt, cli.rest[0]);
        tn_runtime_free(rt);
    }
    int code = rc ? tn_cli_fail(&cli, rc) : 0;
    if (!rc && !cli.quiet) printf("figures written to %s/figures\n", cli.rest[0]);
    tn_context_free(cli.ctx);
    return code;
}
