/* Options shared by the subcommands: -c FILE, --set S.K=V, --plugin-path DIR, -o DIR, --json,
 * --resume, --quiet; and the runtime they open. */
#ifndef TENTACLE_CLI_COMMON_H
#define TENTACLE_CLI_COMMON_H

#include <tentacle/host/runtime.h>

#define TN_CLI_MAX_SETS 256

typedef struct tn_cli {
    const char *config_file;
    const char *sets[TN_CLI_MAX_SETS];
    int nsets;
    const char *paths[64];
    int npaths;
    const char *output;   /* -o DIR */
    int json;
    int resume;
    int quiet;
    int nrest;            /* arguments that are not options, in order */
    char *rest[256];
    const char *flag_name[32];  /* extra flags seen, and their values ("" for a switch) */
    const char *flag_value[32];
    int nflags;
    unsigned peek_kinds;  /* set before tn_cli_open: the kinds the command only checks (tn_runtime_open_lazy) */
    tn_context *ctx;
    tn_runtime *rt;
} tn_cli;

/** Parses the common options; other words go to rest. Unknown "--x" flags are refused unless
 * listed in extra_flags (NULL-terminated, e.g. "--timeseries" with a value: "--timeseries=").
 * Returns 0, or 2 after printing the error and the usage. */
int tn_cli_parse(tn_cli *cli, int argc, char **argv, const char *usage,
                 const char *const *extra_flags);

/** The value of an extra flag from the parsed rest ("--timeseries" -> its value), or NULL. */
const char *tn_cli_flag(const tn_cli *cli, const char *flag);

/** For a command that sets its own configuration: when -c, --set, -o or --resume was given,
 * prints "tentacle: CMD: FLAG does not apply: WHY" and the usage to stderr and returns 2;
 * else 0. */
int tn_cli_no_config(const tn_cli *cli, const char *cmd, const char *why, const char *usage);

/** Creates the context and opens the runtime; on failure prints the error, frees both (as
 * tn_cli_close) and returns 2 (or 1 for a failure that is not the user's input). */
int tn_cli_open(tn_cli *cli);

/** Under mpirun, right after tn_cli_open (open_rc its result): every rank agrees that the
 * configuration loaded, then the ranks other than 0 serve rank 0's batches. Returns 1 when the
 * caller should finalise MPI and return *status at once (a serving rank is done, or some rank
 * could not load the configuration), else 0 (rank 0, or no MPI: go on). */
int tn_cli_mpi(tn_cli *cli, const char *cmd, int open_rc, int *status);

/** Frees what tn_cli_open made. */
void tn_cli_close(tn_cli *cli);

/** Prints "tentacle: <message>" from the context's last error to stderr and returns the exit
 * status for the status: 2 for invalid input, plugins and versions, 1 otherwise. */
int tn_cli_fail(tn_cli *cli, int status);

/** The exit status for a status code (0, 1 or 2). */
int tn_cli_exit_code(int status);

#endif
