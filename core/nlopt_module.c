/* tn_nlopt (nlopt_module.h): loads tentacle-nlopt.so beside libtentacle-host (host_module.h) on
 * the first call and keeps its table. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#include "host_module.h"
#include "nlopt_module.h"

/* Written once, under pthread_once, then only read. */
static const tn_nlopt_fns *g_fns;
static char g_err[TN_NLOPT_ERR_SIZE];
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

static void load(void) {
    static const char prefix[] = "the NLopt module ";
    memcpy(g_err, prefix, sizeof prefix);
    void *s = tn_host_module_symbol("tentacle-nlopt.so", RTLD_NOW | RTLD_LOCAL, "tn_nlopt_module_fns",
                                    g_err + sizeof prefix - 1, sizeof g_err - sizeof prefix + 1);
    if (!s) return;
    tn_nlopt_module_entry entry;
    memcpy(&entry, &s, sizeof entry);
    const tn_nlopt_fns *f = entry();
    if (!f || f->size < sizeof *f) {
        snprintf(g_err, sizeof g_err, "the NLopt module tentacle-nlopt.so is of another build (its table has %zu bytes, expected %zu)",
                 f ? f->size : 0, sizeof *f);
        return;
    }
    g_fns = f;
}

const tn_nlopt_fns *tn_nlopt(char *err, size_t err_size) {
    pthread_once(&g_once, load);
    if (!g_fns && err && err_size) snprintf(err, err_size, "%s", g_err);
    return g_fns;
}
