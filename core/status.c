/* Status codes: names and messages. */
#include <stddef.h>

#include <tentacle/status.h>

typedef struct { int code; const char *name, *message; } status_row;

static const status_row rows[] = {
    { TN_OK, "ok", "success" },
    { TN_RETRY, "retry", "recoverable: retry with a smaller step or another input" },
    { TN_ERR, "error", "failure" },
    { TN_ERR_NOMEM, "nomem", "out of memory" },
    { TN_ERR_INVALID, "invalid", "invalid argument, option, configuration or design" },
    { TN_ERR_IO, "io", "a file could not be read or written" },
    { TN_ERR_PLUGIN, "plugin", "a plugin was refused or is missing" },
    { TN_ERR_SOLVER, "solver", "an integrator, optimizer or fit failed" },
    { TN_ERR_UNSUPPORTED, "unsupported", "the plugin does not provide this operation" },
    { TN_ERR_NONFINITE, "nonfinite", "a NaN or infinite value appeared" },
    { TN_ERR_TIMEOUT, "timeout", "a wall-time limit was exceeded" },
    { TN_ERR_BUDGET, "budget", "a step or evaluation budget was exceeded" },
    { TN_ERR_INTERRUPTED, "interrupted", "stopped by a signal or by the user" },
    { TN_ERR_STORE, "store", "the sample store is corrupt, foreign or locked" },
    { TN_ERR_VERSION, "version", "a file or plugin of another version" },
};

static const status_row *find(int code) {
    for (unsigned i = 0; i < sizeof rows / sizeof rows[0]; i++)
        if (rows[i].code == code) return &rows[i];
    return NULL;
}

const char *tn_status_name(int status) {
    const status_row *r = find(status);
    return r ? r->name : (status > 0 ? "recoverable" : "error");
}

const char *tn_status_message(int status) {
    const status_row *r = find(status);
    return r ? r->message : (status > 0 ? "recoverable failure" : "unknown failure");
}
