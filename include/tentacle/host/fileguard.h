/* tentacle: guards for reading files a user may point anywhere (a FIFO, /dev/zero, a
 * directory, a huge file), and the advisory lock of an output folder. */
#ifndef TENTACLE_FILEGUARD_H
#define TENTACLE_FILEGUARD_H

#include <stddef.h>

#include "tentacle/context.h"
#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

/** The largest configuration or study.ini read: 16 MiB. */
#define TN_MAX_CONFIG_BYTES (16L << 20)
/** The largest CSV table read (history.csv, front.csv, samples.csv): 1 GiB. */
#define TN_MAX_TABLE_BYTES (1L << 30)

/** 0 when path is a regular file of at most max bytes (after following symbolic links); else
 * TN_ERR_INVALID naming the file and what it is, or TN_ERR_IO when it cannot be examined. */
TN_API int tn_file_check(tn_context *ctx, const char *path, long max);

/** Reads a whole regular file of at most max bytes into a NUL-terminated malloc'd buffer
 * (*len its length, which may contain NUL bytes); NULL with the error in ctx (*rc its code,
 * TN_ERR_IO with errno ENOENT when the file does not exist). */
TN_API char *tn_file_read(tn_context *ctx, const char *path, long max, size_t *len, int *rc);

/** Takes the advisory lock of the output folder dir (DIR/.lock, holding the PID), for as long
 * as the returned descriptor stays open; -1 with TN_ERR_STORE in ctx when another process
 * holds it (the message names the folder and that PID) or when it cannot be taken. */
TN_API int tn_dir_lock(tn_context *ctx, const char *dir);

#ifdef __cplusplus
}
#endif
#endif
