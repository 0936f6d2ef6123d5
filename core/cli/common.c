/* The options every subcommand shares, and opening the runtime from them. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "common.h"

#include "evaluator_serve.h"
#include "mpi_world.h"

int tn_cli_exit_code(int status) {
    if (status == 0) return 0;
    switch (status) {
    case TN_ERR_INVALID:
    case TN_ERR_PLUGIN:
    case TN_ERR_VERSION:
    case TN_ERR_IO:
        return 2;
    default:
        return 1;
    }
}

static int usage_error(const char *usage, const char *fmt, const char *arg) {
    fprintf(stderr, "tentacle: ");
    fprintf(stderr, fmt, arg);
    fprintf(stderr, "\nusage: %s\n", usage);
    return 2;
}

/* A flag in the list of extras: "--name" (a switch) or "--name=" (takes a value). */
static int extra_kind(const char *const *extra, const char *arg, size_t *namelen) {
    for (int i = 0; extra && extra[i]; i++) {
        size_t l = strlen(extra[i]);
        int takes = extra[i][l - 1] == '=';
        size_t nl = takes ? l - 1 : l;
        if (strncmp(arg, extra[i], nl) == 0 && (arg[nl] == 0 || (takes && arg[nl] == '='))) {
            *namelen = nl;
            return takes ? 2 : 1;
        }
    }
    return 0;
}

int tn_cli_parse(tn_cli *cli, int argc, char **argv, const char *usage, const char *const *extra) {
    memset(cli, 0, sizeof *cli);
    for (int i = 0; i < argc; i++) {
        const char *a = argv[i];
        const char *val = NULL;
#define NEEDS_VALUE(flag)                                                              \
        do {                                                                           \
            size_t fl_ = strlen(flag);                                                 \
            if (a[fl_] == '=') val = a + fl_ + 1;                                      \
            else if (i + 1 < argc) val = argv[++i];                                    \
            else return usage_error(usage, "%s needs a value", flag);                 \
        } while (0)
        size_t nl;
        int ek;
        if (strcmp(a, "-h") == 0 || strcmp(a, "--help") == 0) {
            printf("usage: %s\n", usage);
            exit(0);
        } else if (strcmp(a, "-c") == 0 || (strncmp(a, "--config", 8) == 0 && (a[8] == 0 || a[8] == '='))) {
            NEEDS_VALUE(a[1] == 'c' ? "-c" : "--config");
            if (cli->config_file) {
                fprintf(stderr, "tentacle: -c '%s': a configuration file is already given (-c '%s'); give one, and change its keys with --set\n",
                        val, cli->config_file);
                return 2;
            }
            cli->config_file = val;
        } else if (strncmp(a, "--set", 5) == 0 && (a[5] == 0 || a[5] == '=')) {
            NEEDS_VALUE("--set");
            if (cli->nsets == TN_CLI_MAX_SETS) return usage_error(usage, "%s", "too many --set flags");
            cli->sets[cli->nsets++] = val;
        } else if (strncmp(a, "--plugin-path", 13) == 0 && (a[13] == 0 || a[13] == '=')) {
            NEEDS_VALUE("--plugin-path");
            if (cli->npaths == 64) return usage_error(usage, "%s", "too many --plugin-path flags");
            cli->paths[cli->npaths++] = val;
        } else if (strcmp(a, "-o") == 0 || (strncmp(a, "--output", 8) == 0 && (a[8] == 0 || a[8] == '='))) {
            NEEDS_VALUE(a[1] == 'o' ? "-o" : "--output");
            if (cli->output) {
                fprintf(stderr, "tentacle: -o '%s': an output folder is already given (-o '%s'); give one\n", val, cli->output);
                return 2;
            }
            cli->output = val;
        } else if (strcmp(a, "--json") == 0) {
            cli->json = 1;
        } else if (strcmp(a, "--resume") == 0) {
            cli->resume = 1;
        } else if (strcmp(a, "--quiet") == 0 || strcmp(a, "-q") == 0) {
            cli->quiet = 1;
        } else if ((ek = extra_kind(extra, a, &nl)) != 0) {
            if (cli->nflags == 32) return usage_error(usage, "%s", "too many flags");
            val = "";
            if (ek == 2) {
                if (a[nl] == '=') val = a + nl + 1;
                else if (i + 1 < argc) val = argv[++i];
                else return usage_error(usage, "%s needs a value", a);
            }
            cli->flag_name[cli->nflags] = a;
            cli->flag_value[cli->nflags++] = val;
        } else if (a[0] == '-' && a[1] != 0 && !(a[1] >= '0' && a[1] <= '9')) {
            return usage_error(usage, "unknown option '%s'", a);
        } else {
            if (cli->nrest == 256) return usage_error(usage, "%s", "too many arguments");
            cli->rest[cli->nrest++] = argv[i];
        }
#undef NEEDS_VALUE
    }
    return 0;
}

const char *tn_cli_flag(const tn_cli *cli, const char *flag) {
    size_t l = strlen(flag);
    for (int i = cli->nflags - 1; i >= 0; i--)
        if (strncmp(cli->flag_name[i], flag, l) == 0 &&
            (cli->flag_name[i][l] == 0 || cli->flag_name[i][l] == '='))
            return cli->flag_value[i];
    return NULL;
}

int tn_cli_no_config(const tn_cli *cli, const char *cmd, const char *why, const char *usage) {
    if (!cli->config_file && cli->nsets == 0 && !cli->output && !cli->resume) return 0;
    fprintf(stderr, "tentacle: %s: %s does not apply: %s\n%s", cmd,
            cli->config_file ? "-c" : cli->nsets > 0 ? "--set" : cli->output ? "-o" : "--resume", why, usage);
    return 2;
}

int tn_cli_fail(tn_cli *cli, int status) {
    const char *m = cli->ctx ? tn_errmsg(cli->ctx) : "";
    fprintf(stderr, "tentacle: %s\n", *m ? m : tn_status_message(status));
    return tn_cli_exit_code(status);
}

int tn_cli_open(tn_cli *cli) {
    cli->ctx = tn_context_new(1);
    if (!cli->ctx) {
        fprintf(stderr, "tentacle: out of memory\n");
        return 1;
    }
    tn_runtime_args a = { cli->config_file, cli->sets, cli->nsets, cli->paths, cli->npaths };
    int rc = tn_runtime_open_lazy(cli->ctx, &a, cli->peek_kinds, &cli->rt);
    if (rc) {
        /* the callers return at once: nothing of the failed open is theirs to close */
        rc = tn_cli_fail(cli, rc);
        tn_cli_close(cli);
        return rc;
    }
    tn_context_set_seed(cli->ctx, (uint64_t)tn_runtime_study(cli->rt)->seed);
    /* a fit or an optimisation may use the command's threads */
    tn_context_set_threads(cli->ctx, tn_evaluator_threads_of(cli->rt));
    return 0;
}

int tn_cli_mpi(tn_cli *cli, const char *cmd, int open_rc, int *status) {
    if (tn_mpi_size() < 2) return 0;
    if (!tn_mpi_agree(open_rc == 0)) {
        if (!open_rc && tn_mpi_rank() == 0)
            fprintf(stderr, "tentacle: %s: another MPI rank could not load the configuration (see its message)\n", cmd);
        *status = open_rc ? open_rc : 2;
        return 1;
    }
    if (tn_mpi_rank() == 0) return 0;
    tn_evaluator *ev = NULL;
    int rc = tn_evaluator_new(cli->rt, cli->ctx, &ev);
    if (rc) {
        fprintf(stderr, "tentacle: %s: MPI rank %d: %s\n", cmd, tn_mpi_rank(), tn_errmsg(cli->ctx));
        tn_mpi_abort(1);
    }
    tn_evaluator_serve(ev);
    tn_evaluator_free(ev);
    *status = 0;
    return 1;
}

void tn_cli_close(tn_cli *cli) {
    tn_runtime_free(cli->rt);
    tn_context_free(cli->ctx);
    cli->rt = NULL;
    cli->ctx = NULL;
}
