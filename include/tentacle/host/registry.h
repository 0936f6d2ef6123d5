/* tentacle: the plugin loader and registry. */
#ifndef TENTACLE_REGISTRY_H
#define TENTACLE_REGISTRY_H

#include "tentacle/plugin.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_registry tn_registry;

/** A new empty registry; NULL on no memory. */
TN_API tn_registry *tn_registry_new(void);

/** Unloads every plugin and frees the registry. NULL is allowed. */
TN_API void tn_registry_free(tn_registry *reg);

/** Loads one shared object. Refuses, naming the file and the reason, and closing the handle:
 * no entry symbol (saying so when a C++-mangled one is there), another ABI major, a newer
 * minor, a descriptor or ops table smaller than the 2.0 layout, an unknown kind, a missing
 * name or ops, a NULL required op (named), a faulty option table (a default that does not
 * parse or lies out of range, a name declared twice, a field outside the state), a name
 * already loaded for the kind. Returns TN_ERR_PLUGIN on refusal and remembers it
 * (tn_registry_refused_at). */
TN_API int tn_registry_load(tn_registry *reg, tn_context *ctx, const char *path);

/** Loads every "*.so" of a folder, in name order. A refused file is logged as a warning and
 * skipped; a name already loaded from an earlier folder is skipped silently (first match
 * wins). Returns the number loaded, or a negative status if the folder cannot be read. */
TN_API int tn_registry_scan(tn_registry *reg, tn_context *ctx, const char *dir);

/** Loads the search path, first match wins: the extra folders (--plugin-path), then
 * TENTACLE_PLUGIN_PATH (colon separated), then the build tree's plugins folder when the
 * running program is in the build tree, then the install folder. A file that the plugin cache
 * holds unchanged (same path, device, inode, size, modification and change times; the cache
 * is $XDG_CACHE_HOME/tentacle/plugins.tsv, else ~/.cache/tentacle/plugins.tsv, or the file
 * TENTACLE_PLUGIN_CACHE names, "off" for none) is only listed, by its plugins' kinds and names:
 * it is loaded, with every check of tn_registry_load, when tn_registry_find (or find_any)
 * looks one of its plugins up, or when tn_registry_count or tn_registry_at reads the whole
 * registry; a refusal then is remembered as the scan's would be, and the plugin is not found.
 * Every other file is loaded now, and entered in the cache when it passes. A lookup that loads
 * a file changes the registry: look plugins up from one thread at a time (tn_runtime_open
 * loads the selected plugins' files before any simulation thread starts). */
TN_API int tn_registry_load_search_path(tn_registry *reg, tn_context *ctx,
                                        const char *const *extra, int nextra);

/** The number of plugins (loading every file only listed so far). */
TN_API int tn_registry_count(const tn_registry *reg);

/** The i-th plugin's descriptor, and the file it came from (file may be NULL); loads every file
 * only listed so far. */
TN_API const tn_plugin_desc *tn_registry_at(const tn_registry *reg, int i, const char **file);

/** The plugin of a kind with this name, or NULL. */
TN_API const tn_plugin_desc *tn_registry_find(const tn_registry *reg, int kind, const char *name);

/** The plugin of a kind with this name without loading its file when the plugin cache holds a
 * snapshot of its descriptor: the loaded descriptor if its file is loaded, else the snapshot's
 * (data only: init, fini and every op NULL, ops NULL but for a model, whose ops table holds
 * only its outputs), else as tn_registry_find (which loads the file). NULL if there is no such
 * plugin. For what the core reads of a plugin without running it: its name, version, summary,
 * options, state size, design variables and outputs. A snapshot stays valid (and stays a
 * snapshot, even once the file is loaded) until the registry is freed. */
TN_API const tn_plugin_desc *tn_registry_peek(const tn_registry *reg, int kind, const char *name);

/** As tn_registry_peek, but a snapshot is read without its texts (its summary and the help of
 * its options and design variables are NULL): what checking and writing a configuration read,
 * at half the cost. */
TN_API const tn_plugin_desc *tn_registry_peek_data(const tn_registry *reg, int kind, const char *name);

/** Whether desc, from tn_registry_peek or tn_registry_peek_data, is a snapshot rather than a
 * loaded descriptor. */
TN_API int tn_registry_is_snapshot(const tn_registry *reg, const tn_plugin_desc *desc);

/** Whether the plugin's init is known to accept an option state whose tn_hash_bytes is
 * state_hash without running it: 1 if the plugin has no init, or if the plugin cache records
 * (tn_registry_note_init_ok) that the init of this version of its file returned 0 on such a
 * state; else 0. */
TN_API int tn_registry_init_known_ok(const tn_registry *reg, int kind, const char *name,
                                     uint64_t state_hash);

/** Records in the plugin cache (written when the registry is freed) that the plugin's init
 * returned 0 on an option state whose hash is state_hash. Nothing without a cache. */
TN_API void tn_registry_note_init_ok(const tn_registry *reg, int kind, const char *name,
                                     uint64_t state_hash);

/** The file a loaded descriptor (or a snapshot from tn_registry_peek) came from, or NULL (a
 * descriptor the registry does not hold, or one added with tn_registry_add: its origin). Loads
 * nothing. */
TN_API const char *tn_registry_file(const tn_registry *reg, const tn_plugin_desc *desc);

/** The plugin of any kind with this name (the first), or NULL. */
TN_API const tn_plugin_desc *tn_registry_find_any(const tn_registry *reg, const char *name);

/** The number of refusals remembered (each file or descriptor refused by load or scan). */
TN_API int tn_registry_refused_count(const tn_registry *reg);

/** The i-th refusal's message ("FILE: refused: reason"); kind, name and file (each may be
 * NULL) receive the refused plugin's kind and name (0 and NULL if the file was refused before
 * a descriptor could be read) and the file. Valid until the registry is freed. */
TN_API const char *tn_registry_refused_at(const tn_registry *reg, int i, int *kind,
                                          const char **name, const char **file);

/** The message of the refusal of a plugin of this kind and name, or NULL if none was refused. */
TN_API const char *tn_registry_refusal(const tn_registry *reg, int kind, const char *name);

/** Registers a descriptor linked into the program (tests, built-ins); same checks as load. */
TN_API int tn_registry_add(tn_registry *reg, tn_context *ctx, const tn_plugin_desc *desc,
                           const char *origin);

#ifdef __cplusplus
}
#endif
#endif
