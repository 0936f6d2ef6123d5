/* The host's own modules: shared objects in the folder "tentacle" beside libtentacle-host
 * (build/lib/tentacle/, <libdir>/tentacle/), loaded only by the commands that need the heavy
 * libraries behind them: tentacle-mpi.so (libmpi, under an MPI launcher) and tentacle-plot.so
 * (PLplot and giflib, for figures). Internal to libtentacle-host. */
#ifndef TENTACLE_CORE_HOST_MODULE_H
#define TENTACLE_CORE_HOST_MODULE_H

#include <stddef.h>

/* The folder of the libtentacle that is running (where libtentacle-host is installed, with its
 * modules in tentacle/ and the plugins in tentacle/plugins/) into out; 0, or -1 if it is unknown
 * or longer than size. */
int tn_host_lib_dir(char *out, size_t size);

/* Loads the module FILE (e.g. "tentacle-plot.so") with dlopen's flags and returns the address
 * of its symbol entry; NULL with "PATH cannot be loaded: REASON" in err (err_size bytes). */
void *tn_host_module_symbol(const char *file, int flags, const char *entry, char *err, size_t err_size);

#endif
