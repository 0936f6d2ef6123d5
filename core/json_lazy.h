/* jansson, reached through a table of its functions that core/json_lazy.c fills on the first
 * call (dlopen of libjansson), so that the commands that read or write no JSON (config without
 * -c, plugins, --version, simulate without --json) do not map libjansson at their start
 * (issue 17: 7 page faults and 9 system calls). The host's and the command's sources include
 * this header instead of <jansson.h>: it includes jansson's header (its types and macros) and
 * then names each function they call after the table's member (json_object_get(o, k) calls
 * tn_json()->object_get(o, k)); a jansson function they start calling is added to TN_JSON_FNS
 * (the link of the command fails until it is). The plot module links jansson itself. Internal
 * to libtentacle-host. */
#ifndef TENTACLE_CORE_JSON_LAZY_H
#define TENTACLE_CORE_JSON_LAZY_H

#include <jansson.h>

/* Every jansson function the host and the command call (without the json_ prefix). */
#define TN_JSON_FNS(X)                                                                         \
    X(array) X(array_append_new) X(array_get) X(array_size) X(delete) X(dumpf) X(dumps)         \
    X(integer) X(integer_value) X(loadf) X(null) X(number_value) X(object) X(object_get)        \
    X(object_iter) X(object_iter_key) X(object_iter_next) X(object_iter_value)                  \
    X(object_key_to_iter) X(object_set_new) X(real) X(string) X(string_value)

/* The table: each member has its jansson function's type. */
typedef struct tn_json_fns {
#define TN_JSON_MEMBER(f) __typeof__(json_##f) *f;
    TN_JSON_FNS(TN_JSON_MEMBER)
#undef TN_JSON_MEMBER
} tn_json_fns;

/* The table, libjansson loaded on the first call (thread-safe). If it cannot be loaded, or
 * lacks one of the functions, the process ends with exit status 1 and a message naming the
 * library and the reason on stderr, as the dynamic loader would have refused to start it. */
const tn_json_fns *tn_json(void);

#define json_array (tn_json()->array)
#define json_array_append_new (tn_json()->array_append_new)
#define json_array_get (tn_json()->array_get)
#define json_array_size (tn_json()->array_size)
#define json_delete (tn_json()->delete)
#define json_dumpf (tn_json()->dumpf)
#define json_dumps (tn_json()->dumps)
#define json_integer (tn_json()->integer)
#define json_integer_value (tn_json()->integer_value)
#define json_loadf (tn_json()->loadf)
#define json_null (tn_json()->null)
#define json_number_value (tn_json()->number_value)
#define json_object (tn_json()->object)
#define json_object_get (tn_json()->object_get)
#define json_object_iter (tn_json()->object_iter)
#define json_object_iter_key (tn_json()->object_iter_key)
#define json_object_iter_next (tn_json()->object_iter_next)
#define json_object_iter_value (tn_json()->object_iter_value)
#define json_object_key_to_iter (tn_json()->object_key_to_iter)
#define json_object_set_new (tn_json()->object_set_new)
#define json_real (tn_json()->real)
#define json_string (tn_json()->string)
#define json_string_value (tn_json()->string_value)

/* jansson's inline json_decref, calling json_delete through the table. */
static inline void tn_json_decref(json_t *j) {
    if (j && j->refcount != (size_t)-1 && JSON_INTERNAL_DECREF(j) == 0) json_delete(j);
}
#define json_decref(j) tn_json_decref(j)

#endif
