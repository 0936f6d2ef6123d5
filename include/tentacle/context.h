/* tentacle: the context object. It carries the logger, the last error and the seed of the
 * random-number streams, so that threads and MPI ranks share no hidden state. Give each
 * thread its own context (tn_context_clone). */
#ifndef TENTACLE_CONTEXT_H
#define TENTACLE_CONTEXT_H

#include <stdarg.h>
#include <stdint.h>

#include "tentacle/export.h"
#include "tentacle/rng.h"
#include "tentacle/status.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_context tn_context;

typedef enum tn_log_level {
    TN_LOG_ERROR = 0,
    TN_LOG_WARN = 1,
    TN_LOG_INFO = 2,
    TN_LOG_DEBUG = 3
} tn_log_level;

/** A log sink: receives each message at or below the context's level. */
typedef void (*tn_log_fn)(void *user, tn_log_level level, const char *message);

/** A new context with the given seed; logs warnings and errors to stderr. NULL on no memory. */
TN_API tn_context *tn_context_new(uint64_t seed);

/** A new context with the same seed, level and log sink, and no error recorded. */
TN_API tn_context *tn_context_clone(const tn_context *ctx);

/** Frees a context. NULL is allowed. */
TN_API void tn_context_free(tn_context *ctx);

/** The seed of the context's random-number streams. */
TN_API uint64_t tn_context_seed(const tn_context *ctx);

/** Sets the seed of the context's random-number streams. */
TN_API void tn_context_set_seed(tn_context *ctx, uint64_t seed);

/** Sets the threads a call on this context may use (a fit, an optimisation: the caller's share
 * of the cores); 0 (the default) leaves the choice to the callee. Since ABI 2.4. */
TN_API void tn_context_set_threads(tn_context *ctx, int threads);

/** The threads set by tn_context_set_threads (0: not set). Since ABI 2.4. */
TN_API int tn_context_threads(const tn_context *ctx);

/** Sets the log sink (NULL restores stderr) and the most verbose level it receives. */
TN_API void tn_context_set_log(tn_context *ctx, tn_log_fn fn, void *user, tn_log_level level);

/** Logs a printf-style message at a level. */
TN_API void tn_log(tn_context *ctx, tn_log_level level, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/** Records an error message (printf-style) with its status and returns the status, so that
 * a failing function can `return tn_error(ctx, TN_ERR_INVALID, "...", ...)`. */
TN_API int tn_error(tn_context *ctx, int status, const char *fmt, ...)
    __attribute__((format(printf, 3, 4)));

/** As tn_error, with a va_list. */
TN_API int tn_verror(tn_context *ctx, int status, const char *fmt, va_list ap);

/** Prefixes the recorded error message with a printf-style text and ": ", keeping the status;
 * returns the status. Use it to add where a lower-level error happened. */
TN_API int tn_error_prefix(tn_context *ctx, const char *fmt, ...)
    __attribute__((format(printf, 2, 3)));

/** The last error message recorded (empty if none); valid until the next error. */
TN_API const char *tn_errmsg(const tn_context *ctx);

/** The status of the last error recorded (TN_OK if none). */
TN_API int tn_errcode(const tn_context *ctx);

/** Forgets the recorded error. */
TN_API void tn_error_clear(tn_context *ctx);

/* The random-number streams (tn_rng_new and the draws) are declared in rng.h. */

/** A 64-bit FNV-1a hash of bytes, continuing from h (start with TN_HASH_INIT). */
#define TN_HASH_INIT 14695981039346656037ULL
TN_API uint64_t tn_hash_bytes(uint64_t h, const void *data, size_t n);

/** The version of libtentacle, "0.1.0". */
TN_API const char *tn_version(void);

/** Seconds on a monotonic clock. */
TN_API double tn_now(void);

/** Returns nonzero once an interrupt (SIGINT, SIGTERM) has been requested; long loops poll it. */
TN_API int tn_interrupted(void);

/** Requests an interrupt (as the signal handler does), or clears it with 0. */
TN_API void tn_set_interrupted(int on);

#ifdef __cplusplus
}
#endif
#endif
