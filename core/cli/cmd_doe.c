/* tentacle doe: the design of experiments into DIR/samples.db and DIR/samples.csv. */
#include <stdio.h>
#include <stdlib.h>

#include <tentacle/host/study.h>

#include "commands.h"
#include "common.h"
#include "mpi_world.h"

int tn_cmd_doe(int argc, char **argv) {
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, "tentacle doe [-c FILE] [--set S.K=V]... [-o DIR] [--resume]", NULL);
    if (rc) return rc;
    if (cli.nrest) {
        fprintf(stderr, "tentacle: doe: unexpected argument '%s'\n", cli.rest[0]);
        return 2;
    }
    tn_mpi_init(&argc, &argv);
    rc = tn_cli_open(&cli);
    int status = 0;
    if (tn_cli_mpi(&cli, "doe", rc, &status) || rc) {
        if (!rc) tn_cli_close(&cli);
        tn_mpi_finalize();
        return rc ? rc : status;
    }
    const char *dir = cli.output ? cli.output : tn_runtime_study(cli.rt)->output;
    tn_evaluator *ev = NULL;
    tn_store *st = NULL;
    double *x = NULL;
    int n = 0;
    rc = tn_evaluator_new(cli.rt, cli.ctx, &ev);
    int nout = 0;
    const tn_output_desc *outs = rc ? NULL : tn_evaluator_outputs(ev, &nout);
    /* The points and the memory to simulate them first: a sampler refused or too large leaves
     * the folder as it was. */
    if (!rc) rc = tn_doe_points(cli.rt, cli.ctx, &x, &n);
    if (!rc) rc = tn_evaluator_reserve(ev, cli.ctx, n);
    if (!rc && tn_interrupted()) rc = tn_error(cli.ctx, TN_ERR_INTERRUPTED, "interrupted");
    if (!rc) rc = tn_outdir_open(cli.rt, cli.ctx, dir, cli.resume, 0, outs, nout, &st);
    if (!rc) tn_store_set_constraints(st, tn_runtime_constraints(cli.rt));
    tn_eval_stats s = { 0, 0, 0, 0, 0 };
    if (!rc) rc = tn_evaluate(ev, cli.ctx, st, n, x, 0, NULL, cli.quiet ? NULL : "doe", &s);
    int export_failed = 0;
    if (st && (!rc || rc == TN_ERR_INTERRUPTED)) {
        char csv[2048];
        snprintf(csv, sizeof csv, "%s/samples.csv", dir);
        int erc = tn_store_export_csv(st, cli.ctx, csv);
        if (!rc && erc) {
            rc = erc;
            export_failed = 1;
        }
    }
    if (export_failed) {
        /* a failure while running, whatever its kind: the samples are safe in the store */
        fprintf(stderr, "tentacle: doe: %s\n", tn_errmsg(cli.ctx));
        status = 1;
    } else if (rc == TN_ERR_INTERRUPTED) {
        fprintf(stderr, "tentacle: doe: %s; run the same command with --resume to finish\n", tn_errmsg(cli.ctx));
        status = 1;
    } else if (rc) {
        status = tn_cli_fail(&cli, rc);
    } else {
        printf("doe: %ld designs (%ld simulated, %ld already in the store, %ld failed) in %.1f s on %d thread%s x %d rank%s -> %s/samples.db\n",
               s.total, s.simulated, s.cached, s.failed, s.wall_s, tn_evaluator_threads(ev),
               tn_evaluator_threads(ev) > 1 ? "s" : "", tn_mpi_size(), tn_mpi_size() > 1 ? "s" : "", dir);
        if (s.failed && tn_store_print_failures(st, stdout, "doe: "))
            printf("doe: the reasons of every failure are in %s/samples.csv (status, message); failed designs are kept out of every fit\n", dir);
        if (s.total > 0 && s.failed == s.total) {
            fflush(stdout);
            fprintf(stderr, "tentacle: doe: all %ld simulations failed: no successful sample to stand on\n", s.total);
            status = 1;
        }
    }
    free(x);
    tn_store_close(st);
    tn_evaluator_free(ev);
    tn_cli_close(&cli);
    tn_mpi_finalize();
    return status;
}
