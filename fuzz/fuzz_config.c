/* libFuzzer target: the configuration reader and the option engine on arbitrary text. Each
 * entry read is applied to a table of every option type, and given back as a --set override. */
#include <stdint.h>
#include <stdlib.h>
#include <string.h>

#include <tentacle/host/config.h>
#include <tentacle/options.h>

typedef struct st {
    int b, i, e;
    double d;
    char s[TN_STR_MAX];
    tn_dlist l;
} st;

static const char *const choices[] = { "a", "bb", "ccc", NULL };
static const tn_option table[] = {
    TN_OPT_BOOL_(st, b, "b", "false", "bool"),
    TN_OPT_INT_(st, i, "i", "1", -5, 1000, "int"),
    TN_OPT_DOUBLE_(st, d, "d", "0.5", 0, 1, NULL, "double"),
    TN_OPT_STRING_(st, s, "s", "x", "string"),
    TN_OPT_ENUM_(st, e, "e", "a", choices, "enum"),
    TN_OPT_DLIST_(st, l, "l", "1 2", -INFINITY, INFINITY, 1, TN_LIST_MAX, NULL, "list"),
    TN_OPT_END
};

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    char *text = malloc(size + 1);
    memcpy(text, data, size);
    text[size] = 0;
    tn_context *ctx = tn_context_new(1);
    tn_config *cfg = tn_config_new();
    tn_config_read_string(cfg, ctx, "fuzz.ini", text);
    st s;
    memset(&s, 0, sizeof s);
    tn_options_defaults(ctx, table, &s);
    int n = tn_config_count(cfg);
    for (int k = 0; k < n; k++) {
        const tn_config_entry *e = tn_config_at(cfg, k);
        tn_option_set(ctx, table, &s, e->key, e->value);
        char where[256];
        tn_config_where(e, where, sizeof where);
        char buf[8192];
        snprintf(buf, sizeof buf, "%s.%s=%s", e->section, e->key, e->value);
        tn_config_set(cfg, ctx, buf, k + 1); /* may move the entries: e is not used after it */
    }
    tn_config_set(cfg, ctx, text, 1);
    char out[8192];
    for (const tn_option *o = table; o->name; o++) {
        tn_option_format(o, &s, out, sizeof out);
        st t = s;
        if (tn_option_parse(ctx, o, &t, out) == 0 && o->type == TN_OPT_DOUBLE && t.d != s.d) abort(); /* round trip */
    }
    tn_config_free(cfg);
    tn_context_free(ctx);
    free(text);
    return 0;
}
