/* tentacle report DIR [--markdown] [--paper]: the paper's tables 3 and 4, the iteration
 * history and the study's counts, from an output folder. */
#include <stdio.h>

#include <tentacle/host/report.h>

#include "commands.h"
#include "common.h"

static const char *const report_usage =
    "tentacle report DIR [--markdown] [--paper]\n"
    "  prints table 3 (the best simulated design per objective), table 4 (min, max and mean of\n"
    "  each objective on the final front), the iteration history, the number of samples and\n"
    "  failures and the stop reason of the output folder DIR. --markdown: as Markdown tables;\n"
    "  --paper: with the paper's values alongside.";

int tn_cmd_report(int argc, char **argv) {
    static const char *const extra[] = { "--markdown", "--paper", NULL };
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, report_usage, extra);
    if (rc) return rc;
    if (cli.nrest != 1) {
        fprintf(stderr, "tentacle: report needs one output folder\nusage: %s\n", report_usage);
        return 2;
    }
    cli.ctx = tn_context_new(1);
    if (!cli.ctx) {
        fprintf(stderr, "tentacle: out of memory\n");
        return 1;
    }
    int flags = TN_REPORT_TEXT;
    if (tn_cli_flag(&cli, "--markdown")) flags |= TN_REPORT_MARKDOWN;
    if (tn_cli_flag(&cli, "--paper")) flags |= TN_REPORT_PAPER;
    rc = tn_report_folder_ex(cli.ctx, cli.rest[0], flags, stdout);
    int code = rc ? tn_cli_fail(&cli, rc) : 0;
    tn_context_free(cli.ctx);
    return code;
}
