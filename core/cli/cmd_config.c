/* tentacle config [--all]: the resolved configuration, as INI that reads back to the same: the
 * selected plugins' own sections, or with --all every loaded plugin's. */
#include <stdio.h>

#include "commands.h"
#include "common.h"

int tn_cmd_config(int argc, char **argv) {
    static const char *const extra[] = { "--all", NULL };
    tn_cli cli;
    int rc = tn_cli_parse(&cli, argc, argv, "tentacle config [-c FILE] [--set S.K=V]... [--all] [--plugin-path DIR]", extra);
    if (rc) return rc;
    if (cli.nrest) {
        fprintf(stderr, "tentacle: config: unexpected argument '%s'\n", cli.rest[0]);
        return 2;
    }
    /* config runs no plugin: with a warm plugin cache it loads none (tn_runtime_open_lazy) */
    for (int k = TN_KIND_FIRST; k <= TN_KIND_LAST; k++) cli.peek_kinds |= 1u << k;
    if ((rc = tn_cli_open(&cli))) return rc;
    rc = (tn_cli_flag(&cli, "--all") ? tn_runtime_write_ini_all(cli.rt, stdout) : tn_runtime_write_ini(cli.rt, stdout)) ? 1 : 0;
    tn_cli_close(&cli);
    return rc;
}
