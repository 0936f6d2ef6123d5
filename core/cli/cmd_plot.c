/* tentacle plot DIR: figures 4 to 7 of an output folder, as PNG and SVG in DIR/figures/. */
#include <stdio.h>

#include <tentacle/host/report.h>

#include "commands.h"
#include "common.h"

static const char *const plot_usage =
    "tentacle plot DIR\n"
    "  draws DIR/figures/fig4 to fig7 (.png and .svg) from the output folder DIR: the surrogate's\n"
    "  losses and |delta HV| per iteration, the final front coloured by power, each design\n"
    "  variable along the front, and the surrogate's sweeps around each optimum.";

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
    int code = rc ? tn_cli_fail(&cli, rc) : 0;
    if (!rc && !cli.quiet) printf("figures written to %s/figures\n", cli.rest[0]);
    tn_context_free(cli.ctx);
    return code;
}
