/* The plugin cache: which plugins each plugin file holds, so that the loader can list a folder
 * without loading every shared object in it, and load one only when it is needed. One text
 * file, by default $XDG_CACHE_HOME/tentacle/plugins.tsv (else ~/.cache/tentacle/plugins.tsv);
 * TENTACLE_PLUGIN_CACHE names another file, or turns the cache off when empty or "off". An
 * entry is keyed by the file's path, device, inode, size, modification and change times, so a
 * file rebuilt, replaced or touched is loaded again. Only files that loaded and passed every
 * check are entered, each with a snapshot of its descriptors (plugin_snapshot.h) and the
 * verdicts of its plugins' init on the option states it accepted (tn_runtime_open). Internal to
 * libtentacle-host (registry.c). */
#ifndef TENTACLE_CORE_PLUGIN_CACHE_H
#define TENTACLE_CORE_PLUGIN_CACHE_H

typedef struct tn_pcache tn_pcache;

/* What identifies one version of a file. */
typedef struct tn_pcache_key {
    unsigned long long dev, ino, size;
    long long mtime_s, mtime_ns, ctime_s, ctime_ns;
} tn_pcache_key;

/* Reads the cache; NULL when it is turned off or there is no home folder (the loader then
 * loads every file). A missing or unreadable file gives an empty cache. */
tn_pcache *tn_pcache_open(void);

/* The key of the file at path; 0, or -1 if it cannot be stat'ed. */
int tn_pcache_key_of(const char *path, tn_pcache_key *k);

/* The plugins held by the file at path with key k, as "KIND:NAME" separated by spaces (KIND
 * the kind's number), or NULL if the cache has no entry for this version of the file. */
const char *tn_pcache_lookup(const tn_pcache *c, const char *path, const tn_pcache_key *k);

/* The snapshot of the descriptors of the file at path with key k (one line of text, see
 * plugin_snapshot.h), or NULL if the cache has none for this version of the file. */
const char *tn_pcache_snapshot(const tn_pcache *c, const char *path, const tn_pcache_key *k);

/* Enters (or replaces) the file's entry, with its snapshot (NULL for none) and no verdicts.
 * Paths with a tab or a newline, and a plugin list or snapshot with one, are not entered. */
void tn_pcache_put(tn_pcache *c, const char *path, const tn_pcache_key *k, const char *plugins,
                   const char *snapshot);

/* Whether the cache records that the init of the plugin name of the file at path (key k)
 * accepted an option state of this hash. */
int tn_pcache_verdict(const tn_pcache *c, const char *path, const tn_pcache_key *k, const char *name,
                      unsigned long long hash);

/* Records that verdict for the file's entry (which must exist for this version of the file);
 * an entry keeps its last TN_PCACHE_MAX_VERDICTS. */
#define TN_PCACHE_MAX_VERDICTS 32
void tn_pcache_put_verdict(tn_pcache *c, const char *path, const tn_pcache_key *k, const char *name,
                           unsigned long long hash);

/* Writes the cache now if an entry or verdict was put since it was read or last written (as
 * tn_pcache_close does). NULL is allowed. */
void tn_pcache_flush(tn_pcache *c);

/* Writes the cache if an entry was put (to a temporary file renamed into place, dropping the
 * entries of files that no longer exist; a failure to write is ignored), and frees it. NULL
 * is allowed. The entries this process looked up or put come first and are all kept; the
 * others follow, up to TN_PCACHE_MAX_ENTRIES entries in all. */
#define TN_PCACHE_MAX_ENTRIES 128
void tn_pcache_close(tn_pcache *c);

#endif
