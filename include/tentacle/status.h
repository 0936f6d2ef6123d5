/* tentacle: status codes. 0 is success, negative codes are fatal, positive codes are
 * recoverable (an ODE right-hand side may return TN_RETRY to ask for a smaller step). */
#ifndef TENTACLE_STATUS_H
#define TENTACLE_STATUS_H

#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef enum tn_status {
    TN_OK = 0,
    TN_RETRY = 1,             /* recoverable: try again with a smaller step or another input */
    TN_ERR = -1,              /* unspecified failure */
    TN_ERR_NOMEM = -2,        /* out of memory */
    TN_ERR_INVALID = -3,      /* bad argument, option, configuration or design */
    TN_ERR_IO = -4,           /* a file could not be read or written */
    TN_ERR_PLUGIN = -5,       /* a plugin was refused or is missing */
    TN_ERR_SOLVER = -6,       /* an integrator, optimizer or fit failed */
    TN_ERR_UNSUPPORTED = -7,  /* the plugin does not provide this operation */
    TN_ERR_NONFINITE = -8,    /* a NaN or infinite value appeared */
    TN_ERR_TIMEOUT = -9,      /* a wall-time limit was exceeded */
    TN_ERR_BUDGET = -10,      /* a step or evaluation budget was exceeded */
    TN_ERR_INTERRUPTED = -11, /* stopped by a signal or by the user */
    TN_ERR_STORE = -12,       /* the sample store is corrupt, foreign or locked */
    TN_ERR_VERSION = -13      /* a file or plugin of another version */
} tn_status;

/** The name of a status code ("ok", "invalid", ...); never NULL. */
TN_API const char *tn_status_name(int status);

/** A sentence describing a status code; never NULL. */
TN_API const char *tn_status_message(int status);

#ifdef __cplusplus
}
#endif
#endif
