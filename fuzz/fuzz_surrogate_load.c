/* libFuzzer target: the surrogate model-file loader (core header, then the plugin's payload)
 * on arbitrary bytes. A file that loads must also predict without crashing. */
#define _POSIX_C_SOURCE 200809L
#include <stdint.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include <tentacle/host/registry.h>
#include <tentacle/host/surr.h>

static tn_registry *reg;
static tn_context *ctx;

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size);
int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size) {
    if (!reg) {
        ctx = tn_context_new(1);
        tn_context_set_log(ctx, NULL, NULL, TN_LOG_ERROR);
        reg = tn_registry_new();
        tn_registry_scan(reg, ctx, TN_FUZZ_PLUGIN_DIR);
    }
    char path[64];
    snprintf(path, sizeof path, "/tmp/tn_fuzz_model_%d", (int)getpid());
    FILE *f = fopen(path, "wb");
    if (!f) return 0;
    fwrite(data, 1, size, f);
    fclose(f);
    tn_surr *s = NULL;
    if (tn_surr_load_registry(reg, ctx, path, NULL, &s) == 0) {
        int dim = tn_surr_dim(s), nout = tn_surr_nout(s);
        if (dim > 0 && dim <= 64 && nout > 0 && nout <= 64) {
            double x[64] = { 0 }, y[64];
            tn_surr_predict(s, ctx, 1, x, y, NULL, NULL);
        }
        tn_surr_free(s);
    }
    tn_error_clear(ctx);
    unlink(path);
    return 0;
}
