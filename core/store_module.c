/* The store's entry points in libtentacle-host: the store (store.c, which alone links SQLite) is
 * the module tentacle-store.so (host_module.h), loaded on the first call of a tn_store_ or
 * tn_samples_ function, so that the commands that open no store (config, simulate, plugins,
 * report, --version) do not load and relocate SQLite (issue 17). Each function calls the
 * module's function of the same name through a table filled once. A module that cannot be
 * loaded makes tn_store_open and the other functions with a context fail (TN_ERR, exit status
 * 1) naming its file and the reason; the others then do nothing (they take a store or samples,
 * which only a loaded module gives). */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include <tentacle/host/store.h>

#include "host_module.h"

#define TN_STORE_MODULE_FILE "tentacle-store.so"

typedef struct store_fns {
    int (*open)(tn_context *, const char *, tn_store_mode, const tn_runtime *, const tn_output_desc *, int,
                tn_store **);
    void (*close)(tn_store *);
    int (*lookup)(tn_store *, const double *, tn_sim_result *);
    int (*put)(tn_store *, tn_context *, const double *, const tn_sim_result *, int, long *);
    int (*read)(tn_store *, tn_context *, tn_samples *);
    void (*samples_free)(tn_samples *);
    int (*samples_ok)(const tn_samples *, double **, double **);
    void (*set_constraints)(tn_store *, const tn_constraints *);
    int (*export_csv)(tn_store *, tn_context *, const char *);
    long (*print_failures)(tn_store *, FILE *, const char *);
    int (*meta_set)(tn_store *, tn_context *, const char *, const char *);
    int (*meta_get)(tn_store *, const char *, char *, size_t);
} store_fns;

/* Written once, under pthread_once, then only read. */
static store_fns g_fns;
static int g_ok;
static char g_err[PATH_MAX + 512];
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

static int sym(void *fp, size_t size, const char *name) {
    if (!g_ok) return -1;
    void *s = tn_host_module_symbol(TN_STORE_MODULE_FILE, RTLD_NOW | RTLD_LOCAL, name, g_err, sizeof g_err);
    if (!s) return g_ok = 0, -1;
    memcpy(fp, &s, size);
    return 0;
}

#define SYM(field, name) sym(&g_fns.field, sizeof g_fns.field, name)

static void load(void) {
    g_ok = 1;
    SYM(open, "tn_store_open");
    SYM(close, "tn_store_close");
    SYM(lookup, "tn_store_lookup");
    SYM(put, "tn_store_put");
    SYM(read, "tn_store_read");
    SYM(samples_free, "tn_samples_free");
    SYM(samples_ok, "tn_samples_ok");
    SYM(set_constraints, "tn_store_set_constraints");
    SYM(export_csv, "tn_store_export_csv");
    SYM(print_failures, "tn_store_print_failures");
    SYM(meta_set, "tn_store_meta_set");
    SYM(meta_get, "tn_store_meta_get");
}

/* The module's table, or NULL (the reason in g_err). */
static const store_fns *fns(void) {
    pthread_once(&g_once, load);
    return g_ok ? &g_fns : NULL;
}

static int unavailable(tn_context *ctx) { return tn_error(ctx, TN_ERR, "the sample store: the store module %s", g_err); }

int tn_store_open(tn_context *ctx, const char *dir, tn_store_mode mode, const tn_runtime *rt,
                  const tn_output_desc *outputs, int nout, tn_store **out) {
    const store_fns *f = fns();
    if (!f) {
        *out = NULL;
        return unavailable(ctx);
    }
    return f->open(ctx, dir, mode, rt, outputs, nout, out);
}

void tn_store_close(tn_store *st) {
    const store_fns *f = st ? fns() : NULL;
    if (f) f->close(st);
}

int tn_store_lookup(tn_store *st, const double *x, tn_sim_result *res) {
    const store_fns *f = fns();
    return f ? f->lookup(st, x, res) : 0;
}

int tn_store_put(tn_store *st, tn_context *ctx, const double *x, const tn_sim_result *res, int iteration, long *id) {
    const store_fns *f = fns();
    return f ? f->put(st, ctx, x, res, iteration, id) : unavailable(ctx);
}

int tn_store_read(tn_store *st, tn_context *ctx, tn_samples *out) {
    const store_fns *f = fns();
    return f ? f->read(st, ctx, out) : unavailable(ctx);
}

void tn_samples_free(tn_samples *s) {
    const store_fns *f = s ? fns() : NULL;
    if (f) f->samples_free(s);
}

int tn_samples_ok(const tn_samples *s, double **x, double **y) {
    const store_fns *f = fns();
    if (f) return f->samples_ok(s, x, y);
    *x = *y = NULL;
    return 0;
}

void tn_store_set_constraints(tn_store *st, const tn_constraints *c) {
    const store_fns *f = fns();
    if (f) f->set_constraints(st, c);
}

int tn_store_export_csv(tn_store *st, tn_context *ctx, const char *path) {
    const store_fns *f = fns();
    return f ? f->export_csv(st, ctx, path) : unavailable(ctx);
}

long tn_store_print_failures(tn_store *st, FILE *out, const char *prefix) {
    const store_fns *f = fns();
    return f ? f->print_failures(st, out, prefix) : 0;
}

int tn_store_meta_set(tn_store *st, tn_context *ctx, const char *key, const char *value) {
    const store_fns *f = fns();
    return f ? f->meta_set(st, ctx, key, value) : unavailable(ctx);
}

int tn_store_meta_get(tn_store *st, const char *key, char *buf, size_t size) {
    const store_fns *f = fns();
    if (f) return f->meta_get(st, key, buf, size);
    if (size) buf[0] = 0;
    return -1;
}
