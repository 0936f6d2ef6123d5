/* tn_json (json_lazy.h): libjansson loaded on the first call, its functions looked up once. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <pthread.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "json_lazy.h"

/* Written once, under pthread_once, then only read. */
static tn_json_fns g_fns;
static pthread_once_t g_once = PTHREAD_ONCE_INIT;

static void load(void) {
    void *h = dlopen(TN_JANSSON_SONAME, RTLD_NOW | RTLD_LOCAL);
    if (!h) {
        fprintf(stderr, "tentacle: the JSON library %s cannot be loaded: %s\n", TN_JANSSON_SONAME, dlerror());
        exit(1);
    }
#define TN_JSON_LOOKUP(f)                                                                           \
    {                                                                                               \
        void *s = dlsym(h, "json_" #f);                                                             \
        if (!s) {                                                                                   \
            fprintf(stderr, "tentacle: the JSON library %s has no function json_" #f "\n", TN_JANSSON_SONAME); \
            exit(1);                                                                                \
        }                                                                                           \
        memcpy(&g_fns.f, &s, sizeof g_fns.f);                                                       \
    }
    TN_JSON_FNS(TN_JSON_LOOKUP)
#undef TN_JSON_LOOKUP
}

const tn_json_fns *tn_json(void) {
    pthread_once(&g_once, load);
    return &g_fns;
}
