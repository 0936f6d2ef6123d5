/* The context object: logger, last error, seed of the random-number streams; and the library's
 * version (tn_version). */
#define _POSIX_C_SOURCE 200809L
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include <tentacle/context.h>

#define TN_ERRMSG_MAX 2048

struct tn_context {
    uint64_t seed;
    tn_log_fn log_fn;
    void *log_user;
    tn_log_level level;
    int errcode;
    char errmsg[TN_ERRMSG_MAX];
    int threads;
};

tn_context *tn_context_new(uint64_t seed) {
    tn_context *c = calloc(1, sizeof *c);
    if (!c) return NULL;
    c->seed = seed;
    c->level = TN_LOG_WARN;
    return c;
}

tn_context *tn_context_clone(const tn_context *ctx) {
    tn_context *c = tn_context_new(ctx->seed);
    if (!c) return NULL;
    c->log_fn = ctx->log_fn;
    c->log_user = ctx->log_user;
    c->level = ctx->level;
    c->threads = ctx->threads;
    return c;
}

void tn_context_free(tn_context *ctx) { free(ctx); }

uint64_t tn_context_seed(const tn_context *ctx) { return ctx->seed; }

void tn_context_set_threads(tn_context *ctx, int threads) { ctx->threads = threads > 0 ? threads : 0; }

int tn_context_threads(const tn_context *ctx) { return ctx->threads; }

void tn_context_set_seed(tn_context *ctx, uint64_t seed) { ctx->seed = seed; }

void tn_context_set_log(tn_context *ctx, tn_log_fn fn, void *user, tn_log_level level) {
    ctx->log_fn = fn;
    ctx->log_user = user;
    ctx->level = level;
}

void tn_log(tn_context *ctx, tn_log_level level, const char *fmt, ...) {
    if (!ctx || level > ctx->level) return;
    char buf[TN_ERRMSG_MAX];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(buf, sizeof buf, fmt, ap);
    va_end(ap);
    if (ctx->log_fn) {
        ctx->log_fn(ctx->log_user, level, buf);
    } else {
        static const char *const tags[] = { "error", "warning", "info", "debug" };
        fprintf(stderr, "tentacle: %s: %s\n", tags[level], buf);
    }
}

int tn_verror(tn_context *ctx, int status, const char *fmt, va_list ap) {
    if (!ctx) return status;
    vsnprintf(ctx->errmsg, sizeof ctx->errmsg, fmt, ap);
    ctx->errcode = status;
    return status;
}

int tn_error(tn_context *ctx, int status, const char *fmt, ...) {
    va_list ap;
    va_start(ap, fmt);
    tn_verror(ctx, status, fmt, ap);
    va_end(ap);
    return status;
}

int tn_error_prefix(tn_context *ctx, const char *fmt, ...) {
    if (!ctx) return TN_ERR;
    char buf[2 * TN_ERRMSG_MAX + 2];
    va_list ap;
    va_start(ap, fmt);
    int n = vsnprintf(buf, TN_ERRMSG_MAX, fmt, ap);
    va_end(ap);
    if (n < 0) n = 0;
    if (n > TN_ERRMSG_MAX - 1) n = TN_ERRMSG_MAX - 1;
    buf[n++] = ':';
    buf[n++] = ' ';
    size_t old = strlen(ctx->errmsg);
    memcpy(buf + n, ctx->errmsg, old + 1);
    size_t total = (size_t)n + old;
    if (total >= sizeof ctx->errmsg) total = sizeof ctx->errmsg - 1;
    memcpy(ctx->errmsg, buf, total);
    ctx->errmsg[total] = 0;
    return ctx->errcode ? ctx->errcode : TN_ERR;
}

const char *tn_errmsg(const tn_context *ctx) { return ctx ? ctx->errmsg : ""; }

int tn_errcode(const tn_context *ctx) { return ctx ? ctx->errcode : TN_OK; }

void tn_error_clear(tn_context *ctx) {
    ctx->errcode = 0;
    ctx->errmsg[0] = 0;
}

uint64_t tn_hash_bytes(uint64_t h, const void *data, size_t n) {
    const unsigned char *p = data;
    for (size_t i = 0; i < n; i++) {
        h ^= p[i];
        h *= 1099511628211ULL;
    }
    return h;
}

/* splitmix64: turns the combined hash into a well-mixed seed. */
static uint64_t mix64(uint64_t z) {
    z += 0x9e3779b97f4a7c15ULL;
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
    return z ^ (z >> 31);
}

tn_rng *tn_rng_new(const tn_context *ctx, const char *stream, uint64_t index) {
    uint64_t h = tn_hash_bytes(TN_HASH_INIT, &ctx->seed, sizeof ctx->seed);
    h = tn_hash_bytes(h, stream, strlen(stream));
    h = tn_hash_bytes(h, &index, sizeof index);
    uint64_t s = mix64(h);
    return tn_rng_new_seeded((unsigned long)(s ? s : 1));
}

double tn_now(void) {
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* The one piece of process-wide state: a signal can only reach the program through it. */
static volatile sig_atomic_t interrupt_flag = 0;

int tn_interrupted(void) { return interrupt_flag != 0; }

void tn_set_interrupted(int on) { interrupt_flag = on ? 1 : 0; }

const char *tn_version(void) { return TN_VERSION; }
