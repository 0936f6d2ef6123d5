/* The tentacle command: dispatches to its subcommands. */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <string.h>

#include <tentacle/context.h>

#include "commands.h"
#include "prefault.h"

typedef struct subcommand {
    const char *name;
    int (*fn)(int, char **);
    const char *synopsis;
} subcommand;

static const subcommand commands[] = {
    { "simulate", tn_cmd_simulate, "simulate [-c FILE] [--set S.K=V]... l=0.4 c=0.4 f=0.5 A=60 [--json] [--timeseries F.csv]\n                   [--plot DIR] [--animate FILE.gif [--frames N] [--fps R] [--size WxH] [--span FROM:TO]]" },
    { "doe", tn_cmd_doe, "doe [-c FILE] [--set ...] [-o DIR] [--resume]   the design of experiments only" },
    { "run", tn_cmd_run, "run [-c FILE] [--set ...] [-o DIR] [--resume]   the whole study" },
    { "fit", tn_cmd_fit, "fit DIR [--set surrogate.plugin=gp] [--folds K] [--json]" },
    { "report", tn_cmd_report, "report DIR   tables 3 and 4 and the history" },
    { "plot", tn_cmd_plot, "plot DIR     figures into DIR/figures" },
    { "bench", tn_cmd_bench, "bench integrators|optimizers|studies [-c FILE] [--set ...] [--json]" },
    { "plugins", tn_cmd_plugins, "plugins [NAME] [--markdown]   list plugins, or one plugin's options" },
    { "check-plugin", tn_cmd_check_plugin, "check-plugin NAME|FILE   exercise a plugin's contract (exit 1 naming what failed)" },
    { "config", tn_cmd_config, "config [-c FILE] [--set ...]   print the resolved configuration" },
};

static void usage(FILE *out) {
    fprintf(out, "usage: tentacle COMMAND [ARGS]\n\ncommands:\n");
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        fprintf(out, "  tentacle %s\n", commands[i].synopsis);
    fprintf(out, "\ncommon options: -c FILE, --set SECTION.KEY=VALUE, --plugin-path DIR, -o DIR\n"
                 "exit status: 0 success, 1 a failure while running, 2 bad usage or configuration\n");
}

/* The first SIGINT or SIGTERM sets the flag every phase polls (the command then stops with
 * exit status 1, keeping what finished); a second one ends the process at once. */
static void on_signal(int sig) {
    if (tn_interrupted()) {
        signal(sig, SIG_DFL);
        raise(sig);
        return;
    }
    tn_set_interrupted(1);
}

int main(int argc, char **argv) {
    if (argc < 2) {
        usage(stderr);
        return 2;
    }
    if (strcmp(argv[1], "-h") == 0 || strcmp(argv[1], "--help") == 0 || strcmp(argv[1], "help") == 0) {
        usage(stdout);
        return 0;
    }
    if (strcmp(argv[1], "--version") == 0) {
        printf("tentacle %s\n", tn_version());
        return 0;
    }
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigaction(SIGINT, &sa, NULL);
    sigaction(SIGTERM, &sa, NULL);
    tn_cli_prefault_heap();
    for (size_t i = 0; i < sizeof commands / sizeof commands[0]; i++)
        if (strcmp(argv[1], commands[i].name) == 0) return commands[i].fn(argc - 2, argv + 2);
    fprintf(stderr, "tentacle: unknown command '%s'\n", argv[1]);
    usage(stderr);
    return 2;
}
