/* Descriptor snapshots: what the core reads of a plugin's descriptors without running its code,
 * as one line of JSON that the plugin cache keeps beside the file's key, so that a command can
 * check and print a configuration from the cache without loading the plugin's shared object.
 * A snapshot holds each descriptor's ABI head, kind, name, version, summary, state size, option
 * table (every field), design variables and their design_sigma, whether it has an init, and a
 * model's outputs. A descriptor read back has no code: init, fini and every op are NULL, and
 * ops is NULL but for a model, whose ops table holds only outputs and n_outputs. Doubles are
 * kept as C99 hex floats, so every bound reads back bit for bit. Internal to libtentacle-host
 * (registry.c). */
#ifndef TENTACLE_CORE_PLUGIN_SNAPSHOT_H
#define TENTACLE_CORE_PLUGIN_SNAPSHOT_H

#include <tentacle/plugin.h>

typedef struct tn_snapshot tn_snapshot;

/* The snapshot of n descriptors (already checked by the loader) as a NUL-terminated line of
 * JSON without a tab or a newline (malloc'd; the caller frees it), or NULL on no memory or a
 * descriptor that cannot be kept (more than TN_MAX_OUTPUTS outputs). */
char *tn_snapshot_write(const tn_plugin_desc *const *descs, int n);

/* The descriptors of a snapshot's text, or NULL if it is malformed. */
tn_snapshot *tn_snapshot_read(const char *text);

/* The number of descriptors, the i-th (valid until tn_snapshot_free), and whether its plugin
 * has an init. */
int tn_snapshot_count(const tn_snapshot *s);
const tn_plugin_desc *tn_snapshot_at(const tn_snapshot *s, int i);
int tn_snapshot_has_init(const tn_snapshot *s, int i);

/* Frees the snapshot and its descriptors. NULL is allowed. */
void tn_snapshot_free(tn_snapshot *s);

#endif
