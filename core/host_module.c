/* The host's modules (host_module.h): found beside the libtentacle that is running (the folder
 * of libtentacle-host too), so that a build tree and an installed (or moved) tree each load
 * their own. */
#define _GNU_SOURCE
#include <dlfcn.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/context.h>

#include "host_module.h"

int tn_host_lib_dir(char *out, size_t size) {
    Dl_info info;
    /* tn_version is libtentacle's: the host may be linked into the program that runs */
    char *lib = dladdr((void *)tn_version, &info) && info.dli_fname ? realpath(info.dli_fname, NULL) : NULL;
    if (!lib) return -1;
    char *slash = strrchr(lib, '/');
    int n = slash ? snprintf(out, size, "%.*s", (int)(slash - lib), lib) : -1;
    free(lib);
    return n > 0 && (size_t)n < size ? 0 : -1;
}

void *tn_host_module_symbol(const char *file, int flags, const char *entry, char *err, size_t err_size) {
    char dir[PATH_MAX], path[PATH_MAX + 64];
    if (tn_host_lib_dir(dir, sizeof dir)) {
        snprintf(err, err_size, "%s cannot be loaded: the folder of libtentacle is unknown", file);
        return NULL;
    }
    snprintf(path, sizeof path, "%s/tentacle/%s", dir, file);
    void *h = dlopen(path, flags);
    void *sym = h ? dlsym(h, entry) : NULL;
    if (!sym) snprintf(err, err_size, "%s cannot be loaded: %s", path, dlerror());
    return sym;
}
