/* tentacle run: the whole study, with the built-in configuration (the paper's) by default. */
#include <stdio.h>
#include <stdlib.h>

#include <tentacle/host/report.h>
#include <tentacle/host/simplot.h>
#include <tentacle/host/study.h>

#include "commands.h"
#include "common.h"
#include "mpi_world.h"

int tn_cmd_run(int argc, char **argv) {
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, "tentacle run [-c FILE] [--set S.K=V]... [-o DIR] [--resume]", NULL);
    if (rc) return rc;
    if (cli.nrest) {
        fprintf(stderr, "tentacle: run: unexpected argument '%s'\n", cli.rest[0]);
        return 2;
    }
    tn_mpi_init(&argc, &argv);
    rc = tn_cli_open(&cli);
    int status = 0;
    if (tn_cli_mpi(&cli, "run", rc, &status) || rc) {
        if (!rc) tn_cli_close(&cli);
        tn_mpi_finalize();
        return rc ? rc : status;
    }
    const char *dir = cli.output ? cli.output : tn_runtime_study(cli.rt)->output;
    double t0 = tn_now();
    /* tn_study_run checks the sampler's size and memory before the folder is touched. */
    if (tn_interrupted()) rc = tn_error(cli.ctx, TN_ERR_INTERRUPTED, "interrupted");
    if (!rc) rc = tn_study_run(cli.rt, cli.ctx, dir, cli.resume);
    if (rc == TN_ERR_INTERRUPTED) {
        fprintf(stderr, "tentacle: run: %s; run the same command with --resume to continue\n", tn_errmsg(cli.ctx));
        status = 1;
    } else if (rc) {
        status = tn_cli_fail(&cli, rc);
    } else {
        int prc = tn_plot_folder(cli.ctx, dir);
        if (!prc) prc = tn_plot_best(cli.ctx, cli.rt, dir);
        if (!prc && tn_interrupted()) prc = tn_error(cli.ctx, TN_ERR_INTERRUPTED, "interrupted while plotting");
        if (prc == TN_ERR_INTERRUPTED) {
            fprintf(stderr, "tentacle: run: %s; the study is complete in %s, `tentacle plot %s` draws its figures\n",
                    tn_errmsg(cli.ctx), dir, dir);
            status = 1;
        } else if (prc) {
            fprintf(stderr, "tentacle: run: the study is in %s but its figures could not be made: %s\n", dir,
                    tn_errmsg(cli.ctx));
            status = 1;
        }
        if (!prc) printf("run: the study is in %s (%.1f s); `tentacle report %s` prints its tables\n", dir, tn_now() - t0, dir);
    }
    tn_cli_close(&cli);
    tn_mpi_finalize();
    return status;
}
