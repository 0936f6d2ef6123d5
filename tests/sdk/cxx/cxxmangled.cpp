// A C++ plugin that defines its entry by hand without extern "C": the loader refuses it and
// says that it found the C++-mangled name.
#include <tentacle/plugin.h>

__attribute__((visibility("default"))) const tn_plugin_desc *const *tn_plugin_entry(void);
__attribute__((visibility("default"))) const tn_plugin_desc *const *tn_plugin_entry(void) {
    return NULL;
}
