/* tentacle: the study configuration as read: INI files (inih) and --set overrides, every
 * entry with the file and line it came from. Validation against the option tables is the
 * runtime's job (runtime.h). */
#ifndef TENTACLE_CONFIG_H
#define TENTACLE_CONFIG_H

#include "tentacle/context.h"
#include "tentacle/export.h"

#ifdef __cplusplus
extern "C" {
#endif

typedef struct tn_config_entry {
    char *section;
    char *key;
    char *value;
    char *file;  /* the file, or "--set" for a command-line override */
    int line;    /* 1-based line in the file, or the index of the --set flag */
} tn_config_entry;

typedef struct tn_config tn_config;

/** A new empty configuration; NULL on no memory. */
TN_API tn_config *tn_config_new(void);

/** Frees a configuration. NULL is allowed. */
TN_API void tn_config_free(tn_config *cfg);

/** Reads an INI file. Refuses a missing or unreadable file, a syntax error, a key outside any
 * section and a key given twice in one section, each naming the file and line. */
TN_API int tn_config_read_file(tn_config *cfg, tn_context *ctx, const char *path);

/** Reads INI text; name stands for the file in messages. */
TN_API int tn_config_read_string(tn_config *cfg, tn_context *ctx, const char *name,
                                 const char *text);

/** Applies an override "section.key=value" (the index-th --set flag, for messages). */
TN_API int tn_config_set(tn_config *cfg, tn_context *ctx, const char *assignment, int index);

/** The number of entries. */
TN_API int tn_config_count(const tn_config *cfg);

/** The i-th entry, in the order read (overrides replace the value in place). The pointer is
 * valid until the configuration next changes. */
TN_API const tn_config_entry *tn_config_at(const tn_config *cfg, int i);

/** The entry for section.key, or NULL. */
TN_API const tn_config_entry *tn_config_find(const tn_config *cfg, const char *section,
                                             const char *key);

/** "FILE:LINE" or "--set #N" for an entry, into buf. */
TN_API const char *tn_config_where(const tn_config_entry *e, char *buf, size_t size);

#ifdef __cplusplus
}
#endif
#endif
