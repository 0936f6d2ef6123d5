/* Descriptor snapshots: what the core reads of a plugin's descriptors without running its code,
 * as one line of text that the plugin cache keeps beside the file's key, so that a command can
 * check and print a configuration from the cache without loading the plugin's shared object.
 * A snapshot holds each descriptor's ABI head, kind, name, version, summary, state size, option
 * table (every field), design variables and their design_sigma, whether it has an init, and a
 * model's outputs. A descriptor read back has no code: init, fini and every op are NULL, and
 * ops is NULL but for a model, whose ops table holds only outputs and n_outputs. Doubles are
 * kept as integers where that is exact, else as C99 hex floats, so every bound reads back bit
 * for bit. The format (plugin_snapshot.c) needs no JSON parser. Internal to libtentacle-host
 * (registry.c). */
#ifndef TENTACLE_CORE_PLUGIN_SNAPSHOT_H
#define TENTACLE_CORE_PLUGIN_SNAPSHOT_H

#include <tentacle/plugin.h>

typedef struct tn_snapshot tn_snapshot;

/* The snapshot of n descriptors (already checked by the loader), two texts each (its data,
 * then its summary and help texts) after an RS (0x1e) each, NUL-terminated, without a tab or a
 * newline (malloc'd; the caller frees it); NULL on no memory or a descriptor that cannot be kept
 * (more than TN_MAX_OUTPUTS outputs, a string with an RS, a US (0x1f), a tab or a newline). */
char *tn_snapshot_write(const tn_plugin_desc *const *descs, int n);

/* The index-th descriptor of a snapshot's text (only its texts are parsed), with its summary
 * and help texts when texts is nonzero (else they are NULL), or NULL if there is none or it is
 * malformed. */
tn_snapshot *tn_snapshot_read(const char *text, int index, int texts);

/* The number of descriptors read (1), the i-th (valid until tn_snapshot_free), and whether its
 * plugin has an init. */
int tn_snapshot_count(const tn_snapshot *s);
const tn_plugin_desc *tn_snapshot_at(const tn_snapshot *s, int i);
int tn_snapshot_has_init(const tn_snapshot *s, int i);

/* Frees the snapshot and its descriptors. NULL is allowed. */
void tn_snapshot_free(tn_snapshot *s);

#endif
