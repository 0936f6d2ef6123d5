/* tentacle: a study's output folder: its checks, study.ini and the store, and the files written
 * into it atomically. */
#ifndef TENTACLE_OUTDIR_H
#define TENTACLE_OUTDIR_H

#include "tentacle/host/runtime.h"
#include "tentacle/host/store.h"

#ifdef __cplusplus
extern "C" {
#endif

/** Prepares an output folder: creates it, refuses one holding another configuration (compared
 * with its study.ini, ignoring [study] threads, progress and output), refuses an existing study
 * without resume when require_new is set, writes study.ini (atomically) and opens the store.
 * Nothing is written before every check has passed. */
TN_API int tn_outdir_open(const tn_runtime *rt, tn_context *ctx, const char *dir, int resume,
                          int require_new, const tn_output_desc *outputs, int nout, tn_store **st);

/** Writes text to DIR/name through a temporary file and a rename: never half-written. */
TN_API int tn_write_file_atomic(tn_context *ctx, const char *dir, const char *name, const char *text);

#ifdef __cplusplus
}
#endif
#endif
